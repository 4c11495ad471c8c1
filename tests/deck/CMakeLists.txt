nmmkit_test(test_deck test_range.cpp test_deck.cpp test_deck_bad.cpp test_deck_docs.cpp
  LIBS nmmkit_io)
