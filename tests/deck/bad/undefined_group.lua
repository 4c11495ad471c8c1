-- range.group names a group never defined.
geom.domain{ polygon = {{0,0},{10,0},{10,10},{0,10}}, edges = {"bottom","right","top","left"} }
cover.mesh{ size = 1 }
material.define("granite", { E = 60e9, nu = 0.25, rho = 2650 })
material.assign(range.all(), "granite")
zone.group("near", range.circle{ center = {5, 5}, radius = 2 })
zone.method("pnmm", range.group("nera"), { particle_size = 0.1 })
bc.fix(range.boundary("bottom"), "y")
model.solve{ static = true }
