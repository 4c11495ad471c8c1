-- A zone.adaptive with a buffer that is not a whole number of rings.
geom.domain{ polygon = {{0,0},{10,0},{10,10},{0,10}}, edges = {"bottom","right","top","left"} }
cover.mesh{ size = 1 }
material.define("granite", { E = 60e9, nu = 0.25, rho = 2650, tensile = 10e6, cohesion = 30e6, friction = 35 })
material.assign(range.all(), "granite")
zone.adaptive(range.all(), { particle_size = 0.5, buffer = 1.5 })
bc.fix(range.boundary("bottom"), "y")
model.solve{ static = true }
