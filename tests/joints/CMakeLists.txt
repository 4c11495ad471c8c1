nmmkit_test(test_joints test_joints.cpp LIBS nmmkit_io)
