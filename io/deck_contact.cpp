// contact.params, wall.add: particle contact and rigid walls.
#include <fmt/format.h>

#include <lua.hpp>

#include "io/deck_args.hpp"
#include "io/deck_builder.hpp"

namespace nmmkit::io::detail {

namespace {

int contact_params(lua_State* L, Builder& b) {
  check_arg_count(L, 1, 1, "contact.params{ kn = 100e9, friction = 30 }");
  auto& c = b.scene.contact;
  if (c.line) fail(fmt::format("already called at line {}; give all keys in one call", c.line));
  TableArg t(L, 1, "argument 1", {"kn", "ks", "friction", "max_open_close", "max_step_halvings", "damping"});
  c.kn = t.opt_number("kn");
  if (c.kn) check_positive(*c.kn, "kn", " (Pa/m)");
  c.ks = t.opt_number("ks");
  if (c.ks) check_non_negative(*c.ks, "ks", " (Pa/m)");
  c.friction = t.number_or("friction", c.friction);
  check_angle(c.friction, "friction");
  c.max_open_close = t.integer_or("max_open_close", c.max_open_close);
  if (c.max_open_close < 1)
    fail(
        fmt::format("max_open_close must be >= 1 (iterations per step), got {}", c.max_open_close));
  c.max_step_halvings = t.integer_or("max_step_halvings", c.max_step_halvings);
  if (c.max_step_halvings < 0 || c.max_step_halvings > 20)
    fail(fmt::format("max_step_halvings must be 0 .. 20 (the step is cut to dt / 2^n at most), got {}",
                     c.max_step_halvings));
  c.damping = t.number_or("damping", c.damping);
  if (!(c.damping >= 0 && c.damping < 1))
    fail(fmt::format("damping must be in [0, 1) (a fraction of the contacts' critical damping), got {}", c.damping));
  c.line = b.line;
  return 0;
}

int wall_add(lua_State* L, Builder& b) {
  check_arg_count(L, 1, 1, "wall.add{ name = \"platen\", point = {0, 1}, normal = {0, -1} }");
  TableArg t(L, 1, "argument 1", {"name", "point", "normal", "velocity", "friction"});
  coupling::Wall w;
  w.name = t.opt_string("name").value_or("");
  if (w.name.empty()) t.missing("name", "the wall's name for history.add, e.g. name = \"platen\"");
  for (const auto& other : b.scene.walls)
    if (other.name == w.name)
      fail(fmt::format("wall '{}' is already defined at line {}; give this one another name",
                       w.name, other.line));
  w.point = t.vec2("point", "a point on the wall, e.g. point = {0, 0.05}");
  const Vec2 n = t.vec2("normal", "towards the particles' side, e.g. normal = {0, -1}");
  if (n.norm() == 0) fail("normal must not be {0, 0}: it points to the particles' side");
  w.normal = n.normalized();
  w.velocity = t.opt_vec2("velocity").value_or(Vec2(0, 0));
  w.friction = t.number_or("friction", 0);
  check_angle(w.friction, "friction");
  w.line = b.line;
  b.scene.walls.push_back(std::move(w));
  return 0;
}

}  // namespace

const std::vector<DeckFunction>& contact_functions() {
  static const std::vector<DeckFunction> fs = {{"contact", "params", contact_params},
                                               {"wall", "add", wall_add}};
  return fs;
}

}  // namespace nmmkit::io::detail
