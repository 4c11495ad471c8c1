// Bad decks (tests/deck/bad/*.lua): each must fail with a DeckError that names the file
// and line ("<file>:<line>:") and says what is wrong; most when read, those marked
// `model` when their model is built (`nmmkit check`: io::run with check_only).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "io/deck.hpp"
#include "io/run.hpp"

namespace nmmkit::test {
namespace {

struct BadDeck {
  const char* file;  // in tests/deck/bad/
  int line;
  const char* fragment;
  bool model = false;  // the error comes from the model build, not from reading the deck
};

const BadDeck kBadDecks[] = {
    {"syntax_error", 4, "'}' expected"},
    {"runtime_error", 4, "attempt to perform arithmetic on a nil value (field 'size')"},
    {"unknown_key", 2, "model.new: unknown key 'thicknes'; did you mean 'thickness'?"},
    {"unknown_key_nested", 3,
     "geom.hole: unknown key 'circle.radus'; did you mean 'circle.radius'?"},
    {"undefined_material", 5, "material 'granit' is not defined; did you mean 'granite'?"},
    {"nu_half", 4, "nu = 0.5 is not allowed: an isotropic solid needs -1 < nu < 0.5"},
    {"negative_E", 4, "material.define: E must be > 0"},
    {"unknown_criterion", 4, "criterion = \"mohr\" is not known: use \"principal\""},
    {"second_domain", 3, "geom.domain: already called at line 2"},
    {"second_model", 3, "model.new: already called at line 2"},
    {"unknown_boundary", 6, "boundary 'bottm' is not defined; did you mean 'bottom'?"},
    {"unknown_quantity", 7,
     "unknown quantity 'displacement_z'; did you mean 'displacement_x'? "
     "(the quantities are displacement_x, displacement_y"},
    {"wrong_type", 3, "cover.mesh: size must be a number, got string"},
    {"io_open", 2, "attempt to index a nil value (global 'io')"},
    {"os_execute", 2, "attempt to index a nil value (global 'os')"},
    {"require", 2, "attempt to call a nil value (global 'require')"},
    {"dofile", 2, "attempt to call a nil value (global 'dofile')"},
    {"negative_size", 3, "cover.mesh: size must be > 0 (m), got -1"},
    {"missing_cover", 6, "the deck has no cover.mesh: add one, e.g. cover.mesh{ size = 1.0 }"},
    {"missing_solve", 6, "the deck never calls model.solve"},
    {"missing_domain", 5, "the deck has no geom.domain"},
    {"material_twice", 5, "material 'granite' is already defined at line 4"},
    {"edges_count", 2, "edges names 3 edges but the polygon has 4"},
    {"fix_component", 6, "bc.fix: the fixed components must be \"x\", \"y\" or \"xy\", got \"z\""},
    {"plane", 2, "plane must be \"strain\" or \"stress\", got \"strian\"; did you mean 'strain'?"},
    {"friction_range", 5, "friction is an angle in degrees and must lie in [0, 90), got 90"},
    {"circle_radius", 3, "circle.radius must be > 0 (m), got 0"},
    {"segments", 3, "segments must be >= 3"},
    {"polygon_points", 6, "range.polygon: a polygon needs at least 3 points"},
    {"polyline_points", 3, "polyline needs at least 2 points"},
    {"undefined_group", 7, "group 'nera' is not defined; did you mean 'near'?"},
    {"undefined_joint_material", 3,
     "joint material 'smoth' is not defined; did you mean 'smooth'?"},
    {"missing_key", 4, "'E' is missing: Young's modulus in Pa, e.g. E = 60e9"},
    {"dt_zero", 8, "model.solve: dt must be > 0 (s), got 0"},
    {"time_negative", 8, "model.solve: time must be > 0 (s), got -1"},
    {"particle_size", 6, "particle_size must be > 0 (m), got 0"},
    {"negative_kn", 5, "joint.define: kn must be >= 0 (Pa/m), got -1e+09"},
    {"negative_rho", 4, "rho must be >= 0"},
    {"thickness", 2, "thickness must be > 0 (m), got 0"},
    {"area_range_for_bc", 6, "bc.fix: argument 1 must be a boundary range"},
    {"mixed_union", 6, "range a + b: cannot unite an area range with a boundary range"},
    {"positional_args", 5,
     "material.assign: argument 2 (the material name) must be a string, got table"},
    {"undefined_wall", 7, "wall 'platten' is not defined; did you mean 'platen'?"},
    {"hole_name_clash", 3,
     "the hole name 'top' is already used by an edge of geom.domain (line 2)"},
    {"group_cycle", 6, "group 'a' is defined through itself (a -> b -> a)"},
    {"error_object", 2, "error(...) was given a table value instead of a message"},
    {"fracture_damping_range", 8, "fracture_damping must be in [0, 1)"},
    {"fracture_damping_trigger_range", 8, "fracture_damping_trigger must be in [0, 1]"},
    {"adaptive_trigger", 6, "trigger must be in (0, 1]"},
    {"history_disc_radius", 6, "the disc's radius must be > 0"},
    {"history_disc_not_stress", 6, "displacement_x takes no fourth argument"},
    {"checkpoint_every", 6, "every must be > 0"},
    {"checkpoint_nothing", 6, "give every (s of model time between checkpoints), wall"},
    {"adaptive_buffer", 6, "buffer must be a whole number of element rings in [0, 8]"},
    {"adaptive_no_strength", 4, "is used in a PNMM zone, where links need a strength: add tensile", true},
    {"fracture_damping_newmark", 8, "fracture_damping belongs to the explicit scheme"},
    {"fracture_energy_negative", 4, "fracture_energy must be >= 0"},
    {"fracture_energy_no_tensile", 4, "fracture_energy softens a crack from the link's tensile strength: add tensile"},
    {"fracture_damping_trigger_newmark", 8, "fracture_damping_trigger belongs to the explicit scheme"},
    {"remove_before_solve", 7, "bc.fix (line 6) is removed before any model.solve uses it"},
    {"remove_reaction_of_load", 9, "bc.traction carries no reaction: remove it with :remove()"},
    {"excavate_before_solve", 6, "an excavation comes after a stage"},
    {"excavation_name_clash", 8, "the excavation name 'top' is already used by an edge of geom.domain"},
    {"excavation_relax", 8, "relax must be >= 0"},
    {"initial_stress_function", 7, "syy as a function takes the position: write function(x, y) ... end (this one takes 1 argument)"},
    // Found by fuzz/ (fuzz/README.md).
    {"wall_through_model", 10, "wall 'platen' cuts into the model: the particle at", true},
};

class BadDeckTest : public ::testing::TestWithParam<BadDeck> {};

TEST_P(BadDeckTest, FailsNamingFileLineAndProblem) {
  const BadDeck& bad = GetParam();
  const std::string path = std::string(NMMKIT_SOURCE_DIR) + "/tests/deck/bad/" + bad.file + ".lua";
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  try {
    if (bad.model) {
      io::RunOptions check;
      check.deck_path = path;
      check.check_only = true;
      io::run(check, {});
    } else {
      io::load_deck(path, {}, {});
    }
    FAIL() << bad.file << (bad.model ? " built without error" : " loaded without error");
  } catch (const io::DeckError& e) {
    const std::string message = e.what();
    const std::string where = path + ":" + std::to_string(bad.line) + ":";
    EXPECT_EQ(message.rfind(where, 0), 0u)
        << "expected it to start with " << where << "\n  got: " << message;
    EXPECT_NE(message.find(bad.fragment), std::string::npos)
        << "expected: " << bad.fragment << "\n  got: " << message;
  }
}

INSTANTIATE_TEST_SUITE_P(Deck, BadDeckTest, ::testing::ValuesIn(kBadDecks),
                         [](const ::testing::TestParamInfo<BadDeck>& row) {
                           return std::string(row.param.file);
                         });

// Every file in bad/ has a row above, so none goes untested.
TEST(BadDecks, EveryFileIsListed) {
  std::set<std::string> listed;
  for (const auto& b : kBadDecks) listed.insert(b.file);
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(NMMKIT_SOURCE_DIR) + "/tests/deck/bad")) {
    if (entry.path().extension() == ".lua") {
      EXPECT_EQ(listed.count(entry.path().stem().string()), 1u) << entry.path();
    }
  }
}

// io::DeckLimits (the fuzz harness's, fuzz/): a deck that never ends or grows without
// bound stops with a DeckError; without limits nothing changes.
std::string temp_deck(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("nmmkit_test_" + name + ".lua");
  std::ofstream(path) << text;
  return path.string();
}

std::string load_error(const std::string& path, const io::DeckLimits& limits) {
  try {
    io::load_deck(path, {}, {}, limits);
  } catch (const io::DeckError& e) {
    return e.what();
  }
  return "(loaded)";
}

TEST(DeckLimits, InstructionLimitStopsAnEndlessLoopAtItsLine) {
  const std::string path = temp_deck("endless_loop", "-- never ends\nlocal n = 0\nwhile true do n = n + 1 end\n");
  io::DeckLimits limits;
  limits.max_instructions = 100000;
  EXPECT_EQ(load_error(path, limits), path + ":3: the deck ran more than 100000 Lua instructions (the limit of this run)");
}

TEST(DeckLimits, MemoryLimitStopsAGrowingDeck) {
  const std::string path =
      temp_deck("growing_table", "local t = {}\nwhile true do t[#t + 1] = string.rep('x', 1000) .. #t end\n");
  io::DeckLimits limits;
  limits.max_memory = 8u << 20;
  EXPECT_EQ(load_error(path, limits), path + ": the deck ran out of memory (Lua: not enough memory)");
}

TEST(DeckLimits, AnExampleLoadsWithinTheHarnessLimits) {
  io::DeckLimits limits;
  limits.max_instructions = 20'000'000;
  limits.max_memory = 256u << 20;
  const std::string path = std::string(NMMKIT_SOURCE_DIR) + "/examples/tunnel_rockburst/deck.lua";
  const coupling::Scene scene = io::load_deck(path, {}, {}, limits);
  EXPECT_FALSE(scene.stages.empty());
}

}  // namespace
}  // namespace nmmkit::test
