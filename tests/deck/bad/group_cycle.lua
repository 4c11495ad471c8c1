-- A group defined through itself.
geom.domain{ polygon = {{0,0},{10,0},{10,10},{0,10}}, edges = {"bottom","right","top","left"} }
cover.mesh{ size = 1 }
material.define("granite", { E = 60e9, nu = 0.25, rho = 2650 })
material.assign(range.all(), "granite")
zone.group("a", range.group("b"))
zone.group("b", range.group("a") + range.all())
bc.fix(range.boundary("bottom"), "y")
model.solve{ static = true }
