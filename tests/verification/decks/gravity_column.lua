-- A rock column (width 2, height H) under its own weight, on a roller base with roller
-- sides, plane strain: σyy = −ρ g (H − y), σxx = ν/(1−ν) σyy.
local H = 10.0
model.new{ title = "gravity column", plane = "strain", gravity = {0, -9.81} }
geom.domain{ polygon = {{0, 0}, {2, 0}, {2, H}, {0, H}}, edges = {"bottom", "right", "top", "left"} }
cover.mesh{ size = param.h or 0.25 }
material.define("rock", { E = 30e9, nu = 0.2, rho = 2700 })
material.assign(range.all(), "rock")
bc.fix(range.boundary("bottom"), "y")
bc.fix(range.boundary{"left", "right"}, "x")
history.add("syy_mid", "stress_yy", {1.0, 5.0})
history.add("sxx_mid", "stress_xx", {1.0, 5.0})
history.add("uy_top", "displacement_y", {1.0, H})
model.solve{ static = true }
