// docs/deck.md documents every deck function under a "### table.function" heading.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "io/deck.hpp"

namespace nmmkit::test {
namespace {

TEST(DeckDocs, EveryFunctionHasAHeading) {
  std::ifstream in(std::string(NMMKIT_SOURCE_DIR) + "/docs/deck.md");
  ASSERT_TRUE(in) << "docs/deck.md is missing";
  std::set<std::string> headings;
  for (std::string line; std::getline(in, line);)
    if (line.rfind("### ", 0) == 0) headings.insert(line.substr(4));
  for (const auto& name : io::deck_function_names())
    EXPECT_EQ(headings.count(name), 1u) << "docs/deck.md has no heading '### " << name << "'";
}

}  // namespace
}  // namespace nmmkit::test
