-- A negative fracture energy.
geom.domain{ polygon = {{0,0},{10,0},{10,10},{0,10}}, edges = {"bottom","right","top","left"} }
cover.mesh{ size = 1 }
material.define("granite", { E = 60e9, nu = 0.25, rho = 2650, tensile = 10e6, cohesion = 30e6, friction = 35,
                             fracture_energy = -100 })
