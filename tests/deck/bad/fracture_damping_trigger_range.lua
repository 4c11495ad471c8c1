-- fracture_damping_trigger outside [0, 1].
geom.domain{ polygon = {{0,0},{10,0},{10,10},{0,10}}, edges = {"bottom","right","top","left"} }
cover.mesh{ size = 1 }
material.define("granite", { E = 60e9, nu = 0.25, rho = 2650 })
material.assign(range.all(), "granite")
bc.fix(range.boundary("bottom"), "y")
model.solve{ static = true }
model.solve{ time = 0.01, fracture_damping_trigger = -0.2 }
