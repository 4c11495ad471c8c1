-- An inclined bar for the adaptive-zone tests (tests/adaptive): 0.6 m x 0.1 m, its axis
-- at 20 degrees to x (so no test sees only axis-aligned walls, loads or facets), plane
-- stress, granite-like, with a weak band across it at a third of its length.
-- -D mode=pnmm|adaptive|nmm: the bar's particle zone drawn in advance, left to a
--   zone.adaptive, or none.
-- -D zone=all|part: the zone is the whole bar, or (part) its lower 60 % next to the band
--   (the rest NMM, outside every adaptive range): a crack there reaches the zone's edge.
-- -D load=pull|pulse: the far end pulled along the axis at 0.05 m/s (reached smoothly
--   over 0.1 ms; the near end held), or a compressive pulse (1 MPa for 20 us) on the near end of a free
--   bar. -D strong=1: strengths 1e6 times higher (nothing breaks). -D trigger=<fraction>,
--   -D weibull=<m>, -D fd=<fracture_damping>, -D fdt=<fracture_damping_trigger>, -D time=<s>, -D dt=<grid step, s>, -D scheme=newmark, -D Gf=<J/m^2>.
local L, H, theta = 0.6, 0.1, math.rad(20)
local a = {math.cos(theta), math.sin(theta)}   -- axis
local n = {-a[2], a[1]}                          -- across
local function at(s, t) return {s * a[1] + t * n[1], s * a[2] + t * n[2]} end
local mode = param.mode or "adaptive"
local hp = 0.01

model.new{ title = "adaptive bar", plane = "stress", thickness = 1.0 }
geom.domain{ polygon = {at(0, 0), at(L, 0), at(L, H), at(0, H)}, edges = {"bottom", "far", "top", "near"} }
cover.mesh{ size = 0.02 }
local k = (param.strong or 0) == 1 and 1e6 or 1
local rock = { E = 60e9, nu = 0.2, rho = 2650, tensile = 8e6 * k, cohesion = 30e6 * k, friction = 40,
               weibull_m = param.weibull, seed = param.weibull and 7 or nil, fracture_energy = param.Gf }
local weak = {}
for key, v in pairs(rock) do weak[key] = v end
weak.tensile = 5e6 * k
material.define("rock", rock)
material.define("weak", weak)
material.assign(range.all(), "rock")
local band = range.polygon{ at(0.18, -0.01), at(0.22, -0.01), at(0.22, H + 0.01), at(0.18, H + 0.01) }
material.assign(band, "weak")

local region = range.all()
if param.zone == "part" then region = range.polygon{ at(-0.01, -0.01), at(L + 0.01, -0.01), at(L + 0.01, 0.6 * H), at(-0.01, 0.6 * H) } end
if mode == "pnmm" then zone.method("pnmm", region, { particle_size = hp }) end
if mode == "adaptive" then zone.adaptive(region, { particle_size = hp, trigger = param.trigger or 0.8 }) end
if mode == "adaptive" and param.zone == "part" then
  -- the rest of the bar: adaptive (-D rest=adaptive) or plain NMM
  if param.rest == "adaptive" then
    zone.adaptive(range.polygon{ at(-0.01, 0.6 * H), at(L + 0.01, 0.6 * H), at(L + 0.01, H + 0.01), at(-0.01, H + 0.01) },
                  { particle_size = hp })
  end
end

-- The pull speeds up smoothly over tr: a speed that jumps at t = 0 puts a blow on the
-- end that the stiff fixity springs take within one step (its energy shows as the
-- budget's closing error, 5.7 J of 38 J here).
local v, tr = 0.05, 1e-4
local function pulled(t) return t < tr and v * t * t / (2 * tr) or v * (t - tr / 2) end
if (param.load or "pull") == "pull" then
  bc.displacement(range.boundary("far"), { x = function(t) return pulled(t) * a[1] end, y = function(t) return pulled(t) * a[2] end })
  -- held along the axis only, at its mid-point across too (no rigid motion)
  bc.displacement(range.boundary("near"), { x = 0, y = 0 })
else
  bc.pressure(range.boundary("near"), { {0, 1e6}, {2e-5, 1e6}, {2.01e-5, 0} })
end

history.add("ux_mid", "displacement_x", at(0.4, 0.05))
history.add("vy_mid", "velocity_y", at(0.3, 0.03))
history.add("s_band", "stress_xx", at(0.2, 0.05))
history.add("broken", "broken_links")
history.add("area", "pnmm_area")
history.add("converted", "converted_elements")
history.add("Ek", "kinetic_energy")
history.add("closing", "energy_error")
if param.Gf then history.add("fracture_work", "fracture_work") end
if param.scheme == "newmark" then  -- -D scheme=newmark: the average acceleration rule
  model.solve{ time = param.time or 1.6e-3, dt = 1e-6, scheme = "newmark", gamma = 0.5, beta = 0.25 }
else
  model.solve{ time = param.time or 1.6e-3, dt = param.dt or 1e-6, scheme = "explicit", fracture_damping = param.fd,
                fracture_damping_trigger = param.fdt }
end
