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
  /// A checkpoint to continue from (io/checkpoint.hpp): the run goes on from where it
  /// was written, with the deck's -D values stored in it, and gives the same bits as the
  /// run that was never stopped.
  std::filesystem::path restart;
};

struct RunSummary {
  std::filesystem::path out_dir;
  long n_covers = 0, n_elements = 0, n_dofs = 0;
  double total_s = 0;
  bool stopped = false;  // request_stop() ended the run early (summary.json "stopped" says where)
  std::filesystem::path checkpoint;  // the last checkpoint written (empty: none)
};

RunSummary run(const RunOptions& options, const Logger& log);

/// Asks the run in progress to stop at the end of its current step (or stage). Async-
/// signal-safe: the app's SIGINT / SIGTERM handler calls it. The run then writes a
/// checkpoint of that state (checkpoint.nmmck in the output folder: --restart continues
/// it) and every output for the state it reached, as a complete run would (history.csv
/// up to that step, the .pvd listing complete frames, a last frame of that state,
/// fragments.csv), summary.json saying where it stopped, and returns with `stopped` set.
/// A stop asked for before the first stage writes nothing.
void request_stop();

const char* version();

}  // namespace nmmkit::io
