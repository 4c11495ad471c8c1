// Joints (issue 3, item 4): interface springs with Mohr-Coulomb slip and a tension
// cut-off between the faces of a joint, and normal contact on a traction-free crack,
// found by open-close iteration in static stages and Newmark steps. Coarse covers keep
// every test to a fraction of a second.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "coupling/model.hpp"
#include "coupling/stepper.hpp"
#include "common/input_error.hpp"
#include "io/deck.hpp"

namespace nmmkit::testing {
namespace {

using coupling::Stage;
using nmm::InterfaceState;
using Params = std::map<std::string, std::string>;

std::string deck_path(const std::string& name) {
  return std::string(NMMKIT_SOURCE_DIR) + "/tests/joints/decks/" + name;
}

/// A deck run in-process; `step` is called after the static stages and after every
/// dynamic step.
struct JointRun {
  std::unique_ptr<coupling::Scene> scene;
  std::unique_ptr<coupling::Model> model;
  std::unique_ptr<coupling::Stepper> stepper;
  std::vector<coupling::StageReport> reports;

  double probe(const std::string& name) const {
    for (const auto& p : model->probes)
      if (p.name == name) return stepper->probe(p);
    throw std::invalid_argument("no history named " + name);
  }
  int count(InterfaceState::Mode mode) const {
    int n = 0;
    for (const auto& s : stepper->interface_states())
      for (auto m : s.mode) n += m == mode;
    return n;
  }
};

JointRun run_joint(const std::string& deck, const Params& params, const std::function<void(JointRun&)>& step = {}) {
  JointRun r;
  r.scene = std::make_unique<coupling::Scene>(io::load_deck(deck_path(deck), params, {}));
  r.model = coupling::build_model(*r.scene, {});
  r.stepper = std::make_unique<coupling::Stepper>(*r.model, Logger{});
  for (const auto& stage : r.scene->stages) {
    if (stage.kind == Stage::Kind::Static) {
      r.reports.push_back(r.stepper->static_stage());
      if (step) step(r);
    }
    if (stage.kind == Stage::Kind::ResetDisplacement) r.stepper->reset_displacement();
    if (stage.kind == Stage::Kind::Dynamic)
      r.reports.push_back(r.stepper->dynamic_stage(stage, [&](const coupling::StepInfo&) {
        if (step) step(r);
      }));
  }
  return r;
}

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// A block pressed on a joint by sn and sheared by a slowly ramped tau (uniform stress):
// no point slides below tau_c = c + sn tan(phi); all slide at it. Newmark finds the
// states by open-close iteration, the explicit scheme by return mapping each step.
void block_slides_at_mohr_coulomb_strength(const std::string& scheme) {
  const double sn = 1e6, c = 0.2e6, phi = 30, tau_end = 0.9e6, T = 0.1, t1 = 0.02;
  const double tau_c = c + sn * std::tan(phi * M_PI / 180);
  const double ks = 10e9, G = 10e9;  // joint shear stiffness; rock E/2 (nu = 0)
  struct Row {
    double tau, slip;
    int sliding, open;
  };
  std::vector<Row> rows;
  const JointRun r = run_joint("slide.lua", {{"sn", num(sn)}, {"c", num(c)}, {"phi", num(phi)}, {"tau_end", num(tau_end)},
                                  {"T", num(T)}, {"t1", num(t1)}, {"scheme", scheme}},
                    [&](JointRun& s) {
                      const double t = s.model->time, rate = tau_end / (T - t1 / 2);
                      const double tau = t < t1 ? rate * t * t / (2 * t1) : rate * (t - t1 / 2);
                      rows.push_back({tau, s.probe("ux_above") - s.probe("ux_below"),
                                      s.count(InterfaceState::Slide), s.count(InterfaceState::Open)});
                    });
  ASSERT_FALSE(r.model->interfaces.empty());
  const int points = 2 * static_cast<int>(r.model->interfaces.size());
  double onset = -1, all = -1;
  for (const auto& row : rows) {
    if (row.tau < 0.98 * tau_c) {
      EXPECT_EQ(row.open, 0) << "tau = " << row.tau;
      EXPECT_EQ(row.sliding, 0) << "tau = " << row.tau;
      // Elastic slip: the joint spring plus the rock's shear over the probes' 0.1 m.
      const double elastic = row.tau * (1 / ks + 0.1 / G);
      if (row.tau > 0.1 * tau_c) {
        EXPECT_NEAR(row.slip, elastic, 0.05 * elastic) << "tau = " << row.tau;
      }
    }
    if (onset < 0 && row.sliding > 0) {
      onset = row.tau;
      // Uniform stress: every point slides at once. The explicit step resolves the waves
      // that the joint's release sends through the block, so its points follow within a
      // few steps (checked below).
      if (scheme == "newmark") {
        EXPECT_EQ(row.sliding, points) << "uniform stress: every point slides at once";
      }
    }
    if (all < 0 && row.sliding == points) all = row.tau;
  }
  ASSERT_GT(onset, 0) << "never slid";
  EXPECT_LT(all, 1.01 * tau_c) << "every point slides within 1 % of the strength";
  std::printf("%s: slide onset: tau = %.5g Pa, c + sn tan(phi) = %.5g Pa (ratio %.4f); open-close max %d, total %ld\n",
              scheme.c_str(), onset, tau_c, onset / tau_c, r.reports.back().max_open_close,
              r.reports.back().total_open_close);
  EXPECT_NEAR(onset / tau_c, 1.0, 0.02);
  // Beyond the strength the block runs away: slip far above the elastic value.
  EXPECT_GT(rows.back().slip, 20 * tau_end / ks);
  if (scheme == "newmark") {
    EXPECT_GE(r.reports.back().max_open_close, 2);  // the step where the states changed
  }
}

TEST(Joints, BlockSlidesAtMohrCoulombStrength) { block_slides_at_mohr_coulomb_strength("newmark"); }
TEST(Joints, BlockSlidesAtMohrCoulombStrengthExplicit) { block_slides_at_mohr_coulomb_strength("explicit"); }

// Transmission across a joint of normal stiffness kn: |T| = [1 + (omega Z / 2 kn)^2]^(-1/2),
// from the Fourier component at omega of the transmitted stress over that of the same run
// without the joint.
std::complex<double> fourier(const std::vector<double>& t, const std::vector<double>& v, double omega) {
  std::complex<double> s = 0;
  for (size_t i = 1; i < t.size(); ++i) {
    const double dt = t[i] - t[i - 1];
    s += 0.5 * dt * (v[i] * std::exp(std::complex<double>(0, -omega * t[i])) +
                     v[i - 1] * std::exp(std::complex<double>(0, -omega * t[i - 1])));
  }
  return s;
}

void wave_transmission_across_normal_spring(const std::string& scheme) {
  const double f = 5000, omega = 2 * M_PI * f, rho = 2650, E = 60e9;
  const double Z = rho * std::sqrt(E / rho);
  auto record = [&](const Params& p, JointRun* out = nullptr) {
    std::vector<double> t, s;
    JointRun r = run_joint("wave.lua", p, [&](JointRun& x) {
      t.push_back(x.model->time);
      s.push_back(x.probe("sxx"));
    });
    if (out) *out = std::move(r);
    return std::abs(fourier(t, s, omega));
  };
  const double reference = record({{"f", num(f)}, {"scheme", scheme}});
  for (const double ratio : {0.25, 0.5, 1.0, 2.0}) {
    const double kn = ratio * omega * Z;
    JointRun r;
    const double a = record({{"f", num(f)}, {"kn", num(kn)}, {"scheme", scheme}}, &r);
    ASSERT_FALSE(r.model->interfaces.empty());
    const double x = omega * Z / (2 * kn);
    const double theory = 1 / std::sqrt(1 + x * x);
    std::printf("%s: kn/(omega Z) = %.2f: |T| = %.4f, theory %.4f (error %+.2f%%); steps %ld, solves %d, "
                "factorisations %d\n",
                scheme.c_str(), ratio, a / reference, theory, 100 * (a / reference / theory - 1),
                r.reports.back().steps, r.reports.back().solves, r.reports.back().factorizations);
    EXPECT_NEAR(a / reference / theory, 1.0, 0.03) << scheme << ", kn/(omega Z) = " << ratio;
    if (scheme == "newmark") {
      // A linear joint that stays in stick: one open-close iteration a step, factorised once.
      EXPECT_EQ(r.reports.back().max_open_close, 1);
      EXPECT_EQ(r.reports.back().factorizations, 1);
    } else {
      EXPECT_EQ(r.reports.back().max_open_close, 0);  // no iteration
    }
  }
}

TEST(Joints, WaveTransmissionAcrossNormalSpring) { wave_transmission_across_normal_spring("newmark"); }
TEST(Joints, WaveTransmissionAcrossNormalSpringExplicit) { wave_transmission_across_normal_spring("explicit"); }

/// The least face gap δn over the Gauss points of the crack's pieces (m; < 0: overlap).
double min_gap(const JointRun& r) {
  Eigen::VectorXd d;
  r.stepper->total_displacement(d);
  double g = 1e300;
  for (const auto& p : r.model->interfaces)
    for (const Vec2& x : nmm::interface_gauss_points(p)) g = std::min(g, nmm::interface_jump(*r.model->space, p, x, d).normal);
  return g;
}

// A traction-free crack: pressed closed it carries the compression without
// interpenetrating; pulled it opens and carries nothing.
TEST(Joints, CrackContactClosedAndOpen) {
  const double u0 = 1e-4, E = 20e9, H = 2.0;
  {
    const JointRun r = run_joint("crack.lua", {{"uy", num(-u0)}});
    ASSERT_FALSE(r.model->interfaces.empty());
    const double gap = min_gap(r);
    std::printf("crack pressed: gap %.3g m (%.2g of u0), syy %.5g / %.5g Pa (expected %.5g)\n", gap, gap / u0,
                r.probe("syy_above"), r.probe("syy_below"), -E * u0 / H);
    EXPECT_GT(gap, -1e-3 * u0);
    EXPECT_NEAR(r.probe("syy_above"), -E * u0 / H, 0.01 * E * u0 / H);
    EXPECT_NEAR(r.probe("syy_below"), -E * u0 / H, 0.01 * E * u0 / H);
    EXPECT_EQ(r.count(InterfaceState::Open), 0);
  }
  {
    const JointRun r = run_joint("crack.lua", {{"uy", num(u0)}});
    const double gap = min_gap(r);
    std::printf("crack pulled: gap %.4g m, syy %.3g / %.3g Pa; open-close %d\n", gap, r.probe("syy_above"),
                r.probe("syy_below"), r.reports.back().max_open_close);
    EXPECT_NEAR(gap, u0, 0.01 * u0);
    EXPECT_LT(std::abs(r.probe("syy_above")), 1e-6 * E * u0 / H);
    EXPECT_LT(std::abs(r.probe("syy_below")), 1e-6 * E * u0 / H);
    EXPECT_EQ(r.count(InterfaceState::Open), 2 * static_cast<int>(r.model->interfaces.size()));
    EXPECT_GE(r.reports.back().max_open_close, 2);
  }
}

// The explicit scheme refuses joints with a message that names the way out.
}  // namespace
}  // namespace nmmkit::testing
