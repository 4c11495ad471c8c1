// bc.*, load.body, stress.initial: boundary conditions and loads. Boundary conditions
// take boundary ranges, loads over the area take area ranges.
#include <fmt/format.h>

#include <lua.hpp>
#include <memory>

#include "io/deck_args.hpp"
#include "io/deck_builder.hpp"
#include "io/deck_range.hpp"
#include "io/deck_values.hpp"

namespace nmmkit::io::detail {

namespace {

using coupling::Value;

int fix(lua_State* L, Builder& b) {
  check_arg_count(L, 2, 2, "bc.fix(range.boundary(\"bottom\"), \"y\")");
  const coupling::Range r = to_boundary(L, 1, b, "argument 1");
  const std::string c = to_string(L, 2, "argument 2 (the fixed components)");
  if (c != "x" && c != "y" && c != "xy")
    fail(fmt::format("the fixed components must be \"x\", \"y\" or \"xy\", got \"{}\"", c));
  b.scene.fixes.push_back({r, c != "y", c != "x", b.line});
  return 0;
}

int displacement(lua_State* L, Builder& b) {
  check_arg_count(L, 2, 2, "bc.displacement(range.boundary(\"left\"), { x = 0 })");
  coupling::PrescribedDisplacement d{to_boundary(L, 1, b, "argument 1"), {}, {}, b.line};
  TableArg t(L, 2, "argument 2", {"x", "y"});
  if (!t.has("x") && !t.has("y"))
    fail("give at least one component: { x = ... }, { y = ... } or both (m)");
  for (const char* key : {"x", "y"})
    if (t.has(key)) {
      const Value v = to_value(L, t.push(key), b, key, Position::Allowed);
      lua_pop(L, 1);
      (key[0] == 'x' ? d.x : d.y) = v;
    }
  b.scene.displacements.push_back(std::move(d));
  return 0;
}

int traction(lua_State* L, Builder& b) {
  check_arg_count(L, 2, 2, "bc.traction(range.boundary(\"top\"), {0, -1e6})");
  const coupling::Range r = to_boundary(L, 1, b, "argument 1");
  auto [tx, ty] = to_vector_value(L, 2, b, "the traction (Pa)", Position::Allowed);
  b.scene.tractions.push_back({r, std::move(tx), std::move(ty), b.line});
  return 0;
}

// {sxx = ..., syy = ..., sxy = ...}; absent components are zero.
std::array<Value, 3> stress_components(lua_State* L, Builder& b, Position position) {
  TableArg t(L, 2, "argument 2", {"sxx", "syy", "sxy"});
  std::array<Value, 3> s;
  const char* keys[] = {"sxx", "syy", "sxy"};
  for (int i = 0; i < 3; ++i)
    if (t.has(keys[i])) {
      s[i] = to_value(L, t.push(keys[i]), b, keys[i], position);
      lua_pop(L, 1);
    }
  return s;
}

int stress(lua_State* L, Builder& b) {
  check_arg_count(L, 2, 2, "bc.stress(range.boundary(\"right\"), { sxx = -5e6 })");
  const coupling::Range r = to_boundary(L, 1, b, "argument 1");
  auto s = stress_components(L, b, Position::Allowed);
  b.scene.boundary_stresses.push_back({r, s[0], s[1], s[2], b.line});
  return 0;
}

int pressure(lua_State* L, Builder& b) {
  check_arg_count(L, 2, 2, "bc.pressure(range.boundary(\"tunnel\"), 1e6)");
  const coupling::Range r = to_boundary(L, 1, b, "argument 1");
  b.scene.pressures.push_back(
      {r, to_value(L, 2, b, "the pressure (Pa)", Position::Allowed), b.line});
  return 0;
}

int viscous(lua_State* L, Builder& b) {
  check_arg_count(L, 1, 1, "bc.viscous(range.boundary{\"left\", \"right\"})");
  b.scene.viscous.push_back({to_boundary(L, 1, b, "argument 1"), b.line});
  return 0;
}

int body(lua_State* L, Builder& b) {
  check_arg_count(L, 2, 2, "load.body(range.all(), {0, -9.81 * 2650})");
  const coupling::Range r = to_area(L, 1, b, "argument 1");
  auto [bx, by] = to_vector_value(L, 2, b, "the body force (N/m^3)", Position::NotAllowed);
  b.scene.body_forces.push_back({r, std::move(bx), std::move(by), b.line});
  return 0;
}

/// A stress component of stress.initial: a number, or function(x, y) returning one.
coupling::Value position_value(lua_State* L, const TableArg& t, const char* key, Builder& b) {
  const int index = t.push(key);
  coupling::Value v;
  if (lua_isnil(L, index)) {
    v = coupling::Value::constant(0);
  } else if (lua_type(L, index) == LUA_TFUNCTION) {
    auto f = std::make_shared<const LuaFunction>(b.state, index);
    if (f->nparams() != 2)
      fail(fmt::format("{} as a function takes the position: write function(x, y) ... end (this one takes "
                       "{} argument{})",
                       t.name(key), f->nparams(), f->nparams() == 1 ? "" : "s"));
    v = coupling::Value::of_time_and_position([f](double, double x, double y) { return f->number({x, y}); });
  } else {
    v = coupling::Value::constant(to_number(L, index, t.name(key) + " (Pa, or function(x, y))"));
  }
  lua_pop(L, 1);
  return v;
}

int initial_stress(lua_State* L, Builder& b) {
  check_arg_count(L, 2, 2, "stress.initial(range.all(), { sxx = -5e6, syy = -10e6 })");
  const coupling::Range r = to_area(L, 1, b, "argument 1");
  TableArg t(L, 2, "argument 2", {"sxx", "syy", "sxy", "lithostatic"});
  coupling::InitialStress s{r, position_value(L, t, "sxx", b), position_value(L, t, "syy", b),
                            position_value(L, t, "sxy", b), std::nullopt, b.line};
  if (t.has("lithostatic")) {
    const int index = t.push("lithostatic");
    TableArg lith(L, index, t.name("lithostatic"), {"surface", "k0"}, "lithostatic.");
    coupling::Lithostatic l;
    l.surface = lith.number("surface", "the ground level y (m), e.g. lithostatic = { surface = 0, k0 = 0.5 }");
    l.k0 = lith.number_or("k0", 1.0);
    if (!(l.k0 >= 0))
      fail(fmt::format("lithostatic.k0 (the ratio of horizontal to vertical stress) must be >= 0, got {}", l.k0));
    lua_pop(L, 1);
    s.lithostatic = l;
  }
  b.scene.initial_stresses.push_back(std::move(s));
  return 0;
}

}  // namespace

const std::vector<DeckFunction>& load_functions() {
  static const std::vector<DeckFunction> fs = {
      {"bc", "fix", fix},       {"bc", "displacement", displacement}, {"bc", "traction", traction},
      {"bc", "stress", stress}, {"bc", "pressure", pressure},         {"bc", "viscous", viscous},
      {"load", "body", body},   {"stress", "initial", initial_stress}};
  return fs;
}

}  // namespace nmmkit::io::detail
