nmmkit_test(test_geometry
  test_polygon.cpp
  test_domain.cpp
  test_mesh.cpp
  LIBS nmmkit_geometry)
