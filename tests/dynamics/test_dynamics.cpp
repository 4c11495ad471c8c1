// Elastodynamics (issue 3): Newmark and explicit central difference against closed
// forms — wave speed and free-end reflection in a bar, energy conservation, viscous
// boundaries, Rayleigh damping — and the stage chain static → reset → dynamic.
// Coarse covers keep every test well under a few seconds.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "coupling/model.hpp"
#include "coupling/stepper.hpp"
#include "common/input_error.hpp"
#include "io/deck.hpp"
#include "nmm/element_integrals.hpp"
#include "nmm/sparse_assembler.hpp"

namespace nmmkit::testing {
namespace {

using coupling::Stage;
using Params = std::map<std::string, std::string>;

std::string deck_path(const std::string& name) {
  if (name.find('/') != std::string::npos) return std::string(NMMKIT_SOURCE_DIR) + "/" + name;
  return std::string(NMMKIT_SOURCE_DIR) + "/tests/dynamics/decks/" + name;
}

/// A deck run in-process, every step recorded: time, each history probe and the total
/// energy (kinetic + strain + fixity springs).
struct DeckRun {
  std::unique_ptr<coupling::Scene> scene;  // the model points into it
  std::unique_ptr<coupling::Model> model;
  std::unique_ptr<coupling::Stepper> stepper;
  std::vector<double> time, energy;
  std::map<std::string, std::vector<double>> h;
  std::vector<coupling::StageReport> reports;

  const std::vector<double>& operator[](const std::string& name) const { return h.at(name); }
  void record() {
    time.push_back(model->time);
    for (const auto& p : model->probes) h[p.name].push_back(stepper->probe(p));
    energy.push_back(stepper->total_energy());
  }
};

/// `edit` may change the scene before the model is built; `before_dynamic` runs just
/// before each dynamic stage (e.g. to set an initial velocity).
DeckRun run_deck(const std::string& deck, const Params& params = {},
             const std::function<void(coupling::Scene&)>& edit = {},
             const std::function<void(DeckRun&)>& before_dynamic = {}) {
  DeckRun r;
  r.scene = std::make_unique<coupling::Scene>(io::load_deck(deck_path(deck), params, {}));
  if (edit) edit(*r.scene);
  r.model = coupling::build_model(*r.scene, {});
  r.stepper = std::make_unique<coupling::Stepper>(*r.model, Logger{});
  for (size_t i = 0; i < r.scene->stages.size(); ++i) {
    const auto& stage = r.scene->stages[i];
    r.stepper->enter_stage(static_cast<int>(i));
    switch (stage.kind) {
      case Stage::Kind::Static:
        r.reports.push_back(r.stepper->static_stage());
        r.record();
        break;
      case Stage::Kind::ResetDisplacement:
        r.stepper->reset_displacement();
        break;
      case Stage::Kind::Excavate:
        ADD_FAILURE() << "this runner does not excavate (tests/verification/pipeline.hpp does)";
        break;
      case Stage::Kind::Dynamic:
        if (before_dynamic) before_dynamic(r);
        r.reports.push_back(r.stepper->dynamic_stage(stage, [&](const coupling::StepInfo&) { r.record(); }));
        break;
    }
  }
  return r;
}

/// Time of the extreme (sign = -1: minimum, +1: maximum) of v over t in [t0, t1],
/// refined by a parabola through the extreme sample and its neighbours. No interior
/// sample in [t0, t1] (or v not as long as t) fails the test and gives NaN for both,
/// which fails any comparison the caller makes, instead of reading outside v.
struct Peak {
  double time, value;
};
Peak peak(const std::vector<double>& t, const std::vector<double>& v, double t0, double t1, int sign) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  if (v.size() != t.size()) {
    ADD_FAILURE() << "peak: " << v.size() << " values for " << t.size() << " times";
    return {nan, nan};
  }
  size_t best = 0;
  bool found = false;
  for (size_t i = 1; i + 1 < t.size(); ++i)
    if (t[i] >= t0 && t[i] <= t1 && (!found || sign * v[i] > sign * v[best])) best = i, found = true;
  if (!found) {
    ADD_FAILURE() << "peak: no interior sample of " << t.size() << " in [" << t0 << ", " << t1 << "] s";
    return {nan, nan};
  }
  const double ym = v[best - 1], y0 = v[best], yp = v[best + 1], dt = t[best + 1] - t[best];
  const double denom = ym - 2 * y0 + yp;
  const double s = denom != 0 ? 0.5 * (ym - yp) / denom : 0;
  return {t[best] + s * dt, y0 - 0.25 * (ym - yp) * s};
}

/// Full precision for -D parameters (std::to_string keeps 6 decimals).
std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

constexpr double kE = 60e9, kRho = 2650, kP = 1e6, kT = 1e-3, kL = 10;

// --- The 1D bar -------------------------------------------------------------------------

// A compressive Hann pulse of length T = 1 ms (c0 T = 4.8 m, about 10 strip heights) is
// applied at x = 0; its peak leaves at T/2 and reaches the element at mid-length (centroid
// x_c) at T/2 + x_c/c0, with the bar velocity c0 = sqrt(E/rho) of a plane-stress strip with
// free lateral edges. The free end at x = L sends it back as tension of the same amplitude,
// at mid-length at T/2 + (2L − x_c)/c0. With nu = 0 the strip is exactly 1D; with nu = 0.25
// (the rock) the long pulse still travels at c0 to well within 2 % (the strip's
// dispersion is of order (nu π H/λ)²/6 ≈ 0.2 %).
void check_bar(double nu, const std::string& scheme, const std::string& mass) {
  Params p{{"nu", std::to_string(nu)}, {"scheme", scheme}};
  if (!mass.empty()) p["mass"] = mass;
  const DeckRun r = run_deck("bar.lua", p);
  const double c0 = std::sqrt(kE / kRho);
  const Vec2 c = r.model->element_centroid(r.model->locator->locate({kL / 2, 0.25}));
  const Peak in = peak(r.time, r["sxx_mid"], 0, 2.6e-3, -1);
  const Peak back = peak(r.time, r["sxx_mid"], 2.6e-3, 1, +1);
  const double arrival = in.time - kT / 2, expected = c.x() / c0;
  const double arrival_back = back.time - kT / 2, expected_back = (2 * kL - c.x()) / c0;
  std::printf("bar nu=%.2f %s %s: arrival %.5g s vs x/c0 %.5g s (%+.2f %%), reflected %.5g vs %.5g (%+.2f %%); "
              "peaks %.6g / %.6g Pa, tension/compression %.5f\n",
              nu, scheme.c_str(), mass.c_str(), arrival, expected, 100 * (arrival / expected - 1), arrival_back,
              expected_back, 100 * (arrival_back / expected_back - 1), in.value, back.value, back.value / -in.value);
  EXPECT_NEAR(arrival, expected, 0.02 * expected);
  EXPECT_NEAR(arrival_back, expected_back, 0.02 * expected_back);
  EXPECT_NEAR(-in.value, kP, 0.05 * kP);                   // the pulse's amplitude arrives
  EXPECT_NEAR(back.value / -in.value, 1.0, 0.05);          // tension of the same amplitude
}

// The time scale a Newmark step must resolve in a load table (the warning of
// coupling/newmark.cpp): the shortest segment over which the value changes, among those
// reaching into the window; flat segments, jumps (zero length), numbers and functions
// do not count. The table is given out of order: it is sorted by time first.
TEST(Value, ShortestRampCountsTheChangingSegmentsInTheWindow) {
  using coupling::Value;
  const Value v = Value::table({{3e-3, 5}, {0, 0}, {1e-3, 10}, {1e-3, 4}, {2.5e-3, 5}, {4e-3, 5}, {4.2e-3, 0}});
  EXPECT_NEAR(v.shortest_ramp(0, 1), 2e-4, 1e-18);               // 4e-3 .. 4.2e-3 (5 -> 0), rounded
  EXPECT_DOUBLE_EQ(v.shortest_ramp(0, 3.9e-3), 1e-3);             // 0 .. 1e-3 (0 -> 10)
  EXPECT_DOUBLE_EQ(v.shortest_ramp(1.1e-3, 3.9e-3), 1.5e-3);      // 1e-3 .. 2.5e-3; 2.5e-3 .. 3e-3 is flat
  EXPECT_TRUE(std::isinf(v.shortest_ramp(5e-3, 1)));              // after the table
  EXPECT_TRUE(std::isinf(v.shortest_ramp(2.5e-3, 4e-3)));         // only flat segments
  EXPECT_DOUBLE_EQ(v(1e-3), 4.0);                                 // the jump: the later point holds
  EXPECT_TRUE(std::isinf(Value::constant(3).shortest_ramp(0, 1)));
  EXPECT_TRUE(std::isinf(Value::of_time([](double t) { return t; }).shortest_ramp(0, 1)));
}

TEST(Bar, PulseArrivalAndFreeEndReflectionExact1D) { check_bar(0.0, "newmark", ""); }
TEST(Bar, PulseArrivalAndFreeEndReflectionRock) { check_bar(0.25, "newmark", ""); }
TEST(Bar, ExplicitPulseArrivalAndReflection) { check_bar(0.25, "explicit", ""); }
TEST(Bar, LumpedNewmarkPulseArrivalAndReflection) { check_bar(0.25, "newmark", "lumped"); }

// Lumped-mass explicit and Newmark (consistent mass) agree on the peak stress at
// mid-length, incident and reflected, within 1 %; same Δt (below the critical step).
TEST(Bar, ExplicitAndNewmarkAgreeOnPeakStress) {
  const DeckRun nm = run_deck("bar.lua", {{"nu", "0.25"}});
  const DeckRun ex = run_deck("bar.lua", {{"nu", "0.25"}, {"scheme", "explicit"}});
  for (int sign : {-1, +1}) {
    const double t0 = sign < 0 ? 0 : 2.6e-3, t1 = sign < 0 ? 2.6e-3 : 1;
    const Peak a = peak(nm.time, nm["sxx_mid"], t0, t1, sign), b = peak(ex.time, ex["sxx_mid"], t0, t1, sign);
    std::printf("peak %s: newmark %.6g Pa, explicit %.6g Pa (%+.3f %%)\n", sign < 0 ? "compression" : "tension",
                a.value, b.value, 100 * (b.value / a.value - 1));
    EXPECT_NEAR(b.value, a.value, 0.01 * std::abs(a.value));
  }
}

// --- Energy ----------------------------------------------------------------------------

// Undamped free vibration with Newmark average acceleration: a cantilever bent by a tip
// load in the static stage, released at t = 0+. From the first step on no force works on
// it, and ½vᵀMv + ½Σ εᵀDε + ½dᵀK_pen d (the fixity springs) stays constant to 1e-6
// over 1000 steps (the release step itself does work: the load is applied by the
// trapezoidal rule over that step). Both consistent and lumped mass.
TEST(Energy, NewmarkConservesEnergyInFreeVibration) {
  for (const std::string mass : {"consistent", "lumped"}) {
    const DeckRun r = run_deck("cantilever.lua", {{"mass", mass}});
    ASSERT_EQ(r.energy.size(), 1001u);  // static row + 1000 steps
    const double e1 = r.energy[1];
    double worst = 0, kinetic_max = 0;
    for (size_t i = 1; i < r.energy.size(); ++i) {
      worst = std::max(worst, std::abs(r.energy[i] - e1) / e1);
      kinetic_max = std::max(kinetic_max, r["Ek"][i]);
    }
    std::printf("cantilever (%s): E0 = %.9g J, E1 = %.9g J, max |E - E1|/E1 over 1000 steps = %.2e, max Ek/E1 = %.3f, "
                "tip uy %.4g -> min %.4g m\n",
                mass.c_str(), r.energy[0], e1, worst, kinetic_max / e1, r["uy_tip"][0],
                *std::min_element(r["uy_tip"].begin(), r["uy_tip"].end()));
    EXPECT_LT(worst, 1e-6);
    EXPECT_GT(kinetic_max, 0.5 * e1);  // it really vibrates: energy goes kinetic and back
  }
}

// A run that blows up stops with an error that says so (Stepper::check_bounded) instead
// of stepping on into overflow and NaN: Newmark with beta = 0.05 < gamma/2 at 8 times its
// stability limit (tests/dynamics/decks/unstable_newmark.lua). The velocity bound is
// twice the P-wave speed (2900 m/s here); a stable run stays many orders below it (the
// free vibration above peaks at a few m/s), so the check cannot fire on a sound run.
TEST(Runaway, DivergedNewmarkStopsWithAnError) {
  // Newmark with beta < gamma/2 is stable for omega_max dt <= (gamma/2 - beta)^(-1/2).
  double omega_max = 0;
  {
    const DeckRun probe = run_deck("unstable_newmark.lua", {{"time", "1e-9"}, {"dt", "1e-9"}});
    omega_max = probe.stepper->critical_time_step().omega_max;
  }
  const double limit = 1 / (omega_max * std::sqrt(0.5 / 2 - 0.05));
  bool threw = false;
  try {
    run_deck("unstable_newmark.lua", {{"dt", num(8 * limit)}, {"time", num(400 * limit)}});
  } catch (const std::runtime_error& e) {
    threw = true;
    const std::string what = e.what();
    std::printf("dt = 8 x %.3g s: %s\n", limit, what.c_str());
    EXPECT_NE(what.find("the solution diverged at step"), std::string::npos);
    EXPECT_NE(what.find("P-wave speed"), std::string::npos);
    EXPECT_NE(what.find("reduce dt"), std::string::npos);
  }
  EXPECT_TRUE(threw);
  // At half the limit the same deck runs through its 200 steps.
  EXPECT_NO_THROW(run_deck("unstable_newmark.lua", {{"dt", num(0.5 * limit)}, {"time", num(100 * limit)}}));
}

// The explicit scheme does not conserve the energy exactly but keeps it bounded: at
// 0.98 of the critical step for 4000 steps it stays within 1 % of its initial value.
// The cantilever is held by penalty springs of 1e4 E/h: integrated implicitly, they do
// not enter the critical step (explicitly they would lower it about 70 times).
TEST(Energy, ExplicitStaysBoundedNearTheCriticalStep) {
  double dt_crit = 0;
  {
    const DeckRun probe = run_deck("cantilever.lua", {{"time", "1e-5"}, {"dt", "1e-5"}});
    dt_crit = probe.stepper->critical_time_step().dt;
  }
  const double dt = 0.98 * dt_crit;
  const DeckRun r = run_deck("cantilever.lua", {{"scheme", "explicit"}, {"dt", num(dt)}, {"time", num(4000 * dt)}});
  const double e1 = r.energy[1];
  double worst = 0;
  for (size_t i = 1; i < r.energy.size(); ++i) worst = std::max(worst, std::abs(r.energy[i] - e1) / e1);
  std::printf("explicit cantilever at 0.98 dt_crit = %.4g s: max |E - E1|/E1 = %.2e over %zu steps\n", dt, worst,
              r.energy.size() - 1);
  EXPECT_LT(worst, 0.01);
}

// Rayleigh damping C = αM on a rigid translation (a free bar moving at v0): v = v0 e^{−αt}
// (K·1 = 0), which both schemes follow to O((αΔt)²). The stage starts out of balance
// (−αMv0), so it also checks the initial acceleration.
TEST(Energy, MassProportionalDampingDecaysAsExponential) {
  const double alpha = 200, v0 = 0.1;
  for (const std::string scheme : {"newmark", "explicit"}) {
    const DeckRun r = run_deck(
        "bar.lua", {{"scheme", scheme}, {"time", "2e-3"}}, [&](coupling::Scene& s) {
          s.pressures.clear();  // no pulse
          s.stages.back().damping_alpha = alpha;
        },
        [&](DeckRun& run) {
          for (Id i = 0; i < run.model->n_dofs(); i += 2) run.model->velocity[i] = v0;
        });
    const double t = r.time.back(), v = r["vx_mid"].back(), exact = v0 * std::exp(-alpha * t);
    std::printf("damping %s: v(%.3g s) = %.8g vs %.8g (%.2e); initial acceleration %s\n", scheme.c_str(), t, v, exact,
                v / exact - 1, r.reports.back().initial_acceleration.c_str());
    EXPECT_NEAR(v, exact, 1e-4 * exact);
    EXPECT_EQ(r.reports.back().initial_acceleration, "solved");
  }
}

// Stiffness-proportional damping takes energy out of a vibrating cantilever every step
// (average acceleration: E_{n+1} − E_n = −Δt v̄ᵀ C v̄ ≤ 0).
TEST(Energy, StiffnessProportionalDampingDissipates) {
  // First bending mode ω1 ≈ 90 rad/s: ξ1 = β ω1 / 2 ≈ 0.09 takes out a good part of
  // the energy as the cantilever swings through its straight position (t ≈ 17 ms).
  const DeckRun r = run_deck("cantilever.lua", {{"beta", "2e-3"}, {"time", "0.02"}});
  for (size_t i = 2; i < r.energy.size(); ++i) EXPECT_LE(r.energy[i], r.energy[i - 1] * (1 + 1e-12)) << i;
  std::printf("beta damping: E %.6g -> %.6g J over %zu steps\n", r.energy[1], r.energy.back(), r.energy.size() - 1);
  EXPECT_LT(r.energy.back(), 0.9 * r.energy[1]);
}

// --- Viscous boundary ---------------------------------------------------------------

// A P-wave (uniaxial strain: plane strain on rollers) meets Lysmer dashpots ρc_p, ρc_s at
// the far end head-on. The energy left in the model once the pulse has reached the end
// and its reflection travels back is below 2 % of the pulse's energy; without dashpots
// it is all still there.
// Rayleigh's β K includes the fixity springs; on a support that bc.displacement moves it
// must act on the springs' stretch rate v − ū̇, not on v: damping the support's own motion
// dragged the strip pulled at 0.1 m/s by β K_pen ū̇, and with β = 1e-6 s the damping took
// 99.9 % of the support's work (80 kJ where the strip stores 108 J). Now, for β = 1e-6
// and 1e-5 s: the strip's stress is E v0 (t − tr/2) / L (1 %: the ringing of the start),
// the support does the work of the undamped run (1 %: the ringing's kinetic energy,
// measured 0.3 %), the damping takes under 1 % of it (measured 0.05 % and 0.14 %: the
// strip's own strain-rate dissipation is supplied through the support's damper), and
// the budget closes within 0.5 % (measured 0.1 %, 0.02 %).
TEST(Energy, RayleighDampingActsOnTheStretchOfMovingSupports) {
  const double E = 60e9, v0 = 0.1, tr = 2e-4, L = 1.0;
  const DeckRun plain = run_deck("pulled_strip.lua");
  const double work0 = plain.reports.back().budget.external;
  for (const char* beta : {"1e-6", "1e-5"}) {
    const DeckRun r = run_deck("pulled_strip.lua", {{"beta", beta}});
    const auto& b = r.reports.back().budget;
    std::printf("beta %s s: external %.6g J (undamped %.6g), damping %.4g J, closing %.3g J\n", beta, b.external, work0,
                b.damping, b.closing);
    EXPECT_NEAR(r["sxx_mid"].back(), E * v0 * (r.time.back() - tr / 2) / L, 0.01 * E * v0 * r.time.back() / L);
    EXPECT_NEAR(b.external, work0, 0.01 * work0);
    EXPECT_LT(std::abs(b.damping), 0.01 * b.external);
    EXPECT_LT(std::abs(b.closing), 0.005 * b.external);
  }
}

TEST(Viscous, PWaveHeadOnReflectsLessThanTwoPercent) {
  for (const std::string scheme : {"newmark", "explicit"}) {
    for (int viscous : {1, 0}) {
      const DeckRun r = run_deck("p_wave.lua", {{"scheme", scheme}, {"viscous", std::to_string(viscous)}});
      auto energy_at = [&](double t) {
        size_t i = 0;
        while (i + 1 < r.time.size() && r.time[i] < t) ++i;
        return r.energy[i];
      };
      const double e_in = energy_at(1.5e-3), e_out = energy_at(4.2e-3);  // front at the end: 1.9 ms
      std::printf("p-wave %s viscous=%d: pulse energy %.6g J, left after reflection %.6g J (%.3f %%)\n",
                  scheme.c_str(), viscous, e_in, e_out, 100 * e_out / e_in);
      if (viscous) {
        EXPECT_LT(e_out, 0.02 * e_in);
      } else {
        EXPECT_NEAR(e_out, e_in, 0.01 * e_in);
      }
    }
  }
}

// --- Stages ---------------------------------------------------------------------------

// In-situ stress around a hole: static, reset_displacement, then a dynamic stage without
// new loads: the model stays at rest (velocities at rounding level against the velocity
// scale σ/(ρ c_p) ≈ 1 m/s) and keeps its stress. Both schemes, also with dashpots.
TEST(Stages, PrestressedModelStaysAtRest) {
  for (const Params& p : {Params{}, Params{{"scheme", "explicit"}, {"dt", "5e-6"}},
                          Params{{"viscous", "1"}}, Params{{"scheme", "explicit"}, {"dt", "5e-6"}, {"viscous", "1"}}}) {
    const DeckRun r = run_deck("prestressed.lua", p);
    const double s0 = r["syy_wall"][0];
    double vmax = 0, ds = 0;
    for (size_t i = 1; i < r.time.size(); ++i) {
      vmax = std::max({vmax, std::abs(r["vx_wall"][i]), std::abs(r["vy_crown"][i])});
      ds = std::max(ds, std::abs(r["syy_wall"][i] - s0));
    }
    for (Id i = 0; i < r.model->n_dofs(); ++i) vmax = std::max(vmax, std::abs(r.model->velocity[i]));
    std::printf("prestressed %s%s: syy at the wall %.6g Pa, max |v| %.2e m/s, max stress change %.2e Pa, "
                "initial acceleration %s\n",
                p.count("scheme") ? "explicit" : "newmark", p.count("viscous") ? " + viscous" : "", s0, vmax, ds,
                r.reports.back().initial_acceleration.c_str());
    EXPECT_LT(s0, -20e6);  // the hole concentrates the stress (Kirsch: −25 MPa at the wall)
    EXPECT_LT(vmax, 1e-9);
    EXPECT_LT(ds, 1e-6 * std::abs(s0));
    EXPECT_NEAR(r.time.back(), 2e-3, 1e-12);
  }
}

// Two identical dynamic stages after a static one: one analysis for all (K and K_eff
// share the pattern), one factorisation per distinct matrix, the second stage reuses the
// factor; history time continues.
TEST(Stages, FactorIsReusedAndTimeContinues) {
  const DeckRun r = run_deck("cantilever.lua", {{"time", "2e-3"}},
                         [](coupling::Scene& s) { s.stages.push_back(s.stages.back()); });
  ASSERT_EQ(r.reports.size(), 3u);
  const auto& st = r.stepper->solver_stats();
  EXPECT_EQ(st.analyses, 1);
  EXPECT_EQ(st.factorizations, 2);
  EXPECT_EQ(st.solves, 1 + 2 * 100);
  EXPECT_EQ(r.reports[1].factorizations, 1);
  EXPECT_FALSE(r.reports[1].factor_reused);
  EXPECT_EQ(r.reports[2].factorizations, 0);
  EXPECT_TRUE(r.reports[2].factor_reused);
  EXPECT_EQ(r.reports[2].initial_acceleration, "kept");
  EXPECT_NEAR(r.time.back(), 4e-3, 1e-12);
  EXPECT_EQ(r.time.size(), 201u);
}

// A time-only load value is evaluated once per step (plus the stage's start), not per
// element or Gauss point.
TEST(Stages, TimeValuesAreEvaluatedOncePerStep) {
  auto calls = std::make_shared<long>(0);
  const DeckRun r = run_deck("bar.lua", {{"time", "1e-4"}}, [&](coupling::Scene& s) {
    s.pressures.front().p = coupling::Value::of_time([calls](double t) {
      ++*calls;
      return t < 5e-5 ? 1e6 : 0.0;
    });
  });
  const long steps = r.reports.back().steps;
  std::printf("pressure value: %ld calls for %ld steps on %zu boundary pieces\n", *calls, steps,
              r.model->loads.front().pieces.size());
  EXPECT_GT(r.model->loads.front().pieces.size(), 3u);
  EXPECT_LE(*calls, steps + 2);
}

// --- The critical time step ------------------------------------------------------------

/// λ_max(K_el, M_lumped) from below by power iteration (a Rayleigh quotient never
/// exceeds it).
double omega_from_power_iteration(const coupling::Model& m, int iterations) {
  nmm::DofSets sets;
  for (Id e = 0; e < m.n_elements(); ++e) sets.add(m.space->dofs(e));
  nmm::SparseAssembler K(m.n_dofs(), sets);
  Eigen::VectorXd mass = Eigen::VectorXd::Zero(m.n_dofs());
  for (Id e = 0; e < m.n_elements(); ++e) {
    K.add(e, nmm::stiffness(*m.space, e, m.element_D[e], m.scene->thickness));
    const auto dofs = m.space->dofs(e);
    const auto ml = nmm::lumped_mass(*m.space, e, m.element_material[e]->rho, m.scene->thickness);
    for (int i = 0; i < 6; ++i) mass[dofs[i]] += ml[i];
  }
  Eigen::VectorXd x = Eigen::VectorXd::Zero(m.n_dofs());
  for (Id i = 0; i < m.n_dofs(); ++i) x[i] = ((i * 7919) % 13) - 6.0 + 0.1 * (i % 3);
  double rq = 0;
  for (int k = 0; k < iterations; ++k) {
    Eigen::VectorXd y = K.matrix() * x;
    rq = x.dot(y) / x.dot(mass.cwiseProduct(x));
    x = y.cwiseQuotient(mass);
    x /= x.norm();
  }
  return std::sqrt(rq);
}

// The (scaled) Gershgorin bound is never below the highest frequency, so the step it
// gives is stable, and it is within 20 % of it, on uncut and on cut covers.
TEST(CriticalStep, GershgorinBoundsTheHighestFrequency) {
  for (const char* deck : {"bar.lua", "prestressed.lua", "bench/decks/cavern.lua"}) {
    const DeckRun r = run_deck(deck, {{"time", "1e-5"}, {"dt", "1e-5"}});
    const coupling::CriticalStep c = r.stepper->critical_time_step();
    const double omega = omega_from_power_iteration(*r.model, 3000);
    std::printf("%s: Gershgorin omega %.6g rad/s (dt %.4g s, element at (%.3g, %.3g)), power iteration %.6g rad/s "
                "(2/omega = %.4g s), ratio %.3f; h_min/c_p = %.4g s\n",
                deck, c.omega_max, c.dt, c.centroid.x(), c.centroid.y(), omega, 2 / omega, c.omega_max / omega,
                c.h_over_cp);
    EXPECT_GE(c.omega_max, omega * (1 - 1e-12));
    EXPECT_LT(c.omega_max, 1.2 * omega);
  }
}

// An explicit stage with dt above the critical step stops with the limit and the element.
TEST(CriticalStep, ExplicitRefusesTooLargeStep) {
  const DeckRun r = run_deck("bar.lua", {{"time", "1e-5"}, {"dt", "1e-5"}});
  Stage s = r.scene->stages.back();
  s.scheme = "explicit";
  s.mass = "lumped";
  s.dt = 1e-4;
  s.time = 1e-3;
  const double limit = r.stepper->critical_time_step().dt;
  try {
    r.stepper->check_stage(s);
    FAIL() << "an explicit dt of 1e-4 s was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    std::printf("%s\n", what.c_str());
    EXPECT_EQ(e.line(), s.line);
    EXPECT_NE(what.find("dt = 0.0001 s is above the critical time step"), std::string::npos) << what;
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g s", limit);
    EXPECT_NE(what.find(buf), std::string::npos) << what;
    EXPECT_NE(what.find("(element at ("), std::string::npos) << what;
  }
  // Stiffness damping lowers the limit: Δt = 2/ω (√(1+ξ²) − ξ).
  EXPECT_LT(r.stepper->critical_time_step(1e-6).dt, limit);
  s.dt = 0.99 * limit;
  EXPECT_NO_THROW(r.stepper->check_stage(s));
}

// Covers cut small at the cavern wall (examples/cavern_wave) set the explicit step far
// below h_min/c_p of the mesh; mass scaling (max_added_mass, default 1e-3) lifts it to at
// least half of that (measured 0.80 and 0.83 h_min/c_p), and the histories stay within
// 1 % of the unscaled run (measured 4e-5 of the peak; the same dt for both, 0.95 of the
// unscaled critical step).
TEST(CriticalStep, MassScalingLiftsTheStepOfCutCovers) {
  for (const char* refine : {"1", "0"}) {
    const Params p = {{"scheme", "explicit"}, {"time", "1e-5"}, {"dt", "1e-6"}, {"refine", refine},
                      {"h", refine[0] == '1' ? "0.5" : "0.25"}};
    const DeckRun probe = run_deck("examples/cavern_wave/deck.lua", p);
    const coupling::CriticalStep plain = probe.stepper->critical_time_step(0, 0);
    const coupling::CriticalStep scaled = probe.stepper->critical_time_step(0, 1e-3);
    std::printf("cavern (%s): critical step %.3g s unscaled, %.3g s scaled; h_min/c_p = %.3g s\n",
                refine[0] == '1' ? "graded 0.5/0.25 m" : "uniform 0.25 m", plain.dt, scaled.dt, plain.h_over_cp);
    EXPECT_LT(plain.dt, 0.5 * plain.h_over_cp);  // the cut covers do set it
    EXPECT_GE(scaled.dt, 0.5 * plain.h_over_cp);
    // Histories: the same step (0.95 of the unscaled limit) with and without scaling.
    std::map<std::string, std::vector<double>> runs[2];
    for (int k = 0; k < 2; ++k) {
      const DeckRun r = run_deck("examples/cavern_wave/deck.lua",
                                 {{"scheme", "explicit"}, {"time", "0.006"}, {"dt", std::to_string(0.95 * plain.dt)},
                                  {"refine", refine}, {"h", p.at("h")}},
                                 [&](coupling::Scene& s) { s.stages.back().max_added_mass = k == 0 ? 0 : 1e-3; });
      runs[k] = r.h;
      if (k == 1) {
        EXPECT_GT(r.reports.back().scaled_dofs, 0);
      }
    }
    for (const char* name : {"uy_10m", "vy_10m"}) {  // the pulse has passed 10 m by 6 ms
      const auto &a = runs[0].at(name), &b = runs[1].at(name);
      ASSERT_EQ(a.size(), b.size());
      double peak = 0, diff = 0;
      for (size_t i = 0; i < a.size(); ++i) peak = std::max(peak, std::abs(a[i])), diff = std::max(diff, std::abs(a[i] - b[i]));
      std::printf("  %s: max difference %.3g of the peak\n", name, diff / peak);
      EXPECT_LT(diff, 0.01 * peak) << name;
    }
  }
}

// --- Deck ------------------------------------------------------------------------------

TEST(Deck, DampingKeyAndItsChecks) {
  const coupling::Scene s = io::load_deck(deck_path("cantilever.lua"), {{"alpha", "3"}, {"beta", "1e-5"}}, {});
  EXPECT_DOUBLE_EQ(s.stages.back().damping_alpha, 3);
  EXPECT_DOUBLE_EQ(s.stages.back().damping_beta, 1e-5);
  try {
    (void)io::load_deck(deck_path("damping_static.lua"), {}, {});
    FAIL() << "a static stage accepted damping";
  } catch (const io::DeckError& e) {
    EXPECT_NE(std::string(e.what()).find("damping_static.lua:6:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("a static stage takes no 'damping'"), std::string::npos) << e.what();
  }
  try {
    (void)io::load_deck(deck_path("cantilever.lua"), {{"alpha", "-1"}}, {});
    FAIL() << "a negative damping was accepted";
  } catch (const io::DeckError& e) {
    EXPECT_NE(std::string(e.what()).find("damping.alpha"), std::string::npos) << e.what();
  }
}

// A dynamic stage needs a density.
TEST(Deck, DynamicStageNeedsDensity) {
  try {
    (void)run_deck("bar.lua", {{"time", "1e-5"}, {"dt", "1e-5"}},
                   [](coupling::Scene& s) { s.materials.at("rock").rho = 0; });
    FAIL() << "rho = 0 was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("needs a density"), std::string::npos) << e.what();
  }
}

// Staged boundaries (docs/deck.md "Staged conditions"): a block in equilibrium with
// gravity, a lithostatic stress and a tectonic σxx, held by rollers in the static stage,
// keeps still when the rollers are removed with their reactions kept as loads and
// viscous boundaries take their place: |v| < 1e-10 m/s through 0.01 s (three P-wave
// transits), both schemes. The static stage leaves the state in equilibrium to the
// solver's rounding, so the bound is rounding (measured ~1e-15 m/s); released instead,
// the rollers' reactions vanish and the block moves at once (|v| > 1e-3 m/s), which
// shows the test can fail.
TEST(Dynamics, PrestressedBoxStaysAtRestWhenItsFixitiesBecomeViscousBoundaries) {
  auto fastest = [](const DeckRun& r) {
    double v = 0;
    for (const char* name : {"vx_corner", "vy_mid"})
      for (double x : r[name]) v = std::max(v, std::abs(x));
    const auto& vel = r.model->velocity;
    return std::max(v, vel.cwiseAbs().maxCoeff());
  };
  for (const char* scheme : {"newmark", "explicit"}) {
    const DeckRun kept = run_deck("staged_box.lua", {{"scheme", scheme}});
    const DeckRun released = run_deck("staged_box.lua", {{"scheme", scheme}, {"reaction", "release"}});
    ASSERT_EQ(kept.reports.size(), 2u);
    std::printf("staged box (%s): max |v| %.3g m/s with the reactions kept, %.3g m/s released\n", scheme,
                fastest(kept), fastest(released));
    EXPECT_LT(fastest(kept), 1e-10);
    EXPECT_GT(fastest(released), 1e-3);
    EXPECT_GT(kept["vy_mid"].size(), 100u);
  }
}

// Wave input on a viscous boundary (bc.viscous{ incident = ... }, the 2ρc traction
// form: the boundary takes 2 (σ n + τ s) while its dashpots absorb what returns, so the
// wave enters with its full amplitude). A sin² pulse of 1 MPa and 10 ms enters a strip
// at its left end and leaves through the viscous right end: at x ≈ 100 m the stress
// peaks at the input amplitude within 2 % and at T/2 + x/c within 1 % (c_p of the
// constrained modulus for P, c_s for S); after the pulse has left, the energy in the
// strip is below 2 % of its peak. 38 (P) and 22 (S) elements per wavelength and 50 steps
// per pulse: the mesh's dispersion and the trapezoidal rule's period error are well below
// these bounds.
TEST(Dynamics, WaveInputOnAViscousBoundaryEntersWithItsFullAmplitude) {
  const double E = 30e9, nu = 0.25, rho = 2500, T = 0.01;
  const double cp = std::sqrt(E * (1 - nu) / ((1 + nu) * (1 - 2 * nu)) / rho), cs = std::sqrt(E / (2 * (1 + nu)) / rho);
  for (const char* wave : {"P", "S"}) {
    const DeckRun r = run_deck("wave_input.lua", {{"wave", wave}});
    const bool p = std::string(wave) == "P";
    const std::vector<double>& sigma = r[p ? "sxx" : "sxy"];
    const double x = r.model->element_centroid(r.model->locator->locate({100, 5})).x();
    const Peak pk = peak(r.time, sigma, 0, 0.13, p ? -1 : 1);
    const double arrival = T / 2 + x / (p ? cp : cs);
    double e_max = 0;
    for (double e : r.energy) e_max = std::max(e_max, e);
    const double e_end = r.energy.back();
    std::printf("wave input (%s): peak %.6g Pa at %.6g s (expected %.6g Pa at %.6g s); energy at the end %.3g of its "
                "peak\n",
                wave, pk.value, pk.time, p ? -1e6 : 1e6, arrival, e_end / e_max);
    EXPECT_NEAR(std::abs(pk.value), 1e6, 0.02e6);
    EXPECT_NEAR(pk.time, arrival, 0.01 * arrival);
    EXPECT_LT(e_end, 0.02 * e_max);
  }
  // The explicit stage's budget: what the input traction did (external work) leaves
  // through the viscous boundaries (radiated), within 2 % once the pulse has passed out,
  // and the budget closes within 1 % of it. The work is twice the wave's energy
  // ∫ σ²/(ρ c_p) dt H = σ0² (3T/8) H / (ρ c_p) (3953 J): the input end's dashpots take
  // half of it back (within 2 %).
  const DeckRun ex = run_deck("wave_input.lua", {{"wave", "P"}, {"scheme", "explicit"}});
  const auto& b = ex.reports.back().budget;
  std::printf("wave input (P, explicit): external work %.6g J, radiated %.6g J, kinetic %.3g J, closing %.3g J\n",
              b.external, b.radiated, b.kinetic, b.closing);
  EXPECT_GT(b.external, 0.0);
  EXPECT_NEAR(b.radiated, b.external, 0.02 * b.external);
  const double wave = 1e12 * (3 * T / 8) * 10.0 / (rho * cp);
  EXPECT_NEAR(b.external, 2 * wave, 0.02 * 2 * wave);
  EXPECT_LT(std::abs(b.closing), 0.01 * b.external);
}

}  // namespace
}  // namespace nmmkit::testing
