-- Kirsch: a circular tunnel (radius 1 m) excavated in pre-stressed rock, plane strain.
-- Quarter model by symmetry; the far-field stress is the initial stress, and the outer
-- boundary carries it as a balancing stress, so only the hole is out of balance.
-- Parameters: -D h=<cover size at the wall> (m), -D R=<model size> (m),
-- -D size=<cover size elsewhere> (m), -D nu=<Poisson's ratio> (docs/deck.md tabulates the
-- error against nu: constant covers lock as nu approaches 0.5).
local a  = 1.0                      -- hole radius, m
local R  = param.R or 20.0          -- model extent, m
local h  = param.h or 0.04          -- cover size near the wall, m
local sxx, syy = -5e6, -10e6        -- far field, Pa (compression negative)

model.new{ title = "Kirsch quarter model", plane = "strain" }
geom.domain{ polygon = {{0, 0}, {R, 0}, {R, R}, {0, R}},
             edges = {"bottom", "right", "top", "left"} }
geom.hole{ circle = {center = {0, 0}, radius = a}, segments = 720, name = "tunnel" }

cover.mesh{ size = param.size or R / 10,
            refine = { {range = range.circle{center = {0, 0}, radius = 1.6 * a}, size = h} } }

material.define("rock", { E = 10e9, nu = param.nu or 0.25, rho = 2500 })
material.assign(range.all(), "rock")

stress.initial(range.all(), { sxx = sxx, syy = syy, sxy = 0 })
bc.stress(range.boundary{"right", "top"}, { sxx = sxx, syy = syy, sxy = 0 })
bc.fix(range.boundary("left"), "x")      -- symmetry planes
bc.fix(range.boundary("bottom"), "y")

-- Hoop stress at r = 1.2 a (θ = 0°, 45°, 90°) and the wall's radial displacement.
local r, c = 1.2 * a, math.sqrt(0.5)
history.add("sxx_r12_t90", "stress_xx", {0.0, r})
history.add("syy_r12_t0", "stress_yy", {r, 0.0})
history.add("sxx_r12_t45", "stress_xx", {r * c, r * c})
history.add("syy_r12_t45", "stress_yy", {r * c, r * c})
history.add("sxy_r12_t45", "stress_xy", {r * c, r * c})
history.add("ux_wall_t0", "displacement_x", {a + 1e-3, 1e-3})
history.add("uy_wall_t90", "displacement_y", {1e-3, a + 1e-3})

-- Profiles for examples/kirsch/plot.py: σxx and σyy at 25 radii from 1.02 a to 5 a,
-- spaced geometrically (denser at the wall), on the line θ = 0° (y = 1e-3) and on the
-- line θ = 90° (x = 1e-3), just off the symmetry planes. The name carries the radius:
-- "syy_t0_r1.24" is σyy at (1.24, 1e-3), which is σθθ there; "sxx_t90_r1.24" is σxx at
-- (1e-3, 1.24), σθθ on the vertical line. Radii are rounded to 2 decimals, so the name
-- is exact. Radii beyond a small model (-D R < 5) are left out.
local n_profile = 25
for i = 0, n_profile - 1 do
  local ri = math.floor(100 * 1.02 * (5.0 / 1.02) ^ (i / (n_profile - 1)) + 0.5) / 100
  if ri * a < R then
    local tag = string.format("_r%.2f", ri)
    history.add("sxx_t0" .. tag, "stress_xx", {ri * a, 1e-3})
    history.add("syy_t0" .. tag, "stress_yy", {ri * a, 1e-3})
    history.add("sxx_t90" .. tag, "stress_xx", {1e-3, ri * a})
    history.add("syy_t90" .. tag, "stress_yy", {1e-3, ri * a})
  end
end
output.vtk{ every = 1 }

model.solve{ static = true }
