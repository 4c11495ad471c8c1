nmmkit_test(test_interface
  test_pairing.cpp
  test_interface_law.cpp
  test_interface_cut.cpp
  LIBS nmmkit_nmm)
