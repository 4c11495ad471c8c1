-- Griffith crack: a straight traction-free crack (a joint without material) of
-- half-length a in a large plate under remote tension σ, plane strain.
-- Closed form (infinite plate): opening at the centre δ = 4 σ a (1 − ν²) / E.
-- Parameters: -D h=<cover size along the crack> (m), -D W=<plate half-width> (m).
local a  = 1.0
local W  = param.W or 10.0
local h  = param.h or 0.02
local sigma, E, nu = 1e6, 10e9, 0.25

model.new{ title = "Griffith crack", plane = "strain" }
geom.domain{ polygon = {{-W, -W}, {W, -W}, {W, W}, {-W, W}},
             edges = {"bottom", "right", "top", "left"} }
geom.joint{ polyline = {{-a, 0}, {a, 0}}, name = "crack" }   -- no material: traction-free

-- The supports (below) sit on short, refined pieces of the boundary at the symmetry lines.
local s = 0.05   -- support piece size, m
local function at(x, y) return range.circle{center = {x, y}, radius = 4 * s} end
cover.mesh{ size = W / 5,
            refine = { {range = range.box{min = {-1.2 * a, -0.2 * a}, max = {1.2 * a, 0.2 * a}}, size = h},
                       {range = at(0, W) + at(0, -W) + at(W, 0) + at(-W, 0), size = s} } }
material.define("rock", { E = E, nu = nu, rho = 2600 })
material.assign(range.all(), "rock")

bc.stress(range.boundary{"top", "bottom"}, { sxx = 0, syy = sigma, sxy = 0 })
-- Rigid-body modes only: ux = 0 where x = 0 meets the top and bottom, uy = 0 where
-- y = 0 meets the sides. The exact solution has these values there by symmetry, and
-- each support is one boundary piece (|x| or |y| < 1.2 s) where it barely varies.
bc.fix(range.boundary{"top", "bottom"} * range.box{min = {-1.2 * s, -W}, max = {1.2 * s, W}}, "x")
bc.fix(range.boundary{"left", "right"} * range.box{min = {-W, -1.2 * s}, max = {W, 1.2 * s}}, "y")

history.add("uy_top_face", "displacement_y", {0, 1e-6})
history.add("uy_bottom_face", "displacement_y", {0, -1e-6})
-- Crack opening profile for examples/griffith_crack/plot.py: displacement_y just above
-- (y = +1e-6) and just below (y = -1e-6) the crack at 21 points x = -0.98 a .. 0.98 a.
-- "uy_top_x-0.490" is displacement_y at (-0.49, 1e-6), "uy_bot_x-0.490" at (-0.49, -1e-6).
for i = -10, 10 do
  local xi = 0.098 * i * a
  local tag = string.format("_x%+.3f", xi)
  history.add("uy_top" .. tag, "displacement_y", {xi, 1e-6})
  history.add("uy_bot" .. tag, "displacement_y", {xi, -1e-6})
end
output.vtk{ every = 1 }
model.solve{ static = true }
