-- A PNMM square whose every link fails in the first step: a uniform initial tension of
-- 10 times the tensile strength, all boundaries free (the initial stress is out of
-- balance only at the boundary, but every link is already past its strength). The square
-- turns into loose particles that fly apart on the released strain energy.
-- Parameters: -D hp=<particle size, m>, -D time=<s>.
local L = 0.2
model.new{ title = "every link breaks at once", plane = "strain" }
geom.domain{ polygon = {{0, 0}, {L, 0.03}, {L - 0.02, L}, {-0.01, L - 0.03}} }
cover.mesh{ size = 0.05 }
material.define("rock", { E = 50e9, nu = 0.25, rho = 2650, tensile = 10e6, cohesion = 30e6, friction = 35 })
material.assign(range.all(), "rock")
zone.method("pnmm", range.all(), { particle_size = param.hp or 0.025 })
stress.initial(range.all(), { sxx = param.s or 100e6, syy = param.s or 100e6, sxy = 0 })
history.add("broken", "broken_links")
history.add("Ek", "kinetic_energy")
history.add("error", "energy_error")
model.solve{ time = param.time or 2e-5, scheme = "explicit", fracture_damping = param.fd }
