-- Lamé: a thick-walled cylinder (a = 1, b = 4) under internal pressure p, plane strain,
-- quarter model. The outer boundary is a polygon through points on r = b, the bore a
-- hole that cuts the symmetry edges.
local a, b, p = 1.0, 4.0, 20e6
local h = param.h or 0.05
local n = 256  -- segments of the quarter arc
local outer = {{0, 0}}
local names = {"bottom"}
for i = 0, n do
  local t = 0.5 * math.pi * i / n
  outer[#outer + 1] = {b * math.cos(t), b * math.sin(t)}
  names[#names + 1] = (i < n) and "outer" or "left"
end
model.new{ title = "Lame cylinder", plane = "strain" }
geom.domain{ polygon = outer, edges = names }
geom.hole{ circle = {center = {0, 0}, radius = a}, segments = 1024, name = "bore" }
cover.mesh{ size = 4 * h, refine = { {range = range.circle{center = {0, 0}, radius = 2.5 * a}, size = h} } }
material.define("steel", { E = 200e9, nu = 0.3 })
material.assign(range.all(), "steel")
bc.pressure(range.boundary("bore"), p)
bc.fix(range.boundary("left"), "x")
bc.fix(range.boundary("bottom"), "y")
history.add("ux_bore", "displacement_x", {a + 1e-4, 1e-4})
history.add("ux_r2", "displacement_x", {2.0, 1e-4})
history.add("syy_r2", "stress_yy", {2.0, 1e-4})
model.solve{ static = true }
