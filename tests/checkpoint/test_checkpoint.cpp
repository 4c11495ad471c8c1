// Checkpoint and restart (io/checkpoint.hpp, coupling/model_state.hpp, Stepper::save_state):
// a run continued from any of its checkpoints writes the same outputs, byte for byte, as
// the run that was never stopped: history.csv (every value with 17 digits), the .pvd
// listing, every VTK file and fragments.csv. The tolerance is zero because the state is
// stored as bits and the step after a restart evaluates the same expressions on them in
// the same order; any difference is a piece of state the checkpoint missed.
//
// Cases (each deck gets `output.checkpoint{...}` appended in a scratch copy, the text the
// restart compares):
//  * a bar inclined at 20° pulled to failure with a zone.adaptive: conversions, links
//    breaking, elements and covers splitting, crack contacts, explicit; restarted from
//    every checkpoint, alternately with 1 and 2 threads;
//  * the spalling bar under Newmark: open-close iterations, step cuts, fracture;
//  * a bar whose crack softens under a fracture energy (the cohesive state), explicit;
//  * the tunnel, small, with an excavation: static, excavation, static, then the pulse
//    through viscous boundaries, explicit, with checkpoints between stages and inside;
//  * a PNMM block sliding on a wall inclined at 30° (friction, slip memory);
//  * refusals: another deck text, other -D values, another format version, a truncated
//    or altered file (its checksum) and a file that is no checkpoint, each with its
//    reason and nothing written.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "io/deck.hpp"
#include "io/run.hpp"

namespace nmmkit::testing {
namespace {

namespace fs = std::filesystem;
using Params = std::map<std::string, std::string>;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A scratch folder of its own per test.
fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("nmmkit_checkpoint_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/// A copy of the deck (path relative to the source tree) in `dir` with `line` appended.
fs::path deck_copy(const std::string& rel, const fs::path& dir, const std::string& line) {
  const fs::path to = dir / fs::path(rel).filename();
  std::ofstream(to) << slurp(fs::path(NMMKIT_SOURCE_DIR) / rel) << "\n" << line << "\n";
  return to;
}

/// The checkpoints a run kept (checkpoint_<k>.nmmck), by k.
std::vector<fs::path> checkpoints(const fs::path& out) {
  std::vector<std::pair<int, fs::path>> found;
  for (const auto& f : fs::directory_iterator(out)) {
    const std::string n = f.path().filename().string();
    if (n.rfind("checkpoint_", 0) == 0) found.emplace_back(std::stoi(n.substr(11)), f.path());
  }
  std::sort(found.begin(), found.end());
  std::vector<fs::path> paths;
  for (auto& [k, p] : found) paths.push_back(p);
  return paths;
}

io::RunSummary run(const fs::path& deck, const fs::path& out, const Params& params, int threads = 1,
                   const fs::path& restart = {}) {
  io::RunOptions o;
  o.deck_path = deck.string();
  o.out_dir = out;
  o.params = params;
  o.threads = threads;
  o.restart = restart;
  return io::run(o, Logger{});
}

/// Every file of the uninterrupted run's outputs that a restart rewrites, byte-compared.
void expect_same_outputs(const fs::path& full, const fs::path& restarted, const std::string& what) {
  std::vector<fs::path> files = {"history.csv", "fragments.csv"};
  for (const auto& f : fs::directory_iterator(full / "vtk")) files.push_back(fs::path("vtk") / f.path().filename());
  for (const auto& f : files) {
    if (!fs::exists(full / f)) continue;
    ASSERT_TRUE(fs::exists(restarted / f)) << what << ": " << f << " missing";
    EXPECT_TRUE(slurp(full / f) == slurp(restarted / f)) << what << ": " << f << " differs";
  }
}

/// Runs the deck through, then restarts from its checkpoints (every `stride`-th, and the
/// last) and compares. Returns the number of checkpoints.
size_t expect_restarts_identical(const fs::path& deck, const fs::path& dir, const Params& params, size_t stride = 1) {
  run(deck, dir / "full", params);
  const auto cks = checkpoints(dir / "full");
  for (size_t i = 0; i < cks.size(); ++i) {
    if (i % stride != 0 && i + 1 != cks.size()) continue;
    const fs::path out = dir / ("restart_" + std::to_string(i + 1));
    const io::RunSummary s = run(deck, out, {}, 1 + static_cast<int>(i % 2), cks[i]);  // -D from the checkpoint
    EXPECT_FALSE(s.stopped);
    expect_same_outputs(dir / "full", out, cks[i].filename().string());
    EXPECT_NE(slurp(out / "summary.json").find("\"restarted_from\": {"), std::string::npos);
  }
  return cks.size();
}

/// The last value of a history.csv column.
double last_value(const fs::path& history, const std::string& column) {
  std::ifstream in(history);
  std::string header, line, last;
  std::getline(in, header);
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  std::vector<std::string> names, values;
  for (std::stringstream h(header); std::getline(h, line, ',');) names.push_back(line);
  for (std::stringstream v(last); std::getline(v, line, ',');) values.push_back(line);
  const auto at = std::find(names.begin(), names.end(), column) - names.begin();
  return static_cast<size_t>(at) < values.size() ? std::stod(values[at]) : -1;
}

TEST(Checkpoint, AdaptiveBarBreakingExplicit) {
  const fs::path dir = scratch("adaptive_bar");
  const fs::path deck =
      deck_copy("tests/adaptive/decks/bar.lua", dir, "output.vtk{ every = 200 }\noutput.checkpoint{ every = 1e-4, keep = true }");
  EXPECT_EQ(expect_restarts_identical(deck, dir, {}), 16u);
  // Writing the checkpoints changed nothing: the deck without them gives the same history.
  run(fs::path(NMMKIT_SOURCE_DIR) / "tests/adaptive/decks/bar.lua", dir / "plain", {});
  EXPECT_TRUE(slurp(dir / "plain/history.csv") == slurp(dir / "full/history.csv"));
  // The run converted elements and broke links between checkpoints (0.87 ms, 1.2 ms).
  EXPECT_GT(last_value(dir / "full/history.csv", "broken"), 10);
  EXPECT_GT(last_value(dir / "full/history.csv", "converted"), 10);
  fs::remove_all(dir);
}

// The fracture damping switched on element by element (fracture_damping_trigger): which
// elements are damped is state, stored in the checkpoint; a restart that lost it would
// damp none of them until their stress reached the trigger again.
TEST(Checkpoint, AdaptiveBarWithTheDampingSwitchedOnByStress) {
  const fs::path dir = scratch("adaptive_bar_trigger");
  const fs::path deck = deck_copy("tests/adaptive/decks/bar.lua", dir, "output.checkpoint{ every = 2e-4, keep = true }");
  const Params params{{"fdt", "0.5"}};
  EXPECT_EQ(expect_restarts_identical(deck, dir, params), 8u);
  const std::string text = slurp(dir / "full/summary.json");
  const size_t at = text.find("\"damped_elements\": ");
  ASSERT_NE(at, std::string::npos);
  const long damped = std::stol(text.substr(at + 19));
  EXPECT_GT(damped, 0) << "some elements must be damped";
  EXPECT_GT(last_value(dir / "full/history.csv", "broken"), 10);
  fs::remove_all(dir);
}

// Cracks with a fracture energy (nmm/cohesive_law.hpp): each Gauss point's largest
// separation is state, and so is the fracture work the budget carries. The bar of
// tests/pnmm_fracture under G_f = 2000 J/m², checkpointed while its crack softens
// (16.7 to 40 ms).
TEST(Checkpoint, BarWhoseCrackSoftensUnderAFractureEnergy) {
  const fs::path dir = scratch("cohesive_bar");
  const fs::path deck = deck_copy("tests/pnmm_fracture/decks/bar.lua", dir, "output.checkpoint{ every = 4e-3, keep = true }");
  const Params params{{"scheme", "explicit"}, {"Gf", "2000"}, {"T", "0.03"}};
  EXPECT_EQ(expect_restarts_identical(deck, dir, params), 7u);
  EXPECT_GT(last_value(dir / "full/history.csv", "fracture_work"), 100);  // J: softening under way
  fs::remove_all(dir);
}

TEST(Checkpoint, SpallingBarNewmark) {
  const fs::path dir = scratch("spall_newmark");
  const fs::path deck = deck_copy("examples/spalling_bar/deck.lua", dir, "output.checkpoint{ every = 4e-5, keep = true }");
  EXPECT_GE(expect_restarts_identical(deck, dir, {{"h", "0.025"}, {"hp", "0.025"}, {"scheme", "newmark"}}, 2), 8u);
  EXPECT_GT(last_value(dir / "full/history.csv", "broken"), 0);
  fs::remove_all(dir);
}

TEST(Checkpoint, StagedTunnelWithExcavation) {
  const fs::path dir = scratch("tunnel");
  const fs::path deck = deck_copy("examples/tunnel_rockburst/deck.lua", dir,
                                  "output.checkpoint{ every = 8e-4, stages = true, keep = true }");
  // Static, excavation, static, dynamic: 3 checkpoints between stages, 3 inside the
  // dynamic one, 1 after it.
  EXPECT_EQ(expect_restarts_identical(deck, dir, {{"size", "small"}, {"h", "0.5"}, {"time", "2.4e-3"}, {"excavate", "1"}}),
            7u);
  fs::remove_all(dir);
}

TEST(Checkpoint, BlockSlidingOnInclinedWall) {
  const fs::path dir = scratch("incline");
  const fs::path deck = deck_copy("tests/pnmm_contact/decks/incline.lua", dir, "output.checkpoint{ every = 0.05, keep = true }");
  EXPECT_EQ(expect_restarts_identical(deck, dir, {{"time", "0.2"}}), 4u);
  fs::remove_all(dir);
}

/// The message of what a restart throws, and that it wrote nothing.
std::string refusal(const fs::path& deck, const fs::path& checkpoint, const Params& params, const fs::path& out) {
  try {
    run(deck, out, params, 1, checkpoint);
  } catch (const std::exception& e) {
    EXPECT_FALSE(fs::exists(out)) << "a refused restart wrote " << out;
    return e.what();
  }
  return "no error";
}

TEST(Checkpoint, RefusedWithTheReason) {
  const fs::path dir = scratch("refused");
  const fs::path deck = deck_copy("tests/adaptive/decks/bar.lua", dir, "output.checkpoint{ every = 1e-4 }");
  run(deck, dir / "full", {{"time", "2e-4"}});
  const fs::path ck = dir / "full/checkpoint.nmmck";
  ASSERT_TRUE(fs::exists(ck));
  const std::string bytes = slurp(ck);

  // Another deck text.
  const fs::path other = dir / "other.lua";
  std::ofstream(other) << slurp(deck) << "-- edited\n";
  EXPECT_NE(refusal(other, ck, {}, dir / "r1").find("is not the deck the checkpoint was written from"), std::string::npos);
  // Other -D values (the same ones are accepted).
  EXPECT_NE(refusal(deck, ck, {{"time", "3e-4"}}, dir / "r2").find("-D time=2e-4; give the same -D values or none"),
            std::string::npos);
  EXPECT_NO_THROW(run(deck, dir / "r3", {{"time", "2e-4"}}, 1, ck));
  // Another format version: the 4 bytes after the magic string (8-byte length + 17 bytes).
  std::string future = bytes;
  future[25] = 99;
  std::ofstream(dir / "future.nmmck", std::ios::binary) << future;
  EXPECT_NE(refusal(deck, dir / "future.nmmck", {}, dir / "r4").find("checkpoint format 99, this nmmkit"),
            std::string::npos);
  // Truncated (a copy cut short), and not a checkpoint at all.
  std::ofstream(dir / "cut.nmmck", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  EXPECT_NE(refusal(deck, dir / "cut.nmmck", {}, dir / "r5").find("checkpoint damaged"), std::string::npos);
  std::string altered = bytes;
  altered[altered.size() / 2] ^= 1;
  std::ofstream(dir / "altered.nmmck", std::ios::binary) << altered;
  EXPECT_NE(refusal(deck, dir / "altered.nmmck", {}, dir / "r7").find("checksum does not match"), std::string::npos);
  EXPECT_NE(refusal(deck, deck, {}, dir / "r6").find("not an nmmkit checkpoint"), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace nmmkit::testing
