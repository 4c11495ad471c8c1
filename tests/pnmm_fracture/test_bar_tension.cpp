// Tension of a PNMM bar (issue 4): a 1 m × 0.2 m bar, ν = 0, pulled at a constant rate,
// with a band 0.45 < x < 0.55 of tensile strength σt = 10 MPa in a 14 MPa bar.
//
// Default (principal) criterion: a link fails when its principal stress σ1 = σ reaches
// σt f, f = 1 + C ln(ε̇/ε̇₀), whatever its facet's direction, so the bar must break at σt
// and the band's links must be the crack.
//
// Facet criterion (criterion = "facet"): every link carries σn = σ n_x² and
// τ = σ |n_x n_y| on its facet (normal n), so the first link fails when
//   σ = σ* = min over links of min( σt f / n_x²,  c f / (|n_x n_y| + n_x² tan φ) ):
// the closed form that run is checked against. σ* is above σt by the lattice factor
// 1 / n_x² of the best-aligned facet in the band: the CGAL mesh of this bar has no facet
// normal to the load (the test prints the factor, about 1.39), which is why the principal
// criterion is the default.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <string>

#include "coupling/fracture.hpp"
#include "common/input_error.hpp"
#include "common/parallel.hpp"
#include "coupling/model.hpp"
#include "coupling/stepper.hpp"
#include "io/deck.hpp"
#include "io/model_frame.hpp"

namespace nmmkit::testing {
namespace {

using Params = std::map<std::string, std::string>;

struct BarRun {
  std::unique_ptr<coupling::Scene> scene;
  std::unique_ptr<coupling::Model> model;
  std::unique_ptr<coupling::Stepper> stepper;
  double first_break_stress = 0, first_break_time = -1;
  double peak_stress = 0;     // the largest σxx at the probe (Pa) up to the separation
  double separated_time = -1;  // the first step with two blocks
  double predicted = 0;        // facet criterion: σ* with f = 1
};

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

struct StopRun {};  // thrown by the observer to end a run at its first failure

/// Runs the bar (to its end, to the first broken link if `stop_at_failure`, or to
/// `stop_after` seconds past the first broken link if that is positive).
BarRun run_bar(const Params& params, bool stop_at_failure = false, double stop_after = 0) {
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
      // The load the bar carries: after it separates, the released halves ring between
      // about ±σt and their crack faces collide (measured up to 10.25 MPa 0.4 ms later),
      // which is no strength.
      if (r.separated_time < 0) r.peak_stress = std::max(r.peak_stress, r.stepper->probe(probes[0]));
      if (r.separated_time < 0 && r.model->pnmm.splits_covers > 0) {
        coupling::refresh_blocks(*r.model);
        if (r.model->pnmm.n_blocks >= 2) r.separated_time = info.time;
      }
      if (r.first_break_time >= 0) {
        if (stop_after > 0 && info.time > r.first_break_time + stop_after) throw StopRun{};
        return;
      }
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

/// The crack: links that broke before a wave from the band (x >= 0.45 - hp) reaches a
/// support (0.4 m at c = 4760 m/s: 84 µs) all lie in the weak band (facet midpoint, one
/// particle of slack), all in tension, and they cross the bar (at least one per particle
/// row of its 0.2 m height); the bar separates. Later, the released elastic waves ring at
/// the penalty supports and break links there too (counted, not checked: a dynamic
/// effect, not the crack).
void expect_crack_across_the_band(BarRun& r) {
  coupling::refresh_blocks(*r.model);
  const auto& z = r.model->pnmm;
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

// Quasi-static: ε̇ = 0.01/s, failure at 0.017-0.023 s is 85-115 wave transits
// (L/c = 2e-4 s); dt = 2e-5 s. The stress at the step a link fails is its limit plus at
// most one load step (E ε̇ dt = 12 kPa, 0.1 %) and the Newmark overshoot of a ramp start
// (ρ c v / σ, 0.1 %): 2 % is ample and still excludes any other facet orientation or
// strength.
//
// Principal criterion: the first failure, the peak stress and the stress when the bar
// separates are all σt (measured: 10.01 MPa); the facets that break are the band's, so
// the crack is normal to the load.
TEST(PnmmBarTension, BreaksAtTheTensileStrengthWithTheCrackAcrossTheBand) {
  BarRun r = run_bar({});
  ASSERT_GT(r.first_break_time, 0) << "no link broke";
  ASSERT_GT(r.separated_time, 0) << "the bar did not separate";
  const double sigma_t = 10e6;
  std::printf("first failure at %s MPa, peak %s MPa, separated at t = %s s (first failure at %s s)\n",
              fmt(r.first_break_stress / 1e6).c_str(), fmt(r.peak_stress / 1e6).c_str(),
              fmt(r.separated_time).c_str(), fmt(r.first_break_time).c_str());
  EXPECT_NEAR(r.first_break_stress / sigma_t, 1.0, 0.02);
  EXPECT_NEAR(r.peak_stress / sigma_t, 1.0, 0.02);
  // It separates within a few steps of the first failure (a quasi-static cascade at one
  // load), not after the load has risen: 0.02 σt of load is 17 steps.
  EXPECT_LT(r.separated_time - r.first_break_time, 17 * 2e-5);
  expect_crack_across_the_band(r);
}

// The same bar with the explicit scheme's defaults (dt omitted: 0.9 of the critical step,
// contact damping 0.1, fracture_damping 0.15, no Rayleigh damping), run to 0.5 ms past
// the first failure: the crack window and the separation. Quasi-static at this rate (the
// ringing of the start, ρ c v = 0.13 MPa, is 1.3 % of σt: hence 2 %). Measured: first
// failure and peak 10.015 MPa, separated in the same output step, 11 crack links, no
// later ones, 2 blocks. (Without fracture_damping the release waves' overshoot, where
// the stress at the pulled end jumps from −σt to +σt 0.32 ms after the crack, broke
// about 260 links among the small particles there.)
TEST(PnmmBarTension, ExplicitDefaultsBreakAtTheTensileStrengthAcrossTheBand) {
  BarRun r = run_bar({{"scheme", "explicit"}}, false, 5e-4);
  ASSERT_GT(r.first_break_time, 0) << "no link broke";
  ASSERT_GT(r.separated_time, 0) << "the bar did not separate";
  const double sigma_t = 10e6;
  std::printf("explicit: first failure at %s MPa, peak %s MPa, separated at t = %s s (first failure at %s s)\n",
              fmt(r.first_break_stress / 1e6).c_str(), fmt(r.peak_stress / 1e6).c_str(),
              fmt(r.separated_time).c_str(), fmt(r.first_break_time).c_str());
  EXPECT_NEAR(r.first_break_stress / sigma_t, 1.0, 0.02);
  EXPECT_NEAR(r.peak_stress / sigma_t, 1.0, 0.02);
  EXPECT_LT(r.separated_time - r.first_break_time, 17 * 2e-5);  // as the Newmark run
  expect_crack_across_the_band(r);
}

// Two PNMM zones of particle sizes h = 0.025 m (x < 0.5) and 2h (x > 0.5) meeting across
// the weak band, on 0.2 m covers: one particle mesh of both (a size field), so it
// conforms where they meet: the particles tile the bar (areas sum to 0.2 m² within
// 1e-12), every particle edge inside the bar is shared by exactly two particles and is
// one link, and each edge on the bar's outline is used once. The right half's particles
// are larger (measured 2.8 times the left's mean area; 4 for an ideal halving of the
// edge, less in the transition). On covers about the particle size (0.05 m) the element
// edges, all constraints, carry the fine size across the whole mesh (a Delaunay
// refinement cascade), so zones of different sizes need covers coarser than their
// particles (docs/deck.md). With the explicit defaults, to 0.5 ms past the first failure
// (as ExplicitDefaultsBreakAtTheTensileStrengthAcrossTheBand), the bar breaks at σt
// within 2 % (as with one size), across the band.
TEST(PnmmBarTension, TwoParticleSizesConformAndBreakAtTheTensileStrength) {
  BarRun r = run_bar({{"h", "0.2"}, {"hp", "0.025"}, {"hp2", "0.05"}, {"scheme", "explicit"}}, false, 5e-4);
  const auto& z = r.model->pnmm;
  double area = 0, left = 0, right = 0;
  long n_left = 0, n_right = 0;
  std::map<std::pair<Id, Id>, int> edges;
  for (Id p = 0; p < z.particles.size(); ++p) {
    area += z.particles.area[p];
    (z.particles.centroid[p].x() < 0.5 ? left : right) += z.particles.area[p];
    ++(z.particles.centroid[p].x() < 0.5 ? n_left : n_right);
    const auto& n = z.particles.nodes[p];
    for (int k = 0; k < 3; ++k) ++edges[{std::min(n[k], n[(k + 1) % 3]), std::max(n[k], n[(k + 1) % 3])}];
  }
  long interior = 0;
  for (const auto& [e, count] : edges) {
    ASSERT_LE(count, 2);
    if (count == 2) {
      ++interior;
      continue;
    }
    // An edge used once lies on the bar's outline.
    const Vec2 a = z.particles.vertices[e.first], b = z.particles.vertices[e.second];
    const bool on_outline = (std::abs(a.x()) < 1e-12 && std::abs(b.x()) < 1e-12) ||
                            (std::abs(a.x() - 1) < 1e-12 && std::abs(b.x() - 1) < 1e-12) ||
                            (std::abs(a.y()) < 1e-12 && std::abs(b.y()) < 1e-12) ||
                            (std::abs(a.y() - 0.2) < 1e-12 && std::abs(b.y() - 0.2) < 1e-12);
    EXPECT_TRUE(on_outline) << a.transpose() << " - " << b.transpose();
  }
  const double ratio = (right / n_right) / (left / n_left);
  std::printf("two sizes: %d particles, area %.15g m², mean area right / left %.3g, %ld interior edges, %d links\n",
              static_cast<int>(z.particles.size()), area, ratio, interior, static_cast<int>(z.links.size()));
  EXPECT_NEAR(area, 0.2, 0.2 * 1e-12);
  EXPECT_EQ(interior, static_cast<long>(z.links.size()));
  EXPECT_GT(ratio, 2.0);
  EXPECT_LT(ratio, 5.0);
  ASSERT_GT(r.first_break_time, 0) << "no link broke";
  ASSERT_GT(r.separated_time, 0) << "the bar did not separate";
  std::printf("two sizes: first failure at %s MPa, peak %s MPa\n", fmt(r.first_break_stress / 1e6).c_str(),
              fmt(r.peak_stress / 1e6).c_str());
  EXPECT_NEAR(r.first_break_stress / 10e6, 1.0, 0.02);
  EXPECT_NEAR(r.peak_stress / 10e6, 1.0, 0.02);
  expect_crack_across_the_band(r);
}

// Facet criterion: the first failure is the closed form σ* (measured 13.908 MPa vs
// σ* = 13.906 MPa, 1.39 σt on this mesh).
TEST(PnmmBarTension, FacetCriterionFailsAtTheWeakestFacetsStrengthAndTheCrackCrossesTheBand) {
  BarRun r = run_bar({{"criterion", "facet"}});
  ASSERT_GT(r.first_break_time, 0) << "no link broke";
  const double sigma_t = 10e6;
  std::printf("first failure at sigma = %s MPa, predicted %s MPa (lattice factor %s of sigma_t)\n",
              fmt(r.first_break_stress / 1e6).c_str(), fmt(r.predicted / 1e6).c_str(),
              fmt(r.predicted / sigma_t).c_str());
  EXPECT_NEAR(r.first_break_stress / r.predicted, 1.0, 0.02);
  expect_crack_across_the_band(r);
}

// Rate effect: strain rates 10, 100 and 1000 times ε̇₀ = 1e-5 /s raise every link's
// strength by f = 1 + C ln(ε̇/ε̇₀) (C = 0.05: 1.115, 1.230, 1.345); the first failure stress
// relative to a rate below ε̇₀ (f = 1) must follow f within 5 %. Each run takes 400 steps
// to failure, quasi-static (Δt at or above the wave transit). The principal criterion
// uses the strain rate along σ1, here ε̇ itself (ν = 0): measured -0.19 %, -0.19 %,
// 0.00 % at 10, 100, 1000 ε̇₀ (one load step is 0.25 %). (The facet criterion uses
// n·ε̇·n = n_x² ε̇, 0.72 ε̇ on this mesh's best facet: C ln 0.72 = -1.6 % below f.)
//
// Both tests run Newmark with numerical damping (γ = 0.6, β = 0.3025, deck default):
// with average acceleration the stiff penalty supports ring undamped after any jolt
// (the start of loading, a crack opening) and break links next to them early (at
// 1000 ε̇₀ the first failure came at 0.75 f).
TEST(PnmmBarTension, StrengthFollowsTheJhbRateLaw) {
  const double C = 0.05, ref = 1e-5, E = 60e9;
  auto at_rate = [&](double rate, double factor) {
    const double t_fail = 1.25 * 10e6 * factor / (E * rate);  // past σt f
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

// Threads do not change the result: the bar pulled fast (2 /s, explicit defaults)
// fragments within 0.15 ms (hundreds of broken links, hundreds of blocks, contacts
// active), and its histories and final state are the same bits with 1 and 2 threads.
TEST(PnmmBarTension, FragmentingRunIsBitIdenticalWithOneAndTwoThreads) {
  std::vector<std::vector<double>> rows[2];
  long broken[2] = {0, 0};
  Eigen::VectorXd d[2];
  const long parallel_min_before = parallel_min();
  set_parallel_min(1);  // every loop parallel, though the bar is small
  for (int k = 0; k < 2; ++k) {
    set_threads(k + 1);
    BarRun r;
    r.scene = std::make_unique<coupling::Scene>(io::load_deck(
        std::string(NMMKIT_SOURCE_DIR) + "/tests/pnmm_fracture/decks/bar.lua",
        {{"scheme", "explicit"}, {"rate", "2"}, {"T", "1.5e-4"}}, {}));
    r.model = coupling::build_model(*r.scene, {});
    r.stepper = std::make_unique<coupling::Stepper>(*r.model, Logger{});
    r.stepper->dynamic_stage(r.scene->stages.at(0), [&](const coupling::StepInfo&) {
      std::vector<double> row;
      for (const auto& p : r.model->probes) row.push_back(r.stepper->probe(p));
      rows[k].push_back(row);
    });
    broken[k] = static_cast<long>(r.model->pnmm.links.size() - r.model->pnmm.links.count(pnmm::LinkState::Intact));
    d[k] = r.model->displacement;
  }
  set_threads(max_threads());
  set_parallel_min(parallel_min_before);
  std::printf("broken links %ld and %ld\n", broken[0], broken[1]);
  EXPECT_GT(broken[0], 100);  // it does fragment
  EXPECT_EQ(broken[0], broken[1]);
  EXPECT_EQ(rows[0], rows[1]);  // exact equality of every history value
  ASSERT_EQ(d[0].size(), d[1].size());
  EXPECT_TRUE(d[0] == d[1]);
}

/// A bar pulled through the softening of its crack, with the history `stress` (a stress
/// component, sigma_t at failure) and `closing` (the budget's energy_error): the stress at
/// the first break, its peak, the time from which it stays below 2 % of sigma_t, and at
/// the end the fracture work, the broken facets' length and how much the closing error
/// moved after the first break.
struct Softening {
  double first_break_stress = 0, peak = 0, free_since = -1;
  double fracture_work = 0, crack_length = 0, error_change = 0;
  long free_facets = 0;  // crack segments of the VTK frame whose softening is complete (1)
};
Softening run_softening(const std::string& deck, const Params& params, const std::string& stress,
                        const std::string& closing, double sigma_t) {
  const coupling::Scene scene = io::load_deck(std::string(NMMKIT_SOURCE_DIR) + deck, params, {});
  const auto model = coupling::build_model(scene, {});
  coupling::Stepper stepper(*model, Logger{});
  auto probe = [&](const std::string& name) {
    for (const auto& p : model->probes)
      if (p.name == name) return stepper.probe(p);
    ADD_FAILURE() << "no history " << name;
    return 0.0;
  };
  Softening r;
  double error_at_break = 0;
  stepper.dynamic_stage(scene.stages.at(0), [&](const coupling::StepInfo& info) {
    const double s = probe(stress);
    r.peak = std::max(r.peak, s);
    if (r.first_break_stress == 0 && model->pnmm.links.count(pnmm::LinkState::Intact) < model->pnmm.links.size()) {
      r.first_break_stress = s;
      error_at_break = probe(closing);
    }
    if (r.first_break_stress > 0 && std::abs(s) < 0.02 * sigma_t) {
      if (r.free_since < 0) r.free_since = info.time;
    } else {
      r.free_since = -1;
    }
  });
  r.fracture_work = probe("fracture_work");
  r.error_change = probe(closing) - error_at_break;
  r.crack_length = model->pnmm.links.broken_length();
  const io::CrackFrame cracks = io::crack_frame(*model, stepper.interface_states());
  for (const double s : cracks.softening) {
    EXPECT_GE(s, 0.0);
    EXPECT_LE(s, 1.0);
    r.free_facets += s == 1.0;
  }
  return r;
}

/// The closed forms of a bar of height H and thickness t: the first break at σt (2 %),
/// free from t_free on (3 %), the fracture work between G_f H t (a straight crack) and
/// G_f × the broken facets' area, a budget that closes through the softening (its error
/// moves by under 1 % of the fracture work).
void expect_softening(const Softening& r, double sigma_t, double t_free, double gf, double H, double t) {
  const double section = H * t;
  std::printf("first break %.4g MPa, peak %.4g MPa, free from t = %.4g s (closed form %.4g s), fracture work %.4g J "
              "= %.4g G_f A (broken facets %.4g m), budget error change %.3g J\n",
              r.first_break_stress / 1e6, r.peak / 1e6, r.free_since, t_free, r.fracture_work,
              r.fracture_work / (gf * section), r.crack_length, r.error_change);
  EXPECT_NEAR(r.first_break_stress / sigma_t, 1.0, 0.02);
  ASSERT_GT(r.free_since, 0) << "the bar still carries stress at the end";
  EXPECT_NEAR(r.free_since / t_free, 1.0, 0.03);
  EXPECT_GE(r.fracture_work, gf * section);
  EXPECT_LE(r.fracture_work, gf * r.crack_length * t);
  EXPECT_LT(std::abs(r.error_change), 0.01 * r.fracture_work);
  // The separated crack is drawn free: at least one facet per 5 cm of the section.
  EXPECT_GE(r.free_facets, static_cast<long>(H / 0.05)) << "VTK cracks' softening";
  // Each facet holds at most σt along the jump, so the crack carries at most σt × the area
  // of its facets, and separating them takes G_f × that area: the peak's excess over σt
  // is bounded by the work's over G_f H t (measured 1.17 ≤ 1.19 and 1.25 ≤ 1.27; 5 % for
  // the probe's local stress and the ringing).
  EXPECT_LT(r.peak / sigma_t, 1.05 * r.fracture_work / (gf * section));
}

// The links' fracture energy (nmm/cohesive_law.hpp), G_f = 2000 J/m²: the broken
// facets soften linearly to free at the separation δc = 2 G_f / σt = 0.4 mm. Under the
// end displacement u, the bar carries σ with u = σ L / E + w, w the crack's separation
// along the load, so it is stable (no snap-back) when δc > σt L / E = 0.167 mm, and it
// carries nothing from the moment w = δc, i.e. u = δc: at t = δc / (ε̇ L) = 40 ms,
// whatever the path the crack took through the particles. Closed forms checked:
//   - the first link breaks at σt (2 %, as the brittle bar: the law changes nothing
//     before a break);
//   - the stress falls below 2 % of σt, for good, at u = δc within 3 % (measured 0.8 %
//     early: the law's last 2 % of σt go in the last 2 % of δc);
//   - the work the cracks dissipated is G_f times their area, which is at least the
//     bar's section H t and at most G_f × the broken facets' length: measured 1.19 H t
//     (the zig-zag of a crack along particle facets); the peak stress, 1.17 σt, rises by
//     at most the same factor, since each facet holds σt along the jump;
//   - the energy budget closes through the fracture: its error changes by under 1 % of
//     the fracture work from the first break to the end (measured 1.8 J, 0.38 %).
// The brittle bar, by contrast, separates within a few steps of the first break, and the
// bar's 167 J of strain energy go into the damping of its release waves.
TEST(PnmmBarTension, WithAFractureEnergyTheCrackSoftensAndTakesGfPerArea) {
  const double gf = 2000, sigma_t = 10e6, rate = 0.01, L = 1.0, H = 0.2, t = 1.0;
  const Softening r = run_softening("/tests/pnmm_fracture/decks/bar.lua",
                                    {{"scheme", "explicit"}, {"Gf", "2000"}, {"T", "0.045"}}, "sxx", "energy_error", sigma_t);
  expect_softening(r, sigma_t, 2 * gf / sigma_t / (rate * L), gf, H, t);
}

// The same closed forms on tests/adaptive's bar, inclined at 20° (no facet, load or
// crack along an axis), drawn all PNMM: 0.6 m × 0.1 m, a weak band of σt = 5 MPa, the far
// end pulled along the axis as v (t − tr / 2) with v = 0.05 m/s, tr = 0.1 ms, G_f =
// 500 J/m²: δc = 0.2 mm > σt L / E = 0.05 mm (stable), so the bar is free when the end has
// moved δc, at t = δc / v + tr / 2 = 4.05 ms. The probe reads σxx = σ cos² 20° of the
// axial stress σ. Measured: first break at 4.40 MPa (= 5 cos² 20°), free from 4.046 ms
// (−0.1 %), fracture work 63.6 J = 1.27 G_f H t.
TEST(PnmmBarTension, WithAFractureEnergyAnInclinedBarSoftensAndTakesGfPerArea) {
  const double gf = 500, v = 0.05, tr = 1e-4, H = 0.1, t = 1.0;
  const double c2 = std::pow(std::cos(20 * M_PI / 180), 2), sigma_t = 5e6 * c2;
  const Softening r = run_softening("/tests/adaptive/decks/bar.lua",
                                    {{"mode", "pnmm"}, {"Gf", "500"}, {"time", "4.6e-3"}}, "s_band", "closing", sigma_t);
  expect_softening(r, sigma_t, 2 * gf / 5e6 / v + tr / 2, gf, H, t);
}

// A penalty too soft for the strength: with G_f = 1 J/m² and the default kn = 10 E / hp
// = 1.2e13 Pa/m, the cohesion can only peak at sqrt(2 G_f kn) = 4.9 MPa, below both
// materials' strength; the build says so once per material, with the kn that would do
// (T² / 2 G_f), and not at all at G_f = 100 (peak 49 MPa).
TEST(PnmmBarTension, ACohesionTooSoftForTheStrengthIsReportedWithTheCure) {
  for (const char* gf : {"1", "100"}) {
    std::vector<std::string> warnings;
    const Logger log = [&](LogLevel level, const std::string& line) {
      if (level == LogLevel::Warn && line.find("is too soft for fracture_energy") != std::string::npos)
        warnings.push_back(line);
    };
    const coupling::Scene scene = io::load_deck(std::string(NMMKIT_SOURCE_DIR) + "/tests/pnmm_fracture/decks/bar.lua",
                                                {{"Gf", gf}, {"scheme", "explicit"}}, {});
    const auto model = coupling::build_model(scene, log);
    if (std::string(gf) == "1") {
      ASSERT_EQ(warnings.size(), 2u);
      for (const auto& w : warnings) EXPECT_NE(w.find("peaks at sqrt(2 G_f kn) = 4.9e+06 Pa"), std::string::npos) << w;
      EXPECT_NE(warnings[0].find("kn = 9.8e+13"), std::string::npos) << warnings[0];  // 'strong': 14 MPa
    } else {
      EXPECT_TRUE(warnings.empty());
    }
  }
}

// The softening is an explicit law: a Newmark stage on links with a fracture energy is
// refused before it runs, naming the stage, the material and the cure.
TEST(PnmmBarTension, ANewmarkStageRefusesLinksWithAFractureEnergy) {
  const coupling::Scene scene =
      io::load_deck(std::string(NMMKIT_SOURCE_DIR) + "/tests/pnmm_fracture/decks/bar.lua", {{"Gf", "100"}}, {});
  const auto model = coupling::build_model(scene, {});
  coupling::Stepper stepper(*model, Logger{});
  try {
    stepper.check_stage(scene.stages.at(0));
    FAIL() << "the Newmark stage was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), scene.stages.at(0).line);
    EXPECT_NE(std::string(e.what()).find("material 'strong'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("use scheme = \"explicit\" or remove fracture_energy"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace nmmkit::testing
