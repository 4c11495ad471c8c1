-- A P-wave hitting a viscous (Lysmer) boundary head-on: a plane-strain strip held on
-- rollers top and bottom (so the strain is uniaxial and the wave is a P-wave of speed
-- c_p = sqrt(M/rho)), a compressive Hann pulse on the left end, dashpots on the right end.
local L, H = 10.0, 0.5
local h = param.h or 0.1
local T = 1e-3
model.new{ title = "p wave", plane = "strain" }
geom.domain{ polygon = {{0, 0}, {L, 0}, {L, H}, {0, H}}, edges = {"bottom", "right", "top", "left"} }
cover.mesh{ size = h }
material.define("rock", { E = 60e9, nu = 0.25, rho = 2650 })
material.assign(range.all(), "rock")
bc.fix(range.boundary{"bottom", "top"}, "y")
bc.pressure(range.boundary("left"), function(t)
  if t <= 0 or t >= T then return 0 end
  return 0.5e6 * (1 - math.cos(2 * math.pi * t / T))
end)
if param.viscous ~= 0 then bc.viscous(range.boundary("right")) end
history.add("sxx_mid", "stress_xx", {L / 2, H / 2})
history.add("Ek", "kinetic_energy")
history.add("Es", "strain_energy")
model.solve{ time = 4.2e-3, dt = param.dt or 5e-6, scheme = param.scheme or "newmark" }
