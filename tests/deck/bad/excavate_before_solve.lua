-- An excavation before any stage: there is no solved, pre-stressed state to excavate.
geom.domain{ polygon = {{0,0},{10,0},{10,10},{0,10}}, edges = {"bottom","right","top","left"} }
cover.mesh{ size = 1 }
material.define("granite", { E = 60e9, nu = 0.25, rho = 2650 })
material.assign(range.all(), "granite")
model.excavate{ circle = {center = {5, 5}, radius = 1}, name = "tunnel" }
model.solve{ static = true }
