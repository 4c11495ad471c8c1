// bc.*, load.body, stress.initial: boundary conditions and loads. Boundary conditions
// take boundary ranges, loads over the area take area ranges. Each bc.* returns a handle
// whose :remove() ends the condition with the stages declared so far (coupling::StageWindow).
#include <fmt/format.h>

#include <lua.hpp>
#include <memory>
#include <stdexcept>

#include "io/deck_args.hpp"
#include "io/deck_builder.hpp"
#include "io/deck_range.hpp"
#include "io/deck_values.hpp"

namespace nmmkit::io::detail {

namespace {

using coupling::Value;

// The handle a bc.* call returns: { remove = function(self, opts) }, the kind and the
// index of its condition in the scene as the closure's upvalues.
enum class ConditionKind { Fix, Displacement, Traction, Stress, Pressure, Viscous };

coupling::StageWindow& window_of(Builder& b, ConditionKind kind, size_t i, const char*& what, int& line) {
  auto& s = b.scene;
  switch (kind) {
    case ConditionKind::Fix: what = "bc.fix", line = s.fixes.at(i).line; return s.fixes.at(i).window;
    case ConditionKind::Displacement:
      what = "bc.displacement", line = s.displacements.at(i).line;
      return s.displacements.at(i).window;
    case ConditionKind::Traction: what = "bc.traction", line = s.tractions.at(i).line; return s.tractions.at(i).window;
    case ConditionKind::Stress:
      what = "bc.stress", line = s.boundary_stresses.at(i).line;
      return s.boundary_stresses.at(i).window;
    case ConditionKind::Pressure: what = "bc.pressure", line = s.pressures.at(i).line; return s.pressures.at(i).window;
    case ConditionKind::Viscous: what = "bc.viscous", line = s.viscous.at(i).line; return s.viscous.at(i).window;
  }
  throw std::logic_error("window_of: unknown condition kind");
}

// handle:remove{ reaction = "keep" | "release" }: the condition ends with the stages
// declared so far.
void remove_condition(lua_State* L, Builder& b, ConditionKind kind, size_t index) {
  const char* what = nullptr;
  int line = 0;
  coupling::StageWindow& w = window_of(b, kind, index, what, line);
  if (w.removed_line > 0) fail(fmt::format("{} (line {}) was already removed at line {}", what, line, w.removed_line));
  const int stages = static_cast<int>(b.scene.stages.size());
  if (stages <= w.from)
    fail(fmt::format("{} (line {}) is removed before any model.solve uses it: remove it after the stage that "
                     "needs it",
                     what, line));
  const bool penalty = kind == ConditionKind::Fix || kind == ConditionKind::Displacement;
  if (lua_gettop(L) >= 2 && !lua_isnil(L, 2)) {
    TableArg t(L, 2, "argument 1", {"reaction"});
    const std::string reaction = t.string_or("reaction", "keep");
    if (!penalty && t.has("reaction"))
      fail(fmt::format("{} carries no reaction: remove it with :remove()", what));
    if (reaction != "keep" && reaction != "release")
      fail(fmt::format("reaction must be \"keep\" (the force it carried stays as a load) or \"release\" (it "
                       "goes with the condition), got \"{}\"",
                       reaction));
    w.keep_reaction = reaction == "keep";
    if (!w.keep_reaction && w.from > 0)
      fail(fmt::format("{} (line {}) starts after the first stage: only a condition of the first stage can be "
                       "released (use reaction = \"keep\")",
                       what, line));
  }
  w.until = stages;
  w.removed_line = b.line;
}

int remove_dispatch(lua_State* L) {
  const auto kind = static_cast<ConditionKind>(lua_tointeger(L, lua_upvalueindex(1)));
  const auto index = static_cast<size_t>(lua_tointeger(L, lua_upvalueindex(2)));
  try {
    Builder& b = Builder::of(L);
    b.line = b.state->current_line(1);
    remove_condition(L, b, kind, index);
    return 0;
  } catch (const std::exception& e) {
    const LuaState& state = LuaState::of(L);
    const std::string message = state.where(state.current_line(1)) + "remove: " + e.what();
    lua_pushlstring(L, message.data(), message.size());
  }
  return lua_error(L);
}

/// Records that the condition acts from the next stage on and pushes its handle.
int push_handle(lua_State* L, Builder& b, ConditionKind kind, size_t index) {
  const char* what = nullptr;
  int line = 0;
  window_of(b, kind, index, what, line).from = static_cast<int>(b.scene.stages.size());
  lua_createtable(L, 0, 1);
  lua_pushinteger(L, static_cast<lua_Integer>(kind));
  lua_pushinteger(L, static_cast<lua_Integer>(index));
  lua_pushcclosure(L, remove_dispatch, 2);
  lua_setfield(L, -2, "remove");
  return 1;
}

int fix(lua_State* L, Builder& b) {
  check_arg_count(L, 2, 2, "bc.fix(range.boundary(\"bottom\"), \"y\")");
  const coupling::Range r = to_boundary(L, 1, b, "argument 1");
  const std::string c = to_string(L, 2, "argument 2 (the fixed components)");
  if (c != "x" && c != "y" && c != "xy")
    fail(fmt::format("the fixed components must be \"x\", \"y\" or \"xy\", got \"{}\"", c));
  b.scene.fixes.push_back({r, c != "y", c != "x", b.line, {}});
  return push_handle(L, b, ConditionKind::Fix, b.scene.fixes.size() - 1);
}

int displacement(lua_State* L, Builder& b) {
  check_arg_count(L, 2, 2, "bc.displacement(range.boundary(\"left\"), { x = 0 })");
  coupling::PrescribedDisplacement d{to_boundary(L, 1, b, "argument 1"), {}, {}, b.line, {}};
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
  return push_handle(L, b, ConditionKind::Displacement, b.scene.displacements.size() - 1);
}

int traction(lua_State* L, Builder& b) {
  check_arg_count(L, 2, 2, "bc.traction(range.boundary(\"top\"), {0, -1e6})");
  const coupling::Range r = to_boundary(L, 1, b, "argument 1");
  auto [tx, ty] = to_vector_value(L, 2, b, "the traction (Pa)", Position::Allowed);
  b.scene.tractions.push_back({r, std::move(tx), std::move(ty), b.line, {}});
  return push_handle(L, b, ConditionKind::Traction, b.scene.tractions.size() - 1);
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
  b.scene.boundary_stresses.push_back({r, s[0], s[1], s[2], b.line, {}});
  return push_handle(L, b, ConditionKind::Stress, b.scene.boundary_stresses.size() - 1);
}

int pressure(lua_State* L, Builder& b) {
  check_arg_count(L, 2, 2, "bc.pressure(range.boundary(\"tunnel\"), 1e6)");
  const coupling::Range r = to_boundary(L, 1, b, "argument 1");
  b.scene.pressures.push_back(
      {r, to_value(L, 2, b, "the pressure (Pa)", Position::Allowed), b.line, {}});
  return push_handle(L, b, ConditionKind::Pressure, b.scene.pressures.size() - 1);
}

int viscous(lua_State* L, Builder& b) {
  check_arg_count(L, 1, 2, "bc.viscous(range.boundary{\"left\", \"right\"})");
  coupling::Viscous v{to_boundary(L, 1, b, "argument 1"), b.line, {}, std::nullopt, std::nullopt};
  if (lua_gettop(L) == 2) {
    TableArg t(L, 2, "argument 2", {"incident"});
    if (t.has("incident")) {
      const int index = t.push("incident");
      TableArg in(L, index, "incident", {"normal", "shear"}, "incident.");
      if (!in.has("normal") && !in.has("shear"))
        fail("incident needs normal = ... (the P wave's normal stress, Pa, tension positive) and/or shear = ... "
             "(the S wave's shear stress, Pa)");
      for (const char* key : {"normal", "shear"})
        if (in.has(key)) {
          const Value value = to_value(L, in.push(key), b, in.name(key), Position::NotAllowed);
          lua_pop(L, 1);
          (key[0] == 'n' ? v.incident_normal : v.incident_shear) = value;
        }
      lua_pop(L, 1);
    }
  }
  b.scene.viscous.push_back(std::move(v));
  return push_handle(L, b, ConditionKind::Viscous, b.scene.viscous.size() - 1);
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
