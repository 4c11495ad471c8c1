-- A fracture energy without the tensile strength the crack softens from.
geom.domain{ polygon = {{0,0},{10,0},{10,10},{0,10}}, edges = {"bottom","right","top","left"} }
cover.mesh{ size = 1 }
material.define("granite", { E = 60e9, nu = 0.25, rho = 2650, fracture_energy = 100 })
