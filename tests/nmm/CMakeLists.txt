nmmkit_test(test_nmm
  test_elasticity.cpp
  test_cover_space.cpp
  test_element_integrals.cpp
  test_boundary_integrals.cpp
  test_sparse_assembler.cpp
  test_linear_solver.cpp
  LIBS nmmkit_nmm)
