nmmkit_test(test_dynamics test_dynamics.cpp LIBS nmmkit_io)
