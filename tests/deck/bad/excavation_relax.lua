-- A negative relaxation time.
geom.domain{ polygon = {{0,0},{10,0},{10,10},{0,10}}, edges = {"bottom","right","top","left"} }
cover.mesh{ size = 1 }
material.define("granite", { E = 60e9, nu = 0.25, rho = 2650 })
material.assign(range.all(), "granite")
bc.fix(range.boundary("bottom"), "xy")
model.solve{ static = true }
model.excavate{ circle = {center = {5, 5}, radius = 1}, name = "tunnel", relax = -1 }
model.solve{ time = 0.01 }
