-- A tone burst (Hann-windowed sine, f, n cycles) travels along a 1D strip (plane stress,
-- nu = 0) and crosses a joint of normal stiffness kn at x = J (no joint when kn is not
-- given); the far end is viscous. stress_xx is recorded just beyond the joint.
local L, H, J = 7.0, 0.1, 5.013
local f = param.f or 5000
local n = param.cycles or 6
local Td = n / f
local P = 1e6
model.new{ title = "wave", plane = "stress" }
geom.domain{ polygon = {{0, 0}, {L, 0}, {L, H}, {0, H}}, edges = {"bottom", "right", "top", "left"} }
if param.kn then
  geom.joint{ polyline = {{J, 0}, {J, H}}, name = "J", material = "spring" }
  -- strengths far above the wave: a linear spring that never opens or slides
  joint.define("spring", { kn = param.kn, ks = param.kn, friction = 0, cohesion = 1e15, tensile = 1e15 })
end
cover.mesh{ size = param.h or 0.05 }
material.define("rock", { E = 60e9, nu = 0, rho = 2650 })
material.assign(range.all(), "rock")
bc.pressure(range.boundary("left"), function(t)
  if t <= 0 or t >= Td then return 0 end
  return P * math.sin(2 * math.pi * f * t) * 0.5 * (1 - math.cos(2 * math.pi * t / Td))
end)
bc.viscous(range.boundary("right"))
history.add("sxx", "stress_xx", {J + 0.4, H / 2})
-- param.scheme: "newmark" (the default here) or "explicit" (dt = "auto" unless param.dt)
local explicit = param.scheme == "explicit"
model.solve{ time = param.time or 2.9e-3, dt = param.dt or (explicit and "auto" or 1e-5), scheme = param.scheme or "newmark" }
