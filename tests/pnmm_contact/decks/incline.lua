-- A PNMM block on a rigid wall inclined at theta (its normal (-sin, cos): no axis), with
-- vertical gravity: it slides down the slope as s(t) = 1/2 g (sin theta - cos theta
-- tan phi) t^2 for phi < theta and sticks for phi > theta. Strong material: no link
-- breaks. Parameters: theta, phi (degrees), scheme ("explicit" unless given), time, dt,
-- ramp (s): gravity raised smoothly over that time instead of at once. Applied at once,
-- gravity drops the block onto its contact springs: the contact force rings between 0 and
-- twice the weight (the block's bounce on the stiff springs, which the contact dashpots,
-- scaled to a particle's mass, hardly damp), and at its dips friction cannot hold a
-- block that should stick.
local theta = math.rad(param.theta or 30)
local phi = param.phi or 20
local W, H = 0.5, 0.25
local c, s = math.cos(theta), math.sin(theta)
-- The block's corners rotated by theta about the origin, which lies on the wall.
local function at(x, y) return {c * x - s * y, s * x + c * y} end
local ramp = param.ramp or 0
model.new{ title = "block on an inclined wall", plane = "strain", gravity = {0, ramp > 0 and 0 or -9.81} }
geom.domain{ polygon = {at(-W / 2, 0), at(W / 2, 0), at(W / 2, H), at(-W / 2, H)},
             edges = {"bottom", "right", "top", "left"} }
cover.mesh{ size = 0.125 }
material.define("rock", { E = 1e9, nu = 0.25, rho = 2000, tensile = 1e12, cohesion = 1e12, friction = 40 })
material.assign(range.all(), "rock")
if ramp > 0 then
  load.body(range.all(), {0, function(t)
    local f = t >= ramp and 1 or 0.5 * (1 - math.cos(math.pi * t / ramp))
    return -9.81 * 2000 * f
  end})
end
zone.method("pnmm", range.all(), { particle_size = param.hp or 0.035 })
wall.add{ name = "slope", point = {0, 0}, normal = {-s, c}, friction = phi }
local centre = at(0, H / 2)
history.add("ux", "displacement_x", centre)
history.add("uy", "displacement_y", centre)
history.add("Fx", "wall_force_x", "slope")
history.add("Fy", "wall_force_y", "slope")
history.add("KE", "kinetic_energy")
local scheme = param.scheme or "explicit"
if scheme == "explicit" then
  model.solve{ time = param.time or 0.5, dt = param.dt or "auto", scheme = "explicit" }
else
  model.solve{ time = param.time or 0.5, dt = param.dt or 1e-3, scheme = "newmark" }
end
