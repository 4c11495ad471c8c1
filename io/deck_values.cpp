#include "io/deck_values.hpp"

#include <fmt/format.h>

#include <lua.hpp>
#include <memory>
#include <vector>

#include "io/deck_args.hpp"

namespace nmmkit::io::detail {

namespace {

using coupling::Value;

// A Lua function as a Value: of (t) or of (t, x, y) by its parameter count; `which`
// picks the result (2 for the y part of a vector load given as one function).
Value function_value(const std::shared_ptr<const LuaFunction>& f, int which, bool position) {
  if (position)
    return Value::of_time_and_position([f, which](double t, double x, double y) {
      return f->number({t, x, y}, which);
    });
  return Value::of_time([f, which](double t) { return f->number({t}, which); });
}

std::shared_ptr<const LuaFunction> keep_function(int index, Builder& b, const std::string& what,
                                                 Position position, bool& depends_on_position) {
  auto f = std::make_shared<const LuaFunction>(b.state, index);
  depends_on_position = f->nparams() >= 3;
  if (depends_on_position && position == Position::NotAllowed)
    fail(fmt::format("{} may depend on time only: write function(t) ... end", what));
  return f;
}

Value table_value(lua_State* L, int index, const std::string& what) {
  const int n = list_length(L, index, what);
  if (n < 2)
    fail(
        fmt::format("{} as a table needs at least 2 points {{t, value}}, e.g. "
                    "{{{{0, 0}}, {{1e-3, 1e6}}}}, got {}",
                    what, n));
  std::vector<std::pair<double, double>> points;
  for (int i = 1; i <= n; ++i) {
    lua_rawgeti(L, index, i);
    const Vec2 p = to_vec2(L, -1, fmt::format("{}[{}] (a point {{t, value}})", what, i));
    lua_pop(L, 1);
    if (!points.empty() && p.x() < points.back().first)
      fail(
          fmt::format("{}: the times of a table must not decrease, but point {} has t = {} "
                      "after t = {}",
                      what, i, p.x(), points.back().first));
    points.emplace_back(p.x(), p.y());
  }
  return Value::table(std::move(points));
}

}  // namespace

Value to_value(lua_State* L, int index, Builder& b, const std::string& what, Position position) {
  index = lua_absindex(L, index);
  switch (lua_type(L, index)) {
    case LUA_TNUMBER:
      return Value::constant(to_number(L, index, what));
    case LUA_TFUNCTION: {
      bool by_position = false;
      auto f = keep_function(index, b, what, position, by_position);
      return function_value(f, 1, by_position);
    }
    case LUA_TTABLE:
      return table_value(L, index, what);
    default:
      fail(
          fmt::format("{} must be a number, a function(t) or a table of {{t, value}} points, "
                      "got {}",
                      what, type_name(L, index)));
  }
}

std::pair<Value, Value> to_vector_value(lua_State* L, int index, Builder& b,
                                        const std::string& what, Position position) {
  index = lua_absindex(L, index);
  if (lua_type(L, index) == LUA_TFUNCTION) {
    bool by_position = false;
    auto f = keep_function(index, b, what, position, by_position);
    return {function_value(f, 1, by_position), function_value(f, 2, by_position)};
  }
  // {x = ..., y = ...} as bc.displacement takes it (both keys, nothing else).
  if (lua_type(L, index) == LUA_TTABLE && lua_rawlen(L, index) == 0) {
    int keys = 0;
    bool named = true;
    lua_pushnil(L);
    while (lua_next(L, index) != 0) {
      ++keys;
      named = named && lua_type(L, -2) == LUA_TSTRING &&
              (std::string(lua_tostring(L, -2)) == "x" || std::string(lua_tostring(L, -2)) == "y");
      lua_pop(L, 1);
    }
    if (keys == 2 && named) {
      std::pair<Value, Value> v;
      lua_getfield(L, index, "x");
      v.first = to_value(L, -1, b, what + ".x", position);
      lua_getfield(L, index, "y");
      v.second = to_value(L, -1, b, what + ".y", position);
      lua_pop(L, 2);
      return v;
    }
  }
  if (lua_type(L, index) != LUA_TTABLE || lua_rawlen(L, index) != 2)
    fail(
        fmt::format("{} must be {{x, y}} or {{x = ..., y = ...}} (each a number, function or table) or one "
                    "function(t) returning two values, got {}",
                    what,
                    lua_type(L, index) == LUA_TTABLE
                        ? fmt::format("a table of {} entries", lua_rawlen(L, index))
                        : type_name(L, index)));
  std::pair<Value, Value> v;
  lua_rawgeti(L, index, 1);
  v.first = to_value(L, -1, b, what + "[1]", position);
  lua_rawgeti(L, index, 2);
  v.second = to_value(L, -1, b, what + "[2]", position);
  lua_pop(L, 2);
  return v;
}

}  // namespace nmmkit::io::detail
