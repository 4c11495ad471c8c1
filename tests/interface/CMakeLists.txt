nmmkit_test(test_interface
  test_pairing.cpp
  test_interface_law.cpp
  test_interface_cut.cpp
  test_cohesive_law.cpp
  LIBS nmmkit_nmm)
