nmmkit_test(test_pnmm test_particles.cpp LIBS nmmkit_pnmm)
nmmkit_test(test_pnmm_fracture test_fracture.cpp LIBS nmmkit_pnmm)
