-- Two blocks on a joint: the lower one fixed at its base, the upper one pressed by a
-- normal stress sn and sheared by tau(t) = rate * t. The whole boundary but the base
-- carries the same stress state (syy = -sn, sxy = tau) and nu = 0, so the stress is
-- uniform in both blocks and the joint traction is exactly (sn, tau) everywhere: the
-- upper block slides when tau = c + sn tan(phi). The ramp starts smoothly (tau = r t^2 /
-- (2 t1) up to t1, then linear) and is slow against the block's shear vibration on the
-- joint (period ~3 ms), so the run is quasi-static up to the onset of sliding.
local L, H = 2.0, 2.0
local sn = param.sn or 1e6
local tau_end = param.tau_end or 1.2e6        -- Pa at the end of the ramp
local T = param.T or 0.1                      -- s
local t1 = param.t1 or 0.02                   -- s: smooth start
local rate = tau_end / (T - t1 / 2)
model.new{ title = "slide", plane = "stress" }
geom.domain{ polygon = {{0, 0}, {L, 0}, {L, H}, {0, H}}, edges = {"bottom", "right", "top", "left"} }
geom.joint{ polyline = {{0, H / 2}, {L, H / 2}}, name = "J", material = "rough" }
cover.mesh{ size = param.h or 0.5 }
material.define("rock", { E = 20e9, nu = 0, rho = 2650 })
material.assign(range.all(), "rock")
joint.define("rough", { kn = 20e9, ks = 10e9, friction = param.phi or 30, cohesion = param.c or 0.2e6,
                        tensile = 0.1e6 })
bc.fix(range.boundary("bottom"), "xy")
bc.stress(range.boundary{"left", "right", "top"},
          { sxx = 0, syy = -sn, sxy = function(t)
  if t < t1 then return rate * t * t / (2 * t1) end
  return rate * (t - t1 / 2)
end })
history.add("ux_above", "displacement_x", {L / 2, H / 2 + 0.05})
history.add("ux_below", "displacement_x", {L / 2, H / 2 - 0.05})
model.solve{ static = true }
-- param.scheme: "newmark" (the default here) or "explicit" (with dt = "auto" unless param.dt)
local explicit = param.scheme == "explicit"
model.solve{ time = T, dt = param.dt or (explicit and "auto" or 5e-4), scheme = param.scheme or "newmark" }
