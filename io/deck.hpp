#pragma once
// The Lua deck (docs/deck.md, the user's reference): runs a deck script in a sandbox and
// records what it describes as a coupling::Scene. Lua itself stays inside io/deck*.cpp.
#include <cstddef>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "coupling/log.hpp"
#include "coupling/scene.hpp"

namespace nmmkit::io {

/// Any error in a deck. The message already reads "file:line: text" (several such lines
/// when the end-of-deck checks find several problems).
class DeckError : public std::runtime_error {
 public:
  using runtime_error::runtime_error;
};

/// Limits on the Lua side of a deck, for decks that may never end or may grow without
/// bound (the fuzz harness, fuzz/). 0: no limit, the default and what the app uses.
struct DeckLimits {
  /// Lua VM instructions, counted over the state's whole life: the deck and then the
  /// functions the scene keeps (loads, range tests). Past it the running Lua code raises
  /// "<file>:<line>: the deck ran more than N Lua instructions (the limit of this run)"
  /// (counted in blocks of 1000 instructions; C functions such as string.rep count as one).
  long long max_instructions = 0;
  /// Bytes the Lua state may hold at once. Past it an allocation fails and the deck stops
  /// with "<file>: the deck ran out of memory" (or Lua's "not enough memory" inside a
  /// function the scene keeps).
  std::size_t max_memory = 0;
};

/// Runs the deck in a Lua 5.4 sandbox (base, math, string, table; no io/os/require/
/// dofile/loadfile/load: `load` is the deck table of load.body) and records the scene.
/// `params` become the global table `param` (values that parse fully as numbers become
/// numbers). print() goes to `log` at Info; warnings (e.g. a load defined after
/// model.solve) go to `log` at Warn.
/// Throws DeckError on any error. Lua functions kept in the scene (Value, Range::fn) hold
/// a shared_ptr to the Lua state, so they stay valid after this returns; an error raised
/// inside them at evaluation time throws DeckError with the deck line. Calls into them
/// are serialised by a mutex (a Lua state is single-threaded). `limits` bound the Lua
/// state (none by default).
coupling::Scene load_deck(const std::string& path, const std::map<std::string, std::string>& params,
                          const Logger& log, const DeckLimits& limits = {});

/// Every deck function name exposed, as "table.function" (e.g. "geom.domain", "range.box").
std::vector<std::string> deck_function_names();

}  // namespace nmmkit::io
