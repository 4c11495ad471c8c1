model.new{ plane = "strain" }
geom.domain{ polygon = {{0, 0}, {4, 0}, {4, 2}, {0, 2}}, edges = {"bottom", "right", "top", "left"} }
cover.mesh{ size = 0.5 }
material.define("rock", { E = 10e9, nu = 0.25 })
material.assign(range.all(), "rock")
bc.traction(range.boundary("top"), {0, -1e6})
model.solve{ static = true }
