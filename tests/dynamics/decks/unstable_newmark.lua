-- A free plate (no supports, so no penalty springs: the highest mode is that of the mesh)
-- struck by a traction step and integrated by Newmark with beta = 0.05 < gamma / 2,
-- which is stable only for omega_max dt <= (gamma/2 - beta)^(-1/2) = 2.24. Beyond that dt
-- the solution must blow up and the stepper must stop it with an error
-- (Stepper::check_bounded), not write overflowing fields. Used by tests/dynamics (Runaway.*).
model.new{ title = "unstable_newmark", plane = "stress" }
geom.domain{ polygon = {{0, 0}, {4, 0}, {4, 0.5}, {0, 0.5}}, edges = {"bottom", "right", "top", "left"} }
cover.mesh{ size = 0.125 }
material.define("rock", { E = 20e9, nu = 0.25, rho = 2500 })
material.assign(range.all(), "rock")
bc.traction(range.boundary("right"), { 1e6, 0 })
model.solve{ time = param.time or 0.04, dt = param.dt or 2e-4, beta = 0.05, gamma = 0.5 }
