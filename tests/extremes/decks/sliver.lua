-- A 1 m square pulled by a uniform traction (a patch test) with a joint cutting a corner
-- piece of size delta off its lower-left corner: the corner element and its covers are
-- cut to a sliver of about (delta / h)^2 of their area. The joint is bonded (stiff
-- springs, unbreakable), so the corner stays on the body. Rollers on the left and bottom.
-- Parameters: -D delta=<m>, -D scheme=explicit|static.
local h, delta = 0.1, param.delta or 1e-3
local E = 10e9
model.new{ title = "sliver", plane = "stress" }
geom.domain{ polygon = {{0, 0}, {1, 0}, {1, 1}, {0, 1}}, edges = {"bottom", "right", "top", "left"} }
cover.mesh{ size = h }
material.define("rock", { E = E, nu = 0.25, rho = 2500 })
material.assign(range.all(), "rock")
joint.define("bonded", { kn = 1e3 * E / h, ks = 1e3 * E / h, friction = 45, cohesion = 1e15, tensile = 1e15 })
geom.joint{ polyline = {{delta, -0.01 * delta}, {-0.01 * delta, delta}}, name = "corner", material = "bonded" }
bc.fix(range.boundary("left"), "x")
bc.fix(range.boundary("bottom"), "y")
bc.traction(range.boundary("right"), { x = 1e6, y = 0 })
history.add("sxx", "stress_xx", {0.5, 0.5})
history.add("ux", "displacement_x", {1.0, 0.5})
if param.scheme == "explicit" then
  model.solve{ time = 2e-4, scheme = "explicit", max_added_mass = param.max_added_mass }
else
  model.solve{ static = true }
end
