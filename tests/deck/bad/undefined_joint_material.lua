-- A joint whose material is not defined.
geom.domain{ polygon = {{0,0},{10,0},{10,10},{0,10}}, edges = {"bottom","right","top","left"} }
geom.joint{ polyline = { {1,1}, {4,4} }, material = "smoth" }
joint.define("smooth", { kn = 1e9, ks = 1e9 })
cover.mesh{ size = 1 }
material.define("granite", { E = 60e9, nu = 0.25, rho = 2650 })
material.assign(range.all(), "granite")
bc.fix(range.boundary("bottom"), "y")
model.solve{ static = true }
