-- A static stage takes no damping (deck check).
geom.domain{ polygon = {{0, 0}, {1, 0}, {1, 1}, {0, 1}} }
cover.mesh{ size = 0.5 }
material.define("rock", { E = 1e9, nu = 0.2, rho = 2000 })
material.assign(range.all(), "rock")
model.solve{ static = true, damping = { alpha = 1 } }
