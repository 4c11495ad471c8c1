// history.add, output.vtk: what a run records.
#include <fmt/format.h>

#include <algorithm>
#include <lua.hpp>

#include "io/deck_args.hpp"
#include "io/deck_builder.hpp"

namespace nmmkit::io::detail {

namespace {

const std::vector<std::string> kPointQuantities = {
    "displacement_x", "displacement_y", "velocity_x", "velocity_y", "acceleration_x",
    "acceleration_y", "stress_xx",      "stress_yy",  "stress_xy"};
const std::vector<std::string> kModelQuantities = {
    "kinetic_energy", "strain_energy", "broken_links", "broken_links_tension", "broken_links_shear", "crack_length", "damaged_area",
    "external_work",  "internal_work", "contact_energy", "friction_work", "fracture_work",      "dashpot_work",
    "damping_work",   "radiated_work", "energy_error", "pnmm_area",          "converted_elements"};
const std::vector<std::string> kWallQuantities = {"wall_force_x", "wall_force_y"};

bool in(const std::vector<std::string>& list, const std::string& s) {
  return std::find(list.begin(), list.end(), s) != list.end();
}

int history_add(lua_State* L, Builder& b) {
  check_arg_count(L, 2, 4, "history.add(\"crown_uy\", \"displacement_y\", {0, 1.05})");
  coupling::History h;
  h.name = to_string(L, 1, "argument 1 (the column name)");
  // The name becomes a history.csv column.
  if (h.name.empty() || h.name == "time" || h.name.find_first_of(",\"\n\r") != std::string::npos)
    fail(
        fmt::format("'{}' cannot name a history.csv column: use a non-empty name other than "
                    "\"time\", without commas, quotes or line breaks",
                    h.name));
  for (const auto& other : b.scene.histories)
    if (other.name == h.name)
      fail(fmt::format("history '{}' is already recorded (line {}); give this one another name",
                       h.name, other.line));
  h.quantity = to_string(L, 2, "argument 2 (the quantity)");
  const bool has_third = lua_gettop(L) >= 3;
  if (lua_gettop(L) == 4) {
    // stress_* over a disc: { radius = ρ }.
    if (h.quantity.rfind("stress_", 0) != 0)
      fail(fmt::format("{} takes no fourth argument (a {{ radius = ... }} is for stress_xx, stress_yy and "
                       "stress_xy, the mean over a disc): remove it",
                       h.quantity));
    TableArg t(L, 4, "argument 4", {"radius"});
    h.radius = t.number("radius", "the disc's radius in m, e.g. { radius = 0.1 }");
    if (!(h.radius > 0))
      fail(fmt::format("radius = {} m: the disc's radius must be > 0 (leave argument 4 out for the stress at "
                       "the point)",
                       h.radius));
  }
  if (in(kPointQuantities, h.quantity)) {
    if (!has_third)
      fail(
          fmt::format("{} is measured at a point: add it, e.g. history.add(\"{}\", \"{}\", "
                      "{{0, 1}})",
                      h.quantity, h.name, h.quantity));
    h.point = to_vec2(L, 3, "argument 3 (the point)");
  } else if (in(kModelQuantities, h.quantity)) {
    if (has_third)
      fail(fmt::format("{} is a whole-model quantity and takes no point: remove argument 3",
                       h.quantity));
  } else if (in(kWallQuantities, h.quantity)) {
    if (!has_third)
      fail(fmt::format("{} needs the wall's name, e.g. history.add(\"{}\", \"{}\", \"platen\")",
                       h.quantity, h.name, h.quantity));
    h.target = to_string(L, 3, "argument 3 (the wall name)");  // checked at the end
  } else {
    std::vector<std::string> all = kPointQuantities;
    all.insert(all.end(), kModelQuantities.begin(), kModelQuantities.end());
    all.insert(all.end(), kWallQuantities.begin(), kWallQuantities.end());
    const std::string hint = did_you_mean(h.quantity, all);
    fail(fmt::format("unknown quantity '{}'{} (the quantities are {})", h.quantity, hint,
                     join(all)));
  }
  h.line = b.line;
  b.scene.histories.push_back(std::move(h));
  return 0;
}

int output_vtk(lua_State* L, Builder& b) {
  check_arg_count(L, 0, 1, "output.vtk{ every = 10 } or output.vtk{ interval = 1e-4 }");
  auto& v = b.scene.vtk;
  if (v.line) fail(fmt::format("already called at line {}; call it once", v.line));
  if (lua_gettop(L) == 1) {
    TableArg t(L, 1, "argument 1", {"every", "interval"});
    if (t.has("every") && t.has("interval"))
      fail("give either every (steps) or interval (s), not both");
    v.every = t.integer_or("every", 0);
    if (t.has("every") && v.every < 1)
      fail(fmt::format("every must be >= 1 (steps between outputs), got {}", v.every));
    v.interval = t.number_or("interval", 0);
    if (t.has("interval")) check_positive(v.interval, "interval", " (s)");
  }
  v.enabled = true;
  v.line = b.line;
  return 0;
}

int output_checkpoint(lua_State* L, Builder& b) {
  check_arg_count(L, 1, 1, "output.checkpoint{ every = 1e-3 } or output.checkpoint{ wall = 600 }");
  auto& c = b.scene.checkpoint;
  if (c.line) fail(fmt::format("already called at line {}; call it once", c.line));
  TableArg t(L, 1, "argument 1", {"every", "wall", "stages", "keep"});
  if (!t.has("every") && !t.has("wall") && !t.has("stages"))
    fail("give every (s of model time between checkpoints), wall (s of wall-clock time) or stages = true "
         "(after every stage)");
  c.every = t.number_or("every", 0);
  if (t.has("every")) check_positive(c.every, "every", " (s of model time)");
  c.wall = t.number_or("wall", 0);
  if (t.has("wall")) check_positive(c.wall, "wall", " (s of wall-clock time)");
  c.stages = t.boolean_or("stages", false);
  c.keep = t.boolean_or("keep", false);
  c.line = b.line;
  return 0;
}

int output_fragments(lua_State* L, Builder& b) {
  check_arg_count(L, 1, 1, "output.fragments{ ejection_speed = 2, surface = \"tunnel\" }");
  auto& f = b.scene.fragments;
  if (f.line) fail(fmt::format("already called at line {}; call it once", f.line));
  TableArg t(L, 1, "argument 1", {"ejection_speed", "surface", "sectors"});
  f.ejection_speed = t.number_or("ejection_speed", f.ejection_speed);
  check_positive(f.ejection_speed, "ejection_speed", " (m/s)");
  f.surface = t.string_or("surface", "");
  f.sectors = t.integer_or("sectors", f.sectors);
  if (f.sectors < 1 || f.sectors > 360) fail(fmt::format("sectors must be in 1..360, got {}", f.sectors));
  if (!f.surface.empty()) b.boundary_refs.push_back({f.surface, b.line});
  f.line = b.line;
  return 0;
}

}  // namespace

const std::vector<DeckFunction>& output_functions() {
  static const std::vector<DeckFunction> fs = {{"history", "add", history_add},
                                               {"output", "vtk", output_vtk},
                                               {"output", "fragments", output_fragments},
                                               {"output", "checkpoint", output_checkpoint}};
  return fs;
}

}  // namespace nmmkit::io::detail
