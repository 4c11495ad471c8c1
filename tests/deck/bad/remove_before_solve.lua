-- A fixity removed before any stage uses it.
geom.domain{ polygon = {{0,0},{10,0},{10,10},{0,10}}, edges = {"bottom","right","top","left"} }
cover.mesh{ size = 1 }
material.define("granite", { E = 60e9, nu = 0.25, rho = 2650 })
material.assign(range.all(), "granite")
local base = bc.fix(range.boundary("bottom"), "y")
base:remove()
model.solve{ static = true }
