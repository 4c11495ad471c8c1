// Brazilian disc (issue 4): examples/brazilian_disc/deck.lua, a granite disc of diameter
// D = 0.1 m (σt = 10 MPa, plane stress, t = 1 m) squeezed between a fixed and a moving
// rigid wall through two loading flats (half-angle 11.25°), run through its failure.
//
// Elastic theory (Hondros): the loaded diameter carries a uniform tension 2P/(πDt), so the
// disc splits along it at P = πDtσt/2 = 1570.8 kN/m, the first links near the centre.
// Checked here on the example's own run (to 1.76 ms, 35 µs after the peak; the numbers
// measured are in the README):
//   - the peak force of the fixed wall is within 15 % of πDtσt/2 (the bound;
//     the flattened disc's own value, πDtσt/(2k) with Wang's k = 0.950, is 5 % above it,
//     and the particle mesh's centre stress is a few % low, README);
//   - the disc splits: the wall force falls below half its peak;
//   - the first link to break away from the flats (more than 3 particle sizes from
//     either) lies within R/4 of the centre, in tension. Before it, a few links fail at a
//     flat's corner, where the rigid flat's edge concentrates the contact stress (an
//     elastic punch has a singular edge stress), and stop there: they are counted and
//     must all lie within 2 particle sizes of a corner;
//   - the main crack runs along the loaded diameter: the first 100 links to break from
//     that centre link on lie on average within R/10 of the diameter and span at least
//     0.35 D of its height (measured 2.6 mm and 0.45 D; a crack across the load would
//     give |x| ~ R/2, damage that stays at the centre a span of a few particles).
// Two runs: the example as it is (Newmark with cushioned platens, kn = E / hp), and the
// explicit scheme with the library's defaults (kn = 10 E / hp), which also closes its
// energy budget. The Newmark run needs the step cuts of the Newmark stepper
// (contact.params max_step_halvings): accepted unsettled, the steps after the first
// failures blew up within three steps (README, "Solver problems").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "coupling/model.hpp"
#include "coupling/stepper.hpp"
#include "io/deck.hpp"

namespace nmmkit::testing {
namespace {

constexpr double kPi = 3.14159265358979323846;

const coupling::HistoryProbe& probe_named(const coupling::Model& m, const std::string& name) {
  for (const auto& p : m.probes)
    if (p.name == name) return p;
  throw std::runtime_error("no probe " + name);
}

/// Runs the example with `params` to its end and checks the split (above); `rep` gets the
/// last stage's report.
void check_split(const std::map<std::string, std::string>& params, coupling::StageReport& rep) {
  const auto scene = std::make_unique<coupling::Scene>(
      io::load_deck(std::string(NMMKIT_SOURCE_DIR) + "/examples/brazilian_disc/deck.lua", params, {}));
  const auto model = coupling::build_model(*scene, {});
  coupling::Stepper stepper(*model, Logger{});
  const auto& f_bottom = probe_named(*model, "F_bottom");
  double peak = 0, peak_time = 0, last = 0;
  for (const auto& stage : scene->stages)
    rep = stepper.dynamic_stage(stage, [&](const coupling::StepInfo& s) {
      last = stepper.probe(f_bottom);
      if (last > peak) peak = last, peak_time = s.time;
    });

  const double D = 0.1, R = D / 2, st = 10e6, t = 1.0;
  const double p_bd = kPi * D * t * st / 2;
  const auto& z = model->pnmm;
  const double hp = z.particle_size;
  // The flats: chords at y0 and y1 = D - y0, half-angle 2 * 360° / 64.
  const double alpha = 2 * kPi * 2 / 64, y0 = R - R * std::cos(alpha), y1 = D - y0, half = R * std::sin(alpha);
  std::vector<Id> broken;
  for (Id l = 0; l < z.links.size(); ++l)
    if (!z.links.intact(l)) broken.push_back(l);
  std::stable_sort(broken.begin(), broken.end(),
                   [&](Id a, Id b) { return z.links.failure_time[a] < z.links.failure_time[b]; });
  auto mid = [&](Id l) { return Vec2(0.5 * (z.links.p[l] + z.links.q[l])); };
  auto near_flat = [&](const Vec2& x) { return x.y() < y0 + 3 * hp || x.y() > y1 - 3 * hp; };
  auto corner_distance = [&](const Vec2& x) {
    double d = 1e300;
    for (const Vec2& c : {Vec2(-half, y0), Vec2(half, y0), Vec2(-half, y1), Vec2(half, y1)}) d = std::min(d, (x - c).norm());
    return d;
  };
  ASSERT_GT(broken.size(), 100u) << "the disc did not crack";
  size_t first_centre = broken.size();
  double corner_max = 0;
  for (size_t i = 0; i < broken.size(); ++i) {
    if (!near_flat(mid(broken[i]))) {
      first_centre = i;
      break;
    }
    corner_max = std::max(corner_max, corner_distance(mid(broken[i])));
  }
  ASSERT_LT(first_centre + 100, broken.size()) << "no main crack away from the flats";
  const Id c = broken[first_centre];
  const Vec2 xc = mid(c);
  double sum_x = 0, y_lo = 1e300, y_hi = -1e300;
  for (size_t i = first_centre; i < first_centre + 100; ++i) {
    const Vec2 x = mid(broken[i]);
    sum_x += std::abs(x.x());
    y_lo = std::min(y_lo, x.y());
    y_hi = std::max(y_hi, x.y());
  }
  std::printf("disc: peak %.1f kN/m = %.3f x pi D t st / 2 at %.0f us, end %.1f kN/m; %zu links failed at the flat "
              "corners first (within %.1f mm of one); first centre link at %.0f us, %.1f mm from the centre; the "
              "next 100: mean |x| %.1f mm, y %.1f .. %.1f mm; %ld cuts, %ld sub-steps, smallest %.3g s\n",
              peak / 1e3, peak / p_bd, peak_time * 1e6, last / 1e3, first_centre, corner_max * 1e3,
              z.links.failure_time[c] * 1e6, (xc - Vec2(0, R)).norm() * 1e3, sum_x / 100 * 1e3, y_lo * 1e3,
              y_hi * 1e3, rep.step_cuts, rep.substeps, rep.min_substep);
  ::testing::Test::RecordProperty("peak_over_p_bd", std::to_string(peak / p_bd));
  EXPECT_NEAR(peak / p_bd, 1.0, 0.15);
  EXPECT_LT(last, 0.5 * peak);
  EXPECT_LT(corner_max, 2 * hp);
  EXPECT_LT((xc - Vec2(0, R)).norm(), R / 4);
  EXPECT_EQ(z.links.state[c], pnmm::LinkState::Tension);
  EXPECT_LT(sum_x / 100, R / 10);
  EXPECT_GT(y_hi - y_lo, 0.35 * D);
}

TEST(BrazilianDisc, SplitsAlongTheLoadedDiameterNearTheHondrosLoad) {
  coupling::StageReport rep;
  check_split({}, rep);  // the example as it is (Newmark, cushioned platens; to 1.76 ms)
}

// The explicit scheme with the library's contact defaults (kn = 10 E / hp, the contact
// dashpot): the same checks, and the stage's energy budget closes within 1 % of its
// largest term through the split (measured 0.55 %; the shear springs of contact points
// that open are not counted, docs/deck.md "Energy budget").
TEST(BrazilianDisc, ExplicitWithTheDefaultContactStiffnessSplitsAndClosesItsBudget) {
  coupling::StageReport rep;
  check_split({{"scheme", "explicit"}}, rep);
  const auto& b = rep.budget;
  const double largest = std::max({b.external, b.kinetic, std::abs(b.internal), b.contact, b.fixity, b.friction,
                                   b.contact_dashpots, b.damping, b.radiated});
  std::printf("disc explicit: closing error %.3g J of %.4g J (%.2f %%); %ld sub-steps, smallest %.3g s\n", b.closing,
              largest, 100 * std::abs(b.closing) / largest, rep.explicit_substeps, rep.min_explicit_substep);
  EXPECT_EQ(rep.scheme, "explicit");
  EXPECT_LT(std::abs(b.closing), 0.01 * largest);
}

}  // namespace
}  // namespace nmmkit::testing
