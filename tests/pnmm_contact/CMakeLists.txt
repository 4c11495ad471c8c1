nmmkit_test(test_pnmm_contact test_pnmm_contact.cpp LIBS nmmkit_io)
