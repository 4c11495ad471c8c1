-- bench/dynamic_step: the cavern of issue 3's example, coarse. A 60 m x 30 m plane-strain
-- rock (E = 10 GPa, nu = 0.25, rho = 2500) with a semicircular cavern of radius 3 m centred
-- on the bottom edge, a triangular pressure pulse (0 -> 10 MPa in 1 ms, back to 0 at 2 ms)
-- on the cavern, a roller bottom and viscous sides and top.
local h = param.h or 1.0
model.new{ title = "cavern wave", plane = "strain" }
geom.domain{ polygon = {{-30, 0}, {30, 0}, {30, 30}, {-30, 30}}, edges = {"bottom", "right", "top", "left"} }
geom.hole{ circle = { center = {0, 0}, radius = 3 }, segments = 64, name = "cavern" }
cover.mesh{ size = h, refine = { {range = range.circle{ center = {0, 0}, radius = 5 }, size = h / 3} } }
material.define("rock", { E = 10e9, nu = 0.25, rho = 2500 })
material.assign(range.all(), "rock")
bc.fix(range.boundary("bottom"), "y")
bc.viscous(range.boundary{"left", "right", "top"})
bc.pressure(range.boundary("cavern"), {{0, 0}, {1e-3, 10e6}, {2e-3, 0}})
history.add("uy_10", "displacement_y", {0, 10})
history.add("uy_20", "displacement_y", {0, 20})
history.add("uy_top", "displacement_y", {0, 30})
model.solve{ time = param.time or 0.01, dt = param.dt or 2e-5, scheme = param.scheme or "newmark",
             mass = param.mass }
