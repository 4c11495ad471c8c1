// Verification of PNMM particle contact in the Newmark stepper (pnmm/contact.hpp,
// coupling/stepper.cpp): a block sliding on a rigid wall with Coulomb friction against
// the closed-form slide, and a head-on collision of two blocks (disc contact) against
// momentum conservation and a penetration bound. Decks in tests/pnmm_contact/decks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>

#include "coupling/model.hpp"
#include "coupling/stepper.hpp"
#include "io/deck.hpp"
#include "pnmm/contact.hpp"
#include "pnmm/particle_integrals.hpp"

namespace nmmkit::testing {
namespace {

using Params = std::map<std::string, std::string>;
constexpr double kPi = 3.14159265358979323846;

struct ModelRun {
  std::unique_ptr<coupling::Scene> scene;
  std::unique_ptr<coupling::Model> model;
  std::unique_ptr<coupling::Stepper> stepper;
};

/// `deck` relative to the source tree.
ModelRun build(const std::string& deck, const Params& params) {
  ModelRun r;
  r.scene = std::make_unique<coupling::Scene>(io::load_deck(std::string(NMMKIT_SOURCE_DIR) + "/" + deck, params, {}));
  r.model = coupling::build_model(*r.scene, {});
  r.stepper = std::make_unique<coupling::Stepper>(*r.model, Logger{});
  return r;
}

const coupling::HistoryProbe& probe_named(const coupling::Model& m, const std::string& name) {
  for (const auto& p : m.probes)
    if (p.name == name) return p;
  throw std::runtime_error("no probe " + name);
}

// --- 1. Sliding block ----------------------------------------------------------------
// A rigid block on a slope θ with wall friction φ slides (φ < θ) with the constant
// acceleration g (sin θ − cos θ tan φ): s(t) = ½ g (sin θ − cos θ tan φ) t², or stays
// (φ ≥ θ). The deck tilts gravity instead of the wall. The elastic block adds only its
// settling on the contact springs and its own strain (µm) and a start-up transient: at the
// first step the contacts are new (open) and the friction of a step uses the normal
// stress at its start, so the slide runs about one step of frictionless acceleration
// ahead: s/s_exact − 1 ≈ 1.3 Δt/(1 s) (measured 0.70 % at Δt = 1e-3 s, 1.4 % at 2e-3 s).
// Tolerance 2 %: above that start-up term, far below what a wrong friction force gives
// (the Slide sign fixed with this test, pnmm/contact.hpp ContactState::slide_sign, gave
// 2.3 and 9.4 times the slide at φ = 20° and 25° with the default kn, where steps
// re-iterate open-close; with kn = 1e10, where the steps settle in one solve, it did not
// show).
// The stick case moves by the elastic settling only (measured ~1e-5 m); bound 1e-4 m.
//
// Contact stiffness: the default, 10 E / h = 2.9e11 Pa/m. The contact springs on the
// block's bottom covers have ω Δt ≈ 100, and the open-close iteration of some steps does
// not settle; those steps are cut into sub-steps (Stepper::newmark, max_step_halvings).
// Before steps were cut, unsettled steps were accepted and the block chattered, bounced
// and gained energy (φ = 35° moved 0.25 m at Δt = 1e-3 s, and at 2e-3 s the slide blew
// up), so the deck used kn = 1e10. Now (measured): φ = 10° / 20° within 0.08 % / 0.32 %,
// φ = 35° / 40° move 2e-6 m; at Δt = 2e-3 s, 0.66 % and 3e-5 m.
// γ = 0.6, β = 0.3025 (numerical damping) as the stepper advises for PNMM models.
struct Slide {
  double s = 0, s_exact = 0, uy_max = 0;
  double fx_mean = 0, fy_mean = 0;  // wall force, mean over the steps (N/m)
  long unsettled = 0;
};

Slide run_slide(double theta_deg, double phi_deg) {
  ModelRun r = build("examples/sliding_block/deck.lua", {{"theta", std::to_string(theta_deg)}, {"phi", std::to_string(phi_deg)}});
  const coupling::Model& m = *r.model;
  EXPECT_EQ(m.pnmm.n_blocks, 1);
  EXPECT_GT(m.pnmm.particles.size(), 200);
  EXPECT_LT(m.pnmm.particles.size(), 1000);
  const auto& ux = probe_named(m, "ux");
  const auto& uy = probe_named(m, "uy");
  Slide out;
  long steps = 0;
  double t_end = 0;
  for (const auto& stage : r.scene->stages) {
    r.stepper->dynamic_stage(stage, [&](const coupling::StepInfo& s) {
      out.uy_max = std::max(out.uy_max, std::abs(r.stepper->probe(uy)));
      out.fx_mean += m.pnmm.wall_force[0].x();
      out.fy_mean += m.pnmm.wall_force[0].y();
      ++steps;
      t_end = s.time;
    });
  }
  out.fx_mean /= static_cast<double>(steps);
  out.fy_mean /= static_cast<double>(steps);
  out.s = r.stepper->probe(ux);
  out.unsettled = r.stepper->unsettled_contact_steps();
  EXPECT_EQ(m.pnmm.links.count(pnmm::LinkState::Intact), m.pnmm.links.size());
  const double th = theta_deg * kPi / 180, ph = phi_deg * kPi / 180;
  out.s_exact = 0.5 * 9.81 * std::max(0.0, std::sin(th) - std::cos(th) * std::tan(ph)) * t_end * t_end;
  EXPECT_NEAR(t_end, 1.0, 1e-9);
  return out;
}

TEST(PnmmContact, BlockSlidesDownAFrictionalWallAsTheClosedForm) {
  const double theta = 30;
  const double weight = 2000 * 0.5 * 0.25 * 9.81;  // N/m
  for (const double phi : {10.0, 20.0}) {
    const Slide s = run_slide(theta, phi);
    RecordProperty("slide_phi" + std::to_string(static_cast<int>(phi)), std::to_string(s.s / s.s_exact));
    std::printf("slide phi = %g: s = %.6g m, exact %.6g m (ratio %.5f), mean wall force (%.2f, %.2f) N/m, "
                "|uy| max %.3g m, unsettled steps %ld\n",
                phi, s.s, s.s_exact, s.s / s.s_exact, s.fx_mean, s.fy_mean, s.uy_max, s.unsettled);
    EXPECT_NEAR(s.s, s.s_exact, 0.02 * s.s_exact) << "phi = " << phi;
    // The block stays on the wall (it neither sinks nor jumps: µm of settling).
    EXPECT_LT(s.uy_max, 1e-4) << "phi = " << phi;
    // The mean wall reaction: the normal component of the weight, and Coulomb friction
    // against the slide (1 %: the elastic block's vibration averages out).
    const double N = weight * std::cos(theta * kPi / 180);
    EXPECT_NEAR(s.fy_mean, N, 0.01 * N) << "phi = " << phi;
    EXPECT_NEAR(s.fx_mean, -N * std::tan(phi * kPi / 180), 0.01 * N * std::tan(phi * kPi / 180)) << "phi = " << phi;
  }
}

TEST(PnmmContact, BlockStaysOnAWallSteeperInFriction) {
  // φ > θ (φ = θ is the neutral limit, where the vibration of the elastic block lets it
  // creep: 1 cm in 1 s measured).
  for (const double phi : {35.0, 40.0}) {
    const Slide s = run_slide(30, phi);
    std::printf("stick phi = %g: s = %.3g m, mean wall force (%.2f, %.2f) N/m, |uy| max %.3g m, unsettled %ld\n", phi,
                s.s, s.fx_mean, s.fy_mean, s.uy_max, s.unsettled);
    EXPECT_LT(std::abs(s.s), 1e-4) << "phi = " << phi;
    EXPECT_LT(s.uy_max, 1e-4) << "phi = " << phi;
    const double weight = 2000 * 0.5 * 0.25 * 9.81;
    EXPECT_NEAR(s.fx_mean, -weight * 0.5, 0.01 * weight * 0.5) << "phi = " << phi;
  }
}

// Step cutting (Stepper::newmark, contact.params max_step_halvings): the resting block
// (φ = 35° on 30°) with the default contact stiffness, where the first step's 62 new
// wall contacts do not settle in 8 open-close iterations. Accepted unsettled (no cuts)
// the block blew up when this was written: the divergence guard stopped the run at step
// 37 (measured: 1.2e4 m/s against a P-wave speed of 775 m/s). That run is still made and
// its outcome printed, but not required: a more stable contact may well survive it; what
// is tested is the cut run. Cut (default, to Δt / 256 at most), the steps
// settle or are accepted at sub-steps where the lag is harmless, and the block stays put
// (measured 1.7e-6 m). The stage reports the cuts, the sub-steps and the smallest one,
// and each stage still ends exactly at its end time.
TEST(PnmmContact, StepsWhoseContactsDoNotSettleAreCutIntoSubSteps) {
  {
    ModelRun r = build("examples/sliding_block/deck.lua", {{"phi", "35"}, {"cuts", "0"}});
    try {
      const coupling::StageReport rep = r.stepper->dynamic_stage(r.scene->stages.at(0), {});
      std::printf("uncut: ran all %ld steps, unsettled %ld, s = %.3g m\n", rep.steps,
                  r.stepper->unsettled_contact_steps(), r.stepper->probe(probe_named(*r.model, "ux")));
    } catch (const std::runtime_error& e) {
      std::printf("uncut: stopped: %s\n", e.what());
    }
  }
  ModelRun r = build("examples/sliding_block/deck.lua", {{"phi", "35"}});
  const auto& ux = probe_named(*r.model, "ux");
  const coupling::Stage& stage = r.scene->stages.at(0);
  long observed = 0;
  const coupling::StageReport rep = r.stepper->dynamic_stage(stage, [&](const coupling::StepInfo& s) {
    ++observed;
    EXPECT_NEAR(s.time, static_cast<double>(s.step) * 1e-3, 1e-12) << "step " << s.step;  // the deck's dt
  });
  std::printf("cut: %ld cuts, %ld sub-steps for %ld steps, smallest %.3g s, unsettled %ld, s = %.3g m\n",
              rep.step_cuts, rep.substeps, rep.steps, rep.min_substep, r.stepper->unsettled_contact_steps(),
              r.stepper->probe(ux));
  EXPECT_EQ(observed, rep.steps);  // the observer sees the steps, not the sub-steps
  EXPECT_GT(rep.step_cuts, 0);
  EXPECT_GT(rep.substeps, rep.steps);
  EXPECT_LT(rep.min_substep, rep.dt / 2);
  EXPECT_GE(rep.min_substep, rep.dt / 256 * (1 - 1e-12));
  EXPECT_NEAR(r.model->time, 1.0, 1e-12);
  EXPECT_LT(std::abs(r.stepper->probe(ux)), 1e-4);
}

// --- 2. Head-on collision ------------------------------------------------------------
// Two equal free blocks 0.02 m apart; the left one moves at v0 = 1 m/s towards the
// right. Contact forces are internal (equal and opposite on the two particles' covers,
// and so is the contact dashpot), and Newmark conserves Σ M v for internal forces
// exactly, so the momentum Σ m_k v_k (particle row-sum lumped mass, exact for the linear
// weights) is conserved to rounding: the sums of m v over the covers, and the solves
// and Newmark updates of 200 steps, each round. Measured |ΔP|max / P0 = 5.6e-15
// (OpenBLAS) and 1.2e-14 (reference BLAS) at the deck's Δt = 1e-4 s, 3.9e-14 at Δt / 2
// (twice the steps); bound 1e-13 (about 450 ε), above those roundings and far below a
// real leak (one contact's force missing on one side for one step: kn δn h Δt ≈ 100 N s,
// 0.1 P0). The momentum moves to the right block (an elastic collision hands most of it
// over).
// Penetration: the least δn over the pair contacts (disc overlap beyond the reference)
// with the default kn = 10 E / h. Measured 1.10e-4 m = 2.2e-3 h (2.24e-3 h at Δt / 2,
// 2.28e-3 h at Δt / 4: it does not come from the step). That is some 30 times what the
// 1D wave estimate gives (impact stress ρ c v0 / 2 ≈ 7.8e5 Pa on springs of 10 E / h:
// 3.9e-6 m = 7.8e-5 h), which does not hold on covers of 0.2 m = 4 h; bound 3e-3 h,
// just above the measured values.
TEST(PnmmContact, HeadOnCollisionConservesMomentumAndBarelyPenetrates) {
  ModelRun r = build("tests/pnmm_contact/decks/collide.lua", {});
  coupling::Model& m = *r.model;
  auto& z = m.pnmm;
  ASSERT_EQ(z.n_blocks, 2);
  EXPECT_GT(z.particles.size(), 300);
  const double h = z.particle_size;
  const double v0 = 1.0;
  // The left block's covers get (v0, 0): every cover of an element whose particles lie
  // left of the gap (covers belong to one block: the gap cuts them apart).
  double left_mass = 0;
  for (Id p = 0; p < z.particles.size(); ++p) {
    if (z.particles.centroid[p].x() > 1.0) continue;
    const auto dofs = m.space->dofs(z.particles.element[p]);
    for (int k = 0; k < 3; ++k) m.velocity[dofs[2 * k]] = v0, m.velocity[dofs[2 * k + 1]] = 0;
    left_mass += z.rho[p] * z.particles.area[p] * m.scene->thickness;
  }
  auto momentum = [&](double* right_px) {
    Vec2 P(0, 0), Pr(0, 0);
    for (Id e = 0; e < m.n_elements(); ++e) {
      const auto& ids = z.topology.element_particles[e];
      if (ids.empty()) continue;
      const auto mass = pnmm::particle_lumped_mass(*m.space, e, ids, z.particles, z.rho, m.scene->thickness);
      const auto v = m.space->gather(e, m.velocity);
      Vec2 pe(0, 0);
      for (int k = 0; k < 3; ++k) pe += mass[2 * k] * v.segment<2>(2 * k);
      P += pe;
      if (z.particles.centroid[ids.front()].x() > 1.0) Pr += pe;
    }
    if (right_px) *right_px = Pr.x();
    return P;
  };
  const Vec2 P0 = momentum(nullptr);
  ASSERT_NEAR(P0.x(), left_mass * v0, 1e-9 * left_mass * v0);  // 2000 kg/m³ × 0.99 × 0.5 m²
  double min_dn = 0, max_dev = 0, right_px = 0;
  long contact_steps = 0;
  const auto law = nmm::crack_law(1.0, 1.0, 0);  // δn does not depend on the law
  Eigen::VectorXd d;
  for (const auto& stage : r.scene->stages) {
    r.stepper->dynamic_stage(stage, [&](const coupling::StepInfo& s) {
      r.stepper->total_displacement(d);
      bool any = false;
      for (size_t i = 0; i < r.stepper->contacts().size(); ++i) {
        const auto& c = r.stepper->contacts()[i];
        if (c.element_b < 0) continue;
        const auto t = pnmm::contact_terms(*m.space, c, law, r.stepper->contact_states()[i], d, z.walls, s.time);
        min_dn = std::min(min_dn, t.dn);
        any = any || r.stepper->contact_states()[i].mode != nmm::InterfaceState::Open;
      }
      contact_steps += any ? 1 : 0;
      max_dev = std::max(max_dev, (momentum(nullptr) - P0).norm());
    });
  }
  const Vec2 P1 = momentum(&right_px);
  EXPECT_GT(contact_steps, 5);                                  // they did collide
  EXPECT_LT(max_dev, 1e-13 * P0.norm());                        // rounding only (above)
  EXPECT_LT((P1 - P0).norm(), 1e-13 * P0.norm());
  EXPECT_GT(right_px, 0.5 * P0.x());                            // momentum handed over
  EXPECT_LT(-min_dn, 3e-3 * h);                                 // measured 2.2e-3 h (above)
  EXPECT_EQ(z.links.count(pnmm::LinkState::Intact), z.links.size());
  RecordProperty("momentum_dev", std::to_string(max_dev / P0.norm()));
  RecordProperty("penetration_over_h", std::to_string(-min_dn / h));
  std::printf("collision: |dP|max/P0 = %.3g, right block P = %.4g of P0, max penetration = %.3g m = %.3g h, "
              "%ld steps in contact\n",
              max_dev / P0.norm(), right_px / P0.x(), -min_dn, -min_dn / h, contact_steps);
}

// --- 4. Contacts through fracture ----------------------------------------------------
// Contact points keep their states when elements split: they follow their particles into
// the child elements. (They used to be dropped at every fracture event and found again at
// the next step as new open contacts with an unloaded friction spring: the observer then
// saw no wall contact at all after a fracture step, and every event released, for one
// iteration, the friction that held the block.) A block sticking on a wall (φ = 40° on a
// 30° slope) whose weak band a ramped top pressure breaks: after each fracture step at
// least 90 % of the wall contacts of the step before are there again (a vertex whose
// edges a crack freed can pass to another particle, a new key), and one that sticks in
// both steps holds the same slip s_p exactly (a stuck point's s_p never changes; re-found, it would take the
// current δs, which the block's settling has moved by ~1e-7 m).
TEST(PnmmContact, WallContactsKeepTheirStatesThroughFracture) {
  ModelRun r = build("tests/pnmm_contact/decks/split_on_wall.lua", {});
  using Key = std::pair<Id, std::pair<double, double>>;
  std::map<Key, pnmm::ContactState> before;
  long checked = 0, events_seen = 0, last_events = 0, lost_total = 0;
  r.stepper->dynamic_stage(r.scene->stages.at(0), [&](const coupling::StepInfo&) {
    const auto& cs = r.stepper->contacts();
    const auto& st = r.stepper->contact_states();
    std::map<Key, pnmm::ContactState> now;
    for (size_t i = 0; i < cs.size(); ++i)
      if (cs[i].element_b < 0) now[{cs[i].particle_a, {cs[i].xa.x(), cs[i].xa.y()}}] = st[i];
    const long events = r.stepper->fracture_events();
    if (events > last_events && !before.empty()) {
      ++events_seen;
      long lost = 0;
      for (const auto& [key, s] : before) {
        const auto it = now.find(key);
        if (it == now.end()) {
          ++lost;  // its vertex is now another particle's free vertex (a new key)
          continue;
        }
        if (s.mode == nmm::InterfaceState::Stick && it->second.mode == nmm::InterfaceState::Stick) {
          EXPECT_EQ(it->second.shear_slip, s.shear_slip) << "particle " << key.first;
          ++checked;
        }
      }
      // Before, no wall contact at all was left after a fracture step.
      EXPECT_LE(lost, static_cast<long>(before.size()) / 10) << "of " << before.size();
      lost_total += lost;
    }
    last_events = events;
    before = std::move(now);
  });
  EXPECT_GT(r.model->pnmm.links.size() - r.model->pnmm.links.count(pnmm::LinkState::Intact), 0);
  EXPECT_GE(r.model->pnmm.n_blocks, 2);  // the band broke through
  EXPECT_GT(events_seen, 0);
  EXPECT_GT(checked, 0);
  std::printf("fracture events checked %ld, stuck wall contacts compared %ld, re-keyed %ld\n", events_seen, checked,
              lost_total);
}

}  // namespace
}  // namespace nmmkit::testing
