-- A pre-stressed plate with a hole: in-situ stress, a static stage (the hole
-- redistributes it), reset_displacement, then a dynamic stage without any new load. The
-- model must stay at rest with its stress.
model.new{ title = "prestressed", plane = "strain" }
geom.domain{ polygon = {{-6, -6}, {6, -6}, {6, 6}, {-6, 6}}, edges = {"bottom", "right", "top", "left"} }
geom.hole{ circle = { center = {0, 0}, radius = 1 }, segments = 32, name = "tunnel" }
cover.mesh{ size = param.h or 0.75 }
material.define("rock", { E = 20e9, nu = 0.25, rho = 2500 })
material.assign(range.all(), "rock")
stress.initial(range.all(), { sxx = -5e6, syy = -10e6 })
bc.fix(range.boundary("bottom"), "y")
bc.fix(range.boundary("left"), "x")
bc.stress(range.boundary{"right", "top"}, { sxx = -5e6, syy = -10e6 })
if param.viscous then bc.viscous(range.boundary{"right", "top"}) end
history.add("vx_wall", "velocity_x", {1.05, 0})
history.add("vy_crown", "velocity_y", {0, 1.05})
history.add("syy_wall", "stress_yy", {1.05, 0})
history.add("Ek", "kinetic_energy")
model.solve{ static = true }
model.reset_displacement()
model.solve{ time = param.time or 2e-3, dt = param.dt or 2e-5, scheme = param.scheme or "newmark" }
