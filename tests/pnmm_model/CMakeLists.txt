# PNMM in the global system: a never-breaking PNMM zone against pure NMM, element and
# cover splitting in a stressed model.
nmmkit_test(test_pnmm_model test_pnmm_model.cpp LIBS nmmkit_io)
