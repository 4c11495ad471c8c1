-- Excavation of a circular tunnel (radius a = 1 m) from pre-stressed rock, quarter
-- model (rollers on the symmetry edges, the in-situ stress on the far edges), plane
-- strain (tests/verification/test_excavation.cpp).
-- -D mode=excavate: an in-situ static stage without the hole, model.excavate, then
--   -D after=static (a static stage) or after=dynamic (an explicit stage of -D time);
-- -D mode=hole: the hole from the start (geom.hole), one static stage.
-- -D PH=, -D PV= (Pa, compression positive), -D h= (cover size at the wall, m), -D R= (m),
-- -D relax= (s), -D time= (s), -D reset=1 (model.reset_displacement before excavating).
local a, R = 1.0, param.R or 8.0
local PH, PV = param.PH or 20e6, param.PV or 10e6
local h = param.h or 0.05
local mode = param.mode or "excavate"
local tunnel = { circle = {center = {0, 0}, radius = a}, segments = 96, name = "tunnel" }

model.new{ title = "excavation", plane = "strain" }
geom.domain{ polygon = {{0, 0}, {R, 0}, {R, R}, {0, R}}, edges = {"bottom", "right", "top", "left"} }
if mode == "hole" then geom.hole(tunnel) end
cover.mesh{ size = param.size or 0.5, refine = { {range = range.circle{center = {0, 0}, radius = 3 * a}, size = h} } }
material.define("rock", { E = 10e9, nu = 0.25, rho = 2500 })
material.assign(range.all(), "rock")
stress.initial(range.all(), { sxx = -PH, syy = -PV, sxy = 0 })
bc.stress(range.boundary{"right", "top"}, { sxx = -PH, syy = -PV, sxy = 0 })
bc.fix(range.boundary("left"), "x")
bc.fix(range.boundary("bottom"), "y")
-- The radial displacement at r = 2a, θ = 30° (off the symmetry lines).
local c, s = math.cos(math.pi / 6), math.sin(math.pi / 6)
history.add("ux_2a", "displacement_x", {2 * a * c, 2 * a * s})
history.add("uy_2a", "displacement_y", {2 * a * c, 2 * a * s})
history.add("ux_wall", "displacement_x", {(a + 1e-3) * c, (a + 1e-3) * s})
history.add("W_ext", "external_work")   -- the explicit stage's energy budget
history.add("E_err", "energy_error")

model.solve{ static = true }
if mode == "excavate" then
  if (param.reset or 0) == 1 then model.reset_displacement() end
  tunnel.relax = param.relax
  model.excavate(tunnel)
  if (param.after or "static") == "static" then
    model.solve{ static = true }
  else
    -- The far edges absorb what the excavation radiates, and keep the in-situ stress.
    bc.viscous(range.boundary{"right", "top"})
    model.solve{ time = param.time or 6e-3, dt = param.dt or "auto", scheme = "explicit" }
  end
end
