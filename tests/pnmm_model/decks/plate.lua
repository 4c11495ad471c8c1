-- A plate with a crack under a traction, NMM far field and a PNMM square around its centre
-- (param.pnmm = 0 leaves the whole plate NMM). Strong rock: no link ever breaks.
model.new{ title = "plate with a PNMM ring", plane = "strain" }
geom.domain{ polygon = {{0,0},{4,0},{4,4},{0,4}}, edges = {"bottom","right","top","left"} }
if not param.dynamic then  -- a crack into the zone (contact); the dynamic case goes without
  geom.joint{ polyline = {{1.2, 1.0}, {2.6, 2.4}}, name = "J1" }
end
cover.mesh{ size = 0.5, refine = { {range = range.circle{center = {2, 2}, radius = 1}, size = 0.2} } }
-- -D strength=<Pa>: the rock's tensile strength and cohesion (1e12 unless given).
material.define("rock", { E = 30e9, nu = 0.25, rho = 2600, tensile = param.strength or 1e12,
                          cohesion = param.strength or 1e12, friction = 40,
                          weibull_m = param.weibull, seed = param.seed })
material.define("soft", { E = 10e9, nu = 0.3, rho = 2000, tensile = 1e12, cohesion = 1e12, friction = 40 })
material.assign(range.all(), "rock")
material.assign(range.box{min = {0, 0}, max = {0.9, 4}}, "soft")  -- a second material in the far field
if (param.pnmm or 1) ~= 0 then
  zone.method("pnmm", range.box{min = {1, 1}, max = {3, 3}}, { particle_size = param.hp or 0.08 })
end
bc.fix(range.boundary("bottom"), "y")
bc.fix(range.boundary("left"), "x")
stress.initial(range.all(), { sxx = -1e6, syy = -2e6, sxy = 0 })
bc.traction(range.boundary("top"), param.dynamic and { 0, function(t) return t < 2e-4 and -1e6 or 0 end }
                                                  or { 0, -3e6 })
bc.stress(range.boundary("right"), { sxx = -1e6, syy = 0, sxy = 0 })
history.add("uy_top", "displacement_y", {2, 3.9})
history.add("ux_hole", "displacement_x", {2.6, 2})
history.add("vy_ring", "velocity_y", {2, 2.9})
model.solve{ static = true }
