-- Cantilever with a parabolic end shear (Timoshenko & Goodier), plane stress.
-- The exact displacement is prescribed on x = 0 and the exact traction on x = L, so the
-- only error is the discretisation. Exact tip deflection: 0.0089 (m).
-- Parameters: -D h=<cover size> (m).
local L, D, E, nu, P = 48.0, 12.0, 3e7, 0.3, 1000.0
local I = D^3 / 12
local h = param.h or 0.5

local function ux(x, y) return -P * y / (6 * E * I) * ((6 * L - 3 * x) * x + (2 + nu) * (y * y - D * D / 4)) end
local function uy(x, y)
  return P / (6 * E * I) * (3 * nu * y * y * (L - x) + (4 + 5 * nu) * D * D * x / 4 + (3 * L - x) * x * x)
end

model.new{ title = "Timoshenko cantilever", plane = "stress", penalty = 1e6 }
geom.domain{ polygon = {{0, -D / 2}, {L, -D / 2}, {L, D / 2}, {0, D / 2}},
             edges = {"bottom", "tip", "top", "root"} }
cover.mesh{ size = h }
material.define("steel", { E = E, nu = nu, rho = 7800 })
material.assign(range.all(), "steel")

bc.displacement(range.boundary("root"), { x = function(t, x, y) return ux(x, y) end,
                                          y = function(t, x, y) return uy(x, y) end })
bc.traction(range.boundary("tip"), { 0, function(t, x, y) return P / (2 * I) * (D * D / 4 - y * y) end })

history.add("tip_uy", "displacement_y", {L, 0})
history.add("root_sxx_top", "stress_xx", {h / 4, D / 2 - h / 4})
-- Deflection of the neutral axis y = 0 at x = 0, 4, ..., 48 for examples/cantilever/plot.py:
-- "uy_y0_x12" is displacement_y at (12, 0).
for i = 0, 12 do
  local xi = i * L / 12
  history.add(string.format("uy_y0_x%02d", math.floor(xi + 0.5)), "displacement_y", {xi, 0})
end
output.vtk{ every = 1 }
model.solve{ static = true }
