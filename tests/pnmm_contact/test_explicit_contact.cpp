// PNMM contact in the explicit scheme (coupling/explicit_central.cpp): forces from the
// current displacement, return mapping onto Coulomb, no iteration. A block on walls
// inclined at 20°, 30°, 45° and 60° under vertical gravity (the wall normal along no axis)
// against s(t) = ½ g (sin θ − cos θ tan φ) t², the same block sticking for φ > θ, and a
// head-on collision of two blocks against momentum and energy conservation.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>

#include "coupling/model.hpp"
#include "coupling/fragments.hpp"
#include "coupling/stepper.hpp"
#include "io/deck.hpp"
#include "pnmm/particle_integrals.hpp"

namespace nmmkit::testing {
namespace {

using Params = std::map<std::string, std::string>;
constexpr double kPi = 3.14159265358979323846;

struct DeckRun {
  std::unique_ptr<coupling::Scene> scene;
  std::unique_ptr<coupling::Model> model;
  std::unique_ptr<coupling::Stepper> stepper;
  std::vector<coupling::StageReport> reports;
};

DeckRun build(const std::string& deck, const Params& params) {
  DeckRun r;
  r.scene = std::make_unique<coupling::Scene>(io::load_deck(std::string(NMMKIT_SOURCE_DIR) + "/" + deck, params, {}));
  r.model = coupling::build_model(*r.scene, {});
  r.stepper = std::make_unique<coupling::Stepper>(*r.model, Logger{});
  return r;
}

double probe(const DeckRun& r, const std::string& name) {
  for (const auto& p : r.model->probes)
    if (p.name == name) return r.stepper->probe(p);
  throw std::runtime_error("no probe " + name);
}

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/// Runs tests/pnmm_contact/decks/incline.lua and returns the centre's displacement down
/// the slope (m) at the end, and its magnitude in *moved.
double slide_down(const Params& p, double theta_deg, double* moved = nullptr) {
  DeckRun r = build("tests/pnmm_contact/decks/incline.lua", p);
  for (const auto& stage : r.scene->stages) r.reports.push_back(r.stepper->dynamic_stage(stage));
  const double th = theta_deg * kPi / 180, ux = probe(r, "ux"), uy = probe(r, "uy");
  if (moved) *moved = std::hypot(ux, uy);
  if (p.count("scheme") && p.at("scheme") == "newmark") return -(ux * std::cos(th) + uy * std::sin(th));
  EXPECT_EQ(r.reports.back().scheme, "explicit");
  EXPECT_EQ(r.reports.back().max_open_close, 0);
  // The energy budget closes: gravity's work = kinetic + internal + springs + friction +
  // dashpots, within the 1 % (measured 0.004 % at 30°, 0.14–0.8 % at 60° and for
  // the sticking blocks: the shear spring energy a point loses when it opens, as the
  // law restarts its spring, is not counted, and it grows with the ringing on the wall).
  const auto& e = r.reports.back().budget;
  EXPECT_LT(std::abs(e.closing), 1e-2 * std::max(e.external, 1e-12)) << "closing " << e.closing << " J of " << e.external;
  return -(ux * std::cos(th) + uy * std::sin(th));
}

// The slide for φ = θ/2 and 0.65 θ at t = 0.5 s. Measured within 0.5 % (0.05 % for most):
// the elastic block adds its settling on the contact springs (µm) and the ringing of its
// drop onto them. Tolerance 2 % (the issue's). Closer to θ the friction deficit of that
// ringing (stick phases of points whose normal stress dips) is magnified by tan φ /
// (tan θ − tan φ): at φ = 0.8 θ the slide runs 2–10 % long (open; see the issue note).
/// The slide at t = 0.5 s for walls at 20°, 30°, 45°, 60° and φ = θ/2, 0.65 θ against
/// ½ g (sin θ − cos θ tan φ) t², within `tolerance` (relative), with the deck's scheme
/// ("explicit" unless `scheme` names one).
void expect_slides_as_closed_form(const std::string& scheme, double tolerance) {
  const double T = 0.5, g = 9.81;
  for (const double theta : {20.0, 30.0, 45.0, 60.0})
    for (const double f : {0.5, 0.65}) {
      const double phi = f * theta;
      const double th = theta * kPi / 180, ph = phi * kPi / 180;
      const double exact = 0.5 * g * (std::sin(th) - std::cos(th) * std::tan(ph)) * T * T;
      Params p = {{"theta", num(theta)}, {"phi", num(phi)}, {"time", num(T)}};
      if (!scheme.empty()) p["scheme"] = scheme;
      const double s = slide_down(p, theta);
      std::printf("%s theta %.0f, phi %.2f: slide %.5f m, closed form %.5f m (%+.3f %%)\n",
                  scheme.empty() ? "explicit" : scheme.c_str(), theta, phi, s, exact, 100 * (s / exact - 1));
      EXPECT_NEAR(s / exact, 1.0, tolerance) << scheme << " theta " << theta << ", phi " << phi;
    }
}

TEST(ExplicitContact, BlockSlidesDownInclinedWallsAsTheClosedForm) { expect_slides_as_closed_form("", 0.02); }

// The same slides under Newmark (the deck's dt = 1 ms, average acceleration, the
// open-close iteration with step cuts). The issue measured under a tenth of the closed
// form, with thousands of step cuts; now +0.26 … +0.66 % to 45° and −0.9 / −2.6 % at 60°
// (φ = 30°, 39°). Tolerance 3 %: the measured worst with a margin; the cause of the 60°
// deficit (slower than the closed form, as a stick phase would give) is not traced.
TEST(ExplicitContact, BlockSlidesDownInclinedWallsUnderNewmarkToo) { expect_slides_as_closed_form("newmark", 0.03); }

// φ = 1.25 θ: the block must stay. Gravity is raised over 0.05 s (param ramp): applied at
// once it drops the block onto its contact springs, whose force then rings between 0 and
// twice the weight and lets the block slip at the dips (a property of that start, not of
// the contact). Measured 0.6–7 µm (the elastic settling); bound 1e-4 of the 0.5 m block.
// 45° gained energy in an earlier version and was left out; it now settles as the others
// (2.3 µm, and KE 6e-24 J after 1 s). Which later change cured it was not traced, so the
// case is in again to guard against its return.
TEST(ExplicitContact, BlockSticksOnInclinedWallsWhenFrictionExceedsTheSlope) {
  for (const double theta : {20.0, 30.0, 45.0, 60.0}) {
    double moved = 0;
    slide_down({{"theta", num(theta)}, {"phi", num(1.25 * theta)}, {"time", "0.3"}, {"ramp", "0.05"}}, theta, &moved);
    std::printf("theta %.0f, phi %.2f: moved %.3g m\n", theta, 1.25 * theta, moved);
    EXPECT_LT(moved, 1e-4 * 0.5) << "theta " << theta;
  }
}

// Two equal blocks, the left one at 1 m/s into the other at rest (decks/collide.lua),
// with the contact dashpots and the PNMM elements' damping off: contact forces are equal
// and opposite, so momentum is kept to rounding (bound 1e-12), and the collision is
// elastic: the kinetic and strain energy after it (the blocks apart again) within 5 % of
// before (measured −0.13 %). With the default fracture_damping
// (0.15) the blocks' ringing after the impact is damped: -7.4 %, and momentum is still
// kept (the damping is internal to each block).
TEST(ExplicitContact, HeadOnCollisionConservesMomentumAndEnergy) {
  DeckRun r = build("tests/pnmm_contact/decks/collide.lua",
                    {{"scheme", "explicit"}, {"damping", "0"}, {"fd", "0"}, {"time", "0.02"}});
  coupling::Model& m = *r.model;
  auto& z = m.pnmm;
  ASSERT_EQ(z.n_blocks, 2);
  for (Id p = 0; p < z.particles.size(); ++p) {
    if (z.particles.centroid[p].x() > 1.0) continue;
    const auto dofs = m.space->dofs(z.particles.element[p]);
    for (int k = 0; k < 3; ++k) m.velocity[dofs[2 * k]] = 1.0, m.velocity[dofs[2 * k + 1]] = 0;
  }
  auto momentum = [&] {
    Vec2 P(0, 0);
    for (Id e = 0; e < m.n_elements(); ++e) {
      const auto& ids = z.topology.element_particles[e];
      if (ids.empty()) continue;
      const auto mass = pnmm::particle_lumped_mass(*m.space, e, ids, z.particles, z.rho, m.scene->thickness);
      const auto v = m.space->gather(e, m.velocity);
      for (int k = 0; k < 3; ++k) P += mass[2 * k] * v.segment<2>(2 * k);
    }
    return P;
  };
  const Vec2 P0 = momentum();
  double max_dev = 0, e0 = -1;
  bool touched = false;
  for (const auto& stage : r.scene->stages)
    r.reports.push_back(r.stepper->dynamic_stage(stage, [&](const coupling::StepInfo&) {
      if (e0 < 0) e0 = r.stepper->kinetic_energy() + r.stepper->strain_energy();
      max_dev = std::max(max_dev, (momentum() - P0).norm());
      for (const auto& s : r.stepper->contact_states()) touched = touched || s.mode != nmm::InterfaceState::Open;
    }));
  const double e1 = r.stepper->kinetic_energy() + r.stepper->strain_energy();
  std::printf("collision (explicit): |dP|max/P0 = %.3g, energy %.6g -> %.6g J (%+.2f %%)\n", max_dev / P0.norm(), e0,
              e1, 100 * (e1 / e0 - 1));
  EXPECT_TRUE(touched);
  EXPECT_LT(max_dev, 1e-12 * P0.norm());
  EXPECT_NEAR(e1 / e0, 1.0, 0.05);
}

// The same collision with the library's defaults (contact dashpots, fracture damping):
// the energy budget's history quantities. Every step's closing error within 1 % of the
// initial kinetic energy (the budget is exact for the dissipation and trapezoidal for
// the works: the measured final error is what summary.json reports), the dissipated works
// never decrease, and the last step's energy_error is the stage report's closing error.
TEST(ExplicitContact, EnergyBudgetHistoriesCloseEveryStep) {
  DeckRun r = build("tests/pnmm_contact/decks/collide.lua", {{"scheme", "explicit"}, {"time", "0.02"}});
  coupling::Model& m = *r.model;
  auto& z = m.pnmm;
  for (Id p = 0; p < z.particles.size(); ++p) {
    if (z.particles.centroid[p].x() > 1.0) continue;
    const auto dofs = m.space->dofs(z.particles.element[p]);
    for (int k = 0; k < 3; ++k) m.velocity[dofs[2 * k]] = 1.0, m.velocity[dofs[2 * k + 1]] = 0;
  }
  auto probe = [&](const char* q) {
    coupling::HistoryProbe p;
    p.quantity = q;
    return r.stepper->probe(p);
  };
  double e0 = -1, worst = 0, damping = 0, dashpots = 0, last_error = 0;
  bool monotone = true;
  for (const auto& stage : r.scene->stages)
    r.reports.push_back(r.stepper->dynamic_stage(stage, [&](const coupling::StepInfo&) {
      if (e0 < 0) e0 = r.stepper->kinetic_energy();
      last_error = probe("energy_error");
      worst = std::max(worst, std::abs(last_error));
      monotone = monotone && probe("damping_work") >= damping && probe("dashpot_work") >= dashpots;
      damping = probe("damping_work");
      dashpots = probe("dashpot_work");
    }));
  ASSERT_EQ(r.reports.size(), 1u);
  std::printf("collision budget: worst |error| %.3g J of %.4g J; damping %.4g J, dashpots %.4g J\n", worst, e0, damping,
              dashpots);
  EXPECT_LT(worst, 0.01 * e0);
  EXPECT_TRUE(monotone);
  EXPECT_GT(damping, 0.0);
  EXPECT_EQ(last_error, r.reports[0].budget.closing);
  EXPECT_EQ(probe("external_work"), r.reports[0].budget.external);
}

// Step control (explicit_central.cpp): a grid step above the critical one, where no fine
// region subcycles, is taken in N equal base sub-steps within 0.95 Δt_crit. The spalling
// bar (examples/spalling_bar, all PNMM, critical 5.38e-7 s) with Δ = 2.1e-6 s takes each
// step in N = 5 sub-steps of 4.2e-7 s (halvings would take 8 of 2.6e-7 s), and that is
// the run with dt = 4.2e-7 s itself: to 0.189 ms (the pulse past mid-bar and at the
// spall zone, the bar elastic until 0.24 ms) the histories at the common times agree to
// 1e-9 of their peaks (only the sub-steps' times are formed differently,
// t0 + (s − 1 + p/ticks) Δ against t0 + s Δ/5, a few ulps; measured 6e-15).
TEST(ExplicitContact, GridStepAboveTheBoundIsTakenInEqualSubSteps) {
  struct Run {
    std::vector<std::array<double, 3>> rows;  // sxx_mid, sxx_spall, Ek after each grid step
    coupling::StageReport report;
  };
  auto run = [&](const char* dt) {
    DeckRun r = build("examples/spalling_bar/deck.lua",
                      {{"scheme", "explicit"}, {"dt", dt}, {"time", "1.89e-4"}, {"every", "100000"}});
    Run out;
    for (const auto& stage : r.scene->stages)
      out.report = r.stepper->dynamic_stage(stage, [&](const coupling::StepInfo&) {
        out.rows.push_back({probe(r, "sxx_mid"), probe(r, "sxx_spall"), probe(r, "Ek")});
      });
    return out;
  };
  const Run coarse = run("2.1e-6"), fine = run("4.2e-7");
  ASSERT_EQ(coarse.report.steps, 90);
  ASSERT_EQ(fine.report.steps, 450);
  EXPECT_EQ(coarse.report.base_substeps, 5);
  EXPECT_EQ(coarse.report.explicit_substeps, 450);
  EXPECT_EQ(fine.report.base_substeps, 1);
  EXPECT_EQ(fine.report.explicit_substeps, 450);
  std::array<double, 3> peak{0, 0, 0}, worst{0, 0, 0};
  for (const auto& row : fine.rows)
    for (int q = 0; q < 3; ++q) peak[q] = std::max(peak[q], std::abs(row[q]));
  for (size_t k = 0; k < coarse.rows.size(); ++k)
    for (int q = 0; q < 3; ++q)
      worst[q] = std::max(worst[q], std::abs(coarse.rows[k][q] - fine.rows[5 * k + 4][q]));
  std::printf("5 base sub-steps against dt / 5: largest difference / peak: sxx_mid %.3g (peak %.4g Pa), sxx_spall "
              "%.3g (peak %.4g Pa), Ek %.3g (peak %.4g J)\n",
              worst[0] / peak[0], peak[0], worst[1] / peak[1], peak[1], worst[2] / peak[2], peak[2]);
  for (int q = 0; q < 3; ++q) {
    EXPECT_GT(peak[q], 0.0);
    EXPECT_LT(worst[q], 1e-9 * peak[q]);
  }
}

// Subcycling (coupling/fine_region.hpp): the blocks 0.06 m apart, beyond the contact
// search's margin (half a particle, 0.025 m); the left one at 10 m/s into a right one
// three times as long, on 0.1 m covers cut by the gap (so that the dofs that need the
// fine step are few enough for subcycling to pay: 88 of about 1500), without mass
// scaling (a scaled mass is not the particles' the test sums momentum with: with it both
// runs drift by 3.7e-6 P0). The stage's grid step is 4e-5 s, taken in sub-steps as the
// step needs (no scheme key): the covers cut at the gap need h = 1e-5 s, the others
// allow 2e-5 s, so every step subcycles (a run that never subcycles fails the first
// check). The contact dashpots are off; the PNMM elements keep the default fracture
// damping (0.15), which subcycling needs (below):
// - momentum is kept to rounding (the fine dofs and the halo take the same fine-step
//   impulse of the active elements, their elastic and their damping forces): bound
//   1e-12 P0, measured 1.4e-14 (as one step for all; before the halo took the damping's
//   share, 4e-4 P0);
// - it is the collision of one step for all (subcycle = false: each grid step in equal
//   base sub-steps within the bound, explicit_central.cpp): each block's momentum after it within 1 %
//   of the incoming momentum (measured 0.22 %), and the kinetic and strain energy after
//   it within 1 % of the initial one of that run's (measured 0.33 %; both keep about
//   92 %: the fracture damping takes the collision's ringing).
// Without any damping (fd = 0) the halo's linear drift is weakly unstable: this run's
// energy grew 1.5 % in the 4 ms after the blocks parted and diverged at 36 ms (one step
// for all keeps it to 0.01 %). So an undamped fine region is taken as one step for all:
// the same bits as subcycle = false, and the log says how many steps.
TEST(ExplicitContact, SubcycledCollisionConservesMomentumAndMatchesOneStepForAll) {
  struct Result {
    Vec2 P0, left, right;
    double max_dev = 0, e0 = -1, e1 = 0;
    coupling::StageReport report;
  };
  auto run = [&](const char* subcycle, const char* fracture_damping) {
    DeckRun r = build("tests/pnmm_contact/decks/collide.lua",
                      {{"scheme", "explicit"}, {"damping", "0"}, {"fd", fracture_damping}, {"gap", "0.06"},
                       {"time", "0.02"}, {"L", "4"}, {"h", "0.1"}, {"mam", "0"}, {"grid", "4e-5"},
                       {"subcycle", subcycle}});
    coupling::Model& m = *r.model;
    auto& z = m.pnmm;
    for (Id p = 0; p < z.particles.size(); ++p) {
      if (z.particles.centroid[p].x() > 1.0) continue;
      const auto dofs = m.space->dofs(z.particles.element[p]);
      for (int k = 0; k < 3; ++k) m.velocity[dofs[2 * k]] = 10.0, m.velocity[dofs[2 * k + 1]] = 0;
    }
    // The momentum of the particles left (x < 1) and right of the gap.
    auto momentum = [&](bool left) {
      Vec2 P(0, 0);
      for (Id e = 0; e < m.n_elements(); ++e) {
        const auto& ids = z.topology.element_particles[e];
        if (ids.empty() || (z.particles.centroid[ids.front()].x() < 1.0) != left) continue;
        const auto mass = pnmm::particle_lumped_mass(*m.space, e, ids, z.particles, z.rho, m.scene->thickness);
        const auto v = m.space->gather(e, m.velocity);
        for (int k = 0; k < 3; ++k) P += mass[2 * k] * v.segment<2>(2 * k);
      }
      return P;
    };
    Result out;
    out.P0 = momentum(true) + momentum(false);
    for (const auto& stage : r.scene->stages)
      r.reports.push_back(r.stepper->dynamic_stage(stage, [&](const coupling::StepInfo&) {
        if (out.e0 < 0) out.e0 = r.stepper->kinetic_energy() + r.stepper->strain_energy();
        out.max_dev = std::max(out.max_dev, (momentum(true) + momentum(false) - out.P0).norm());
      }));
    out.e1 = r.stepper->kinetic_energy() + r.stepper->strain_energy();
    out.left = momentum(true);
    out.right = momentum(false);
    out.report = r.reports.at(0);
    return out;
  };
  const Result sub = run("1", "0.15"), one = run("0", "0.15");
  const double P0 = sub.P0.norm();
  std::printf("subcycled collision: %ld of %ld steps subcycled (%ld fine dofs at most); |dP|max/P0 = %.3g (one step: "
              "%.3g); energy %+.3f %% (%+.3f %%; friction %.4g J of %.4g); left block's momentum after %.6g vs "
              "%.6g, right %.6g vs %.6g\n",
              sub.report.subcycled_steps, sub.report.coarse_steps, sub.report.max_fine_dofs, sub.max_dev / P0,
              one.max_dev / P0, 100 * (sub.e1 / sub.e0 - 1), 100 * (one.e1 / one.e0 - 1), one.report.budget.friction,
              one.e0, sub.left.x(), one.left.x(),
              sub.right.x(), one.right.x());
  EXPECT_GT(sub.report.subcycled_steps, sub.report.coarse_steps / 4);
  EXPECT_EQ(one.report.subcycled_steps, 0);
  EXPECT_LT(sub.max_dev, 1e-12 * P0);
  EXPECT_NEAR(sub.e1 / sub.e0, one.e1 / one.e0, 0.01);
  EXPECT_LT((sub.left - one.left).norm(), 0.01 * P0);
  EXPECT_LT((sub.right - one.right).norm(), 0.01 * P0);
  EXPECT_GT(sub.right.x(), 0.5 * P0);  // the collision happened: the right block took most of it

  // Undamped: no step subcycles. The stage sees at its start that no fine region can take
  // the fine steps alone, so it cuts the grid step into equal base sub-steps within the
  // bound (StageReport::base_substeps; a step that would subcycle later is taken as one
  // step for all, subcycle_undamped): the same bits as subcycle = false.
  const Result plain = run("1", "0"), plain_one = run("0", "0");
  std::printf("undamped: %ld subcycled, %ld taken as one step for all; energy %+.4f %% (one step for all %+.4f %%)\n",
              plain.report.subcycled_steps, plain.report.subcycle_undamped, 100 * (plain.e1 / plain.e0 - 1),
              100 * (plain_one.e1 / plain_one.e0 - 1));
  EXPECT_EQ(plain.report.subcycled_steps, 0);
  EXPECT_GT(plain.report.base_substeps, 1);
  EXPECT_EQ(sub.report.base_substeps, 1);  // the damped run subcycles its halvings instead
  EXPECT_EQ(plain.e1, plain_one.e1);
  EXPECT_EQ(plain.right.x(), plain_one.right.x());
}

// Burst measures (coupling/fragments.hpp): of the two blocks of decks/collide.lua (equal,
// all PNMM) the heavier is the rock mass and the other the fragment; given a rigid
// velocity (1, 0.5) m/s on its covers, it reports the mass ρ A t of its 0.99 m x 0.5 m
// rectangle, that velocity and ½ m |v|², to rounding (1e-12 relative: sums over ~300
// particles). With a second gap (three blocks) the two lighter blocks are the fragments.
TEST(Fragments, AMovingBlockReportsItsMassVelocityAndKineticEnergy) {
  DeckRun r = build("tests/pnmm_contact/decks/collide.lua", {{"scheme", "explicit"}});
  coupling::Model& m = *r.model;
  auto frags = coupling::fragments(m);
  ASSERT_EQ(frags.size(), 1u);
  const Id block = frags[0].block;
  const auto& z = m.pnmm;
  const Vec2 v(1.0, 0.5);
  for (Id p = 0; p < z.particles.size(); ++p) {
    if (z.particles.block[p] != block) continue;
    const auto dofs = m.space->dofs(z.particles.element[p]);
    for (int k = 0; k < 3; ++k) m.velocity[dofs[2 * k]] = v.x(), m.velocity[dofs[2 * k + 1]] = v.y();
  }
  frags = coupling::fragments(m);
  ASSERT_EQ(frags.size(), 1u);
  const double mass = 2000 * 0.99 * 0.5 * 1.0;
  std::printf("fragment: %ld particles, %.15g kg, v (%.15g, %.15g), Ek %.15g J\n", frags[0].particles, frags[0].mass,
              frags[0].velocity.x(), frags[0].velocity.y(), frags[0].kinetic_energy);
  EXPECT_NEAR(frags[0].mass, mass, 1e-12 * mass);
  EXPECT_NEAR((frags[0].velocity - v).norm(), 0.0, 1e-12);
  EXPECT_NEAR(frags[0].kinetic_energy, 0.5 * mass * v.squaredNorm(), 1e-12 * mass);
  const Vec2 centre = frags[0].centroid.x() > 1 ? Vec2(1.505, 0.25) : Vec2(0.495, 0.25);
  EXPECT_NEAR((frags[0].centroid - centre).norm(), 0.0, 1e-12);
  const coupling::FragmentSummary s = coupling::summarize(frags, 1.0);
  EXPECT_EQ(s.ejected, 1);  // 1.118 m/s > 1 m/s
  EXPECT_NEAR(s.max_speed, v.norm(), 1e-12);
  EXPECT_EQ(coupling::summarize(frags, 2.0).ejected, 0);
  // Into an opening only: ahead of the fragment (along v) it is ejected, behind it not.
  EXPECT_EQ(coupling::summarize(frags, 1.0, frags[0].centroid + 3 * v).ejected, 1);
  EXPECT_EQ(coupling::summarize(frags, 1.0, frags[0].centroid - 3 * v).ejected, 0);

  DeckRun three = build("tests/pnmm_contact/decks/collide.lua", {{"scheme", "explicit"}, {"gaps", "2"}});
  ASSERT_EQ(three.model->pnmm.n_blocks, 3);
  const auto two = coupling::fragments(*three.model);
  ASSERT_EQ(two.size(), 2u);
  for (const auto& f : two) EXPECT_GT(f.centroid.x(), 1.0);  // the right pieces; the left block is the rock mass
}

// The failure depth (coupling::failure_depth): two links marked broken at known places
// of decks/collide.lua's left block, measured from its "left" edge (x = 0, centre
// (0, 0.25)): each lands in the sector of its angle about that centre, at the distance of
// its facet's midpoint from the edge (its x), exactly; the other sectors stay 0.
TEST(Fragments, FailureDepthIsTheFarthestBrokenLinkPerSector) {
  auto scene = std::make_unique<coupling::Scene>(
      io::load_deck(std::string(NMMKIT_SOURCE_DIR) + "/tests/pnmm_contact/decks/collide.lua", {}, {}));
  scene->fragments.surface = "left";
  auto model = coupling::build_model(*scene, {});
  auto& L = model->pnmm.links;
  auto nearest = [&](const Vec2& x) {
    Id best = -1;
    for (Id l = 0; l < L.size(); ++l)
      if (best < 0 || (0.5 * (L.p[l] + L.q[l]) - x).norm() < (0.5 * (L.p[best] + L.q[best]) - x).norm()) best = l;
    return best;
  };
  const Id a = nearest({0.3, 0.4}), b = nearest({0.6, 0.1});
  L.state[a] = L.state[b] = pnmm::LinkState::Tension;
  const auto depth = coupling::failure_depth(*model, 8);
  ASSERT_EQ(depth.size(), 8u);
  const Vec2 ma = 0.5 * (L.p[a] + L.q[a]), mb = 0.5 * (L.p[b] + L.q[b]);
  EXPECT_EQ(depth[0], ma.x());  // atan2(0.15, 0.3): 27 degrees
  EXPECT_EQ(depth[7], mb.x());  // atan2(-0.15, 0.6): 346 degrees
  for (int k = 1; k < 7; ++k) EXPECT_EQ(depth[k], 0.0) << k;
}

}  // namespace
}  // namespace nmmkit::testing
