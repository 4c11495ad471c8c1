-- Kirsch quarter model (as examples/kirsch) at any length scale and Poisson's ratio, for
-- the extremes suite: a circular hole of radius a in plane strain under the far field
-- sxx = -5 MPa, syy = -10 MPa carried as initial stress and balancing boundary stress.
-- Parameters: -D a=<hole radius, m> (the whole model scales with it), -D nu=, -D penalty=
-- (the fixity penalty factor of model.new).
local a  = param.a or 1.0
local R  = 20 * a                  -- model extent: the outer boundary perturbs by (a/R)^2
local h  = 0.04 * a                -- cover size near the wall
local sxx, syy = -5e6, -10e6       -- Pa, compression negative

model.new{ title = "Kirsch (extremes)", plane = "strain", penalty = param.penalty }
geom.domain{ polygon = {{0, 0}, {R, 0}, {R, R}, {0, R}}, edges = {"bottom", "right", "top", "left"} }
geom.hole{ circle = {center = {0, 0}, radius = a}, segments = 720, name = "tunnel" }
cover.mesh{ size = R / 10, refine = { {range = range.circle{center = {0, 0}, radius = 1.6 * a}, size = h} } }
material.define("rock", { E = param.E or 10e9, nu = param.nu or 0.25, rho = 2500 })
material.assign(range.all(), "rock")
stress.initial(range.all(), { sxx = sxx, syy = syy, sxy = 0 })
bc.stress(range.boundary{"right", "top"}, { sxx = sxx, syy = syy, sxy = 0 })
bc.fix(range.boundary("left"), "x")
bc.fix(range.boundary("bottom"), "y")

local r, c, off = 1.2 * a, math.sqrt(0.5), 1e-3 * a
history.add("sxx_r12_t90", "stress_xx", {0.0, r})
history.add("syy_r12_t0", "stress_yy", {r, 0.0})
history.add("sxx_r12_t45", "stress_xx", {r * c, r * c})
history.add("syy_r12_t45", "stress_yy", {r * c, r * c})
history.add("sxy_r12_t45", "stress_xy", {r * c, r * c})
history.add("ux_wall_t0", "displacement_x", {a + off, off})
history.add("uy_wall_t90", "displacement_y", {off, a + off})
model.solve{ static = true }
