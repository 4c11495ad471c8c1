# The extremes suite: accurate within its tolerance, or warned / refused with the limit
# and the cure, at the extremes of every parameter a user may push (docs/extremes.md).
nmmkit_test(test_extremes test_extremes.cpp LIBS nmmkit_io LABEL extremes COST 200)
