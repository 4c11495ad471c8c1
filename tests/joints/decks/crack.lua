-- Two blocks on a traction-free crack (a joint without material): the base is fixed,
-- the top is moved by uy (x held): pressed (uy < 0) the crack must carry the
-- compression without interpenetrating; pulled (uy > 0) it opens and carries nothing.
local L, H = 2.0, 2.0
model.new{ title = "crack", plane = "stress" }
geom.domain{ polygon = {{0, 0}, {L, 0}, {L, H}, {0, H}}, edges = {"bottom", "right", "top", "left"} }
geom.joint{ polyline = {{0, H / 2}, {L, H / 2}}, name = "C" }
cover.mesh{ size = param.h or 0.5 }
material.define("rock", { E = 20e9, nu = 0, rho = 2650 })
material.assign(range.all(), "rock")
bc.fix(range.boundary("bottom"), "xy")
bc.displacement(range.boundary("top"), { x = 0, y = param.uy or -1e-4 })
history.add("uy_above", "displacement_y", {L / 2, H / 2 + 1e-3})
history.add("uy_below", "displacement_y", {L / 2, H / 2 - 1e-3})
history.add("syy_above", "stress_yy", {L / 2, 3 * H / 4})
history.add("syy_below", "stress_yy", {L / 2, H / 4})
model.solve{ static = true }
