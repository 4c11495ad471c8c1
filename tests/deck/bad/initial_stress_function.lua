-- A stress.initial component as a function of time instead of position.
geom.domain{ polygon = {{0,0},{10,0},{10,10},{0,10}}, edges = {"bottom","right","top","left"} }
cover.mesh{ size = 1 }
material.define("granite", { E = 60e9, nu = 0.25, rho = 2650 })
material.assign(range.all(), "granite")
bc.fix(range.boundary("bottom"), "y")
stress.initial(range.all(), { syy = function(t) return -1e6 * t end })
model.solve{ static = true }
