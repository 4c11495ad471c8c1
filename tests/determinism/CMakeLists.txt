# Determinism: the same deck gives the same bits on every run and with 1 or 2 threads.
nmmkit_test(test_determinism test_determinism.cpp LIBS nmmkit_io COST 60)
