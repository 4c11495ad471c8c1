// zone.adaptive (coupling/adaptive.hpp): NMM elements that become PNMM during a run.
// All cases use tests/adaptive/decks/bar.lua, a bar inclined at 20° (so no load, facet or
// boundary is along an axis), explicit, with a weak band across it.
//
//  * Elastic equality: a homogeneous PNMM element is its NMM element, so a run whose
//    elements convert early (trigger 0.05, a pulse that loads them to ~0.2 of their
//    strength: nothing breaks) equals the run in which they never convert, and the plain
//    NMM run, to rounding (1e-10 of each history's range; measured ~1e-14), explicit
//    and Newmark.
//  * Same break: pulled to failure, the bar left to a zone.adaptive breaks at the same
//    stress, at the same time, along the same links as the bar drawn all PNMM in
//    advance (2 % asked; measured equal to rounding, since the elements convert at 0.8 of
//    their strength before any link can fail), with under half the particle work.
//  * With Weibull heterogeneity too: a waiting element has its particles' mean stiffness,
//    so the adaptive bar equals the drawn one until its first break.
//  * A crack that reaches an NMM element outside every adaptive range stops there with
//    one log line naming the place and the deck line; one that reaches an adaptive
//    range converts it and runs on.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "../deck/deck_test_util.hpp"
#include "../verification/pipeline.hpp"
#include "coupling/adaptive.hpp"
#include "io/model_frame.hpp"

namespace nmmkit::testing {
namespace {

using Params = std::map<std::string, std::string>;

const std::string kDeck = std::string(NMMKIT_SOURCE_DIR) + "/tests/adaptive/decks/bar.lua";
const Vec2 kAxis(std::cos(20 * M_PI / 180), std::sin(20 * M_PI / 180));

/// One run: every history column after every step, and what the test compares.
struct BarRun {
  std::vector<std::vector<double>> rows;  // per step: the deck's history columns
  std::vector<std::string> names;
  double peak_axial = 0;        // Pa: the largest axial stress a·σ·a at the band probe
  double first_break_time = -1;  // s
  long particle_steps = 0;      // Σ over the steps of the particles stepped
  double wall_s = 0;
  std::vector<Vec2> broken_midpoints;  // sorted
  coupling::AdaptiveZones adaptive;    // a copy at the end
  double closing = 0, largest = 0;     // J: the last stage's closing error and largest term
  test::LogRecord log;
  Id n_elements = 0;
  // The elements' output frame at the end: cells with a conversion time, and of those the
  // ones not marked PNMM (must be none).
  long frame_converted = 0, frame_converted_not_pnmm = 0;
  bool frame_has_converted_at = false;
};

BarRun run(const Params& params) {
  BarRun r;
  const auto t0 = std::chrono::steady_clock::now();
  auto solved = run_deck_stages(
      kDeck, params, true,
      [&r](const Solved& s) {
        std::vector<double> row;
        if (r.names.empty())
          for (const auto& p : s.model->probes) r.names.push_back(p.name);
        for (const auto& p : s.model->probes) row.push_back(s.stepper->probe(p));
        r.rows.push_back(row);
        const Eigen::Vector3d sig = s.stress_at(Vec2(0.2 * kAxis.x() - 0.05 * kAxis.y(), 0.2 * kAxis.y() + 0.05 * kAxis.x()));
        const double axial = kAxis.x() * kAxis.x() * sig[0] + kAxis.y() * kAxis.y() * sig[1] +
                             2 * kAxis.x() * kAxis.y() * sig[2];
        r.peak_axial = std::max(r.peak_axial, axial);
        const auto& z = s.model->pnmm;
        if (r.first_break_time < 0 && z.links.size() > z.links.count(pnmm::LinkState::Intact))
          r.first_break_time = s.model->time;
        r.particle_steps += z.particles.size();
      },
      r.log.logger());
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto& z = solved.model->pnmm;
  for (Id l = 0; l < z.links.size(); ++l)
    if (!z.links.intact(l)) r.broken_midpoints.push_back(0.5 * (z.links.p[l] + z.links.q[l]));
  std::sort(r.broken_midpoints.begin(), r.broken_midpoints.end(),
            [](const Vec2& a, const Vec2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  r.adaptive = z.adaptive;
  const auto& E = solved.reports.back().budget;
  r.closing = E.closing;
  r.largest = std::max({E.kinetic, std::abs(E.internal), E.external, E.damping, E.contact_dashpots});
  r.n_elements = solved.model->n_elements();
  const io::ElementFrame frame = io::element_frame(*solved.model);
  r.frame_has_converted_at = !frame.converted_at.empty();
  for (size_t c = 0; c < frame.converted_at.size(); ++c)
    if (frame.converted_at[c] >= 0) ++r.frame_converted, r.frame_converted_not_pnmm += frame.method[c] != 1;
  return r;
}

/// The largest difference of two runs' histories, each column relative to its range in b.
double history_difference(const BarRun& a, const BarRun& b, const std::vector<std::string>& columns) {
  EXPECT_EQ(a.rows.size(), b.rows.size());
  double worst = 0;
  for (const auto& name : columns) {
    const size_t c = std::find(b.names.begin(), b.names.end(), name) - b.names.begin();
    EXPECT_LT(c, b.names.size()) << name;
    if (c >= b.names.size()) continue;
    double range = 0, diff = 0;
    for (size_t i = 0; i < std::min(a.rows.size(), b.rows.size()); ++i) {
      range = std::max(range, std::abs(b.rows[i][c]));
      diff = std::max(diff, std::abs(a.rows[i][c] - b.rows[i][c]));
    }
    EXPECT_GT(range, 0) << name << ": a column that never moves compares nothing";
    worst = std::max(worst, diff / range);
  }
  return worst;
}

const std::vector<std::string> kMotion = {"ux_mid", "vy_mid", "s_band", "Ek"};
const Params kPulse = {{"load", "pulse"}, {"time", "3e-4"}};

Params with(Params p, const Params& more) {
  for (const auto& [k, v] : more) p[k] = v;
  return p;
}

TEST(Adaptive, ConversionChangesNothingInTheElasticState) {
  // Without fracture damping: against the plain NMM bar.
  const BarRun early = run(with(kPulse, {{"mode", "adaptive"}, {"trigger", "0.05"}, {"fd", "0"}}));
  const BarRun nmm = run(with(kPulse, {{"mode", "nmm"}, {"fd", "0"}}));
  ASSERT_GT(early.adaptive.converted, early.n_elements / 2) << "the early trigger must convert most of the bar";
  EXPECT_GT(early.adaptive.events, 10) << "conversions spread over many steps, as the pulse travels";
  for (const auto& row : early.rows) EXPECT_EQ(row[3], 0.0) << "the pulse must break nothing";
  const double d0 = history_difference(early, nmm, kMotion);
  std::printf("early conversion vs NMM (no fracture damping): %.3g of each history's range, %ld elements in %ld "
              "events\n",
              d0, early.adaptive.converted, early.adaptive.events);
  EXPECT_LT(d0, 1e-10);
  EXPECT_NEAR(early.closing, nmm.closing, 1e-10 * nmm.largest) << "no energy jump at a conversion";
  EXPECT_NEAR(early.adaptive.stiffness_energy_change, 0.0, 1e-12 * nmm.largest);

  // With the default fracture damping (on waiting elements as on PNMM ones): against the
  // same zone whose trigger is never reached.
  const BarRun fires = run(with(kPulse, {{"mode", "adaptive"}, {"trigger", "0.05"}}));
  const BarRun never = run(with(kPulse, {{"mode", "adaptive"}, {"trigger", "1"}}));
  EXPECT_EQ(never.adaptive.converted, 0);
  const double d1 = history_difference(fires, never, kMotion);
  std::printf("early conversion vs none (fracture damping 0.15): %.3g\n", d1);
  EXPECT_LT(d1, 1e-10);
}

TEST(Adaptive, ConversionChangesNothingUnderNewmarkEither) {
  // The implicit path: a conversion drops the factor of K_eff (D̄ changed by rounding) and
  // the next step refactorises; the histories stay those of the plain NMM bar.
  const Params newmark = with(kPulse, {{"scheme", "newmark"}});
  const BarRun early = run(with(newmark, {{"mode", "adaptive"}, {"trigger", "0.05"}}));
  const BarRun nmm = run(with(newmark, {{"mode", "nmm"}}));
  ASSERT_GT(early.adaptive.converted, early.n_elements / 2);
  const double d = history_difference(early, nmm, kMotion);
  std::printf("Newmark: early conversion vs NMM: %.3g, %ld elements in %ld events\n", d, early.adaptive.converted,
              early.adaptive.events);
  EXPECT_LT(d, 1e-10);
}

TEST(Adaptive, BreaksAtTheSameLoadAlongTheSamePathAsTheZoneDrawnInAdvance) {
  const BarRun drawn = run({{"mode", "pnmm"}});
  const BarRun adaptive = run({{"mode", "adaptive"}});
  ASSERT_GT(drawn.first_break_time, 0);
  ASSERT_GT(adaptive.first_break_time, 0);
  const double load = adaptive.peak_axial / drawn.peak_axial - 1;
  const double time = adaptive.first_break_time / drawn.first_break_time - 1;
  const double work = static_cast<double>(adaptive.particle_steps) / static_cast<double>(drawn.particle_steps);
  std::printf("peak axial stress %.6g Pa (drawn %.6g Pa, %+.2g); first break at %.6g s (%+.2g); %zu broken links "
              "(drawn %zu); %ld of %d elements converted; particle-steps %.3f of the drawn zone's, wall time %.3f\n",
              adaptive.peak_axial, drawn.peak_axial, load, adaptive.first_break_time, time,
              adaptive.broken_midpoints.size(), drawn.broken_midpoints.size(), adaptive.adaptive.converted,
              static_cast<int>(adaptive.n_elements), work, adaptive.wall_s / drawn.wall_s);
  // The weak band's tension: σt = 5 MPa (the principal criterion breaks at σt).
  EXPECT_NEAR(drawn.peak_axial, 5e6, 0.03 * 5e6);
  EXPECT_LT(std::abs(load), 0.02);
  EXPECT_LT(std::abs(time), 0.02);
  // The same path: one mesh for both, so the same facets.
  ASSERT_EQ(adaptive.broken_midpoints.size(), drawn.broken_midpoints.size());
  for (size_t i = 0; i < drawn.broken_midpoints.size(); ++i)
    EXPECT_LT((adaptive.broken_midpoints[i] - drawn.broken_midpoints[i]).norm(), 1e-9) << i;
  EXPECT_LT(work, 0.5) << "the particles of the elements that never came near failure are never stepped";
  // The .vtu marks them: converted_at on the cells of converted elements (one per
  // particle: a PNMM element is drawn as its particles), all of them PNMM.
  EXPECT_TRUE(adaptive.frame_has_converted_at);
  EXPECT_FALSE(drawn.frame_has_converted_at) << "written only with a zone.adaptive";
  EXPECT_EQ(adaptive.frame_converted, adaptive.adaptive.particles_added);
  EXPECT_EQ(adaptive.frame_converted_not_pnmm, 0);
  EXPECT_LT(std::abs(adaptive.closing), 0.01 * adaptive.largest);
}

TEST(Adaptive, WithWeibullHeterogeneityTheWaitingModelIsTheDrawnModelsElasticTwin) {
  // A waiting element takes its particles' mean stiffness D̄ from the build on, as the
  // element of a zone drawn in advance has it, so with Weibull moduli (m = 6: a particle's
  // E spreads by 20 %) the adaptive bar moves as the drawn one until the first link breaks
  // (1e-10 of each history's range, the elastic equality's bound; measured 3e-15), breaks
  // at the same step, and no conversion changes the stored energy. (With the material's D instead, the
  // runs parted from the first step: the first break came 1.6 % late, the peak axial
  // stress 3.5 % low.) After the first break they part: a link between a converted and a
  // waiting element exists in the adaptive bar only once both have converted. The peak
  // (at the probe, after the first break: measured −1.8 %) is bounded by the 2 %.
  const BarRun drawn = run({{"mode", "pnmm"}, {"weibull", "6"}});
  const BarRun adaptive = run({{"mode", "adaptive"}, {"weibull", "6"}});
  ASSERT_GT(drawn.first_break_time, 0);
  ASSERT_GT(adaptive.adaptive.converted, 0);
  ASSERT_EQ(adaptive.rows.size(), drawn.rows.size());
  // The steps before the first break in either run (column "broken").
  const size_t broken = std::find(drawn.names.begin(), drawn.names.end(), "broken") - drawn.names.begin();
  ASSERT_LT(broken, drawn.names.size());
  size_t intact = 0;
  while (intact < drawn.rows.size() && drawn.rows[intact][broken] == 0 && adaptive.rows[intact][broken] == 0) ++intact;
  ASSERT_GT(intact, 10U);
  BarRun a = adaptive, d = drawn;
  a.rows.resize(intact), d.rows.resize(intact);
  // The motion (the band's stress probe reads a particle's own stress in the drawn bar and
  // the element's mean in a waiting element: they differ by the particle's (D_p − D̄) ε
  // until the element converts, 10 % of the probe's range here).
  const double before = history_difference(a, d, {"ux_mid", "vy_mid", "Ek"});
  const double change = adaptive.adaptive.stiffness_energy_change;
  std::printf("Weibull m = 6: %.3g of each history's range over the %zu steps before the first break; first break "
              "%.6g s (drawn %.6g s), peak %.6g Pa (drawn %.6g Pa), broken %zu (drawn %zu), %ld elements converted, "
              "stiffness energy change %.3g J (largest budget term %.3g J)\n",
              before, intact, adaptive.first_break_time, drawn.first_break_time, adaptive.peak_axial, drawn.peak_axial,
              adaptive.broken_midpoints.size(), drawn.broken_midpoints.size(), adaptive.adaptive.converted, change,
              adaptive.largest);
  EXPECT_LT(before, 1e-10);
  EXPECT_EQ(adaptive.first_break_time, drawn.first_break_time) << "the first break at the same step";
  EXPECT_LT(std::abs(change), 1e-12 * adaptive.largest) << "a conversion stores no energy";
  EXPECT_LT(std::abs(adaptive.peak_axial / drawn.peak_axial - 1), 0.02);
  EXPECT_LT(std::abs(adaptive.closing), 0.01 * adaptive.largest);
  EXPECT_LT(std::abs(drawn.closing), 0.01 * drawn.largest);
}

TEST(Adaptive, WallsPushOnTheSameParticlesAsWithTheZoneDrawnInAdvance) {
  // examples/brazilian_disc in its elastic start (0.2 ms, explicit): walls push on
  // particles only, so the adaptive disc's elements within a particle size of the platens
  // carry particles from the start, and until the first element converts the wall forces
  // equal the all-PNMM disc's to rounding (1e-10; measured 8e-15).
  //
  // After elements next to the platens convert (the wall rule, at 0.11 ms) the forces
  // part by 4e-9 to 9e-9 of their range (with and without friction, with the trigger
  // off): the conversion step re-evaluates the forces and adds particles to the contact
  // sums, a rounding difference, and the contacts' normal dashpots, which act on closed
  // points only, switch on or off at a platen point whose gap is zero to rounding: the
  // switch turns a rounding difference into a 1e-8 one. Without
  // them (-D contact_damping=0) and with one step for every dof (-D subcycle=0) the runs
  // stay equal to 1e-10 throughout (measured 2e-14). Subcycled, they differ by the
  // subcycling's own error (3.5e-9 of the range): its fine region holds the dofs of every
  // contact point within the search margin, and the drawn disc's particles near the
  // platens have such (open) points before the adaptive disc's elements there convert,
  // so the two runs integrate a few dofs at different steps for a while. With dashpots
  // and subcycling (the defaults) the bound after the first conversion (1e-6) guards
  // against growth.
  const std::string disc = std::string(NMMKIT_SOURCE_DIR) + "/examples/brazilian_disc/deck.lua";
  struct Run {
    std::vector<double> force;
    std::vector<long> converted;
    long waiting = 0, particles = 0;
  };
  auto run_disc = [&](const char* adaptive, const char* contact_damping = nullptr) {
    Run r;
    Params params = {{"adaptive", adaptive}, {"scheme", "explicit"}, {"time", "2e-4"}};
    if (contact_damping) params["contact_damping"] = contact_damping, params["subcycle"] = "0";
    auto solved = run_deck_stages(disc, params, true,
                             [&r](const Solved& s) {
                               for (const auto& p : s.model->probes)
                                 if (p.name == "F_top") r.force.push_back(s.stepper->probe(p));
                               r.converted.push_back(s.model->pnmm.adaptive.converted);
                             });
    r.waiting = static_cast<long>(solved.model->pnmm.adaptive.waiting.size());
    r.particles = solved.model->pnmm.particles.size();
    return r;
  };
  const Run drawn = run_disc("0");
  const Run adaptive = run_disc("1");
  EXPECT_EQ(drawn.waiting, 0);
  EXPECT_GT(adaptive.waiting, 0);
  EXPECT_GT(adaptive.particles, 0) << "the elements at the platens carry particles from the start";
  EXPECT_LT(adaptive.particles, drawn.particles / 2);
  ASSERT_EQ(drawn.force.size(), adaptive.force.size());
  double range = 0, before = 0, after = 0;
  size_t first = drawn.force.size();
  for (size_t i = 0; i < drawn.force.size(); ++i) {
    range = std::max(range, std::abs(drawn.force[i]));
    if (first == drawn.force.size() && adaptive.converted[i] > 0) first = i;
    double& worst = i < first ? before : after;
    worst = std::max(worst, std::abs(adaptive.force[i] - drawn.force[i]));
  }
  ASSERT_GT(range, 0) << "the platens must load the disc";
  ASSERT_GT(first, 10u) << "the comparison before the first conversion must cover some steps";
  std::printf("disc to 0.2 ms: wall force differs by %.3g of its range before the first conversion (step %zu), "
              "%.3g after (%ld and %ld particles)\n",
              before / range, first, after / range, adaptive.particles, drawn.particles);
  EXPECT_LT(before / range, 1e-10);
  EXPECT_LT(after / range, 1e-6);

  const Run drawn_undamped = run_disc("0", "0");
  const Run adaptive_undamped = run_disc("1", "0");
  ASSERT_EQ(drawn_undamped.force.size(), adaptive_undamped.force.size());
  ASSERT_GT(adaptive_undamped.converted.back(), 0) << "elements must convert for the comparison to mean anything";
  double undamped = 0;
  for (size_t i = 0; i < drawn_undamped.force.size(); ++i)
    undamped = std::max(undamped, std::abs(adaptive_undamped.force[i] - drawn_undamped.force[i]));
  std::printf("without contact dashpots: %.3g of the range, %ld elements converted\n", undamped / range,
              adaptive_undamped.converted.back());
  EXPECT_LT(undamped / range, 1e-10);
}

long count_warnings(const BarRun& r, const std::string& part) {
  return std::count_if(r.log.lines.begin(), r.log.lines.end(), [&](const auto& l) {
    return l.first == LogLevel::Warn && l.second.find(part) != std::string::npos;
  });
}

TEST(Adaptive, ACrackStopsAtAnNmmEdgeWithOneLineOrRunsOnIntoAnAdaptiveRange) {
  // The particle zone is the lower 60 % of the bar; the crack across the weak band
  // reaches the upper part.
  const BarRun drawn = run({{"mode", "pnmm"}, {"zone", "part"}});
  EXPECT_EQ(count_warnings(drawn, "a crack reached NMM element"), 1);
  EXPECT_EQ(count_warnings(drawn, "widen the zone.method at line 36"), 1);
  EXPECT_GT(drawn.adaptive.crack_stops, 0);
  const BarRun adaptive = run({{"mode", "adaptive"}, {"zone", "part"}});
  EXPECT_EQ(count_warnings(adaptive, "widen the zone.adaptive at line 37"), 1);
  EXPECT_GT(adaptive.adaptive.crack_stops, 0);
  // The upper part adaptive too: the crack converts it and nothing stops it; the result
  // is the whole bar's adaptive run.
  const BarRun on = run({{"mode", "adaptive"}, {"zone", "part"}, {"rest", "adaptive"}});
  const BarRun whole = run({{"mode", "adaptive"}});
  EXPECT_EQ(count_warnings(on, "a crack reached NMM element"), 0);
  EXPECT_EQ(on.adaptive.crack_stops, 0);
  EXPECT_EQ(on.broken_midpoints.size(), whole.broken_midpoints.size());
  EXPECT_LT(history_difference(on, whole, kMotion), 1e-10);
  // Stopped or not, every step was recorded.
  EXPECT_EQ(drawn.rows.size(), on.rows.size());
}

}  // namespace
}  // namespace nmmkit::testing
