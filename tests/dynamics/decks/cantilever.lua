-- Free vibration of a cantilever (4 m x 0.5 m, plane stress, held at x = 0 by penalty
-- springs): a tip load holds it bent in the static stage (t = 0) and is gone for t > 0,
-- so the dynamic stage is an undamped free vibration.
local h = param.h or 0.125
model.new{ title = "cantilever", plane = "stress" }
geom.domain{ polygon = {{0, 0}, {4, 0}, {4, 0.5}, {0, 0.5}}, edges = {"bottom", "right", "top", "left"} }
cover.mesh{ size = h }
material.define("rock", { E = 20e9, nu = 0.25, rho = 2500 })
material.assign(range.all(), "rock")
bc.fix(range.boundary("left"), "xy")
bc.traction(range.boundary("right"), { 0, function(t) if t <= 0 then return -1e6 end return 0 end })
history.add("uy_tip", "displacement_y", {4, 0.25})
history.add("vy_tip", "velocity_y", {4, 0.25})
history.add("Ek", "kinetic_energy")
history.add("Es", "strain_energy")
model.solve{ static = true }
-- the first bending period is about 70 ms (omega1 ~ 90 rad/s): 1000 steps of 2e-5 s take it
-- through its straight position, where nearly all the energy is kinetic
model.solve{ time = param.time or 0.02, dt = param.dt or 2e-5, scheme = param.scheme or "newmark",
             mass = param.mass, damping = { alpha = param.alpha or 0, beta = param.beta or 0 } }
