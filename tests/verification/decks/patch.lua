-- Patch test: a linear displacement field u = (a0 + a1 x + a2 y, b0 + b1 x + b2 y) on a
-- graded cover cut by a hole, a crossing joint and a partial joint. The field is
-- prescribed on the outer edges and its constant stress is applied on every boundary
-- and on both faces of each joint, so the exact solution lies in the NMM space.
local E, nu = 20e9, 0.2
local a0, a1, a2 = 1e-3, 2e-4, -1e-4
local b0, b1, b2 = -5e-4, 3e-4, 1.5e-4
-- plane strain: σ = D ε with ε = (a1, b2, a2 + b1)
local lam = E * nu / ((1 + nu) * (1 - 2 * nu))
local mu = E / (2 * (1 + nu))
local exx, eyy, gxy = a1, b2, a2 + b1
local sxx = lam * (exx + eyy) + 2 * mu * exx
local syy = lam * (exx + eyy) + 2 * mu * eyy
local sxy = mu * gxy

model.new{ title = "patch test", plane = "strain" }
geom.domain{ polygon = {{0, 0}, {6, 0}, {6, 4}, {0, 4}}, edges = {"b", "r", "t", "l"} }
geom.hole{ circle = {center = {4.2, 2.6}, radius = 0.6}, segments = 32, name = "hole" }
geom.joint{ polyline = {{0.0, 1.1}, {6.0, 1.7}}, name = "through" }
geom.joint{ polyline = {{1.0, 2.5}, {2.6, 3.3}}, name = "partial" }
cover.mesh{ size = 0.8, refine = { {range = range.circle{center = {4.2, 2.6}, radius = 1.0}, size = 0.2} } }
material.define("rock", { E = E, nu = nu })
material.assign(range.all(), "rock")

bc.displacement(range.boundary{"b", "r", "t", "l"},
                { x = function(t, x, y) return a0 + a1 * x + a2 * y end,
                  y = function(t, x, y) return b0 + b1 * x + b2 * y end })
bc.stress(range.boundary{"b", "r", "t", "l", "hole", "through", "partial"}, { sxx = sxx, syy = syy, sxy = sxy })
model.solve{ static = true }
