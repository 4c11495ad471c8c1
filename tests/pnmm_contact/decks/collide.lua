-- Two equal PNMM blocks, 0.99 m x 0.5 m, 0.02 m apart (tests/pnmm_contact): one domain
-- with a hole strip that cuts through its top and bottom edges, so the PNMM zone holds
-- two blocks whose particles meet by disc contact. The test gives the left block a
-- velocity; no fixities, no gravity. Strong material: no link ever breaks.
local h = param.hp or 0.05
model.new{ title = "head-on collision", plane = "strain" }
-- param.L: the domain's length (m, default 2: the right block as long as the left one).
local L = param.L or 2.0
geom.domain{ polygon = {{0, 0}, {L, 0}, {L, 0.5}, {0, 0.5}}, edges = {"bottom", "right", "top", "left"} }
-- param.gap: the strip's width (m, default 0.02: the blocks within the contact search's
-- margin from the start; wider, the contacts appear during the run).
local g = (param.gap or 0.02) / 2
geom.hole{ polygon = {{1 - g, -0.1}, {1 + g, -0.1}, {1 + g, 0.6}, {1 - g, 0.6}}, name = "gap" }
-- param.gaps = 2: a second strip at x = 1.6 m cuts the right block in two (three blocks).
if (param.gaps or 1) == 2 then
  geom.hole{ polygon = {{1.59, -0.1}, {1.61, -0.1}, {1.61, 0.6}, {1.59, 0.6}}, name = "gap2" }
end
cover.mesh{ size = param.h or 0.2 }
material.define("rock", { E = 1e9, nu = 0.25, rho = 2000, tensile = 1e12, cohesion = 1e12, friction = 40 })
material.assign(range.all(), "rock")
zone.method("pnmm", range.all(), { particle_size = h })
history.add("vx_left", "velocity_x", {0.5, 0.25})
history.add("vx_right", "velocity_x", {1.5, 0.25})
history.add("ux_left_face", "displacement_x", {1 - g - 0.005, 0.25})
history.add("ux_right_face", "displacement_x", {1 + g + 0.005, 0.25})
history.add("Ek", "kinetic_energy")
-- param.scheme: "newmark" (the default here) or "explicit" (dt = "auto" unless param.dt);
-- param.damping: contact.params damping of the explicit scheme's dashpots;
-- param.fd: the explicit scheme's fracture_damping of the PNMM elements; param.subcycle = 0:
-- one step for every dof; param.mam: max_added_mass; param.kn: the contact normal
-- stiffness (Pa/m; default 10 E / hp).
if param.damping or param.kn then contact.params{ damping = param.damping, kn = param.kn } end
-- param.grid: with scheme = "explicit", no scheme key and dt = grid (s): the default scheme
-- (explicit) takes the grid step in as many sub-steps as it needs.
if param.scheme == "explicit" then
  model.solve{ time = param.time or 0.02, dt = param.grid or param.dt or "auto", scheme = not param.grid and "explicit" or nil,
               fracture_damping = param.fd, subcycle = (param.subcycle or 1) == 1, max_added_mass = param.mam }
else
  model.solve{ time = param.time or 0.02, dt = param.dt or 1e-4, scheme = "newmark" }
end
