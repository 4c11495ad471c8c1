-- Brazilian disc: a granite disc (diameter D = 0.1 m, plane stress, thickness 1 m) squeezed
-- between two rigid walls: the bottom wall (y = 0, normal {0, 1}) is fixed, the top wall
-- (y = D, normal {0, -1}) moves down at a constant speed v, slowly enough for the disc to
-- stay in equilibrium (the failure takes about 50 wave transits of the disc). PNMM over the
-- whole disc. Elastic theory: the loaded diameter carries a uniform tension 2P/(pi D t)
-- across it, so the disc splits along it at P = pi D t st / 2 (P the wall force per unit
-- thickness t), the first links breaking near the centre.
-- Parameters: -D hp=<particle size> (m), -D h=<cover size> (m), -D v=<wall speed> (m/s),
-- -D time=<duration> (s), -D dt=<step> (s), -D n=<polygon vertices>, -D every=<VTK every n
-- steps>, -D mu=<friction angle of walls and contacts> (deg; -D mu_wall=, -D mu_contact=
-- separately), -D kn=<contact normal stiffness, walls included> (Pa/m, default E / hp),
-- -D ks=<contact shear stiffness> (Pa/m), -D oc=<max open-close iterations>, -D cuts=<max
-- halvings of a step whose contacts do not settle>, -D contact_damping=<the contacts' dashpot
-- fraction of critical> (library default 0.1), -D adaptive=1 (below), -D subcycle=0 (explicit:
-- one step for every dof).
local D = param.D or 0.1
local R = D / 2
local n = param.n or 64                       -- polygon vertices of the full circle
local flat = param.flat or 2                  -- edges replaced by each loading flat (0: none)
local hp = param.hp or 0.005
local h = param.h or 0.01                     -- cover size (the 64-gon edges, 4.9 mm, set the mesh)
local v = param.v or 0.05                     -- top wall speed (m/s, downwards)

model.new{ title = "Brazilian disc", plane = "stress", thickness = 1.0 }
-- The circle's polygon: vertex i at angle -90 deg + 360 deg i / n (vertex 0 at the bottom).
-- The loading flats (a flattened Brazilian disc): the vertices within `flat` steps of the
-- bottom and of the top vertex are dropped, so each flat is one chord over 2 * flat edges
-- (half-angle alpha = 360 deg * flat / n, 11.25 deg by default). The bottom flat is named
-- "base" (it can be held in x: -D hold=1), the rest of the outline "rim".
local ca = math.cos(2 * math.pi * flat / n)
local y0, y1 = R - R * ca, R + R * ca         -- heights of the two flats (0 and D without)
local poly, edges = {}, {}
for i = flat, n - 1 do
  if math.abs(i - n / 2) >= flat and n - i >= flat then
    local a = -math.pi / 2 + 2 * math.pi * i / n
    poly[#poly + 1] = {R * math.cos(a), R + R * math.sin(a)}
    edges[#edges + 1] = "rim"
  end
end
edges[#edges] = "base"                        -- the last edge closes to the first vertex
if flat == 0 then edges[1] = "base" end       -- no flat: the two edges at the bottom vertex
geom.domain{ polygon = poly, edges = edges }
cover.mesh{ size = h }
local E = 60e9
material.define("granite", { E = E, nu = 0.25, rho = 2650,
                             tensile = 10e6, cohesion = 40e6, friction = 40 })
material.assign(range.all(), "granite")
-- -D adaptive=1: the disc starts as NMM and its elements become PNMM where the rock
-- nears failure (zone.adaptive; those at the platens carry particles from the start).
if (param.adaptive or 0) == 1 then
  zone.adaptive(range.all(), { particle_size = hp })
  history.add("pnmm_area", "pnmm_area")
else
  zone.method("pnmm", range.all(), { particle_size = hp })
end

wall.add{ name = "top", point = {0, y1}, normal = {0, -1}, velocity = {0, -v}, friction = param.mu_wall or param.mu or 30 }
wall.add{ name = "bottom", point = {0, y0}, normal = {0, 1}, friction = param.mu_wall or param.mu or 30 }
-- Contact stiffness E / hp (one particle layer of rock), a tenth of the default 10 E / hp:
-- a cushioned platen. With the default the rigid flat's edge concentrates the contact
-- stress (a flat punch's edge stress is singular) and a few links there fail first, in
-- shear (README). Steps whose contacts do not settle are cut to dt / 2^cuts at most:
-- dt / 32 = 0.16 us is enough here (omega h ~ 1 on the smallest fragments); the library's
-- default, dt / 256, took 130 s per step once the disc fragments.
-- The explicit scheme (-D scheme=explicit) keeps the library's contact defaults.
local explicit = param.scheme == "explicit"
contact.params{ friction = param.mu_contact or param.mu or 30, max_open_close = param.oc or 8,
                kn = param.kn or (not explicit and E / hp or nil), ks = param.ks,
                max_step_halvings = param.cuts or 5, damping = param.contact_damping }
if (param.hold or 0) == 1 then bc.fix(range.boundary("base"), "x") end

history.add("F_top", "wall_force_y", "top")
history.add("F_bottom", "wall_force_y", "bottom")
history.add("Fx_top", "wall_force_x", "top")
history.add("sxx_c", "stress_xx", {0, R})
history.add("syy_c", "stress_yy", {0, R})
history.add("ux_c", "displacement_x", {0, R})
history.add("broken", "broken_links")
history.add("Ek", "kinetic_energy")
output.vtk{ every = param.every or 10 }

-- Newmark with numerical damping (gamma = 0.6): see docs/deck.md, zone.method. With
-- -D scheme=explicit the library's explicit scheme runs instead (histories every dt,
-- each dt in sub-steps within the critical step, finer as the contacts need): a tenth of
-- Newmark's time here, peak 1.132 against 1.107 x pi D t st / 2 (README).
if explicit then
  model.solve{ time = param.time or 1.76e-3, dt = param.dt or 5e-6,  -- no scheme: explicit, dt the grid
               subcycle = (param.subcycle or 1) == 1 }
else
  model.solve{ time = param.time or 1.76e-3, dt = param.dt or 5e-6,
               scheme = "newmark", gamma = 0.6, beta = 0.3025 }
end
