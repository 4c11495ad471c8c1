// model.new, model.solve, model.reset_displacement: the model's settings and its stages.
#include <fmt/format.h>

#include <algorithm>
#include <lua.hpp>

#include "io/deck_args.hpp"
#include "io/deck_builder.hpp"

namespace nmmkit::io::detail {

namespace {

using coupling::Stage;

std::string one_of(const std::string& value, const std::string& what,
                   const std::vector<std::string>& allowed) {
  if (std::find(allowed.begin(), allowed.end(), value) == allowed.end()) {
    std::vector<std::string> quoted;
    for (const auto& a : allowed) quoted.push_back("\"" + a + "\"");
    fail(fmt::format("{} must be {}, got \"{}\"{}", what, join(quoted, " or "), value,
                     did_you_mean(value, allowed)));
  }
  return value;
}

int model_new(lua_State* L, Builder& b) {
  check_arg_count(L, 1, 1, "model.new{ title = \"...\", plane = \"strain\" }");
  auto& s = b.scene;
  if (s.model_line)
    fail(fmt::format("already called at line {}; a deck describes one model", s.model_line));
  TableArg t(L, 1, "argument 1", {"title", "plane", "thickness", "gravity", "penalty"});
  s.title = t.string_or("title", "");
  s.plane = one_of(t.string_or("plane", "strain"), "plane", {"strain", "stress"}) == "strain"
                ? coupling::Plane::Strain
                : coupling::Plane::Stress;
  s.thickness = t.number_or("thickness", 1.0);
  check_positive(s.thickness, "thickness", " (m)");
  s.gravity = t.opt_vec2("gravity").value_or(Vec2(0, 0));
  s.penalty_factor = t.number_or("penalty", s.penalty_factor);
  check_positive(s.penalty_factor, "penalty", " (fixity penalty = penalty x E / h)");
  s.model_line = b.line;
  return 0;
}

const char* const kSolveUsage =
    "model.solve{ static = true } or model.solve{ time = 0.01, dt = 1e-5 } (dt = \"auto\" or no dt: explicit)";

int model_solve(lua_State* L, Builder& b) {
  check_arg_count(L, 1, 1, kSolveUsage);
  TableArg t(L, 1, "argument 1", {"static", "time", "dt", "scheme", "beta", "gamma", "mass", "damping",
                                          "max_added_mass", "fracture_damping", "fracture_damping_trigger", "subcycle"});
  Stage stage;
  stage.line = b.line;
  if (t.boolean_or("static", false)) {
    for (const char* key :
         {"time", "dt", "scheme", "beta", "gamma", "mass", "damping", "max_added_mass", "fracture_damping",
          "fracture_damping_trigger", "subcycle"})
      if (t.has(key))
        fail(
            fmt::format("a static stage takes no '{}': remove it, or drop static = true for "
                        "a dynamic stage",
                        key));
    stage.kind = Stage::Kind::Static;
  } else {
    if (!t.has("time"))
      fail(std::string("a stage is static or dynamic: call ") + kSolveUsage);
    stage.kind = Stage::Kind::Dynamic;
    stage.time = t.number("time", "the stage duration in s, e.g. time = 0.01");
    check_positive(stage.time, "time", " (s)");
    // The scheme: as named; Newmark when its keys are given; explicit without a dt;
    // otherwise the stepper picks (explicit for PNMM zones, joints and walls, Newmark for
    // the rest), which `scheme` here records as Newmark until then.
    const bool implicit_keys = t.has("beta") || t.has("gamma") || t.has("mass");
    if (t.is_string("dt") && *t.opt_string("dt") != "auto")
      fail(fmt::format("dt must be a number (s) or \"auto\", got \"{}\"", *t.opt_string("dt")));
    stage.dt_auto = !t.has("dt") || t.is_string("dt");
    stage.scheme_given = t.has("scheme") || implicit_keys || stage.dt_auto;
    stage.scheme = one_of(t.string_or("scheme", implicit_keys || !stage.dt_auto ? "newmark" : "explicit"), "scheme",
                          {"newmark", "explicit"});
    const bool newmark = stage.scheme == "newmark";
    if (!stage.dt_auto) {
      stage.dt = t.number("dt", "the time step in s, e.g. dt = 1e-5, or dt = \"auto\" (explicit)");
      check_positive(stage.dt, "dt", " (s)");
      if (stage.dt > stage.time)
        fail(fmt::format("dt = {} is longer than the stage (time = {}); use dt <= time", stage.dt,
                         stage.time));
    } else if (newmark) {
      fail("the Newmark scheme needs a time step: give dt = ... (s), or use the explicit scheme, which "
           "chooses its own (scheme = \"explicit\" or no scheme)");
    }
    if (!newmark && (t.has("beta") || t.has("gamma")))
      fail("beta and gamma are Newmark parameters: remove them, or use scheme = \"newmark\"");
    stage.newmark_params_given = t.has("beta") || t.has("gamma");
    stage.beta = t.number_or("beta", stage.beta);
    check_positive(stage.beta, "beta");
    stage.gamma = t.number_or("gamma", stage.gamma);
    if (!(stage.gamma >= 0.5))
      fail(fmt::format("gamma must be >= 0.5 (smaller values amplify the motion), got {}",
                       stage.gamma));
    // Without a scheme the mass follows the scheme the stepper picks (lumped for explicit).
    stage.mass = one_of(t.string_or("mass", newmark ? "consistent" : "lumped"), "mass", {"consistent", "lumped"});
    if (!newmark && stage.mass != "lumped")
      fail("the explicit scheme needs mass = \"lumped\" (or leave mass out)");
    stage.max_added_mass = t.number_or("max_added_mass", stage.max_added_mass);
    if (!(stage.max_added_mass >= 0 && stage.max_added_mass <= 0.1))
      fail(fmt::format("max_added_mass must be in [0, 0.1] (a fraction of the model's mass that mass scaling "
                       "may add to small covers; 0: none), got {}",
                       stage.max_added_mass));
    stage.fracture_damping = t.number_or("fracture_damping", stage.fracture_damping);
    if (!(stage.fracture_damping >= 0 && stage.fracture_damping < 1))
      fail(fmt::format("fracture_damping must be in [0, 1) (the damping ratio of the PNMM elements at the "
                       "mesh's highest frequency, explicit scheme; 0: none), got {}",
                       stage.fracture_damping));
    stage.fracture_damping_trigger = t.number_or("fracture_damping_trigger", stage.fracture_damping_trigger);
    if (!(stage.fracture_damping_trigger >= 0 && stage.fracture_damping_trigger <= 1))
      fail(fmt::format("fracture_damping_trigger must be in [0, 1] (the fraction of an element's strength its "
                       "stress reaches when its fracture damping comes on; 0: every PNMM element from the "
                       "start), got {}",
                       stage.fracture_damping_trigger));
    for (const char* key : {"fracture_damping", "fracture_damping_trigger"})
      if (newmark && stage.scheme_given && t.has(key))  // without a scheme: the stepper picks
        fail(fmt::format("{} belongs to the explicit scheme (Newmark damps with gamma > 0.5): remove it, or use "
                         "scheme = \"explicit\"",
                         key));
    stage.subcycle = t.boolean_or("subcycle", stage.subcycle);
    if (newmark && stage.scheme_given && t.has("subcycle"))
      fail("subcycle belongs to the explicit scheme (Newmark takes one step for every dof): remove it, or use "
           "scheme = \"explicit\"");
    if (t.has("damping")) {  // Rayleigh: C = alpha M + beta K
      const int at = t.push("damping");
      TableArg d(L, at, "damping", {"alpha", "beta"}, "damping.");
      stage.damping_alpha = d.number_or("alpha", 0);
      check_non_negative(stage.damping_alpha, "damping.alpha", " (1/s, C = alpha M + beta K)");
      stage.damping_beta = d.number_or("beta", 0);
      check_non_negative(stage.damping_beta, "damping.beta", " (s, C = alpha M + beta K)");
      lua_pop(L, 1);
    }
  }
  b.scene.stages.push_back(stage);
  return 0;
}

int model_reset_displacement(lua_State* L, Builder& b) {
  check_arg_count(L, 0, 0, "model.reset_displacement()");
  Stage stage;
  stage.kind = Stage::Kind::ResetDisplacement;
  stage.line = b.line;
  b.scene.stages.push_back(stage);
  return 0;
}

// model.excavate{ circle = ..., name = "tunnel", relax = 0.01 }: the rock inside the
// outline goes between the stages before and after it (coupling/excavation.hpp).
int model_excavate(lua_State* L, Builder& b) {
  check_arg_count(L, 1, 1,
                  "model.excavate{ circle = {center = {0,0}, radius = 1}, name = \"tunnel\", relax = 0.01 }");
  TableArg t(L, 1, "argument 1", {"circle", "segments", "polygon", "name", "relax"});
  const bool solved = std::any_of(b.scene.stages.begin(), b.scene.stages.end(), [](const Stage& st) {
    return st.kind == Stage::Kind::Static || st.kind == Stage::Kind::Dynamic;
  });
  if (!solved)
    fail("an excavation comes after a stage (it removes rock from a solved, pre-stressed model): put a "
         "model.solve before it, or make the opening a geom.hole");
  int n_excavations = 0;
  for (const auto& st : b.scene.stages) n_excavations += st.kind == Stage::Kind::Excavate;
  Stage stage;
  stage.kind = Stage::Kind::Excavate;
  stage.line = b.line;
  stage.excavation.outline = read_outline(L, t, "excavation", fmt::format("excavation{}", n_excavations));
  stage.excavation.outline.line = b.line;
  stage.excavation.relax = t.number_or("relax", 0.0);
  check_non_negative(stage.excavation.relax, "relax", " (s: the time over which the excavated surface's tractions go)");
  b.scene.stages.push_back(stage);
  return 0;
}

}  // namespace

const std::vector<DeckFunction>& model_functions() {
  static const std::vector<DeckFunction> fs = {{"model", "new", model_new}};
  return fs;
}

const std::vector<DeckFunction>& stage_functions() {
  static const std::vector<DeckFunction> fs = {
      {"model", "solve", model_solve},
      {"model", "reset_displacement", model_reset_displacement},
      {"model", "excavate", model_excavate}};
  return fs;
}

}  // namespace nmmkit::io::detail
