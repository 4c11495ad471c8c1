-- Spalling bar: a granite bar (L x H = 1 m x 0.1 m, plane stress, nu = 0 so the wave is
-- uniaxial) hit at its left end by a triangular compressive pulse: the pressure jumps to
-- s0 at t = 0 and falls linearly to 0 at t = tau (length lambda = c tau). The right end
-- and the sides are free. The pulse reflects from the free end as tension; the net
-- stress at distance x from the free end, when the reflected front passes, is
-- 2 s0 x / lambda, so the bar first breaks at delta = st lambda / (2 s0), st the
-- strength of the particle lattice (above the link strength by the lattice factor).
-- Parameters: -D hp=<particle size> (m), -D s0=<peak pressure> (Pa), -D tau=<pulse
-- duration> (s), -D L=<bar length> (m), -D time=<duration> (s), -D dt=<step> (s),
-- -D every=<VTK output every n steps>, -D scheme=explicit (below), -D coupled=1 (below),
-- -D adaptive=1 (below), -D subcycle=0 (explicit: one step for every dof).
local L, H = param.L or 1.0, 0.1
local hp = param.hp or 0.01
local h = param.h or 0.01                           -- cover (NMM) mesh size
local E, rho = 60e9, 2650
local c = math.sqrt(E / rho)                        -- bar wave speed, 4758 m/s (nu = 0)
local s0 = param.s0 or 25e6                         -- peak pressure, 2.5 x tensile
local tau = param.tau or 0.5 / c                    -- pulse length lambda = c tau = 0.5 m

model.new{ title = "spalling bar", plane = "stress", thickness = 1.0 }
geom.domain{ polygon = {{0, 0}, {L, 0}, {L, H}, {0, H}},
             edges = {"bottom", "free_end", "top", "loaded_end"} }
cover.mesh{ size = h }
material.define("granite", { E = E, nu = 0, rho = rho,
                             tensile = 10e6, cohesion = 40e6, friction = 40 })
material.assign(range.all(), "granite")
-- -D coupled=1: PNMM in the right half only (where the bar spalls), NMM elsewhere.
local pnmm_zone = (param.coupled or 0) == 1 and range.box{ min = {L / 2, 0}, max = {L, H} } or range.all()
-- -D adaptive=1: the zone left to a zone.adaptive (its elements become PNMM where the
-- rock nears failure).
if (param.adaptive or 0) == 1 then
  zone.adaptive(pnmm_zone, { particle_size = hp })
else
  zone.method("pnmm", pnmm_zone, { particle_size = hp })
end
-- Steps whose contacts do not settle are accepted as they are (no step cuts, -D cuts=
-- to allow them): the spalls have formed by then, and the fragments' contacts would
-- need sub-steps of dt / 32 and more (small particles, stiff contacts), which made this
-- 30 s run take over 10 minutes (README).
contact.params{ max_step_halvings = param.cuts or 0 }

bc.pressure(range.boundary("loaded_end"), { {0, s0}, {tau, 0} })

history.add("sxx_mid", "stress_xx", {L / 2, H / 2})
history.add("sxx_spall", "stress_xx", {L - 0.15, H / 2})
history.add("vx_free", "velocity_x", {L - 0.001, H / 2})
history.add("broken", "broken_links")
history.add("Ek", "kinetic_energy")
output.vtk{ every = param.every or 10 }

-- Newmark with numerical damping (gamma = 0.6): see docs/deck.md, zone.method.
-- -D scheme=explicit leaves the scheme to the library: explicit with its defaults, dt the
-- output grid cut into stable sub-steps.
-- The run ends after the reflected pulse has crossed the spall zone (1.7 L / c).
if param.scheme == "explicit" then
  model.solve{ time = param.time or 1.7 * L / c, dt = param.dt or hp / c, subcycle = (param.subcycle or 1) == 1 }
else
  model.solve{ time = param.time or 1.7 * L / c, dt = param.dt or hp / c,
               scheme = "newmark", gamma = 0.6, beta = 0.3025 }
end
