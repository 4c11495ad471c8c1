nmmkit_test(test_verification
  test_patch.cpp test_cantilever.cpp test_kirsch.cpp test_griffith.cpp test_loads.cpp test_tunnel.cpp test_excavation.cpp
  LIBS nmmkit_io)
nmmkit_test(test_cutting test_cutting.cpp LIBS nmmkit_geometry)
