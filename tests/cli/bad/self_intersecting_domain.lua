model.new{ plane = "strain" }
geom.domain{ polygon = {{0, 0}, {4, 2}, {4, 0}, {0, 2}} }
cover.mesh{ size = 0.5 }
material.define("rock", { E = 10e9, nu = 0.25 })
material.assign(range.all(), "rock")
bc.fix(range.boundary("edge0"), "xy")
model.solve{ static = true }
