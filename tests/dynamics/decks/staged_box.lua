-- The classic staging (tests/dynamics): a block under gravity with a lithostatic stress
-- plus a tectonic sxx, held by rollers (sides in x, base in y) in a static stage; then
-- the rollers are removed, their reactions kept as loads, and viscous boundaries put on
-- the same sides for a dynamic stage. The block must stay at rest. An irregular mesh.
-- -D reaction=release: the rollers take their reactions with them (the block moves);
-- -D scheme=explicit|newmark.
local top = 7.0
model.new{ title = "staged box", plane = "strain", gravity = {0, -9.81} }
geom.domain{ polygon = {{0, 0}, {10, 0}, {10, top}, {0, top}}, edges = {"bottom", "right", "top", "left"} }
cover.mesh{ size = 0.83 }
material.define("rock", { E = 20e9, nu = 0.27, rho = 2650 })
material.assign(range.all(), "rock")
stress.initial(range.all(), { lithostatic = { surface = top, k0 = 0.6 }, sxx = -2e6 })
local base = bc.fix(range.boundary("bottom"), "y")
local sides = bc.fix(range.boundary{"left", "right"}, "x")
history.add("vx_corner", "velocity_x", {9.9, 0.1})
history.add("vy_mid", "velocity_y", {5.0, 3.5})
model.solve{ static = true }
base:remove{ reaction = param.reaction or "keep" }
sides:remove{ reaction = param.reaction or "keep" }
bc.viscous(range.boundary{"left", "right", "bottom"})
model.solve{ time = 0.01, dt = param.dt or 5e-5, scheme = param.scheme or "newmark" }
