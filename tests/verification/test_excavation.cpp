// model.excavate (coupling/excavation.hpp): a circular tunnel (a = 1 m) excavated from a
// pre-stressed quarter model (tests/verification/decks/excavation.lua).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <cstdio>
#include <vector>

#include "common/input_error.hpp"
#include "pipeline.hpp"

namespace nmmkit::testing {
namespace {

const std::string kDeck = source_path("tests/verification/decks/excavation.lua");
constexpr double a = 1.0, E = 10e9, nu = 0.25, rho = 2500;
constexpr double G = E / (2 * (1 + nu));

double max_abs(const Eigen::VectorXd& v) { return v.cwiseAbs().maxCoeff(); }

// An instant static excavation of the model in its in-situ state (u = 0: the initial
// stress balances the far edges' stress) is the model built with the hole under the same
// initial stress: the same mesh cut the same way, the same covers, so the same system.
// Displacements and element stresses agree to rounding: 1e-10 of their largest values
// (the issue's tolerance; measured ~1e-15). Three in-situ cases, and with a
// reset_displacement before the excavation (the displacement then counts from it).
TEST(Excavation, InstantStaticExcavationEqualsTheModelBuiltWithTheHole) {
  for (const auto& [PH, PV] : std::vector<std::pair<const char*, const char*>>{{"20e6", "10e6"}, {"10e6", "1e6"},
                                                                                 {"20e6", "2e6"}}) {
    for (const char* reset : {"0", "1"}) {
      const Solved ex = solve_deck(kDeck, {{"PH", PH}, {"PV", PV}, {"reset", reset}});
      const Solved hole = solve_deck(kDeck, {{"PH", PH}, {"PV", PV}, {"mode", "hole"}});
      ASSERT_EQ(ex.model->n_dofs(), hole.model->n_dofs());
      ASSERT_EQ(ex.model->n_elements(), hole.model->n_elements());
      // The total displacement: with a reset before the excavation, the displacement
      // counts from the reset, and the in-situ stage's (rounding, 5e-8 m) is the offset.
      Eigen::VectorXd u_ex;
      ex.stepper->total_displacement(u_ex);
      const double du = max_abs(u_ex - hole.model->displacement);
      double ds = 0, smax = 0;
      for (Id e = 0; e < ex.model->n_elements(); ++e) {
        ds = std::max(ds, (ex.model->stress[e] - hole.model->stress[e]).cwiseAbs().maxCoeff());
        smax = std::max(smax, hole.model->stress[e].cwiseAbs().maxCoeff());
      }
      std::printf("excavation PH %s PV %s reset %s: |du| %.3g of %.3g m, |ds| %.3g of %.3g Pa\n", PH, PV, reset, du,
                  max_abs(hole.model->displacement), ds, smax);
      EXPECT_LE(du, 1e-10 * max_abs(hole.model->displacement));
      EXPECT_LE(ds, 1e-10 * smax);
    }
  }
}

// The excavated model against Kirsch (tension positive, Sx = −PH, Sy = −PV): the
// area-weighted mean hoop stress of the elements in the wall windows (0.2 m deep, ±10°)
// at the sidewall (θ = 0) and the crown (θ = 90°) against the same mean of Kirsch, within
// 3 % of the case's largest wall stress |3PH − PV| (the issue's tolerance; see
// test_tunnel.cpp for why a window). The far edges at R = 8a perturb by about (a/R)² =
// 1.6 %. Case b/c's sidewalls are in tension.
TEST(Excavation, ExcavatedWallHoopStressMatchesKirsch) {
  for (const auto& [PH, PV] : std::vector<std::pair<double, double>>{{20e6, 10e6}, {10e6, 1e6}, {20e6, 2e6}}) {
    const Solved s = solve_deck(kDeck, {{"PH", std::to_string(PH)}, {"PV", std::to_string(PV)}, {"R", "12"}});
    const double Sx = -PH, Sy = -PV, scale = std::abs(PV - 3 * PH);
    auto kirsch = [&](double r, double t) {
      return (Sx + Sy) / 2 * (1 + a * a / (r * r)) - (Sx - Sy) / 2 * (1 + 3 * std::pow(a / r, 4)) * std::cos(2 * t);
    };
    for (double theta0 : {0.0, M_PI / 2}) {
      double area = 0, model = 0, closed = 0;
      const auto& m = *s.model;
      for (Id e = 0; e < m.n_elements(); ++e) {
        const Vec2 x = m.element_centroid(e);
        const double r = x.norm(), t = std::atan2(x.y(), x.x());
        if (r > a + 0.2 || std::abs(t - theta0) > 10 * M_PI / 180) continue;
        const Eigen::Vector3d& sg = m.stress[e];
        const double ct = std::cos(t), st = std::sin(t);
        const double A = m.space->area(e);
        model += A * (sg[0] * st * st + sg[1] * ct * ct - 2 * sg[2] * st * ct);
        closed += A * kirsch(r, t);
        area += A;
      }
      model /= area, closed /= area;
      std::printf("excavation PH %.0f PV %.0f MPa θ = %2.0f°: wall window hoop %.4g vs Kirsch %.4g MPa (%.2f %% of %.3g)\n",
                  PH / 1e6, PV / 1e6, theta0 * 180 / M_PI, model / 1e6, closed / 1e6, 100 * (model - closed) / scale,
                  scale / 1e6);
      EXPECT_NEAR(model, closed, 0.03 * scale);
    }
  }
}

// Sudden excavation in a dynamic stage: a hydrostatic p0 = 10 MPa, the cavity unloaded at
// once, against an independent solution: the axisymmetric plane-strain wave equation
//   ρ ü = ∂σ_rr/∂r + (σ_rr − σ_θθ)/r,  σ_rr = M u' + λ u/r,  σ_θθ = λ u' + M u/r,
// with σ_rr(a, t) = p0 H(t) (the in-situ −p0 released), solved by central differences
// on 4000 cells over a ≤ r ≤ 9a (dr = 2 mm, dt = 0.5 dr/c_p; converged to 0.1 %: half dr
// changes u(2a) by less). The radial displacement at r = 2a, θ = 30°, until the far
// edges' reflection returns (t < (2R − 3a)/c_p), within 3 % of its largest value (the
// issue's tolerance). It tends to the static −p0 a²/(2G r).
std::vector<double> cavity_reference(double p0, double r_probe, const std::vector<double>& times, double relax = 0) {
  const double lambda = E * nu / ((1 + nu) * (1 - 2 * nu)), M = lambda + 2 * G, c = std::sqrt(M / rho);
  const double r_end = 9 * a, dr = 2e-3, dt = 0.5 * dr / c;
  const int n = static_cast<int>(std::lround((r_end - a) / dr));
  std::vector<double> u(n + 1, 0.0), v(n + 1, 0.0), f(n + 1, 0.0);
  double t = 0;
  auto r = [&](double i) { return a + i * dr; };
  auto forces = [&] {
    // Cell i + ½ between nodes i and i+1: σ_rr there; node forces per radian and unit
    // thickness: the finite-volume balance of the ring around each node.
    std::fill(f.begin(), f.end(), 0.0);
    for (int i = 0; i < n; ++i) {
      const double rm = r(i + 0.5), du = (u[i + 1] - u[i]) / dr, um = 0.5 * (u[i] + u[i + 1]);
      const double srr = M * du + lambda * um / rm, stt = lambda * du + M * um / rm;
      f[i] += rm * srr - 0.5 * dr * stt;
      f[i + 1] -= rm * srr + 0.5 * dr * stt;
    }
    // The released traction: σ_rr(a) = p0 acts on the cavity face, at once or ramped.
    f[0] -= a * p0 * (relax > 0 ? std::min(t / relax, 1.0) : 1.0);
  };
  std::vector<double> mass(n + 1);
  for (int i = 0; i <= n; ++i) mass[i] = rho * r(i) * dr * (i == 0 || i == n ? 0.5 : 1.0);
  std::vector<double> out;
  const int probe = static_cast<int>(std::lround((r_probe - a) / dr));
  forces();
  for (double target : times) {
    while (t + 0.5 * dt < target) {
      for (int i = 0; i <= n; ++i) v[i] += 0.5 * dt * f[i] / mass[i];
      for (int i = 0; i <= n; ++i) u[i] += dt * v[i];
      forces();
      for (int i = 0; i <= n; ++i) v[i] += 0.5 * dt * f[i] / mass[i];
      t += dt;
    }
    out.push_back(u[probe]);
  }
  return out;
}

// The cavity unloaded in the deck's explicit stage (relax 0: at once), u_r at r = 2a,
// θ = 30° at every step until the far edges' reflection returns (t < (2R − 3a)/c_p,
// R = 8a), against cavity_reference with the same relaxation.
struct CavityRun {
  Solved solved;
  std::vector<double> times, model, reference;
  double peak = 0, worst = 0, t_end = 0;
};
CavityRun run_cavity(double relax) {
  constexpr double p0 = 10e6, R = 8.0;
  const double c30 = std::cos(M_PI / 6), s30 = std::sin(M_PI / 6);
  std::map<std::string, std::string> params{{"PH", "10e6"}, {"PV", "10e6"}, {"after", "dynamic"}, {"time", "5e-3"}};
  if (relax > 0) params["relax"] = std::to_string(relax);
  const double lambda = E * nu / ((1 + nu) * (1 - 2 * nu)), cp = std::sqrt((lambda + 2 * G) / rho);
  CavityRun r;
  r.t_end = (2 * R - 3 * a) / cp;
  r.solved = run_deck_stages(kDeck, params, true, [&](const Solved& s) {
    if (s.model->time > 0 && s.model->time < r.t_end) {
      r.times.push_back(s.model->time);
      r.model.push_back(s.probe("ux_2a") * c30 + s.probe("uy_2a") * s30);
    }
  });
  // The in-situ stage left u = 0 (to rounding): the whole displacement is the excavation's.
  r.reference = cavity_reference(p0, 2 * a, r.times, relax);
  for (size_t i = 0; i < r.reference.size(); ++i) {
    r.peak = std::max(r.peak, std::abs(r.reference[i]));
    r.worst = std::max(r.worst, std::abs(r.model[i] - r.reference[i]));
  }
  for (size_t i = 0; i < r.reference.size(); i += std::max<size_t>(1, r.reference.size() / 8))
    std::printf("  t = %.3f ms: nmmkit %.5g mm, reference %.5g mm\n", 1e3 * r.times[i], 1e3 * r.model[i],
                1e3 * r.reference[i]);
  return r;
}

TEST(Excavation, SuddenDynamicExcavationMatchesTheCylindricalCavityResponse) {
  const CavityRun r = run_cavity(0);
  ASSERT_GT(r.times.size(), 50u);
  std::printf("cavity: u_r(2a) largest %.4g mm (static %.4g mm), worst difference %.3g %% over %zu steps to %.3g ms\n",
              1e3 * r.peak, -1e3 * 10e6 * a * a / (2 * G * 2 * a), 100 * r.worst / r.peak, r.times.size(),
              1e3 * r.t_end);
  EXPECT_LE(r.worst, 0.03 * r.peak);
}

// Relaxed excavation (relax = 2 ms, about 4 a/c_p): the cavity's face traction goes
// linearly, so the response is the step response's running mean over the ramp; against
// the same independent solution with σ_rr(a, t) = p0 min(t / T, 1), within 3 % of its
// largest value until the far edges' reflection returns. The stage's energy budget
// closes within 1e-3 of the hold's work (the strain energy the excavation releases,
// counted in external work).
TEST(Excavation, RelaxedExcavationMatchesTheRampedCavityResponse) {
  const CavityRun r = run_cavity(2e-3);
  ASSERT_GT(r.times.size(), 50u);
  const double work = r.solved.probe("W_ext"), error = r.solved.probe("E_err");
  std::printf("relaxed cavity: u_r(2a) largest %.4g mm, worst difference %.3g %%; external work %.5g J, energy "
              "error %.3g J\n",
              1e3 * r.peak, 100 * r.worst / r.peak, work, error);
  EXPECT_LE(r.worst, 0.03 * r.peak);
  EXPECT_GT(work, 0);
  EXPECT_LE(std::abs(error), 1e-3 * work);
}

// A history point in rock that an excavation removes is refused when the model is built,
// at the history's line, before anything runs.
TEST(Excavation, HistoryPointInTheExcavationIsRefused) {
  coupling::Scene scene = io::load_deck(kDeck, {}, {});
  scene.histories.push_back({"inside", "displacement_x", Vec2(0.5, 0.5), "", 99});
  try {
    (void)coupling::start_simulation(scene, {});
    FAIL() << "a history point in the excavation was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 99);
    EXPECT_NE(std::string(e.what()).find("lies in the excavation of line"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace nmmkit::testing
