-- A disc's mean for a displacement (only the stresses are averaged over a disc).
geom.domain{ polygon = {{0,0},{10,0},{10,10},{0,10}}, edges = {"bottom","right","top","left"} }
cover.mesh{ size = 1 }
material.define("granite", { E = 60e9, nu = 0.25, rho = 2650 })
material.assign(range.all(), "granite")
history.add("u", "displacement_x", {5, 5}, { radius = 0.5 })
bc.fix(range.boundary("bottom"), "y")
model.solve{ static = true }
