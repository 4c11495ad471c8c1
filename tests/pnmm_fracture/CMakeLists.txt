# PNMM fracture in the global system: quasi-static tension of a bar (first failure at
# the weakest facet's JHB strength, a crack across the weak band) and the rate effect.
nmmkit_test(test_pnmm_fracture_model test_bar_tension.cpp LIBS nmmkit_io)
# The Brazilian disc run through its failure (about 4 minutes in Release).
nmmkit_test(test_brazilian_disc test_brazilian_disc.cpp LIBS nmmkit_io COST 1000)
