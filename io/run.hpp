#pragma once
// The driver: deck -> scene -> model -> stages -> outputs. Errors in the deck or in the
// model it describes throw DeckError ("deck.lua:12: ..."); nothing is written before
// the model is built and every stage is checked.
#include <filesystem>
#include <map>
#include <string>

#include "coupling/log.hpp"

namespace nmmkit::io {

struct RunOptions {
  std::string deck_path;
  std::filesystem::path out_dir;  // empty: out/<deck name>
  std::map<std::string, std::string> params;  // -D key=value
  bool check_only = false;  // parse and build, print counts, solve nothing
  int threads = 0;          // threads of the step loops; 0: all cores (results do not depend on it)
};

struct RunSummary {
  std::filesystem::path out_dir;
  long n_covers = 0, n_elements = 0, n_dofs = 0;
  double total_s = 0;
};

RunSummary run(const RunOptions& options, const Logger& log);

const char* version();

}  // namespace nmmkit::io
