-- Tunnel rockburst: a deep circular tunnel (radius a = 1 m) in granite, plane strain.
-- Stage 1 (static) puts the rock mass under the in-situ stresses PH (horizontal) and PV
-- (vertical); stage 2 (dynamic) sends a compressive P pulse in from the left boundary.
-- A PNMM ring (a <= r <= ring·a) around the tunnel may fracture and eject; the rest is a
-- far field of plain NMM covers whose outer boundaries become viscous (Lysmer) in the
-- dynamic stage, carrying the in-situ tractions, so the pulse leaves the model.
--
-- Cases (Li & Zhao's PNMM rockburst study): -D case=a (PH/PV = 20/10 MPa, the default),
-- b (10/1) or c (20/2); or -D PH=<Pa> -D PV=<Pa> (compression positive).
-- Resolution: -D size=small (run.sh: particles 0.1 m), default (0.05 m), fine (0.025 m),
-- production (0.025 m particles in a ring of 3.4 a, about 330 000 of them, in a 100 m x
-- 100 m far field: covers 0.125 m within 15 m of the tunnel, graded to 0.2 m beyond).
-- Other parameters: -D P0=<pulse peak> (Pa), -D T=<pulse duration> (s), -D ring=<near
-- field outer radius / a; 3>, -D L=<half width of the model> (m), -D hp=<particle size> (m),
-- -D h=<far-field cover size> (m), -D time=<dynamic stage duration> (s), -D dt=<time step>
-- (s; explicit: at most the critical step, default "auto"), -D vtk_interval=<s between VTK
-- frames>, -D ejection_speed=<m/s>, -D m=<Weibull shape> (0: uniform),
-- -D scheme=newmark|explicit, -D pnmm=0 (no near field: pure NMM), -D excavate=1 (below), -D tensile=<link
-- tensile strength> (Pa), -D cohesion=<Pa>, -D fracture_damping=<ratio>,
-- -D fracture_damping_trigger=<fraction of the strength: damped from there on; 0.5>, -D seed=<Weibull
-- seed>, -D stages=static (the in-situ stage only), -D adaptive=1 (below), -D subcycle=0
-- (explicit: one step for every dof), -D Gf=<the links' fracture_energy, J/m²; brittle
-- without: README "Fracture energy">.
local cases = { a = {20e6, 10e6}, b = {10e6, 1e6}, c = {20e6, 2e6} }
local case = param.case or "a"
assert(cases[case], "-D case must be a, b or c")
local PH = param.PH or cases[case][1]            -- Pa, compression positive
local PV = param.PV or cases[case][2]

local sizes = { small = 0.1, default = 0.05, fine = 0.025, production = 0.025 }
local size = param.size or "default"
assert(sizes[size], "-D size must be small, default, fine or production")
local production = size == "production"
local hp = param.hp or sizes[size]               -- near-field particle size, m

local a = 1.0                                    -- tunnel radius, m
-- The near field a <= r <= 3a: a 2a ring stopped cracks at its edge in cases b, c and d,
-- and across Weibull seeds its ejected mass scattered tenfold, where the 3a ring's
-- followed the full PNMM model's (README, "Coupled against full PNMM").
local ring = param.ring or (production and 3.4 or 3.0)  -- near field: a <= r <= ring * a
local L = param.L or (production and 50.0 or 10.0)     -- model half width: boundaries 4.5 D from the wall
local h = param.h or (production and 0.2 or 0.125)     -- far-field cover size, m: 15 per pulse wavelength
-- Production: 0.125 m covers within r_mid = 15 m (15 per wavelength where the pulse meets
-- the tunnel); beyond, 0.2 m (9.5 per wavelength over the 35 m the pulse crosses: its peak
-- arrives 0.7 % low; 0.25 m covers, 7.6 per wavelength, took 5.7 % off it).
local r_mid = param.r_mid or (production and 15.0 or nil)

-- Granite (Beishan-like): E = 50 GPa, nu = 0.25, rho = 2650 kg/m³: c_p = 4.77 km/s.
local E, nu, rho = 50e9, 0.25, 2650
local cp = math.sqrt(E * (1 - nu) / ((1 + nu) * (1 - 2 * nu)) / rho)
-- The pulse: a half sine of duration T and peak P0 (compressive), entered through the
-- left viscous boundary. T = 0.4 ms gives a wavelength cp T = 1.9 m, about the diameter.
local P0 = param.P0 or 50e6
local T = param.T or 0.4e-3

model.new{ title = string.format("tunnel rockburst, case %s: PH = %g MPa, PV = %g MPa", case, PH / 1e6, PV / 1e6),
           plane = "strain" }
geom.domain{ polygon = {{-L, -L}, {L, -L}, {L, L}, {-L, L}}, edges = {"bottom", "right", "top", "left"} }
-- -D excavate=1: the tunnel is excavated from the pre-stressed rock (model.excavate after
-- an in-situ stage without it, released at once, then a static stage); otherwise it is
-- there from the start and the in-situ stage is its excavation. Both give the same state.
local tunnel = { circle = {center = {0, 0}, radius = a}, segments = param.segments or 96, name = "tunnel" }
local excavate = (param.excavate or 0) == 1
if not excavate then geom.hole(tunnel) end
local refine = { {range = range.circle{center = {0, 0}, radius = ring * a}, size = 2 * hp} }
if r_mid then refine[#refine + 1] = {range = range.circle{center = {0, 0}, radius = r_mid}, size = param.h_mid or 0.125} end
cover.mesh{ size = h, refine = refine }

-- Link strength: tensile 25 MPa, cohesion 40 MPa, friction 40°, Weibull m = 10 (each
-- particle draws its strength and modulus). Case c's sidewalls start at 14 MPa of hoop
-- tension (3 PV - PH); with a mean tensile strength of 20 MPa or less the weakest links
-- there already break in the in-situ stage (README), so 25 MPa keeps every case intact
-- until the pulse.
local weibull_m = param.m or 10                  -- Weibull shape of strength and modulus (0: uniform)
material.define("granite", { E = E, nu = nu, rho = rho,
                             tensile = param.tensile or 25e6, cohesion = param.cohesion or 40e6, friction = 40,
                             fracture_energy = param.Gf,
                             weibull_m = weibull_m > 0 and weibull_m or nil,
                             seed = weibull_m > 0 and (param.seed or 1) or nil })
material.assign(range.all(), "granite")
-- -D adaptive=1: the near field is not drawn in advance: the ring (or -D adaptive_ring=
-- <outer radius / a>) starts as NMM and its elements become PNMM where the rock nears
-- failure (zone.adaptive), so only the rock that fails pays for particles.
if (param.adaptive or 0) == 1 then
  local outer = (param.adaptive_ring or ring) * a
  zone.adaptive(range.circle{center = {0, 0}, radius = outer}, { particle_size = hp })
  history.add("pnmm_area", "pnmm_area")
elseif (param.pnmm or 1) == 1 then
  zone.method("pnmm", range.circle{center = {0, 0}, radius = ring * a}, { particle_size = hp })
end

-- Stage 1: the in-situ state. The initial stress is the far field; the outer boundary
-- carries it; two short pieces at the middle of the left and right edges hold the rigid
-- body motion (their reactions are ~0: the model is balanced but for the hole).
stress.initial(range.all(), { sxx = -PH, syy = -PV, sxy = 0 })
bc.stress(range.boundary{"left", "right", "top", "bottom"}, { sxx = -PH, syy = -PV, sxy = 0 })
local pin = range.box{min = {-L - 1, -h}, max = {-L + 1, h}}
local hold_left = bc.fix(range.boundary("left") * pin, "xy")
local hold_right = bc.fix(range.boundary("right") * range.box{min = {L - 1, -h}, max = {L + 1, h}}, "y")

-- Wall hoop stress just inside the rock (r = 1.05 a) at the sidewalls (θ = 0°, 180°) and
-- the crown (θ = 90°), the radial velocity at the left wall, and the free field the pulse
-- crosses 3 m left of the wall (x = -4, y = -4: off the tunnel's shadow).
local r = 1.05 * a
history.add("hoop_right", "stress_yy", {r, 0.0})
history.add("hoop_left", "stress_yy", {-r, 0.0})
history.add("hoop_crown", "stress_xx", {0.0, r})
-- The same over discs of radius 0.1 m centred at r = 1.1 a (the rock 0 to 0.2 m from the
-- wall): the mean of the particles and elements in them, which follows the field where
-- one particle's stress follows where the mesh put it (compare runs of different
-- particle sizes with these).
history.add("hoop_right_disc", "stress_yy", {1.1 * a, 0.0}, { radius = 0.1 })
history.add("hoop_left_disc", "stress_yy", {-1.1 * a, 0.0}, { radius = 0.1 })
history.add("hoop_crown_disc", "stress_xx", {0.0, 1.1 * a}, { radius = 0.1 })
history.add("sxx_free", "stress_xx", {-4.0, -4.0})
history.add("vx_left_wall", "velocity_x", {-r, 0.0})
history.add("broken", "broken_links")
history.add("broken_tension", "broken_links_tension")
history.add("broken_shear", "broken_links_shear")
history.add("crack_length", "crack_length")
history.add("damaged_area", "damaged_area")
history.add("Ek", "kinetic_energy")
output.vtk{ interval = param.vtk_interval or (production and 2e-3 or 0.5e-3) }
output.fragments{ ejection_speed = param.ejection_speed or 1.0, surface = "tunnel", sectors = 8 }

model.solve{ static = true }
if excavate then
  model.excavate(tunnel)
  model.solve{ static = true }
end
if param.stages == "static" then return end       -- -D stages=static: the in-situ stage only

-- Stage 2: the fixities go (their ~zero reactions stay), the outer boundary becomes
-- viscous and keeps the in-situ tractions (bc.stress stays); the pulse enters at left.
hold_left:remove()
hold_right:remove()
bc.viscous(range.boundary{"right", "top", "bottom"})
bc.viscous(range.boundary("left"), { incident = { normal = function(t)
  local tt = t - (param.t0 or 0)
  if tt <= 0 or tt >= T then return 0 end
  return -P0 * math.sin(math.pi * tt / T)
end } })
-- The pulse needs (L - a) / cp = 1.9 ms to reach the wall; the run goes on 2.6 ms more
-- (4.5 ms in all at the default L = 10 m; 12.9 ms at L = 50 m).
local time = param.time or math.max(4.5e-3, (L - a) / cp + 2.6e-3)
if param.scheme == "newmark" then
  model.solve{ time = time, dt = param.dt or hp / cp, scheme = "newmark" }
else
  -- The explicit step from the critical one ("auto": 0.9 of it at the stage start, cut into
  -- sub-steps where fragments and contacts need them): a history row every step.
  -- The fracture damping where the rock nears failure only (half its strength): the rest
  -- of the ring carries the pulse undamped, as the NMM far field does.
  model.solve{ time = time, dt = param.dt or "auto", scheme = "explicit", fracture_damping = param.fracture_damping,
                fracture_damping_trigger = param.fracture_damping_trigger or 0.5, subcycle = (param.subcycle or 1) == 1 }
end
