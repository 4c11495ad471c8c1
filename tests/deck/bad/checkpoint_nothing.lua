-- output.checkpoint that says neither when nor how often.
geom.domain{ polygon = {{0,0},{10,0},{10,10},{0,10}}, edges = {"bottom","right","top","left"} }
cover.mesh{ size = 1 }
material.define("granite", { E = 60e9, nu = 0.25, rho = 2650 })
material.assign(range.all(), "granite")
output.checkpoint{ keep = true }
bc.fix(range.boundary("bottom"), "y")
model.solve{ time = 1e-3 }
