// range.*: selections, and the + * - operators on them.
#include "io/deck_range.hpp"

#include <fmt/format.h>

#include <lua.hpp>

#include "io/deck_args.hpp"

namespace nmmkit::io::detail {

namespace {

using coupling::Range;

const char* const kRangeType = "nmmkit.range";

int push_range(lua_State* L, Builder& b, Range r) {
  b.ranges.push_back(std::move(r));
  auto* slot = static_cast<int*>(lua_newuserdatauv(L, sizeof(int), 0));
  *slot = static_cast<int>(b.ranges.size() - 1);
  luaL_setmetatable(L, kRangeType);
  return 1;
}

// Range's own checks throw std::invalid_argument; give them the function's name.
template <class Make>
int make(lua_State* L, Builder& b, Make&& build) {
  try {
    return push_range(L, b, build());
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
}

int all(lua_State* L, Builder& b) {
  check_arg_count(L, 0, 0, "range.all()");
  return push_range(L, b, Range::all());
}

int box(lua_State* L, Builder& b) {
  check_arg_count(L, 1, 1, "range.box{ min = {x0, y0}, max = {x1, y1} }");
  TableArg t(L, 1, "argument 1", {"min", "max"});
  const Vec2 lo = t.vec2("min", "the lower-left corner, e.g. min = {0, 0}");
  const Vec2 hi = t.vec2("max", "the upper-right corner, e.g. max = {1, 1}");
  if (!(lo.x() < hi.x() && lo.y() < hi.y()))
    fail(fmt::format("min must lie below and left of max, got min = {{{}, {}}}, max = {{{}, {}}}",
                     lo.x(), lo.y(), hi.x(), hi.y()));
  return make(L, b, [&] { return Range::box(lo, hi); });
}

int circle(lua_State* L, Builder& b) {
  check_arg_count(L, 1, 1, "range.circle{ center = {x, y}, radius = r }");
  TableArg t(L, 1, "argument 1", {"center", "radius"});
  const Vec2 c = t.vec2("center", "e.g. center = {0, 0}");
  const double r = t.number("radius", "in m, e.g. radius = 4");
  check_positive(r, "radius", " (m)");
  return make(L, b, [&] { return Range::circle(c, r); });
}

int annulus(lua_State* L, Builder& b) {
  check_arg_count(L, 1, 1, "range.annulus{ center = {x, y}, radius = {r_in, r_out} }");
  TableArg t(L, 1, "argument 1", {"center", "radius"});
  const Vec2 c = t.vec2("center", "e.g. center = {0, 0}");
  const Vec2 r = t.vec2("radius", "the inner and outer radius in m, e.g. radius = {3, 9}");
  if (!(r.x() >= 0 && r.x() < r.y()))
    fail(fmt::format("radius = {{r_in, r_out}} needs 0 <= r_in < r_out, got {{{}, {}}}", r.x(),
                     r.y()));
  return make(L, b, [&] { return Range::annulus(c, r.x(), r.y()); });
}

int polygon(lua_State* L, Builder& b) {
  check_arg_count(L, 1, 1, "range.polygon{ {x, y}, {x, y}, {x, y}, ... }");
  auto ring = to_points(L, 1, "the polygon");
  if (ring.size() < 3)
    fail(fmt::format("a polygon needs at least 3 points {{x, y}}, got {}", ring.size()));
  return make(L, b, [&] { return Range::polygon(std::move(ring)); });
}

int halfplane(lua_State* L, Builder& b) {
  check_arg_count(L, 1, 1, "range.halfplane{ point = {x, y}, normal = {nx, ny} }");
  TableArg t(L, 1, "argument 1", {"point", "normal"});
  const Vec2 p = t.vec2("point", "a point on the dividing line, e.g. point = {0, 0}");
  const Vec2 n = t.vec2("normal", "towards the selected side, e.g. normal = {0, 1}");
  if (n.norm() == 0) fail("normal must not be {0, 0}: it points to the selected side");
  return make(L, b, [&] { return Range::halfplane(p, n); });
}

int fn(lua_State* L, Builder& b) {
  check_arg_count(L, 1, 1, "range.fn(function(x, y) return ... end)");
  if (lua_type(L, 1) != LUA_TFUNCTION)
    fail(fmt::format("argument 1 must be a function(x, y) returning true or false, got {}",
                     type_name(L, 1)));
  auto f = std::make_shared<const LuaFunction>(b.state, 1);
  return push_range(L, b, Range::fn([f](double x, double y) { return f->boolean({x, y}); }));
}

int group(lua_State* L, Builder& b) {
  check_arg_count(L, 1, 1, "range.group(\"name\")");
  std::string name = to_string(L, 1, "argument 1 (the group name)");
  b.group_refs.push_back({name, b.line});
  return push_range(L, b, Range::group(std::move(name)));
}

int boundary(lua_State* L, Builder& b) {
  check_arg_count(L, 1, 1, "range.boundary(\"name\") or range.boundary{\"a\", \"b\"}");
  std::vector<std::string> names;
  if (lua_type(L, 1) == LUA_TTABLE)
    names = to_strings(L, 1, "argument 1 (boundary names)");
  else
    names.push_back(to_string(L, 1, "argument 1 (a boundary name or a list of them)"));
  if (names.empty()) fail("argument 1 must name at least one boundary, e.g. {\"left\"}");
  for (const auto& n : names) b.boundary_refs.push_back({n, b.line});
  return push_range(L, b, Range::boundary(std::move(names)));
}

template <Range (*Op)(const Range&, const Range&)>
int binary(lua_State* L, Builder& b) {
  const Range& x = to_range(L, 1, b, "the left operand");
  const Range& y = to_range(L, 2, b, "the right operand");
  return make(L, b, [&] { return Op(x, y); });
}

Range unite(const Range& x, const Range& y) { return x + y; }
Range intersect(const Range& x, const Range& y) { return x * y; }
Range subtract(const Range& x, const Range& y) { return x - y; }

int describe(lua_State* L, Builder& b) {
  const Range& r = to_range(L, 1, b, "argument 1");
  lua_pushstring(L, r.kind() == Range::Kind::Area ? "range (area)" : "range (boundary)");
  return 1;
}

}  // namespace

const std::vector<DeckFunction>& range_functions() {
  static const std::vector<DeckFunction> fs = {{"range", "all", all},
                                               {"range", "box", box},
                                               {"range", "circle", circle},
                                               {"range", "annulus", annulus},
                                               {"range", "polygon", polygon},
                                               {"range", "halfplane", halfplane},
                                               {"range", "fn", fn},
                                               {"range", "group", group},
                                               {"range", "boundary", boundary}};
  return fs;
}

void register_range_type(lua_State* L) {
  // Operators report as "range a + b: ..." (no table: they are not deck functions).
  static const DeckFunction add{nullptr, "range a + b", binary<unite>};
  static const DeckFunction mul{nullptr, "range a * b", binary<intersect>};
  static const DeckFunction sub{nullptr, "range a - b", binary<subtract>};
  static const DeckFunction str{nullptr, "tostring(range)", describe};
  luaL_newmetatable(L, kRangeType);
  const std::pair<const char*, const DeckFunction*> methods[] = {
      {"__add", &add}, {"__mul", &mul}, {"__sub", &sub}, {"__tostring", &str}};
  for (const auto& [key, f] : methods) {
    push_deck_function(L, *f);
    lua_setfield(L, -2, key);
  }
  lua_pushstring(L, "range");  // getmetatable() answers this; setmetatable() is refused
  lua_setfield(L, -2, "__metatable");
  lua_pop(L, 1);
}

bool is_range(lua_State* L, int index) { return luaL_testudata(L, index, kRangeType) != nullptr; }

const Range& to_range(lua_State* L, int index, const Builder& b, const std::string& what) {
  if (!is_range(L, index))
    fail(fmt::format("{} must be a range (e.g. range.all(), range.boundary(\"top\")), got {}", what,
                     type_name(L, index)));
  const int i = *static_cast<const int*>(lua_touserdata(L, index));
  return b.ranges.at(static_cast<std::size_t>(i));
}

void check_kind(const Range& r, Range::Kind kind, const std::string& what) {
  if (r.kind() == kind) return;
  if (kind == Range::Kind::Boundary)
    fail(what +
         " must be a boundary range, e.g. range.boundary(\"left\") or "
         "range.boundary(\"left\") * range.box{...}; got an area range");
  fail(what +
       " must be an area range (range.all(), range.box{...}, range.group(...), ...); "
       "got a boundary range");
}

const Range& to_area(lua_State* L, int index, const Builder& b, const std::string& what) {
  const Range& r = to_range(L, index, b, what);
  check_kind(r, Range::Kind::Area, what);
  return r;
}

const Range& to_boundary(lua_State* L, int index, const Builder& b, const std::string& what) {
  const Range& r = to_range(L, index, b, what);
  check_kind(r, Range::Kind::Boundary, what);
  return r;
}

}  // namespace nmmkit::io::detail
