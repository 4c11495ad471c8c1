nmmkit_test(test_pnmm test_particles.cpp LIBS nmmkit_pnmm)
