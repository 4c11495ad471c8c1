// material.define/assign, joint.define, zone.group, zone.method, zone.adaptive.
#include <fmt/format.h>

#include <cmath>

#include <lua.hpp>

#include "io/deck_args.hpp"
#include "io/deck_builder.hpp"
#include "io/deck_range.hpp"

namespace nmmkit::io::detail {

namespace {

/// The Poisson's ratio above which the locking error on stresses passes 5 % (measured).
constexpr double kNuLockingWarning = 0.46;

int material_define(lua_State* L, Builder& b) {
  check_arg_count(L, 2, 2, "material.define(\"granite\", { E = 60e9, nu = 0.25, rho = 2650 })");
  coupling::Material m;
  m.name = to_string(L, 1, "argument 1 (the material name)");
  if (auto it = b.scene.materials.find(m.name); it != b.scene.materials.end())
    fail(fmt::format("material '{}' is already defined at line {}; give this one another name",
                     m.name, it->second.line));
  TableArg t(L, 2, "argument 2",
             {"E", "nu", "rho", "tensile", "cohesion", "friction", "jhb_C", "ref_rate", "weibull_m",
              "seed", "criterion", "fracture_energy"});
  m.E = t.number("E", "Young's modulus in Pa, e.g. E = 60e9");
  check_positive(m.E, "E", " (Young's modulus, Pa)");
  m.nu = t.number("nu", "Poisson's ratio, e.g. nu = 0.25");
  if (!(m.nu > -1 && m.nu < 0.5))
    fail(
        fmt::format("nu = {} is not allowed: an isotropic solid needs -1 < nu < 0.5 (and above "
                    "nu = 0.46 constant covers lock: see docs/deck.md, \"Near incompressibility\")",
                    m.nu));
  // Constant covers (and PNMM's constant-strain particles) lock volumetrically as ν → 0.5:
  // on the Kirsch example (h = 0.04 a) the hoop stress error at r = 1.2 a is 4.5 % at
  // ν = 0.46, 6.1 % at 0.47, 18 % at 0.49 and 79 % at 0.499 (docs/deck.md, "Near
  // incompressibility"; tests/extremes checks the table). Above the 5 % point, warn.
  if (m.nu > kNuLockingWarning)
    b.warn(fmt::format("{}nu = {} is above {}: constant covers lock volumetrically near "
                       "incompressibility and the stresses come out too low or oscillate (about 6 % "
                       "off at nu = 0.47, 18 % at 0.49, 79 % at 0.499 on the Kirsch example). There "
                       "is no locking-free option yet: for a nearly incompressible solid keep nu <= "
                       "{} (see docs/deck.md, \"Near incompressibility\")",
                       b.state->where(b.line), m.nu, kNuLockingWarning, kNuLockingWarning));
  m.rho = t.number_or("rho", 0);
  check_non_negative(m.rho, "rho", " (density, kg/m^3)");
  m.tensile = t.opt_number("tensile");
  if (m.tensile) check_non_negative(*m.tensile, "tensile", " (tensile strength, Pa)");
  m.cohesion = t.opt_number("cohesion");
  if (m.cohesion) check_non_negative(*m.cohesion, "cohesion", " (Pa)");
  m.friction = t.opt_number("friction");
  if (m.friction) check_angle(*m.friction, "friction");
  m.jhb_C = t.number_or("jhb_C", m.jhb_C);
  check_non_negative(m.jhb_C, "jhb_C", " (rate constant C)");
  m.ref_rate = t.number_or("ref_rate", m.ref_rate);
  check_positive(m.ref_rate, "ref_rate", " (reference strain rate, 1/s)");
  m.fracture_energy = t.number_or("fracture_energy", 0);
  check_non_negative(m.fracture_energy, "fracture_energy", " (J/m^2, the links' fracture energy G_f; 0: brittle)");
  if (m.fracture_energy > 0 && !m.tensile)
    fail("fracture_energy softens a crack from the link's tensile strength: add tensile = ... (Pa)");
  m.weibull_m = t.opt_number("weibull_m");
  if (m.weibull_m) check_positive(*m.weibull_m, "weibull_m", " (Weibull shape)");
  if (t.has("seed") && !m.weibull_m) fail("seed applies only with weibull_m: remove it");
  m.seed = t.integer_or("seed", m.seed);
  const std::string criterion = t.string_or("criterion", "principal");
  if (criterion != "principal" && criterion != "facet")
    fail(fmt::format("criterion = \"{}\" is not known: use \"principal\" (the link's principal stress, the "
                     "default) or \"facet\" (the link's own facet)",
                     criterion));
  m.facet_criterion = criterion == "facet";
  m.line = b.line;
  b.scene.materials.emplace(m.name, std::move(m));
  return 0;
}

int material_assign(lua_State* L, Builder& b) {
  check_arg_count(L, 2, 2, "material.assign(range.all(), \"granite\")");
  const coupling::Range r = to_area(L, 1, b, "argument 1");
  // The name may be defined later in the deck; check_complete looks it up.
  b.scene.material_assigns.push_back(
      {r, to_string(L, 2, "argument 2 (the material name)"), b.line});
  return 0;
}

int joint_define(lua_State* L, Builder& b) {
  check_arg_count(L, 2, 2, "joint.define(\"smooth\", { kn = 50e9, ks = 20e9, friction = 30 })");
  coupling::JointMaterial j;
  j.name = to_string(L, 1, "argument 1 (the joint material name)");
  if (auto it = b.scene.joint_materials.find(j.name); it != b.scene.joint_materials.end())
    fail(
        fmt::format("joint material '{}' is already defined at line {}; give this one another "
                    "name",
                    j.name, it->second.line));
  TableArg t(L, 2, "argument 2", {"kn", "ks", "friction", "cohesion", "tensile"});
  j.kn = t.number("kn", "the normal stiffness in Pa/m, e.g. kn = 50e9");
  check_non_negative(j.kn, "kn", " (Pa/m)");
  j.ks = t.number("ks", "the shear stiffness in Pa/m, e.g. ks = 20e9");
  check_non_negative(j.ks, "ks", " (Pa/m)");
  j.friction = t.number_or("friction", 0);
  check_angle(j.friction, "friction");
  j.cohesion = t.number_or("cohesion", 0);
  check_non_negative(j.cohesion, "cohesion", " (Pa)");
  j.tensile = t.number_or("tensile", 0);
  check_non_negative(j.tensile, "tensile", " (Pa)");
  j.line = b.line;
  b.scene.joint_materials.emplace(j.name, std::move(j));
  return 0;
}

int zone_group(lua_State* L, Builder& b) {
  check_arg_count(L, 2, 2, "zone.group(\"near\", range.circle{...})");
  std::string name = to_string(L, 1, "argument 1 (the group name)");
  for (const auto& g : b.scene.groups)
    if (g.name == name)
      fail(
          fmt::format("group '{}' is already defined at line {}; combine the ranges with + "
                      "instead",
                      name, g.line));
  const coupling::Range r = to_area(L, 2, b, "argument 2");
  b.scene.groups.push_back({std::move(name), r, b.line});
  return 0;
}

int zone_method(lua_State* L, Builder& b) {
  check_arg_count(L, 2, 3,
                  "zone.method(\"pnmm\", range.group(\"near\"), { particle_size = 0.05 })");
  coupling::ZoneMethod z{to_string(L, 1, "argument 1 (the method)"), to_area(L, 2, b, "argument 2"),
                         0, b.line, {}};
  if (z.method != "pnmm" && z.method != "nmm")
    fail(fmt::format("the method must be \"pnmm\" or \"nmm\", got \"{}\"{}", z.method,
                     did_you_mean(z.method, {"pnmm", "nmm"})));
  if (z.method == "pnmm") {
    if (lua_gettop(L) < 3)
      fail("pnmm needs options: zone.method(\"pnmm\", range, { particle_size = 0.05 })");
    TableArg t(L, 3, "argument 3", {"particle_size", "refine"});
    z.particle_size = t.number("particle_size",
                               "the particle edge length in m, e.g. "
                               "particle_size = 0.05");
    check_positive(z.particle_size, "particle_size", " (m)");
    z.refine = read_refine(L, b, t);
  } else if (lua_gettop(L) == 3) {
    TableArg t(L, 3, "argument 3", {"particle_size", "refine"});
    if (t.has("particle_size") || t.has("refine"))
      fail("particle_size and refine apply to \"pnmm\" only: remove them");
  }
  b.scene.zone_methods.push_back(std::move(z));
  return 0;
}

int zone_adaptive(lua_State* L, Builder& b) {
  check_arg_count(L, 2, 2, "zone.adaptive(range.circle{...}, { particle_size = 0.05, trigger = 0.8 })");
  coupling::ZoneMethod z{"adaptive", to_area(L, 1, b, "argument 1"), 0, b.line, {}};
  TableArg t(L, 2, "argument 2", {"particle_size", "refine", "trigger", "buffer"});
  z.particle_size = t.number("particle_size", "the particle edge length in m, e.g. particle_size = 0.05");
  check_positive(z.particle_size, "particle_size", " (m)");
  z.refine = read_refine(L, b, t);
  z.trigger = t.number_or("trigger", z.trigger);
  if (!(z.trigger > 0 && z.trigger <= 1))
    fail(fmt::format("trigger must be in (0, 1] (the fraction of the strength at which an element becomes PNMM; "
                     "default 0.8), got {}",
                     z.trigger));
  const double buffer = t.number_or("buffer", z.buffer);
  if (!(buffer >= 0 && buffer <= 8 && buffer == std::floor(buffer)))
    fail(fmt::format("buffer must be a whole number of element rings in [0, 8] (default 1), got {}", buffer));
  z.buffer = static_cast<int>(buffer);
  b.scene.zone_methods.push_back(std::move(z));
  return 0;
}

}  // namespace

const std::vector<DeckFunction>& material_functions() {
  static const std::vector<DeckFunction> fs = {{"material", "define", material_define},
                                               {"material", "assign", material_assign},
                                               {"joint", "define", joint_define},
                                               {"zone", "group", zone_group},
                                               {"zone", "method", zone_method},
                                               {"zone", "adaptive", zone_adaptive}};
  return fs;
}

}  // namespace nmmkit::io::detail
