# Checkpoint and restart: byte-identical outputs from every checkpoint, refusals with the
# reason (io/checkpoint.hpp).
nmmkit_test(test_checkpoint test_checkpoint.cpp LIBS nmmkit_io COST 30)
