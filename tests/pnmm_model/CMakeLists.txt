# PNMM in the global system: a never-breaking PNMM zone against pure NMM, element and
# cover splitting in a stressed model.
nmmkit_test(test_pnmm_model test_pnmm_model.cpp LIBS nmmkit_io)
# The explicit scheme's bounds without a global matrix equal the assembled ones (bits).
nmmkit_test(test_element_rows test_element_rows.cpp LIBS nmmkit_io)
