-- A link failure criterion that does not exist ("principal" or "facet").
geom.domain{ polygon = {{0,0},{10,0},{10,10},{0,10}}, edges = {"bottom","right","top","left"} }
cover.mesh{ size = 1 }
material.define("granite", { E = 60e9, nu = 0.25, tensile = 10e6, cohesion = 30e6, friction = 35, criterion = "mohr" })
material.assign(range.all(), "granite")
bc.fix(range.boundary("bottom"), "y")
model.solve{ static = true }
