-- Found by fuzz/ (a mutated brazilian_disc deck): a wall placed through the model. The
-- particles behind it were pushed through from the first step and the step halvings of
-- that deep contact made the run crawl (45 s for two steps); now the build refuses it.
model.new{ title = "a platen 0.1 m into the block" }
geom.domain{ polygon = {{0, 0}, {1, 0}, {1, 1}, {0, 1}} }
cover.mesh{ size = 0.25 }
material.define("rock", { E = 60e9, nu = 0.25, rho = 2650, tensile = 10e6, cohesion = 40e6, friction = 40 })
material.assign(range.all(), "rock")
zone.method("pnmm", range.all(), { particle_size = 0.1 })
wall.add{ name = "platen", point = {0, 0.9}, normal = {0, -1} }
model.solve{ time = 1e-4, dt = 1e-6 }
