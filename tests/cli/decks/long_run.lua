-- A run far longer than the test waits (an hour of steps): a coarse strip ringing after
-- a pulse, explicit, a VTK frame every 200 steps. tests/cli/interrupt.sh stops it;
-- interrupt_restart.sh runs it for -D time = <s> and continues it from its checkpoint.
local L, H = 10.0, 0.5
model.new{ title = "long run", plane = "stress" }
geom.domain{ polygon = {{0, 0}, {L, 0}, {L, H}, {0, H}}, edges = {"bottom", "right", "top", "left"} }
cover.mesh{ size = 0.25 }
material.define("rock", { E = 60e9, nu = 0, rho = 2650 })
material.assign(range.all(), "rock")
bc.pressure(range.boundary("left"), function(t) return t < 1e-3 and 1e6 or 0 end)
history.add("sxx_mid", "stress_xx", {L / 2, H / 2})
history.add("Ek", "kinetic_energy")
output.vtk{ every = param.vtk_every or 200 }
model.solve{ time = param.time or 1e4, scheme = "explicit" }
