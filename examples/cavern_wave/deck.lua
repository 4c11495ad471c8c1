-- Cavern wave: a triangular pressure pulse (0 -> 10 MPa in 1 ms, back to 0 at 2 ms) on
-- the surface of a semicircular cavern (radius 3 m) centred on the bottom edge of a
-- 60 m x 30 m plane-strain rock. The P wave reaches points above the crown at
-- (d - 3 m) / c_p. Viscous (Lysmer) side and top boundaries keep reflections out.
-- Parameters: -D h=<cover size> (m), -D viscous=0|1, -D scheme=newmark|explicit,
-- -D time=<duration> (s), -D dt=<step> (s, or "auto" for the explicit scheme), -D refine=0
-- (uniform covers of size h).
local E, nu, rho = 10e9, 0.25, 2500
local R = 3.0
local h = param.h or 0.5
local viscous = (param.viscous or 1) == 1
local scheme = param.scheme or "newmark"

model.new{ title = "cavern wave", plane = "strain" }
geom.domain{ polygon = {{-30, 0}, {30, 0}, {30, 30}, {-30, 30}},
             edges = {"bottom", "right", "top", "left"} }
geom.hole{ circle = {center = {0, 0}, radius = R}, segments = 96, name = "cavern" }
if (param.refine or 1) == 1 then
  cover.mesh{ size = h, refine = { {range = range.circle{center = {0, 0}, radius = 2 * R}, size = h / 2} } }
else
  cover.mesh{ size = h }  -- -D refine=0: uniform covers
end
material.define("rock", { E = E, nu = nu, rho = rho })
material.assign(range.all(), "rock")

bc.fix(range.boundary("bottom"), "y")
bc.pressure(range.boundary("cavern"), { {0, 0}, {1e-3, 10e6}, {2e-3, 0} })
if viscous then bc.viscous(range.boundary{"left", "right", "top"}) end

history.add("uy_10m", "displacement_y", {0, 10})
history.add("uy_20m", "displacement_y", {0, 20})
history.add("uy_top", "displacement_y", {0, 30})
history.add("vy_10m", "velocity_y", {0, 10})
history.add("vy_20m", "velocity_y", {0, 20})
history.add("vy_top", "velocity_y", {0, 30})
output.vtk{ interval = 1e-3 }

-- The explicit scheme is limited to about 1e-5 s at h = 0.5 (the program says the limit).
local dt = param.dt or (scheme == "explicit" and 9e-6 or 5e-5)
model.solve{ time = param.time or 0.02, dt = dt, scheme = scheme,
             mass = scheme == "explicit" and "lumped" or "consistent" }
