-- A cover size far too small for its domain: about 1e13 triangles. Refused before meshing,
-- at the cover.mesh line (it used to mesh until memory ran out: std::bad_alloc).
model.new{ plane = "strain" }
geom.domain{ polygon = {{0, 0}, {400, 0}, {400, 200}, {0, 200}} }
cover.mesh{ size = 1e-4 }
material.define("rock", { E = 10e9, nu = 0.25 })
material.assign(range.all(), "rock")
model.solve{ static = true }
