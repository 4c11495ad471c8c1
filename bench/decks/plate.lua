-- bench/dynamic_step: a plain elastic block (plane strain) on a roller base, a pressure
-- pulse on its top. -D h=<cover size> sets the size: h = 0.0125 gives about 200k dofs.
local h = param.h or 0.05
model.new{ title = "dynamic step bench", plane = "strain" }
geom.domain{ polygon = {{0, 0}, {4, 0}, {4, 4}, {0, 4}}, edges = {"bottom", "right", "top", "left"} }
cover.mesh{ size = h }
material.define("rock", { E = 30e9, nu = 0.25, rho = 2600 })
material.assign(range.all(), "rock")
bc.fix(range.boundary("bottom"), "y")
bc.fix(range.boundary("left"), "x")
bc.pressure(range.boundary("top") * range.box{ min = {0, 3.9}, max = {1, 4.1} },
            {{0, 0}, {1e-4, 10e6}, {2e-4, 0}})
history.add("uy_top", "displacement_y", {0.5, 4})
model.solve{ time = param.time or 1e-3, dt = param.dt or 1e-5, mass = param.mass or "consistent" }
