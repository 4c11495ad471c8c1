nmmkit_test(test_contact
  test_cell_grid.cpp
  test_contact_terms.cpp
  test_contact_search.cpp
  LIBS nmmkit_pnmm)
