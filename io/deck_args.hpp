#pragma once
// Reading and checking the arguments of deck functions. Every check throws ArgError with
// plain text; the dispatcher (io/deck.cpp) prefixes "file:line: table.function: " and
// turns it into a Lua error. Only raw table access is used, so reading an argument never
// runs Lua code (no Lua error can jump over these C++ frames).
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "geometry/types.hpp"

struct lua_State;

namespace nmmkit::io::detail {

struct ArgError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
[[noreturn]] void fail(const std::string& message);

/// "; did you mean 'x'?" for the candidate closest to `word` (edit distance, ignoring
/// case), or "" when none is close.
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);
/// "a, b, c" for listing words in a message; one_of = " or " gives "a, b or c".
std::string join(const std::vector<std::string>& words, const char* last = ", ");

/// Lua's type name, or "range" for a range.
std::string type_name(lua_State* L, int index);

// Conversions of the value at `index`; `what` names it in messages ("E", "argument 2").
double to_number(lua_State* L, int index, const std::string& what);  // finite
int to_integer(lua_State* L, int index, const std::string& what);
bool to_boolean(lua_State* L, int index, const std::string& what);
std::string to_string(lua_State* L, int index, const std::string& what);
Vec2 to_vec2(lua_State* L, int index, const std::string& what);                 // {x, y}
std::vector<Vec2> to_points(lua_State* L, int index, const std::string& what);  // {{x,y},...}
std::vector<std::string> to_strings(lua_State* L, int index, const std::string& what);
/// Number of entries of the list at `index` (a table, else fails).
int list_length(lua_State* L, int index, const std::string& what);

/// Fails unless the call has between `min` and `max` arguments; `usage` shows a call.
void check_arg_count(lua_State* L, int min, int max, const char* usage);

// Range checks on numbers read from the deck, with the accepted range in the message.
void check_positive(double v, const std::string& what, const char* meaning = "");
void check_non_negative(double v, const std::string& what, const char* meaning = "");
void check_angle(double degrees, const std::string& what);  // friction: [0, 90)

/// A table argument with named keys. The constructor fails on a non-table, on list
/// entries and on keys not in `keys` (with a suggestion); the getters fail on wrong
/// types and, for the required ones, name the key with `hint` as a concrete fix.
class TableArg {
 public:
  TableArg(lua_State* L, int index, std::string what, std::vector<std::string> keys,
           std::string prefix = "");

  bool has(const char* key) const;
  /// Whether the key holds a string (not a number that Lua could convert).
  bool is_string(const char* key) const;
  /// Pushes the field (nil when absent) and returns its absolute stack index; for
  /// readers of composite values (ranges, loads). The caller pops it.
  int push(const char* key) const;
  /// The key as messages name it ("circle.radius").
  std::string name(const char* key) const { return prefix_ + key; }
  [[noreturn]] void missing(const char* key, const std::string& hint) const;

  double number(const char* key, const std::string& hint) const;
  std::optional<double> opt_number(const char* key) const;
  double number_or(const char* key, double fallback) const;
  int integer_or(const char* key, int fallback) const;
  bool boolean_or(const char* key, bool fallback) const;
  std::optional<std::string> opt_string(const char* key) const;
  std::string string_or(const char* key, const std::string& fallback) const;
  Vec2 vec2(const char* key, const std::string& hint) const;
  std::optional<Vec2> opt_vec2(const char* key) const;
  std::vector<Vec2> points(const char* key, const std::string& hint) const;
  std::optional<std::vector<std::string>> opt_strings(const char* key) const;

 private:
  lua_State* L_;
  int index_;
  std::string prefix_;
};

}  // namespace nmmkit::io::detail
