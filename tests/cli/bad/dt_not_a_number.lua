model.new{ plane = "strain" }
geom.domain{ polygon = {{0, 0}, {4, 0}, {4, 2}, {0, 2}}, edges = {"bottom", "right", "top", "left"} }
cover.mesh{ size = 0.5 }
material.define("rock", { E = 10e9, nu = 0.25, rho = 2500, tensile = 5e6, cohesion = 10e6, friction = 30 })
material.assign(range.all(), "rock")
zone.method("pnmm", range.all(), { particle_size = 0.25 })
bc.fix(range.boundary("bottom"), "xy")
model.solve{ time = 1e-3, dt = "fast" }
