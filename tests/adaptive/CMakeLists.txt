# zone.adaptive: conversions exact in the elastic state, the same break as a zone drawn in
# advance, Weibull reported, cracks at zone edges (coupling/adaptive.hpp).
nmmkit_test(test_adaptive test_adaptive.cpp LIBS nmmkit_io COST 20)
