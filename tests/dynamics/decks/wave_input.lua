-- A plane wave entered through a viscous boundary (tests/dynamics): a 200 m x 10 m strip,
-- plane strain, viscous at both ends, the left one with an incident sin^2 pulse of
-- 1 MPa and duration T = 10 ms. -D wave=P: a compressive normal stress, top and bottom
-- on rollers in y (uniaxial strain: the P wave of the constrained modulus); -D wave=S: a
-- shear stress, top and bottom held in x (u_x = 0, the S wave's u_y free).
local wave = param.wave or "P"
local L, H, T, s0 = 200.0, 10.0, 0.01, 1e6
model.new{ title = "wave input", plane = "strain" }
geom.domain{ polygon = {{0, 0}, {L, 0}, {L, H}, {0, H}}, edges = {"bottom", "right", "top", "left"} }
cover.mesh{ size = param.h or 1.0 }
material.define("rock", { E = 30e9, nu = 0.25, rho = 2500 })
material.assign(range.all(), "rock")
local pulse = function(t) if t < T then return s0 * math.sin(math.pi * t / T)^2 end return 0 end
if wave == "P" then
  bc.fix(range.boundary{"top", "bottom"}, "y")
  bc.viscous(range.boundary("left"), { incident = { normal = function(t) return -pulse(t) end } })
else
  bc.fix(range.boundary{"top", "bottom"}, "x")
  bc.viscous(range.boundary("left"), { incident = { shear = pulse } })
end
bc.viscous(range.boundary("right"))
history.add("sxx", "stress_xx", {100, 5})
history.add("sxy", "stress_xy", {100, 5})
history.add("Ek", "kinetic_energy")
-- -D scheme=explicit: the explicit scheme (its own step); else undamped Newmark.
if param.scheme == "explicit" then
  model.solve{ time = param.time or 0.13, dt = param.dt or "auto", scheme = "explicit" }
else
  model.solve{ time = param.time or 0.13, dt = param.dt or 2e-4, scheme = "newmark", gamma = 0.5, beta = 0.25 }
end
