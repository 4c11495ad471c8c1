// The extremes suite (ctest label `extremes`; docs/extremes.md tabulates it): each case
// pushes one parameter to an extreme a user may reach for and checks the toolkit's
// answer is either accurate within the stated tolerance, or warned / refused with the
// limit and the cure. The test checks which of the two happened, so a quiet wrong answer
// fails it. Every case prints its value, its measured error and its verdict.
#include <gtest/gtest.h>


#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "../deck/deck_test_util.hpp"
#include "../verification/pipeline.hpp"
#include "coupling/critical_step.hpp"
#include "coupling/model_size.hpp"

namespace nmmkit::testing {
namespace {

/// What a run logged (tests/deck's LogRecord), and whether it warned with `part`.
struct LogLines : test::LogRecord {
  bool warned(const std::string& part) const {
    return std::any_of(lines.begin(), lines.end(), [&](const auto& l) {
      return l.first == LogLevel::Warn && l.second.find(part) != std::string::npos;
    });
  }
};

void verdict(const char* group, const std::string& value, double error, bool accurate, bool warned) {
  std::printf("extremes | %s | %s | %.3g %% | %s\n", group, value.c_str(), 100 * error,
              accurate ? (warned ? "accurate (warned)" : "accurate") : (warned ? "warned" : "QUIET WRONG ANSWER"));
}

// ---- Kirsch (tests/extremes/decks/kirsch.lua): hole radius a, far field Sx = −5, Sy =
// −10 MPa (tension positive), plane strain. Closed forms as in tests/verification/
// test_kirsch.cpp; the outer boundary at 20 a perturbs them by (a/R)² = 0.25 %.
constexpr double Sx = -5e6, Sy = -10e6, E = 10e9;
double hoop(double r, double theta) {
  return (Sx + Sy) / 2 * (1 + 1 / (r * r)) - (Sx - Sy) / 2 * (1 + 3 / std::pow(r, 4)) * std::cos(2 * theta);
}  // r in units of a
double wall_radial(double a, double nu, double theta) {
  const double G = E / (2 * (1 + nu));
  return a / (4 * G) * ((Sx + Sy) + (Sx - Sy) * (3 - 4 * nu) * std::cos(2 * theta));
}

struct KirschErrors {
  double hoop = 0, wall = 0;  // worst relative error of the three hoop stresses and of the two wall u_r
};
KirschErrors kirsch_errors(const Solved& s, double a, double nu) {
  const double t0 = s.probe("syy_r12_t0"), t90 = s.probe("sxx_r12_t90");
  const double t45 = 0.5 * (s.probe("sxx_r12_t45") + s.probe("syy_r12_t45")) - s.probe("sxy_r12_t45");
  KirschErrors e;
  const double th[3] = {0, M_PI / 4, M_PI / 2}, got[3] = {t0, t45, t90};
  for (int k = 0; k < 3; ++k) e.hoop = std::max(e.hoop, std::abs(got[k] - hoop(1.2, th[k])) / std::abs(hoop(1.2, th[k])));
  const double u0 = s.probe("ux_wall_t0"), u90 = s.probe("uy_wall_t90");
  e.wall = std::max(std::abs(u0 - wall_radial(a, nu, 0)) / std::abs(wall_radial(a, nu, 0)),
                    std::abs(u90 - wall_radial(a, nu, M_PI / 2)) / std::abs(wall_radial(a, nu, M_PI / 2)));
  return e;
}
// The Kirsch test's tolerances (5 % hoop at r = 1.2 a, 3 % wall displacement).
constexpr double kHoopTol = 0.05, kWallTol = 0.03;

const std::string kKirsch = source_path("tests/extremes/decks/kirsch.lua");

// Near incompressibility: constant covers lock as ν → 0.5. Accurate up to ν = 0.46 (the
// 5 % point, measured), warned at the deck line above it. ν = 0.45 must not be warned
// (no false alarm below the limit) and must be accurate.
TEST(Extremes, PoissonRatioNearHalfIsAccurateOrWarned) {
  for (double nu : {0.3, 0.45, 0.47, 0.49, 0.499}) {
    LogLines log;
    const Solved s = run_deck_stages(kKirsch, {{"nu", std::to_string(nu)}}, false, {}, log.logger());
    const KirschErrors e = kirsch_errors(s, 1.0, nu);
    const bool accurate = e.hoop <= kHoopTol && e.wall <= kWallTol;
    const bool warned = log.warned("lock volumetrically");
    verdict("nu", std::to_string(nu) + " (hoop; wall u_r " + std::to_string(100 * e.wall).substr(0, 5) + " %)", e.hoop,
            accurate, warned);
    EXPECT_TRUE(accurate || warned) << "nu = " << nu;
    if (nu <= 0.46) {
      EXPECT_FALSE(warned) << "nu = " << nu << ": warned below the limit";
      EXPECT_TRUE(accurate) << "nu = " << nu;
    } else {
      EXPECT_TRUE(warned) << "nu = " << nu;
    }
  }
}

// Units must not matter. Scaled by a power of two every coordinate, size and
// displacement scales exactly in floating point, so any absolute tolerance in the
// geometry, mesher or solver would show as a difference: at a = 2⁻¹⁰ m (about 1 mm) and
// 2¹³ m (about 8 km) the stresses and u / a must equal the 1 m model's to 1e-12 (measured:
// identical). Scaled by 1e-3 or 1e4 the input coordinates round differently and
// Delaunay refinement, which decides on exact predicates, may place a few vertices
// elsewhere (6202 against 6186 dofs at 1 mm): that is another mesh of the same quality,
// so those runs must meet the Kirsch tolerances as the 1 m one does.
TEST(Extremes, ModelScaleFromMillimetresToKilometresGivesTheSameAnswer) {
  const Solved ref = solve_deck(kKirsch, {{"a", "1"}});
  const char* stresses[] = {"syy_r12_t0", "sxx_r12_t90", "sxx_r12_t45", "syy_r12_t45", "sxy_r12_t45"};
  const char* walls[] = {"ux_wall_t0", "uy_wall_t90"};
  for (double a : {std::ldexp(1.0, -10), std::ldexp(1.0, 13)}) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", a);
    const Solved s = solve_deck(kKirsch, {{"a", buf}});
    EXPECT_EQ(s.model->n_dofs(), ref.model->n_dofs()) << "a = " << a << ": the mesh changed with the units";
    double worst = 0;
    for (const char* q : stresses) worst = std::max(worst, std::abs(s.probe(q) - ref.probe(q)) / std::abs(Sy));
    for (const char* q : walls)
      worst = std::max(worst, std::abs(s.probe(q) / a - ref.probe(q)) / std::abs(ref.probe(q)));
    verdict("scale", std::string("a = ") + buf + " m, against 1 m", worst, worst <= 1e-12, false);
    EXPECT_LE(worst, 1e-12) << "a = " << a;
  }
  for (double a : {1e-3, 1e4}) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", a);
    const Solved s = solve_deck(kKirsch, {{"a", buf}});
    const KirschErrors e = kirsch_errors(s, a, 0.25);
    const bool accurate = e.hoop <= kHoopTol && e.wall <= kWallTol;
    verdict("scale", std::string("a = ") + buf + " m, against Kirsch (hoop; wall u_r " +
                         std::to_string(100 * e.wall).substr(0, 5) + " %)",
            e.hoop, accurate, false);
    EXPECT_TRUE(accurate) << "a = " << a;
  }
}

// The fixity penalty factor (stiffness penalty · E / h) over six decades: the symmetry
// planes' rollers stay accurate (Kirsch tolerances), the penalty's compliance being
// below 1/penalty of the cover's.
TEST(Extremes, FixityPenaltyOverSixDecadesStaysAccurate) {
  for (double penalty : {1e2, 1e4, 1e6, 1e8}) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", penalty);
    const Solved s = solve_deck(kKirsch, {{"penalty", buf}});
    const KirschErrors e = kirsch_errors(s, 1.0, 0.25);
    const bool accurate = e.hoop <= kHoopTol && e.wall <= kWallTol;
    verdict("penalty", std::string(buf) + " E/h (hoop; wall u_r " + std::to_string(100 * e.wall).substr(0, 5) + " %)",
            e.hoop, accurate, false);
    EXPECT_TRUE(accurate) << "penalty " << penalty;
  }
}

// ---- The bar (tests/dynamics/decks/bar.lua): a 10 m strip, E = 60 GPa, ρ = 2650, ν = 0
// (exactly 1D, c0 = √(E/ρ) = 4758 m/s), a compressive Hann pulse of P = 1 MPa and
// T = 1e-3 s at its left end. The pulse peak (−P) passes mid-bar at L/2 / c0 + T/2.
const std::string kBar = source_path("tests/dynamics/decks/bar.lua");
constexpr double kBarP = 1e6, kBarArrival = 5.0 / 4758.35 + 0.5e-3;  // Pa, s

// Newmark at a Δt above the stage time: refused at the model.solve line.
void expect_refused_above_stage(const char* group, const std::string& deck, std::map<std::string, std::string> params,
                                const std::string& time) {
  params["dt"] = "0.1", params["time"] = time;
  try {
    solve_deck(deck, params);
    ADD_FAILURE() << "dt = 0.1 s (above the stage time) was not refused";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("use dt <= time"), std::string::npos) << e.what();
    verdict(group, "0.1 s (above the " + time + " s stage)", 0, false, true);
  }
}

// Newmark at nanosecond steps: the energy at `time` from Δt = 1e-7, 1e-8 and 1e-9 s must
// converge at second order, the change from 1e-8 to 1e-9 s at least 50 times smaller
// than from 1e-7 to 1e-8 s (100 for exact Δt²).
void expect_second_order_at_nanoseconds(const char* group, const std::string& deck,
                                        std::map<std::string, std::string> params, const std::string& time) {
  double energy[3] = {0, 0, 0};
  const char* fine[3] = {"1e-7", "1e-8", "1e-9"};
  for (int k = 0; k < 3; ++k) {
    params["dt"] = fine[k], params["time"] = time;
    energy[k] = run_deck_stages(deck, params, true).stepper->total_energy();
  }
  const double coarse = std::abs(energy[0] - energy[1]), finest = std::abs(energy[1] - energy[2]);
  const double ratio = coarse / std::max(finest, 1e-300);
  std::printf("%s: energy at %s s: %.10g (1e-7 s), %.10g (1e-8 s), %.10g (1e-9 s) J; changes %.3g, %.3g: ratio %.1f\n",
              group, time.c_str(), energy[0], energy[1], energy[2], coarse, finest, ratio);
  verdict(group, "1e-9 s (change from 1e-8 s, of the energy at " + time + " s)", finest / energy[2], ratio >= 50,
          false);
  EXPECT_GT(energy[2], 0.0);
  EXPECT_GE(ratio, 50.0);
}

// Newmark's Δt over eight decades. Accurate while the step resolves the pulse: the peak
// at mid-bar within 3 % of −P (the mesh's dispersion at h = 0.1 m takes about 1 %) and on
// time within 5 % (average acceleration lengthens periods by (ω Δt)²/12, 3.3 % at the 10
// steps per pulse of Δt = 1e-4 s, the resolution the warning below assumes). Refused above
// the stage time. In between, the step no longer follows any wave that fits in the model
// and must say so. At 1e-9 s the mass term M/(β Δt²) is 1e10 times the stiffness in
// K_eff, where round-off could take over from the scheme's own error: the energy the
// pulse put in by t = 5 µs must still converge at second order, the change from 1e-8 to
// 1e-9 s at least 50 times smaller than from 1e-7 to 1e-8 s (100 for exact Δt²).
TEST(Extremes, NewmarkStepFromNanosecondsToTheStageTime) {
  for (const char* dt : {"1e-6", "1e-5", "1e-4", "1e-3"}) {
    LogLines log;
    double peak = 0, t_peak = 0;
    run_deck_stages(kBar, {{"dt", dt}, {"time", "2e-3"}}, true,
                    [&](const Solved& s) {
                      const double v = s.probe("sxx_mid");
                      if (v < peak) peak = v, t_peak = s.model->time;
                    },
                    log.logger());
    const double amp_err = std::abs(-peak - kBarP) / kBarP, time_err = std::abs(t_peak - kBarArrival) / kBarArrival;
    const bool accurate = amp_err <= 0.03 && time_err <= 0.05;
    const bool warned = log.warned("no wave that fits in it is resolved");
    verdict("newmark dt", std::string(dt) + " s (peak; arrival " + std::to_string(100 * time_err).substr(0, 5) + " %)",
            amp_err, accurate, warned);
    EXPECT_TRUE(accurate || warned) << "dt = " << dt;
    if (std::string(dt) != "1e-3") {
      EXPECT_FALSE(warned) << "dt = " << dt << ": warned while the pulse is resolved";
    }
  }
  expect_refused_above_stage("newmark dt", kBar, {}, "2e-3");
  expect_second_order_at_nanoseconds("newmark dt", kBar, {}, "5e-6");
}

// ---- The cavern (examples/cavern_wave at h = 1 m): a 2 ms triangle pressure pulse
// (segments of 1 ms) on a semicircular cavern wall in a 60 m x 30 m rock with viscous
// sides. Newmark's Δt over eight decades against the same model at Δt = 5e-6 s (time-
// converged: 1e-5 s is within 0.1 % of 2e-6 s). The peaks of u_y at 10 m and 20 m above
// the crown and their times: accurate within 3 % and 5 % (the bar's tolerances) while each
// load segment takes 10 steps or more (measured: 5 steps move the 20 m peak by 5 %);
// above that the step either follows no wave that
// fits the model, or no longer follows the load's table, and must say which.
const std::string kCavern = source_path("examples/cavern_wave/deck.lua");
struct CavernPeaks {
  double u[2] = {0, 0}, t[2] = {0, 0};  // m, s: |u_y| peaks at 10 m and 20 m, their times
};
CavernPeaks cavern_peaks(const std::string& dt, const Logger& log = {}) {
  CavernPeaks p;
  run_deck_stages(kCavern, {{"h", "1"}, {"dt", dt}, {"time", "0.011"}}, true,
                  [&](const Solved& s) {
                    const char* name[2] = {"uy_10m", "uy_20m"};
                    for (int k = 0; k < 2; ++k) {
                      const double v = std::abs(s.probe(name[k]));
                      if (v > p.u[k]) p.u[k] = v, p.t[k] = s.model->time;
                    }
                  },
                  log);
  return p;
}

TEST(Extremes, NewmarkStepOnTheCavernFromNanosecondsToTheStageTime) {
  const CavernPeaks ref = cavern_peaks("5e-6");
  ASSERT_GT(ref.u[1], 0.0);
  for (const char* dt : {"1e-5", "1e-4", "2e-4", "5e-4", "1e-3", "2e-3", "5e-3"}) {
    LogLines log;
    const CavernPeaks p = cavern_peaks(dt, log.logger());
    double amp_err = 0, time_err = 0;
    for (int k = 0; k < 2; ++k) {
      amp_err = std::max(amp_err, std::abs(p.u[k] - ref.u[k]) / ref.u[k]);
      time_err = std::max(time_err, std::abs(p.t[k] - ref.t[k]) / ref.t[k]);
    }
    const bool accurate = amp_err <= 0.03 && time_err <= 0.05;
    const bool warned = log.warned("the load's shape is not followed") || log.warned("no wave that fits in it");
    verdict("newmark dt, cavern",
            std::string(dt) + " s (u_y peaks at 10, 20 m; their times " + std::to_string(100 * time_err).substr(0, 5) +
                " %)",
            amp_err, accurate, warned);
    EXPECT_TRUE(accurate || warned) << "dt = " << dt;
    if (std::stod(dt) <= 1e-4) {
      EXPECT_FALSE(warned) << "dt = " << dt << ": warned while the pulse is resolved";
    }
  }
  expect_refused_above_stage("newmark dt, cavern", kCavern, {{"h", "1"}}, "0.011");
  // Nanosecond steps: the energy at 2 µs converges at second order (as the bar's).
  expect_second_order_at_nanoseconds("newmark dt, cavern", kCavern, {{"h", "1"}}, "2e-6");
}

// A million elastic explicit steps: the bar, coarse (h = 0.5 m), the pulse then 1e6 steps
// of free vibration with no damping. Central differences conserve a shadow energy
// exactly, so the energy must not drift: after the pulse, the kinetic + strain energy
// stays within 1e-3 of its value (its oscillation about the shadow is of order (ω Δt)²
// times the energy of the highest modes, which the smooth pulse hardly excites).
TEST(Extremes, AMillionExplicitStepsDoNotDriftInEnergy) {
  double e_first = 0, e_min = 1e300, e_max = 0;
  long steps = 0;
  const Solved s = run_deck_stages(kBar, {{"h", "0.5"}, {"scheme", "explicit"}, {"dt", "auto"}, {"time", "20"}}, true,
                                   [&](const Solved& r) {
                                     if (r.model->time < 2e-3) return;  // the pulse is on until 1e-3 s
                                     ++steps;
                                     if (steps % 97 != 0) return;
                                     const double e = r.stepper->total_energy();
                                     if (e_first == 0) e_first = e;
                                     e_min = std::min(e_min, e), e_max = std::max(e_max, e);
                                   });
  const long total = s.reports.at(0).steps;
  const double drift = std::max(e_max - e_first, e_first - e_min) / e_first;
  verdict("explicit steps", std::to_string(total) + " steps (energy band after the pulse)", drift, drift <= 1e-3, false);
  EXPECT_GE(total, 1000000);
  EXPECT_LE(drift, 1e-3);
}

// Every link of a PNMM square breaks in the first step (a uniform initial tension of 10
// times the tensile strength, tests/extremes/decks/shatter.lua): 381 particles fly
// apart as 381 blocks. It must run through, stay bounded, and close its energy budget
// no worse than the same square released elastically (5 MPa, no link breaks): a sudden
// release resolved by 7 steps closes to about 5 % of its largest term by itself (the
// budget's kinetic energy at whole steps lags the central difference's own). Measured:
// 1.4 % with the default fracture damping, 3.9 % without. Before the fracture check moved
// after the step's closing kick, the freed particles' new forces were kicked at the
// coarse step: 170 % (2.4 kJ of kinetic energy from 1.4 kJ released, no damping).
double relative_closing(const coupling::StageReport::Energy& e) {
  return std::abs(e.closing) / std::max({std::abs(e.internal), e.kinetic, e.damping + e.contact_dashpots});
}
TEST(Extremes, EveryLinkBreakingAtOnceRunsThroughAndClosesItsEnergy) {
  const std::string deck = source_path("tests/extremes/decks/shatter.lua");
  const Solved elastic = run_deck_stages(deck, {{"fd", "0"}, {"s", "5e6"}}, true);
  ASSERT_EQ(elastic.model->pnmm.links.count(pnmm::LinkState::Intact), elastic.model->pnmm.links.size());
  const double reference = relative_closing(elastic.reports.at(0).budget);
  verdict("all links at once", "none broken: the elastic release (energy closing)", reference, true, false);
  for (const char* fd : {"0.15", "0"}) {
    const Solved s = run_deck_stages(deck, {{"fd", fd}}, true);
    const auto& links = s.model->pnmm.links;
    const double closing = relative_closing(s.reports.at(0).budget);
    const bool all = links.count(pnmm::LinkState::Intact) == 0;
    verdict("all links at once", std::string("fracture_damping ") + fd + " (energy closing)", closing,
            all && closing <= reference, false);
    EXPECT_TRUE(all) << links.count(pnmm::LinkState::Intact) << " links left intact";
    EXPECT_LE(closing, reference) << "fracture_damping " << fd;
  }
}

// ---- A circular inclusion (tests/extremes/decks/inclusion.lua): radius a in a disc of
// radius R = 20 a under the rim stress S, plane strain, E2 = contrast · E1, one ν. The
// Lamé solution: matrix u = A r + B / r, inclusion u = C r, with K = λ + μ,
//   σ_rr(R) = 2 K1 A − 2 μ1 B / R² = S,  u continuous: C = A + B / a²,
//   σ_rr continuous: 2 K2 C = 2 K1 A − 2 μ1 B / a²;
// inside σxx = σyy = 2 K2 C; in the matrix σθθ = 2 K1 A + 2 μ1 B / r².
struct Lame {
  double A, B, C, K1, K2, mu1;
};
Lame inclusion_solution(double contrast) {
  const double E1 = 10e9, nu = 0.25, a = 1, R = 20, S = -10e6;
  auto lame = [&](double modulus) {
    const double lambda = modulus * nu / ((1 + nu) * (1 - 2 * nu)), mu = modulus / (2 * (1 + nu));
    return std::pair<double, double>(lambda + mu, mu);
  };
  const auto [K1, mu1] = lame(E1);
  const double K2 = lame(contrast * E1).first;
  // Eliminated by hand: a 3x3 solve spans 1e16 to 1 in its entries at contrast 1e6.
  const double b_over_a = a * a * (K1 - K2) / (K2 + mu1);  // B = b_over_a · A
  const double A = S / (2 * K1 - 2 * mu1 * b_over_a / (R * R));
  const double B = b_over_a * A;
  return {A, B, A + B / (a * a), K1, K2, mu1};
}

// Stiffness contrast 1e-6 (nearly a hole) to 1e6 (nearly rigid): the inclusion's stress,
// the matrix hoop stress at 1.2 a (both within 3 % of |S|: the mesh at h = 0.05 a), and
// the displacement at 0.99 a (within 3 % of |S| a / E1, the matrix's displacement scale:
// the rigid inclusion's own displacement is zero). CHOLMOD must not lose the soft or the
// stiff side to round-off at 1e12 between their stiffnesses' extremes.
TEST(Extremes, StiffnessContrastOfTwelveDecadesMatchesTheInclusionSolution) {
  const double S = -10e6, E1 = 10e9;
  for (double contrast : {1e-6, 1e-2, 1.0, 1e2, 1e6}) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", contrast);
    const Solved s = solve_deck(source_path("tests/extremes/decks/inclusion.lua"), {{"contrast", buf}});
    const Lame L = inclusion_solution(contrast);
    const double inside = 2 * L.K2 * L.C, hoop12 = 2 * L.K1 * L.A + 2 * L.mu1 * L.B / 1.44, u_a = 0.99 * L.C;
    const double e_in = std::max(std::abs(s.probe("sxx_in") - inside), std::abs(s.probe("syy_in") - inside)) / std::abs(S);
    const double e_hoop =
        std::max(std::abs(s.probe("sxx_r12_t90") - hoop12), std::abs(s.probe("syy_r12_t0") - hoop12)) / std::abs(S);
    const double e_u = std::abs(s.probe("ux_a_t0") - u_a) / (std::abs(S) / E1);
    const double worst = std::max({e_in, e_hoop, e_u});
    std::printf("contrast %g: inside %.4g vs %.4g MPa, hoop(1.2 a) %.4g vs %.4g MPa, u(a) %.4g vs %.4g mm\n", contrast,
                s.probe("sxx_in") / 1e6, inside / 1e6, s.probe("syy_r12_t0") / 1e6, hoop12 / 1e6,
                s.probe("ux_a_t0") * 1e3, u_a * 1e3);
    verdict("stiffness contrast", std::string(buf) + " (worst of inside, hoop, u(a))", worst, worst <= 0.03, false);
    EXPECT_LE(worst, 0.03) << "contrast " << contrast;
  }
}

// ---- Cut covers down to a sliver (tests/extremes/decks/sliver.lua): a bonded joint cuts a
// corner piece of size δ off a 1 m square's corner element (h = 0.1 m), about (δ / h)² of
// its area, down to 1e-11. Static: the patch test under a uniform 1 MPa traction must
// stay exact to 1e-6 in stress (the joint's springs, 1e3 E / h, add their compliance:
// 6e-6 of the displacement, so 1e-4 there). Atoms below 1e-10 of their triangle are
// dropped and counted (summary.json dropped_slivers). Explicit: the sliver must not set
// the step below a quarter of the mesh's own h / c_p, or the stage must warn (a 1 cm
// corner on the stiff joint: its springs on the piece's mass do set it).
TEST(Extremes, CoversCutToSliversStayExactAndDoNotSetTheStepUnwarned) {
  const std::string deck = source_path("tests/extremes/decks/sliver.lua");
  for (const char* delta : {"1e-2", "1e-4", "1e-6", "3e-7"}) {
    const Solved s = solve_deck(deck, {{"delta", delta}});
    const double e_s = std::abs(s.probe("sxx") - 1e6) / 1e6, e_u = std::abs(s.probe("ux") - 1e-4) / 1e-4;
    const bool accurate = e_s <= 1e-6 && e_u <= 1e-4;
    verdict("sliver, static", std::string("delta ") + delta + " m (stress; u " + std::to_string(100 * e_u).substr(0, 7) +
                                  " %; dropped " + std::to_string(s.model->cut.n_dropped_slivers) + ")",
            e_s, accurate, false);
    EXPECT_TRUE(accurate) << "delta " << delta;
    if (std::string(delta) == "3e-7") {
      EXPECT_EQ(s.model->cut.n_dropped_slivers, 1) << "the 1e-11 sliver is dropped";
    }
  }
  for (const char* delta : {"1e-2", "1e-4", "1e-6"}) {
    LogLines log;
    const Solved s = run_deck_stages(deck, {{"delta", delta}, {"scheme", "explicit"}}, true, {}, log.logger());
    const coupling::StageReport& r = s.reports.at(0);
    const double mesh_step = coupling::critical_step(*s.model, {}, 0).h_over_cp_1;
    const bool fine = r.critical_dt >= 0.25 * mesh_step;
    const bool warned = log.warned("springs on small pieces set it");
    const double closing = relative_closing(r.budget);
    verdict("sliver, explicit step", std::string("delta ") + delta + " m: " + std::to_string(r.critical_dt / mesh_step).substr(0, 5) +
                                         " of h/c_p (energy closing)",
            closing, fine && closing <= 0.01, warned);
    EXPECT_TRUE(fine || warned) << "delta " << delta;
    EXPECT_LE(closing, 0.01) << "delta " << delta;
  }
}

// ---- A model far too large for the machine is refused before meshing
// (coupling/model_size.hpp; ctest cli_bad_model_too_large). The refusal rests on the
// size estimate, so the estimate must be within 2 times of the model built, on NMM and
// PNMM decks, graded and uniform.
TEST(Extremes, ModelSizeEstimateIsWithinTwiceTheBuiltModel) {
  const std::pair<const char*, std::map<std::string, std::string>> decks[] = {
      {"examples/kirsch/deck.lua", {}},
      {"examples/cavern_wave/deck.lua", {}},
      {"tests/pnmm_fracture/decks/bar.lua", {}},
      {"examples/tunnel_rockburst/deck.lua", {{"size", "small"}, {"stages", "static"}}},
  };
  for (const auto& [deck, params] : decks) {
    const auto scene = io::load_deck(source_path(deck), params, {});
    const coupling::ModelSizeEstimate e = coupling::estimate_model_size(scene);
    const auto model = coupling::build_model(scene, {});
    const double triangles = static_cast<double>(model->cut.elements.size());
    const double particles = static_cast<double>(model->pnmm.particles.size());
    std::printf("%s: estimated %.0f triangles, %.0f particles; built %.0f elements, %.0f particles\n", deck,
                e.triangles, e.particles, triangles, particles);
    EXPECT_GT(e.triangles, triangles / 2) << deck;
    EXPECT_LT(e.triangles, triangles * 2) << deck;
    if (particles > 0) {
      EXPECT_GT(e.particles, particles / 2) << deck;
      EXPECT_LT(e.particles, particles * 2) << deck;
    }
  }
}

}  // namespace
}  // namespace nmmkit::testing
