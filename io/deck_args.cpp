#include "io/deck_args.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <lua.hpp>

#include "io/deck_range.hpp"

namespace nmmkit::io::detail {

void fail(const std::string& message) { throw ArgError(message); }

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// Optimal string alignment distance: insertions, deletions, substitutions and swaps of
// two neighbours ("nera" -> "near") each cost 1.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      d[i][j] =
          std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] != b[j - 1])});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

}  // namespace

std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates) {
  // Allow about one typo per four letters, so "granit" finds "granite" but "E" does not
  // find "nu".
  const std::size_t limit = std::max<std::size_t>(1, (word.size() + 2) / 4);
  const std::string* best = nullptr;
  std::size_t best_d = limit + 1;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(lower(word), lower(c));
    if (d < best_d && c != word) {
      best = &c;
      best_d = d;
    }
  }
  return best ? "; did you mean '" + *best + "'?" : "";
}

std::string join(const std::vector<std::string>& words, const char* last) {
  std::string s;
  for (std::size_t i = 0; i < words.size(); ++i)
    s += (i == 0 ? "" : i + 1 == words.size() ? last : ", ") + words[i];
  return s;
}

std::string type_name(lua_State* L, int index) {
  if (is_range(L, index)) return "range";
  return luaL_typename(L, index);
}

double to_number(lua_State* L, int index, const std::string& what) {
  if (lua_type(L, index) != LUA_TNUMBER)
    fail(fmt::format("{} must be a number, got {}", what, type_name(L, index)));
  const double v = lua_tonumber(L, index);
  if (!std::isfinite(v)) fail(fmt::format("{} must be a finite number, got {}", what, v));
  return v;
}

int to_integer(lua_State* L, int index, const std::string& what) {
  const double v = to_number(L, index, what);
  if (v != std::floor(v) || std::abs(v) > 2e9)
    fail(fmt::format("{} must be a whole number, got {}", what, v));
  return static_cast<int>(v);
}

bool to_boolean(lua_State* L, int index, const std::string& what) {
  if (lua_type(L, index) != LUA_TBOOLEAN)
    fail(fmt::format("{} must be true or false, got {}", what, type_name(L, index)));
  return lua_toboolean(L, index);
}

std::string to_string(lua_State* L, int index, const std::string& what) {
  if (lua_type(L, index) != LUA_TSTRING)
    fail(fmt::format("{} must be a string, got {}", what, type_name(L, index)));
  std::size_t n = 0;
  const char* s = lua_tolstring(L, index, &n);
  return std::string(s, n);
}

int list_length(lua_State* L, int index, const std::string& what) {
  if (lua_type(L, index) != LUA_TTABLE)
    fail(fmt::format("{} must be a table, got {}", what, type_name(L, index)));
  return static_cast<int>(lua_rawlen(L, index));
}

Vec2 to_vec2(lua_State* L, int index, const std::string& what) {
  index = lua_absindex(L, index);
  if (lua_type(L, index) != LUA_TTABLE || lua_rawlen(L, index) != 2)
    fail(fmt::format("{} must be a point {{x, y}}, got {}", what,
                     lua_type(L, index) == LUA_TTABLE
                         ? fmt::format("a table of {} entries", lua_rawlen(L, index))
                         : type_name(L, index)));
  Vec2 v;
  for (int i = 0; i < 2; ++i) {
    lua_rawgeti(L, index, i + 1);
    v[i] = to_number(L, -1, fmt::format("{}[{}]", what, i + 1));
    lua_pop(L, 1);
  }
  return v;
}

std::vector<Vec2> to_points(lua_State* L, int index, const std::string& what) {
  index = lua_absindex(L, index);
  const int n = list_length(L, index, what);
  std::vector<Vec2> points;
  for (int i = 1; i <= n; ++i) {
    lua_rawgeti(L, index, i);
    points.push_back(to_vec2(L, -1, fmt::format("{}[{}]", what, i)));
    lua_pop(L, 1);
  }
  return points;
}

std::vector<std::string> to_strings(lua_State* L, int index, const std::string& what) {
  index = lua_absindex(L, index);
  const int n = list_length(L, index, what);
  std::vector<std::string> words;
  for (int i = 1; i <= n; ++i) {
    lua_rawgeti(L, index, i);
    words.push_back(to_string(L, -1, fmt::format("{}[{}]", what, i)));
    lua_pop(L, 1);
  }
  return words;
}

void check_arg_count(lua_State* L, int min, int max, const char* usage) {
  const int n = lua_gettop(L);
  if (n < min || n > max)
    fail(fmt::format("takes {} argument{}, got {}; call it as {}",
                     min == max ? std::to_string(min) : fmt::format("{} to {}", min, max),
                     max == 1 ? "" : "s", n, usage));
}

void check_positive(double v, const std::string& what, const char* meaning) {
  if (!(v > 0)) fail(fmt::format("{} must be > 0{}, got {:g}", what, meaning, v));
}

void check_non_negative(double v, const std::string& what, const char* meaning) {
  if (!(v >= 0)) fail(fmt::format("{} must be >= 0{}, got {:g}", what, meaning, v));
}

void check_angle(double degrees, const std::string& what) {
  if (!(degrees >= 0 && degrees < 90))
    fail(fmt::format("{} is an angle in degrees and must lie in [0, 90), got {}", what, degrees));
}

TableArg::TableArg(lua_State* L, int index, std::string what, std::vector<std::string> keys,
                   std::string prefix)
    : L_(L), index_(lua_absindex(L, index)), prefix_(std::move(prefix)) {
  if (lua_type(L, index_) != LUA_TTABLE)
    fail(fmt::format("{} must be a table {{ {} = ... }}, got {}", what, keys.front(),
                     type_name(L, index_)));
  lua_pushnil(L);
  while (lua_next(L, index_)) {
    lua_pop(L, 1);  // the value; keep the key for lua_next
    if (lua_type(L, -1) != LUA_TSTRING)
      fail(fmt::format("{} takes named keys ({}), not list entries", what, join(keys)));
    const std::string key = lua_tostring(L, -1);
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
      std::vector<std::string> named;
      for (const auto& k : keys) named.push_back(prefix_ + k);
      const std::string hint = did_you_mean(prefix_ + key, named);
      fail(fmt::format("unknown key '{}{}'{}", prefix_, key,
                       hint.empty() ? " (the keys are " + join(named) + ")" : hint));
    }
  }
}

int TableArg::push(const char* key) const {
  lua_pushstring(L_, key);
  lua_rawget(L_, index_);
  return lua_gettop(L_);
}

bool TableArg::has(const char* key) const {
  const bool present = lua_type(L_, push(key)) != LUA_TNIL;
  lua_pop(L_, 1);
  return present;
}

void TableArg::missing(const char* key, const std::string& hint) const {
  fail(fmt::format("'{}' is missing: {}", name(key), hint));
}

double TableArg::number(const char* key, const std::string& hint) const {
  if (!has(key)) missing(key, hint);
  return *opt_number(key);
}

std::optional<double> TableArg::opt_number(const char* key) const {
  const int at = push(key);
  std::optional<double> v;
  if (lua_type(L_, at) != LUA_TNIL) v = to_number(L_, at, name(key));
  lua_pop(L_, 1);
  return v;
}

double TableArg::number_or(const char* key, double fallback) const {
  return opt_number(key).value_or(fallback);
}

int TableArg::integer_or(const char* key, int fallback) const {
  const int at = push(key);
  const int v = lua_type(L_, at) == LUA_TNIL ? fallback : to_integer(L_, at, name(key));
  lua_pop(L_, 1);
  return v;
}

bool TableArg::boolean_or(const char* key, bool fallback) const {
  const int at = push(key);
  const bool v = lua_type(L_, at) == LUA_TNIL ? fallback : to_boolean(L_, at, name(key));
  lua_pop(L_, 1);
  return v;
}

bool TableArg::is_string(const char* key) const {
  const int at = push(key);
  const bool yes = lua_type(L_, at) == LUA_TSTRING;
  lua_pop(L_, 1);
  return yes;
}

std::optional<std::string> TableArg::opt_string(const char* key) const {
  const int at = push(key);
  std::optional<std::string> v;
  if (lua_type(L_, at) != LUA_TNIL) v = to_string(L_, at, name(key));
  lua_pop(L_, 1);
  return v;
}

std::string TableArg::string_or(const char* key, const std::string& fallback) const {
  return opt_string(key).value_or(fallback);
}

Vec2 TableArg::vec2(const char* key, const std::string& hint) const {
  if (!has(key)) missing(key, hint);
  return *opt_vec2(key);
}

std::optional<Vec2> TableArg::opt_vec2(const char* key) const {
  const int at = push(key);
  std::optional<Vec2> v;
  if (lua_type(L_, at) != LUA_TNIL) v = to_vec2(L_, at, name(key));
  lua_pop(L_, 1);
  return v;
}

std::vector<Vec2> TableArg::points(const char* key, const std::string& hint) const {
  if (!has(key)) missing(key, hint);
  const int at = push(key);
  auto v = to_points(L_, at, name(key));
  lua_pop(L_, 1);
  return v;
}

std::optional<std::vector<std::string>> TableArg::opt_strings(const char* key) const {
  const int at = push(key);
  std::optional<std::vector<std::string>> v;
  if (lua_type(L_, at) != LUA_TNIL) v = to_strings(L_, at, name(key));
  lua_pop(L_, 1);
  return v;
}

}  // namespace nmmkit::io::detail
