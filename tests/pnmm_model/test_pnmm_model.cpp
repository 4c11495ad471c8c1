// PNMM in the one global system (issue 4): a PNMM zone that never breaks reproduces pure
// NMM (static to 1e-10, dynamic histories to rounding: see MassIsExact...), and fracture
// splits elements and covers without moving the displacement field or changing momentum.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>

#include "coupling/fracture.hpp"
#include "coupling/model.hpp"
#include "coupling/stepper.hpp"
#include "io/deck.hpp"
#include "pnmm/particle_integrals.hpp"
#include "pnmm/strength.hpp"

namespace nmmkit::testing {
namespace {

using Params = std::map<std::string, std::string>;

struct ModelRun {
  std::unique_ptr<coupling::Scene> scene;
  std::unique_ptr<coupling::Model> model;
  std::unique_ptr<coupling::Stepper> stepper;
};

ModelRun build(const Params& params) {
  ModelRun r;
  r.scene = std::make_unique<coupling::Scene>(
      io::load_deck(std::string(NMMKIT_SOURCE_DIR) + "/tests/pnmm_model/decks/plate.lua", params, {}));
  r.model = coupling::build_model(*r.scene, {});
  r.stepper = std::make_unique<coupling::Stepper>(*r.model, Logger{});
  return r;
}

double rel(const Eigen::VectorXd& a, const Eigen::VectorXd& b) { return (a - b).norm() / b.norm(); }

TEST(PnmmModel, TheZoneHoldsParticlesAndLinks) {
  const ModelRun r = build({});
  const auto& z = r.model->pnmm;
  ASSERT_GT(z.particles.size(), 500);
  EXPECT_GT(z.links.size(), z.particles.size());
  long pnmm = std::count(r.model->element_method.begin(), r.model->element_method.end(), 1);
  EXPECT_GT(pnmm, 20);
  EXPECT_LT(pnmm, r.model->n_elements());  // the far field stays NMM
  for (const auto* m : z.material) EXPECT_EQ(m->name, "rock");
  // The joint cuts the zone: no link lies on it, so its two faces are unbonded.
  EXPECT_GT(r.model->n_joint_interfaces, 0);
}

// Order-0 covers have constant strain per element, so particle sums give exactly the NMM
// element stiffness, initial-stress force and loads (tests/pnmm); the zone's static
// solution is the NMM one to the solver's rounding. 1e-10 relative is 4 orders above the
// rounding seen (~1e-14) and far below any modelling difference.
TEST(PnmmModel, NeverBreakingZoneGivesTheNmmStaticSolution) {
  ModelRun nmm = build({{"pnmm", "0"}});
  ModelRun pnmm = build({});
  ASSERT_EQ(nmm.model->n_dofs(), pnmm.model->n_dofs());  // same covers: particles add no dof
  nmm.stepper->static_stage();
  pnmm.stepper->static_stage();
  EXPECT_LT(rel(pnmm.model->displacement, nmm.model->displacement), 1e-10);
  EXPECT_EQ(pnmm.model->pnmm.links.count(pnmm::LinkState::Intact), pnmm.model->pnmm.links.size());
  // Particle stresses are the element's for one material: the area mean equals σ_e.
  for (Id e = 0; e < pnmm.model->n_elements(); ++e) {
    if (pnmm.model->element_method[e] == 1) {
      EXPECT_LT((pnmm.model->stress[e] - nmm.model->stress[e]).norm(), 1e-9 * 3e6) << e;
    }
  }
  for (const auto& p : pnmm.model->probes)
    EXPECT_NEAR(pnmm.stepper->probe(p), nmm.stepper->probe(p), 1e-10 * 1e-4) << p.name;
}

// The dynamic histories. The particle mass integrates each particle triangle exactly
// (pnmm/particle_integrals.hpp: a one-point rule would give rank-one particle masses and
// singular fragment masses), so the mass-integration difference of the issue is zero by
// construction for one density per element, and the histories agree to rounding. The
// bound 1e-9 of the peak leaves room for 200 Newmark steps of rounding and is far below
// the per-cent differences a one-point (centroid) mass rule would give.
void never_breaking_zone_gives_the_nmm_dynamic_histories(const std::string& scheme) {
  ModelRun nmm = build({{"pnmm", "0"}, {"dynamic", "1"}});
  ModelRun pnmm = build({{"dynamic", "1"}});
  coupling::Stage stage;
  stage.kind = coupling::Stage::Kind::Dynamic;
  stage.time = 2e-3;
  stage.dt = 1e-5;
  stage.scheme = scheme;
  stage.newmark_params_given = true;  // the same (undamped) Newmark for both, not the PNMM default
  // Explicit: without the PNMM elements' damping, which the NMM model does not have.
  if (scheme == "explicit") stage.dt_auto = true, stage.mass = "lumped", stage.fracture_damping = 0;
  std::vector<std::vector<double>> hn, hp;
  nmm.stepper->dynamic_stage(stage, [&](const coupling::StepInfo&) {
    std::vector<double> row;
    for (const auto& p : nmm.model->probes) row.push_back(nmm.stepper->probe(p));
    hn.push_back(row);
  });
  pnmm.stepper->dynamic_stage(stage, [&](const coupling::StepInfo&) {
    std::vector<double> row;
    for (const auto& p : pnmm.model->probes) row.push_back(pnmm.stepper->probe(p));
    hp.push_back(row);
  });
  ASSERT_EQ(hn.size(), hp.size()) << scheme;
  for (size_t k = 0; k < nmm.model->probes.size(); ++k) {
    double pk = 0, diff = 0;
    for (size_t s = 0; s < hn.size(); ++s) {
      pk = std::max(pk, std::abs(hn[s][k]));
      diff = std::max(diff, std::abs(hn[s][k] - hp[s][k]));
    }
    ASSERT_GT(pk, 0) << nmm.model->probes[k].name;
    EXPECT_LT(diff, 1e-9 * pk) << scheme << ": " << nmm.model->probes[k].name;
  }
  EXPECT_GT(pnmm.model->pnmm.links.count(pnmm::LinkState::Intact), 0);
}

TEST(PnmmModel, NeverBreakingZoneGivesTheNmmDynamicHistories) {
  never_breaking_zone_gives_the_nmm_dynamic_histories("newmark");
}
// The explicit scheme (its own step from the critical one of each model; the lumped
// masses agree to rounding, so the steps do).
TEST(PnmmModel, NeverBreakingZoneGivesTheNmmDynamicHistoriesExplicit) {
  never_breaking_zone_gives_the_nmm_dynamic_histories("explicit");
}

// fracture_damping_trigger (coupling/damping_onset.hpp): the fracture damping acts only on
// the PNMM elements whose stress reached trigger × their weakest strength. The plate's
// rock at 5 MPa strength starts at about 0.1 of it (the initial stress; compression
// everywhere, so shear sets it) and the pulse takes part of the zone to 0.3–0.6
// (measured: 305 of 392 elements pass 0.3 within 2 ms, none passes 0.9). With trigger
// 0.9 no element is damped, and with the default ξ_f = 0.15 the histories are the
// undamped NMM ones to rounding (the 1e-9 of the test above; measured 2e-15). With 0.3
// part of the zone is damped, each element left undamped is below its trigger at the
// end (none is left out that should be on), and the histories leave the NMM ones by
// far more than rounding (measured 1.8e-3 of their range): the damping acts.
struct DampedRun {
  std::vector<std::vector<double>> rows;
  coupling::StageReport report;
};

DampedRun explicit_plate(const Params& params, double trigger, ModelRun* keep = nullptr) {
  ModelRun r = build(params);
  coupling::Stage stage;
  stage.kind = coupling::Stage::Kind::Dynamic;
  stage.time = 2e-3;
  stage.dt = 1e-5;
  stage.scheme = "explicit";
  stage.mass = "lumped";
  // A grid step below both models' critical one (the PNMM model's bound counts the
  // damping, which lowers it), so that both take the same steps.
  stage.dt = 5e-6;
  stage.fracture_damping_trigger = trigger;  // the default fracture_damping, 0.15
  DampedRun out;
  out.report = r.stepper->dynamic_stage(stage, [&](const coupling::StepInfo&) {
    std::vector<double> row;
    for (const auto& p : r.model->probes) row.push_back(r.stepper->probe(p));
    out.rows.push_back(row);
  });
  if (keep) *keep = std::move(r);
  return out;
}

double worst_difference(const DampedRun& a, const DampedRun& b) {
  EXPECT_EQ(a.rows.size(), b.rows.size());
  double worst = 0;
  for (size_t k = 0; !b.rows.empty() && k < b.rows[0].size(); ++k) {
    double pk = 0, diff = 0;
    for (size_t s = 0; s < std::min(a.rows.size(), b.rows.size()); ++s) {
      pk = std::max(pk, std::abs(b.rows[s][k]));
      diff = std::max(diff, std::abs(a.rows[s][k] - b.rows[s][k]));
    }
    EXPECT_GT(pk, 0);
    worst = std::max(worst, diff / pk);
  }
  return worst;
}

TEST(PnmmModel, FractureDampingComesOnOnlyWhereTheStressReachesItsTrigger) {
  const Params rock{{"dynamic", "1"}, {"strength", "5e6"}};
  const DampedRun nmm = explicit_plate({{"pnmm", "0"}, {"dynamic", "1"}}, 0);
  const DampedRun below = explicit_plate(rock, 0.9);
  EXPECT_GT(below.report.fracture_damping_beta, 0) << "the default damping is on";
  EXPECT_EQ(below.report.damped_elements, 0);
  const double d_below = worst_difference(below, nmm);
  EXPECT_LT(d_below, 1e-9);

  ModelRun r;
  const DampedRun some = explicit_plate(rock, 0.3, &r);
  const auto& m = *r.model;
  const long pnmm = std::count(m.element_method.begin(), m.element_method.end(), 1);
  EXPECT_GT(some.report.damped_elements, 0);
  EXPECT_LT(some.report.damped_elements, pnmm) << "part of the zone stays below 0.3 of its strength";
  EXPECT_EQ(m.pnmm.links.count(pnmm::LinkState::Intact), m.pnmm.links.size()) << "nothing breaks";
  long below_now = 0;
  for (Id e = 0; e < m.n_elements(); ++e) {
    if (m.element_method[e] != 1 || m.pnmm.damped[e]) continue;
    EXPECT_FALSE(pnmm::may_fail(m.stress[e], Vec2(1, 0), m.pnmm.element_strength[e], 0.3)) << e;
    ++below_now;
  }
  EXPECT_EQ(below_now, pnmm - some.report.damped_elements);
  const double d_some = worst_difference(some, nmm);
  std::printf("trigger 0.9: none damped, %.3g of NMM; trigger 0.3: %ld of %ld damped, %.3g of NMM\n", d_below,
              some.report.damped_elements, pnmm, d_some);
  EXPECT_GT(d_some, 1e-6);
}

// Breaking every link that crosses the line x = x0 inside the ring separates it: the
// elements and covers there split, the new covers copy their parents' displacement and
// velocity, so no particle moves (1e-12 of the largest displacement) and the momentum
// Σ m v with the particle lumped mass is unchanged (1e-12: the split only partitions the
// particles' masses, each keeping the velocity field it had).
TEST(PnmmModel, SplittingAStressedModelMovesNothingAndKeepsMomentum) {
  ModelRun r = build({});
  r.stepper->static_stage();
  coupling::Model& m = *r.model;
  auto& z = m.pnmm;
  // A velocity field to carry: rigid rotation plus a shear, cover by cover.
  for (Id c = 0; c < m.space->n_covers(); ++c) {
    const Vec2 x = m.cut.mesh.nodes[m.cut.covers[c].node];
    m.velocity[2 * c] = 0.3 - 0.2 * x.y();
    m.velocity[2 * c + 1] = 0.1 + 0.2 * x.x() + 0.05 * x.y();
  }
  auto particle_fields = [&]() {
    Eigen::VectorXd u(4 * z.particles.size());
    for (Id p = 0; p < z.particles.size(); ++p) {
      const Id e = z.particles.element[p];
      u.segment<2>(4 * p) = m.space->displacement(e, z.particles.centroid[p], m.displacement);
      u.segment<2>(4 * p + 2) = m.space->displacement(e, z.particles.centroid[p], m.velocity);
    }
    return u;
  };
  auto momentum = [&]() {
    Vec2 P(0, 0);
    for (Id e = 0; e < m.n_elements(); ++e) {
      if (m.element_method[e] != 1) continue;
      const auto mass = pnmm::particle_lumped_mass(*m.space, e, z.topology.element_particles[e], z.particles,
                                                   z.rho, m.scene->thickness);
      const auto v = m.space->gather(e, m.velocity);
      for (int k = 0; k < 3; ++k) P += mass[2 * k] * v.segment<2>(2 * k);
    }
    return P;
  };
  const Eigen::VectorXd before = particle_fields();
  const Vec2 P0 = momentum();
  const Id covers0 = m.space->n_covers(), elements0 = m.n_elements();
  const double x0 = 2.03;
  std::vector<Id> broken;
  for (Id l = 0; l < z.links.size(); ++l) {
    const double xa = z.particles.centroid[z.links.a[l]].x(), xb = z.particles.centroid[z.links.b[l]].x();
    if ((xa - x0) * (xb - x0) < 0 && z.particles.centroid[z.links.a[l]].y() > 2) {
      z.links.state[l] = pnmm::LinkState::Tension;
      broken.push_back(l);
    }
  }
  ASSERT_GT(broken.size(), 5u);
  const coupling::FractureChange change = coupling::apply_fracture(m, broken);
  EXPECT_GT(m.space->n_covers(), covers0);
  EXPECT_GT(m.n_elements(), elements0);
  EXPECT_GT(change.new_interfaces, 0);
  EXPECT_EQ(m.displacement.size(), m.space->n_dofs());
  const Eigen::VectorXd after = particle_fields();
  EXPECT_LT((after - before).cwiseAbs().maxCoeff(), 1e-12 * before.cwiseAbs().maxCoeff());
  const Vec2 P1 = momentum();
  EXPECT_LT((P1 - P0).norm(), 1e-12 * P0.norm());
  // The split model still solves: a static stage from the new topology (the ring's two
  // sides now meet across crack contact) stays in equilibrium.
  coupling::Stepper again(m, Logger{});
  const auto report = again.static_stage();
  EXPECT_LT(report.residual_ratio, 1e-8);
}

// Weibull heterogeneity: each particle's modulus and strength are the stated values times
// a Weibull(m, mean 1) draw, reproducible from (seed, particle). With m = 6 the draws have
// a coefficient of variation of 0.19, so the mean of n ≈ 4000 particles is within
// 3 · 0.19 / √n ≈ 0.9 % of the stated value (2 % is asserted); the spread is checked
// against the closed form within 10 %.
TEST(PnmmModel, WeibullGivesEachParticleItsOwnReproducibleModulusAndStrength) {
  const ModelRun a = build({{"weibull", "6"}, {"seed", "7"}});
  const ModelRun b = build({{"weibull", "6"}, {"seed", "7"}});
  const ModelRun c = build({{"weibull", "6"}, {"seed", "8"}});
  const auto& za = a.model->pnmm;
  const Id n = za.particles.size();
  ASSERT_GT(n, 1000);
  double sumE = 0, sumE2 = 0, sumT = 0;
  Id same_as_c = 0;
  for (Id p = 0; p < n; ++p) {
    EXPECT_EQ(za.E[p], b.model->pnmm.E[p]);
    EXPECT_EQ(za.strength[p].tensile, b.model->pnmm.strength[p].tensile);
    same_as_c += za.E[p] == c.model->pnmm.E[p];
    sumE += za.E[p] / 30e9;
    sumE2 += (za.E[p] / 30e9) * (za.E[p] / 30e9);
    sumT += za.strength[p].tensile / 1e12;
  }
  EXPECT_LT(same_as_c, n / 100);
  const double mean = sumE / n, cv = std::sqrt(sumE2 / n - mean * mean) / mean;
  const double m = 6, cv_exact = std::sqrt(std::tgamma(1 + 2 / m) / std::pow(std::tgamma(1 + 1 / m), 2) - 1);
  EXPECT_NEAR(mean, 1.0, 0.02);
  EXPECT_NEAR(sumT / n, 1.0, 0.02);
  EXPECT_NEAR(cv / cv_exact, 1.0, 0.1);
  // The element matrix is the particle mean: D̄_e = Σ D_p A_p / A_e.
  for (Id e = 0; e < a.model->n_elements(); ++e) {
    if (a.model->element_method[e] != 1) continue;
    Eigen::Matrix3d DA = Eigen::Matrix3d::Zero();
    double A = 0;
    for (Id p : za.topology.element_particles[e]) DA += za.D[p] * za.particles.area[p], A += za.particles.area[p];
    EXPECT_LT((a.model->element_D[e] - DA / A).norm(), 1e-12 * DA.norm() / A) << e;
  }
}

}  // namespace
}  // namespace nmmkit::testing
