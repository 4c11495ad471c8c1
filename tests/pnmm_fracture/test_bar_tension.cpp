// Tension of a PNMM bar (issue 4). Under a uniform uniaxial stress σ every link carries
// σn = σ n_x² and τ = σ |n_x n_y| on its facet (normal n), so the first link fails when
//   σ = σ* = min over links of min( σt f / n_x²,  c f / (|n_x n_y| + n_x² tan φ) ),
// f the JHB rate factor: the closed form the run is checked against. σ* is above σt by
// the lattice factor 1 / n_x² of the best-aligned facet in the weak band: facets are
// particle-mesh edges, and the CGAL mesh of this bar has none normal to the load (the
// test prints the factor; here about 1.19). Link strength and rate law are what is
// verified; the macroscopic strength of a lattice of facets is not σt itself.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <string>

#include "coupling/fracture.hpp"
#include "coupling/model.hpp"
#include "coupling/stepper.hpp"
#include "io/deck.hpp"

namespace nmmkit::testing {
namespace {

using Params = std::map<std::string, std::string>;

struct BarRun {
  std::unique_ptr<coupling::Scene> scene;
  std::unique_ptr<coupling::Model> model;
  std::unique_ptr<coupling::Stepper> stepper;
  double first_break_stress = 0, first_break_time = -1;
  double predicted = 0;  // σ* with f = 1
};

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

struct StopRun {};  // thrown by the observer to end a run at its first failure

/// Runs the bar (to its end, or to the first broken link if `stop_at_failure`).
BarRun run_bar(const Params& params, bool stop_at_failure = false) {
  BarRun r;
  r.scene = std::make_unique<coupling::Scene>(
      io::load_deck(std::string(NMMKIT_SOURCE_DIR) + "/tests/pnmm_fracture/decks/bar.lua", params, {}));
  r.model = coupling::build_model(*r.scene, {});
  r.stepper = std::make_unique<coupling::Stepper>(*r.model, Logger{});
  const auto& z = r.model->pnmm;
  r.predicted = 1e300;
  for (Id l = 0; l < z.links.size(); ++l) {
    const Vec2 n = z.links.normal[l];
    const auto& s = z.link_strength[l];
    const double nx2 = n.x() * n.x(), nxy = std::abs(n.x() * n.y());
    if (nx2 > 0) r.predicted = std::min(r.predicted, s.tensile / nx2);
    if (nxy + nx2 * s.tan_friction > 0) r.predicted = std::min(r.predicted, s.cohesion / (nxy + nx2 * s.tan_friction));
  }
  const auto& probes = r.model->probes;
  try {
    r.stepper->dynamic_stage(r.scene->stages.at(0), [&](const coupling::StepInfo& info) {
      if (r.first_break_time >= 0) return;
      if (r.stepper->probe(probes[1]) > 0) {
        r.first_break_time = info.time;
        r.first_break_stress = r.stepper->probe(probes[0]);
        if (stop_at_failure) throw StopRun{};
      }
    });
  } catch (const StopRun&) {
  }
  return r;
}

// Quasi-static: ε̇ = 0.01/s, the failure time 0.02 s is 100 wave transits (L/c = 2e-4 s);
// dt = 2e-5 s. The stress at the step the first link fails is σ* plus at most one load
// step (E ε̇ dt = 12 kPa, 0.1 %) and the Newmark overshoot of a ramp start (ρ c v / σ*,
// 0.1 %): 2 % is ample and still excludes any other facet orientation or strength
// (measured: 13.908 MPa vs σ* = 13.906 MPa).
TEST(PnmmBarTension, FirstFailureIsTheWeakestFacetsStrengthAndTheCrackCrossesTheBand) {
  BarRun r = run_bar({});
  ASSERT_GT(r.first_break_time, 0) << "no link broke";
  const double sigma_t = 10e6;
  std::printf("first failure at sigma = %s MPa, predicted %s MPa (lattice factor %s of sigma_t)\n",
              fmt(r.first_break_stress / 1e6).c_str(), fmt(r.predicted / 1e6).c_str(),
              fmt(r.predicted / sigma_t).c_str());
  EXPECT_NEAR(r.first_break_stress / r.predicted, 1.0, 0.02);
  coupling::refresh_blocks(*r.model);
  const auto& z = r.model->pnmm;
  // The crack: links that broke before a wave from the band (x >= 0.45 - hp) reaches a
  // support (0.4 m at c = 4760 m/s: 84 µs) all lie in the weak band (facet midpoint, one
  // particle of slack), and they cross the bar (at least one per particle row of its
  // 0.2 m height). Later, the released elastic waves ring at the penalty supports and
  // break links there too (counted, not checked: a dynamic effect, not the crack).
  const double hp = 0.05, c = std::sqrt(60e9 / 2650);
  const double window = r.first_break_time + 0.4 / c;
  long crack = 0, later = 0;
  for (Id l = 0; l < z.links.size(); ++l) {
    if (z.links.intact(l)) continue;
    if (z.links.failure_time[l] > window) {
      ++later;
      continue;
    }
    ++crack;
    const double x = 0.5 * (z.links.p[l] + z.links.q[l]).x();
    EXPECT_GT(x, 0.45 - hp) << l;
    EXPECT_LT(x, 0.55 + hp) << l;
    EXPECT_EQ(z.links.state[l], pnmm::LinkState::Tension) << l;
  }
  std::printf("crack links %ld, later links %ld, blocks %d\n", crack, later, static_cast<int>(z.n_blocks));
  EXPECT_GE(crack, static_cast<long>(0.2 / hp));
  EXPECT_GE(z.n_blocks, 2);
  EXPECT_GT(z.splits_covers, 0);
  EXPECT_FALSE(z.crack_reached_zone_boundary);  // the whole bar is PNMM
}

// Rate effect: strain rates 10, 100 and 1000 times ε̇₀ = 1e-5 /s raise every link's
// strength by f = 1 + C ln(ε̇/ε̇₀) (C = 0.05: 1.115, 1.230, 1.345); the first failure stress
// relative to a rate below ε̇₀ (f = 1) must follow f within 5 %. Each run takes 400 steps
// to failure, quasi-static (Δt at or above the wave transit). The law uses the facet's
// normal strain rate n·ε̇·n = n_x² ε̇ (0.72 ε̇ on this lattice's best facet), so the
// measured ratios sit C ln(0.72) = 1.6 % below f: measured -1.3 % at all three rates.
//
// Both tests run Newmark with numerical damping (γ = 0.6, β = 0.3025, deck default):
// with average acceleration the stiff penalty supports ring undamped after any jolt
// (the start of loading, a crack opening) and break links next to them early (at
// 1000 ε̇₀ the first failure came at 0.75 f).
TEST(PnmmBarTension, StrengthFollowsTheJhbRateLaw) {
  const double C = 0.05, ref = 1e-5, E = 60e9;
  auto at_rate = [&](double rate, double factor) {
    const double t_fail = 1.4e6 * 1.25 * 10 * factor / (E * rate);  // past σ* ≈ 1.2 σt
    Params p{{"rate", fmt(rate)}, {"C", fmt(C)}, {"ref", fmt(ref)}, {"T", fmt(t_fail)},
             {"dt", fmt(t_fail / 400)}};
    BarRun r = run_bar(p, true);
    EXPECT_GT(r.first_break_time, 0) << "rate " << rate;
    return r.first_break_stress;
  };
  const double base = at_rate(0.5 * ref, 1.0);
  ASSERT_GT(base, 0);
  for (const double ratio : {10.0, 100.0, 1000.0}) {
    const double f = 1 + C * std::log(ratio);
    const double s = at_rate(ratio * ref, f);
    std::printf("rate %g x ref: strength ratio %s, 1 + C ln = %s\n", ratio, fmt(s / base).c_str(), fmt(f).c_str());
    EXPECT_NEAR(s / base / f, 1.0, 0.05) << "rate ratio " << ratio;
  }
}

}  // namespace
}  // namespace nmmkit::testing
