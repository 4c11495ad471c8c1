-- A wall force history of a wall never added.
geom.domain{ polygon = {{0,0},{10,0},{10,10},{0,10}}, edges = {"bottom","right","top","left"} }
cover.mesh{ size = 1 }
material.define("granite", { E = 60e9, nu = 0.25, rho = 2650 })
material.assign(range.all(), "granite")
bc.fix(range.boundary("bottom"), "y")
history.add("F", "wall_force_y", "platten")
wall.add{ name = "platen", point = {0, 10}, normal = {0, -1} }
model.solve{ static = true }
