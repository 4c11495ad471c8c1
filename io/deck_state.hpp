#pragma once
// The Lua state of a deck, and the Lua functions the scene keeps from it. Internal to
// io/deck*: nothing Lua leaks out of these files.
#include <initializer_list>
#include <memory>
#include <mutex>
#include <string>

#include "coupling/log.hpp"
#include "io/deck.hpp"

struct lua_State;
struct lua_Debug;

namespace nmmkit::io::detail {

/// Owns one lua_State (closed with it). Shared by every Lua function kept in the scene,
/// so the state lives as long as the last of them.
class LuaState {
 public:
  /// `limits` (io/deck.hpp): an allocator that counts the state's bytes and a count
  /// hook that counts its instructions, each only when its limit is set.
  LuaState(std::string path, Logger log, const DeckLimits& limits = {});
  ~LuaState();
  LuaState(const LuaState&) = delete;
  LuaState& operator=(const LuaState&) = delete;

  lua_State* L() const { return L_.get(); }
  const std::string& path() const { return path_; }
  const Logger& log() const { return log_; }
  /// Serialises calls into the state: a Lua state is single-threaded, and assembly may
  /// evaluate loads from several threads.
  std::mutex& mutex() { return mutex_; }

  /// Lua writes a long chunk name cut short ("...ks/kirsch/deck.lua:3:"); this puts the
  /// path back as the user gave it, so every message starts with "<path>:<line>:".
  std::string full_message(std::string message) const;

  /// The deck line being run: the innermost active line of the deck chunk (or of any Lua
  /// code, for functions made by `load`), from stack level `level` outwards; 0 if none.
  int current_line(int level = 1) const;
  std::string where(int line) const { return path_ + ":" + std::to_string(line) + ": "; }

  /// The LuaState that owns `L` (kept in its registry).
  static LuaState& of(lua_State* L);

 private:
  static void* allocate(void* self, void* block, std::size_t old_size, std::size_t new_size);
  static void count_hook(lua_State* L, struct lua_Debug* ar);

  DeckLimits limits_;
  long long bytes_ = 0, instructions_ = 0;  // held and run so far (with the limits only)
  // Closed first (~LuaState), while the counters the allocator uses still exist.
  std::unique_ptr<lua_State, void (*)(lua_State*)> L_;
  std::string path_, short_src_;
  Logger log_;
  std::mutex mutex_;
};

/// The message handler for lua_pcall: keeps Lua's own "file:line: text" messages and
/// gives non-string error objects a position. Expects the state's registry entry.
int message_handler(lua_State* L);

/// A Lua function held from C++ (a load value, a range.fn test). Calls are protected
/// (lua_pcall) and serialised; an error inside throws DeckError with the deck line.
class LuaFunction {
 public:
  /// Keeps the function at stack `index` of the state's main thread (a registry ref).
  LuaFunction(std::shared_ptr<LuaState> state, int index);
  ~LuaFunction();
  LuaFunction(const LuaFunction&) = delete;
  LuaFunction& operator=(const LuaFunction&) = delete;

  /// Its declared parameter count (function(t, x, y) has 3).
  int nparams() const { return nparams_; }
  /// Result number `which` (1-based) of f(args...), which must be a finite number.
  double number(std::initializer_list<double> args, int which = 1) const;
  /// The first result of f(args...), which must be a boolean.
  bool boolean(std::initializer_list<double> args) const;

 private:
  // Calls f with `args`, leaving `nresults` results on the stack above `base`.
  void call(std::initializer_list<double> args, int nresults, int& base) const;
  [[noreturn]] void bad_result(int base, const char* expected, int which) const;

  std::shared_ptr<LuaState> state_;
  int ref_ = 0, line_defined_ = 0, nparams_ = 0;
};

}  // namespace nmmkit::io::detail
