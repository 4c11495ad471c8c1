-- A PNMM bar (1 m x 0.2 m, plane stress, nu = 0 so the stress is uniaxial and uniform)
-- pulled at a constant strain rate, with a weaker band across its middle where it must
-- break. Parameters: rate (1/s), T, dt (s), hp (particle size, m), C and ref (JHB),
-- criterion ("principal", the default, or "facet"), scheme ("newmark" unless "explicit"),
-- hp2 (the right half's particle size, m), Gf (the links' fracture_energy, J/m^2).
local L, H = 1.0, 0.2
local rate = param.rate or 0.01
model.new{ title = "PNMM bar in tension", plane = "stress" }
geom.domain{ polygon = {{0,0},{L,0},{L,H},{0,H}}, edges = {"bottom","right","top","left"} }
cover.mesh{ size = param.h or 0.05 }
local rock = { E = 60e9, nu = 0, rho = 2650, tensile = 10e6, cohesion = 30e6, friction = 35,
               jhb_C = param.C or 0, ref_rate = param.ref or 1, criterion = param.criterion or "principal",
               fracture_energy = param.Gf }
material.define("rock", rock)
local strong = {}
for k, v in pairs(rock) do strong[k] = v end
strong.tensile = 14e6
material.define("strong", strong)
material.assign(range.all(), "strong")
material.assign(range.box{min = {0.45, -1}, max = {0.55, 1}}, "rock")
zone.method("pnmm", range.all(), { particle_size = param.hp or 0.05 })
-- -D hp2=<m>: the right half (x > 0.5, through the band's middle) has its own particle size.
if param.hp2 then zone.method("pnmm", range.box{min = {0.5, -1}, max = {2, 1}}, { particle_size = param.hp2 }) end
bc.fix(range.boundary("left"), "x")
bc.fix(range.boundary("left") * range.box{min = {-1, -1e-9}, max = {1e-9, param.h and 0.6 * param.h or 0.02}}, "y")
bc.displacement(range.boundary("right"), { x = function(t) return rate * L * t end })
history.add("sxx", "stress_xx", {0.2, 0.1})
history.add("broken", "broken_links")
if param.Gf then
  history.add("fracture_work", "fracture_work")
  history.add("external_work", "external_work")
  history.add("energy_error", "energy_error")
  history.add("crack_length", "crack_length")
end
if param.scheme == "explicit" then  -- the library's explicit scheme, its own step unless dt
  model.solve{ time = param.T or 0.024, dt = param.dt or "auto", scheme = "explicit" }
else
  model.solve{ time = param.T or 0.024, dt = param.dt or 2e-5, scheme = "newmark",
               gamma = param.gamma or 0.6, beta = param.beta or 0.3025 }  -- numerical damping: see the test
end
