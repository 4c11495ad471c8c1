-- A PNMM block resting on a frictional wall (the sliding_block set-up with phi = 40 deg >
-- theta = 30 deg: it sticks) with a weak band across its middle (c = sigma_t = 10 kPa,
-- about twice what the block's weight gives it) that a pressure ramped on the top breaks
-- after some steps (the Mohr radius grows by p/2: first links at t = 10 ms). The run stops
-- at 11 ms: in the next step loose band particles fly off at 1.7 km/s, more than twice
-- this rock's P-wave speed, and the stepper stops the run as diverged
-- (Stepper::check_bounded; small fragments in contact, as in examples/brazilian_disc,
-- "Solver problems"). tests/pnmm_contact
-- checks that the wall contacts keep their states through the fracture events.
local theta = math.rad(30)
local g = 9.81
model.new{ title = "block splitting on a wall", plane = "strain", gravity = {g * math.sin(theta), -g * math.cos(theta)} }
geom.domain{ polygon = {{0, 0}, {0.5, 0}, {0.5, 0.25}, {0, 0.25}}, edges = {"bottom", "right", "top", "left"} }
cover.mesh{ size = 0.125 }
material.define("rock", { E = 1e9, nu = 0.25, rho = 2000, tensile = 1e12, cohesion = 1e12, friction = 40 })
material.define("weak", { E = 1e9, nu = 0.25, rho = 2000, tensile = 1e4, cohesion = 1e4, friction = 0 })
material.assign(range.all(), "rock")
material.assign(range.box{ min = {0.23, -1}, max = {0.27, 1} }, "weak")
zone.method("pnmm", range.all(), { particle_size = 0.035 })
contact.params{ kn = 1e10, friction = 40 }
wall.add{ name = "slope", point = {0.25, 0}, normal = {0, 1}, friction = 40 }
bc.pressure(range.boundary("top"), {{0, 0}, {0.02, 4e4}})
model.solve{ time = param.time or 0.011, dt = 1e-3, scheme = "newmark", gamma = 0.6, beta = 0.3025 }
