-- A strip (1 m x 0.1 m, plane stress, nu = 0) held at its left end and pulled at its right
-- end by a bc.displacement at v0 = 0.1 m/s, reached smoothly over 0.2 ms, explicit, with
-- Rayleigh stiffness damping beta (-D beta, s). After 2 ms the strip stretches uniformly:
-- sigma_xx = E v0 (t - tr/2) / L at mid-length.
local L, H = 1.0, 0.1
local v0, tr = 0.1, 2e-4
model.new{ title = "pulled strip", plane = "stress" }
geom.domain{ polygon = {{0, 0}, {L, 0}, {L, H}, {0, H}}, edges = {"bottom", "right", "top", "left"} }
cover.mesh{ size = 0.025 }
material.define("rock", { E = 60e9, nu = 0, rho = 2650 })
material.assign(range.all(), "rock")
bc.fix(range.boundary("left"), "x")
bc.fix(range.boundary("bottom"), "y")
local function u(t) return t < tr and v0 * t * t / (2 * tr) or v0 * (t - tr / 2) end
bc.displacement(range.boundary("right"), { x = u })
history.add("sxx_mid", "stress_xx", {L / 2, H / 2})
model.solve{ time = 2e-3, scheme = param.scheme or "explicit", dt = param.dt,
             damping = { beta = param.beta or 0 } }
