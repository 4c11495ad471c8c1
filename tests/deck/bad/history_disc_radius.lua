-- A stress history over a disc of zero radius.
geom.domain{ polygon = {{0,0},{10,0},{10,10},{0,10}}, edges = {"bottom","right","top","left"} }
cover.mesh{ size = 1 }
material.define("granite", { E = 60e9, nu = 0.25, rho = 2650 })
material.assign(range.all(), "granite")
history.add("s", "stress_yy", {5, 5}, { radius = 0 })
bc.fix(range.boundary("bottom"), "y")
model.solve{ static = true }
