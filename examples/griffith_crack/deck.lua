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

cover.mesh{ size = W / 5,
            refine = { {range = range.box{min = {-1.2 * a, -0.2 * a}, max = {1.2 * a, 0.2 * a}}, size = h} } }
material.define("rock", { E = E, nu = nu, rho = 2600 })
material.assign(range.all(), "rock")

bc.stress(range.boundary{"top", "bottom"}, { sxx = 0, syy = sigma, sxy = 0 })
-- Rigid-body modes only, on the symmetry lines x = 0 and y = 0 where the exact
-- solution has ux = 0 and uy = 0: these supports add no force.
bc.fix(range.boundary{"top", "bottom"} * range.box{min = {-W / 5, -W}, max = {W / 5, W}}, "x")
bc.fix(range.boundary{"left", "right"} * range.box{min = {-W, -W / 5}, max = {W, W / 5}}, "y")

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
