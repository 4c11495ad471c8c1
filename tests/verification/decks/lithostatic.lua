-- An in-situ stress in equilibrium with gravity (tests/verification/test_loads.cpp): a
-- 10 m x 7 m block, its top at y = 7 m the ground surface, roller sides and base, with
-- the lithostatic initial stress sigma_yy = -rho g (7 - y), sigma_xx = k0 sigma_yy. The
-- static stage must leave it where it is. An irregular mesh (cover size 0.83 m).
-- -D form=functions: the same field written as functions of (x, y); -D pnmm=1: all PNMM;
-- -D k0=<ratio>, -D penalty=<fixity penalty factor>.
local k0 = param.k0 or 0.4
local rho, g, top = 2650, 9.81, 7.0
model.new{ title = "lithostatic block", plane = "strain", gravity = {0, -g}, penalty = param.penalty }
geom.domain{ polygon = {{0, 0}, {10, 0}, {10, top}, {0, top}}, edges = {"bottom", "right", "top", "left"} }
cover.mesh{ size = 0.83 }
material.define("rock", { E = 20e9, nu = 0.27, rho = rho, tensile = 1e12, cohesion = 1e12, friction = 40 })
material.assign(range.all(), "rock")
if (param.pnmm or 0) == 1 then zone.method("pnmm", range.all(), { particle_size = 0.4 }) end
if param.form == "functions" then
  stress.initial(range.all(), { sxx = function(x, y) return -k0 * rho * g * (top - y) end,
                                syy = function(x, y) return -rho * g * (top - y) end })
else
  stress.initial(range.all(), { lithostatic = { surface = top, k0 = k0 } })
end
bc.fix(range.boundary("bottom"), "y")
bc.fix(range.boundary{"left", "right"}, "x")
history.add("uy_top", "displacement_y", {3.3, top})
model.solve{ static = true }
