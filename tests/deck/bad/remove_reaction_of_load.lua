-- A traction has no reaction to keep or release.
geom.domain{ polygon = {{0,0},{10,0},{10,10},{0,10}}, edges = {"bottom","right","top","left"} }
cover.mesh{ size = 1 }
material.define("granite", { E = 60e9, nu = 0.25, rho = 2650 })
material.assign(range.all(), "granite")
bc.fix(range.boundary("bottom"), "xy")
local push = bc.traction(range.boundary("top"), {0, -1e6})
model.solve{ static = true }
push:remove{ reaction = "keep" }
model.solve{ static = true }
