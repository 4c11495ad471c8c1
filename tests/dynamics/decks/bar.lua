-- A 1D bar: a plane-stress strip with free lateral edges (E = 60 GPa, rho = 2650), loaded
-- at its left end by a compressive Hann pulse p(t) = P/2 (1 - cos(2 pi t / T)), 0 <= t <= T,
-- several times longer than the strip height. The right end is free: the pulse comes back
-- as tension. With nu = 0 the strip is exactly 1D (bar velocity c0 = sqrt(E/rho)).
local L, H = 10.0, 0.5
local h = param.h or 0.1
local T = param.T or 1e-3            -- pulse duration, s (wavelength c0 T = 4.8 m ~ 10 H)
local P = 1e6                        -- Pa
model.new{ title = "bar", plane = "stress" }
geom.domain{ polygon = {{0, 0}, {L, 0}, {L, H}, {0, H}}, edges = {"bottom", "right", "top", "left"} }
cover.mesh{ size = h }
material.define("rock", { E = 60e9, nu = param.nu or 0, rho = 2650 })
material.assign(range.all(), "rock")
bc.pressure(range.boundary("left"), function(t)
  if t <= 0 or t >= T then return 0 end
  return P / 2 * (1 - math.cos(2 * math.pi * t / T))
end)
if param.viscous then bc.viscous(range.boundary("right")) end
history.add("sxx_mid", "stress_xx", {L / 2, H / 2})
history.add("vx_mid", "velocity_x", {L / 2, H / 2})
history.add("ax_mid", "acceleration_x", {L / 2, H / 2})
history.add("ux_end", "displacement_x", {L, H / 2})
history.add("Ek", "kinetic_energy")
history.add("Es", "strain_energy")
model.solve{ time = param.time or 4.3e-3, dt = param.dt or 5e-6, scheme = param.scheme or "newmark",
             mass = param.mass }
