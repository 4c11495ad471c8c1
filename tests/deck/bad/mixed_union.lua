-- An area range united with a boundary range.
geom.domain{ polygon = {{0,0},{10,0},{10,10},{0,10}}, edges = {"bottom","right","top","left"} }
cover.mesh{ size = 1 }
material.define("granite", { E = 60e9, nu = 0.25, rho = 2650 })
material.assign(range.all(), "granite")
bc.fix(range.boundary("bottom") + range.box{ min = {0,0}, max = {1,1} }, "y")
model.solve{ static = true }
