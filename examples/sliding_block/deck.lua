-- A PNMM block sliding down a rigid inclined wall (tests/pnmm_contact checks this deck
-- against the closed form to 2 %). The block lies
-- axis-aligned on the wall y = 0 (normal {0, 1}); the slope is made by tilting gravity
-- by theta, so "down the slope" is +x. Strong material: no link ever breaks.
-- param.theta, param.phi (degrees): slope and wall friction angles; param.kn (Pa/m):
-- contact stiffness (default 10 E / h); param.cuts: contact.params max_step_halvings;
-- param.scheme = "explicit": the explicit scheme (below).
local theta = math.rad(param.theta or 30)
local phi = param.phi or 20
local g = 9.81
local h = param.hp or 0.035
model.new{ title = "sliding block", plane = "strain", gravity = {g * math.sin(theta), -g * math.cos(theta)} }
geom.domain{ polygon = {{0, 0}, {0.5, 0}, {0.5, 0.25}, {0, 0.25}}, edges = {"bottom", "right", "top", "left"} }
cover.mesh{ size = 0.125 }
material.define("rock", { E = 1e9, nu = 0.25, rho = 2000, tensile = 1e12, cohesion = 1e12, friction = 40 })
material.assign(range.all(), "rock")
zone.method("pnmm", range.all(), { particle_size = h })
-- The default contact stiffness, 10 E / h = 2.9e11 Pa/m: stiff springs on the block's
-- bottom covers (omega dt ~ 100), so some steps are cut into sub-steps before their
-- contact states settle (the log counts them).
contact.params{ kn = param.kn, max_step_halvings = param.cuts }
wall.add{ name = "slope", point = {0.25, 0}, normal = {0, 1}, friction = phi }
history.add("ux", "displacement_x", {0.25, 0.125})
history.add("uy", "displacement_y", {0.25, 0.125})
history.add("Fx", "wall_force_x", "slope")
history.add("Fy", "wall_force_y", "slope")
-- -D scheme=explicit leaves the scheme to the library: explicit with its defaults, dt the
-- output grid cut into stable sub-steps.
if param.scheme == "explicit" then
  model.solve{ time = param.time or 1.0, dt = param.dt or 1e-3 }
else
  model.solve{ time = param.time or 1.0, dt = param.dt or 1e-3, scheme = "newmark",
               gamma = param.gamma or 0.6, beta = param.beta or 0.3025 }
end
