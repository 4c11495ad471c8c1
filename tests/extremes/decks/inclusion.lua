-- A circular inclusion (radius a = 1 m, modulus E2 = contrast * E1) in a matrix disc of
-- radius R = 20 a under a uniform radial stress S on its rim, plane strain, quarter
-- model. The inclusion's outline is a bonded joint (stiff springs, unbreakable), so the
-- manifold elements conform to it and each takes its own material exactly; the springs'
-- compliance, 1 / kn = 1e-3 h / E1, is far below the matrix's.
-- Parameters: -D contrast=<E2/E1>, -D h=<cover size near the inclusion, m>.
local a, R = 1.0, 20.0
local E1, nu = 10e9, 0.25
local contrast = param.contrast or 1e6
local h = param.h or 0.05
local S = -10e6                          -- Pa, the rim's radial stress (compression)
local n = 180                            -- segments of a quarter circle
local function arc(r)
  local pts = {}
  for i = 0, n do
    local t = 0.5 * math.pi * i / n
    pts[#pts + 1] = {r * math.cos(t), r * math.sin(t)}
  end
  return pts
end
local outline = {{0, 0}}
for _, p in ipairs(arc(R)) do outline[#outline + 1] = p end
local edges = {"bottom"}
for i = 1, n do edges[#edges + 1] = "rim" end
edges[#edges + 1] = "left"

model.new{ title = "inclusion", plane = "strain" }
geom.domain{ polygon = outline, edges = edges }
cover.mesh{ size = R / 8, refine = { {range = range.circle{center = {0, 0}, radius = 1.6 * a}, size = h} } }
joint.define("bonded", { kn = 1e3 * E1 / h, ks = 1e3 * E1 / h, friction = 45, cohesion = 1e15, tensile = 1e15 })
geom.joint{ polyline = arc(a), name = "interface", material = "bonded" }
material.define("matrix", { E = E1, nu = nu, rho = 2500 })
material.define("inclusion", { E = contrast * E1, nu = nu, rho = 2500 })
material.assign(range.all(), "matrix")
local inside = {{0, 0}}                 -- exactly the joint's inside (a circle would
for _, p in ipairs(arc(a)) do inside[#inside + 1] = p end  -- miss the chords' slivers)
material.assign(range.polygon(inside), "inclusion")
bc.pressure(range.boundary("rim"), -S)
bc.fix(range.boundary("left"), "x")
bc.fix(range.boundary("bottom"), "y")

local c = math.sqrt(0.5)
history.add("sxx_in", "stress_xx", {0.5 * a * c, 0.5 * a * c})        -- inside: uniform
history.add("syy_in", "stress_yy", {0.5 * a * c, 0.5 * a * c})
history.add("sxx_r12_t90", "stress_xx", {1e-3, 1.2 * a})               -- matrix hoop at 1.2 a
history.add("syy_r12_t0", "stress_yy", {1.2 * a, 1e-3})
history.add("ux_a_t0", "displacement_x", {0.99 * a, 1e-3})             -- just inside the interface
model.solve{ static = true }
