// The explicit scheme's bounds without a global matrix (coupling/element_rows.hpp): the
// lumped mass, the Gershgorin row sums and the scaled bound from the elements dof by dof
// equal, bit for bit, those of the assembled kel0 (SystemMatrices + row_sums /
// gershgorin_bound), on a model with two materials, a joint and a PNMM zone, before and
// after splitting it along a crack inclined at 27° (new covers and elements at the end,
// changed ones in the middle), and however the columns were reached: updated
// incrementally through the split or computed afresh. And the mesh's step that mass
// scaling aims at, kept up to date through the split, equals the one computed anew. Bit equality is the claim (the
// same sums in the same order), so the comparisons are exact.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "coupling/critical_step.hpp"
#include "coupling/element_forces.hpp"
#include "coupling/element_rows.hpp"
#include "coupling/external_force.hpp"
#include "coupling/fracture.hpp"
#include "coupling/model.hpp"
#include "coupling/system_matrices.hpp"
#include "io/deck.hpp"

namespace nmmkit::testing {
namespace {

struct Assembled {
  Eigen::VectorXd rows;
  coupling::FrequencyBound bound;
};

/// Row sums and bound through the global pattern, as the stepper made them before.
Assembled assembled(const coupling::Model& m, const Eigen::VectorXd& mass) {
  coupling::SystemMatrices sys;
  sys.set_pattern(m, {}, false);
  sys.assemble_stiffness(m, [](nmm::SparseAssembler&) {});
  return {coupling::row_sums(sys, sys.kel0), coupling::gershgorin_bound(sys, sys.kel0, mass)};
}

Eigen::VectorXd lumped_mass(const coupling::Model& m) {
  coupling::SystemMatrices sys;
  sys.ensure_lumped_mass(m);
  return sys.mlump;
}

/// Exact equality, entry by entry (NaN nowhere expected).
void expect_same(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  Eigen::Index differ = 0;
  for (Eigen::Index i = 0; i < a.size(); ++i) differ += a[i] != b[i];
  EXPECT_EQ(differ, 0) << what << ": entries that differ in their bits";
}

TEST(ElementRows, EqualTheAssembledBoundsThroughASplit) {
  auto scene = std::make_unique<coupling::Scene>(
      io::load_deck(std::string(NMMKIT_SOURCE_DIR) + "/tests/pnmm_model/decks/plate.lua", {}, {}));
  auto model = coupling::build_model(*scene, {});
  coupling::Model& m = *model;

  coupling::ElementForces ef;
  ef.track_changes(true);  // as the stepper does without a pattern
  ef.setup(m);
  coupling::ElementRows rows;
  rows.update(m, ef);
  coupling::MassPowers cache;
  Eigen::VectorXd mass = lumped_mass(m);
  // A mass scaled on a few dofs, as mass scaling does: the scaled bound is then
  // limited elsewhere than the plain one.
  for (Eigen::Index i = 0; i < mass.size(); i += 97) mass[i] *= 3.7;
  coupling::MeshStepCache mesh_steps;
  EXPECT_EQ(mesh_steps.percentile(m), coupling::mesh_step(m).second);
  expect_same(rows.lumped_mass(), lumped_mass(m), "lumped mass before the split");
  {
    const Assembled ref = assembled(m, mass);
    expect_same(rows.row_sums(), ref.rows, "row sums before the split");
    const coupling::FrequencyBound b = rows.gershgorin(mass, cache);
    EXPECT_EQ(b.omega, ref.bound.omega);
    EXPECT_EQ(b.dof, ref.bound.dof);
  }

  // Split along a line through (2.1, 1.9) at 27°: every link whose particles lie on
  // either side of it, inside the PNMM square.
  auto& z = m.pnmm;
  const Vec2 o(2.1, 1.9), n(-std::sin(27 * M_PI / 180), std::cos(27 * M_PI / 180));
  std::vector<Id> broken;
  for (Id l = 0; l < z.links.size(); ++l) {
    const double sa = (z.particles.centroid[z.links.a[l]] - o).dot(n);
    const double sb = (z.particles.centroid[z.links.b[l]] - o).dot(n);
    if (sa * sb < 0) {
      z.links.state[l] = pnmm::LinkState::Tension;
      broken.push_back(l);
    }
  }
  ASSERT_GT(broken.size(), 20u);
  const Id dofs0 = m.n_dofs(), elements0 = m.n_elements();
  const coupling::FractureChange change = coupling::apply_fracture(m, broken);
  ASSERT_GT(m.n_dofs(), dofs0);
  ASSERT_GT(m.n_elements(), elements0);
  ASSERT_GT(change.new_covers.size(), 0u);

  ef.setup(m);
  rows.update(m, ef);  // only the columns the split touched
  // The mass scaling's target step: the split elements' steps sorted in.
  EXPECT_EQ(mesh_steps.percentile(m), coupling::mesh_step(m).second);
  mass = lumped_mass(m);
  expect_same(rows.lumped_mass(), mass, "lumped mass after the split, updated");
  for (Eigen::Index i = 0; i < mass.size(); i += 97) mass[i] *= 3.7;
  const Assembled ref = assembled(m, mass);
  expect_same(rows.row_sums(), ref.rows, "row sums after the split, updated");
  const coupling::FrequencyBound b = rows.gershgorin(mass, cache);  // the cache of before
  EXPECT_EQ(b.omega, ref.bound.omega);
  EXPECT_EQ(b.dof, ref.bound.dof);

  // Afresh: a new ElementRows and a new cache give the same.
  coupling::ElementRows fresh;
  fresh.update(m, ef);
  expect_same(fresh.row_sums(), ref.rows, "row sums after the split, afresh");
  coupling::MassPowers cache2;
  EXPECT_EQ(fresh.gershgorin(mass, cache2).omega, ref.bound.omega);

  // Masses changed one dof at a time, as mass scaling and splits change them: the cache
  // must sum again every column with that dof among its rows (its neighbours: a lighter
  // cover raises their scaled sums for p > 0), not only the dof's own. Each change is
  // checked against a fresh cache.
  std::uint64_t state = 12345;
  auto next = [&] { return (state = state * 6364136223846793005ULL + 1442695040888963407ULL) >> 33; };
  int moved_bound = 0;
  for (int it = 0; it < 60; ++it) {
    const auto i = static_cast<Eigen::Index>(next() % static_cast<std::uint64_t>(mass.size()));
    const double before = rows.gershgorin(mass, cache).omega;
    mass[i] *= it % 3 == 0 ? 40.0 : 1e-3;
    coupling::MassPowers clean;
    const coupling::FrequencyBound want = fresh.gershgorin(mass, clean);
    const coupling::FrequencyBound got = rows.gershgorin(mass, cache);
    EXPECT_EQ(got.omega, want.omega) << "after changing the mass of dof " << i;
    EXPECT_EQ(got.dof, want.dof) << "after changing the mass of dof " << i;
    moved_bound += want.omega != before;
  }
  // Some changes did move the bound (5 of the 60 here: the scaled bound is set far from
  // most single covers). Without the neighbours' resum (the cache summing only the
  // changed dof's own column) the equalities above fail.
  EXPECT_GE(moved_bound, 3);

  // The plain lumped mass too (critical_time_step's bound), through the same cache.
  const Eigen::VectorXd plain = lumped_mass(m);
  EXPECT_EQ(rows.gershgorin(plain, cache).omega, assembled(m, plain).bound.omega);

  // The same cache through the assembled bound in between (a stage with a pattern: an
  // explicit stage with Rayleigh β) with other masses: its powers move on, so the
  // columns' sums it kept must not be read as current. (Before drop_ratios the bound
  // that followed read the column sums of the plain masses.)
  coupling::SystemMatrices sys;
  sys.set_pattern(m, {}, false);
  sys.assemble_stiffness(m, [](nmm::SparseAssembler&) {});
  Eigen::VectorXd heavy = plain;
  for (Eigen::Index i = 0; i < heavy.size(); ++i) heavy[i] *= i % 5 == 0 ? 9.0 : 2.0;
  EXPECT_EQ(coupling::gershgorin_bound(sys, sys.kel0, heavy, &cache).omega, assembled(m, heavy).bound.omega);
  const coupling::FrequencyBound again = rows.gershgorin(heavy, cache);
  EXPECT_EQ(again.omega, assembled(m, heavy).bound.omega);
  EXPECT_EQ(again.dof, assembled(m, heavy).bound.dof);
}

// ElementForces::update (the fracture event's packing of the changed elements alone)
// against setup (every element afresh), through two splits in a row, along lines at 27°
// and −61°: the dofs, the dof → slot lists, the changes ElementRows reads, and the forces
// of every pass that reads the packing (the internal force from random stresses, the
// fracture damping's from random velocities, and the internal force made again after the
// event from the one before it for the changed elements alone) are the same bits.
TEST(ElementForces, UpdatedThroughSplitsEqualsSetupAfresh) {
  auto scene = std::make_unique<coupling::Scene>(
      io::load_deck(std::string(NMMKIT_SOURCE_DIR) + "/tests/pnmm_model/decks/plate.lua", {}, {}));
  auto model = coupling::build_model(*scene, {});
  coupling::Model& m = *model;
  coupling::ElementForces updated, afresh;
  updated.track_changes(true);
  afresh.track_changes(true);
  updated.setup(m);
  afresh.setup(m);
  // The loads (the top's traction, the right's bc.stress, the fixities' pull) kept
  // through the events: the splits lie inside the PNMM square, away from the loaded
  // elements, so ExternalForce::follow_event keeps them, and they must equal loads made
  // afresh on the split model.
  coupling::ExternalForce loads(m);
  std::uint64_t state = 977;
  auto uniform = [&] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / 9007199254740992.0 - 0.5;
  };
  auto& z = m.pnmm;
  for (const double angle : {27.0, -61.0}) {
    const Vec2 o(2.1, 1.9), n(-std::sin(angle * M_PI / 180), std::cos(angle * M_PI / 180));
    std::vector<Id> broken;
    for (Id l = 0; l < z.links.size(); ++l) {
      const double sa = (z.particles.centroid[z.links.a[l]] - o).dot(n);
      const double sb = (z.particles.centroid[z.links.b[l]] - o).dot(n);
      if (z.links.intact(l) && sa * sb < 0) {
        z.links.state[l] = pnmm::LinkState::Tension;
        broken.push_back(l);
      }
    }
    ASSERT_GT(broken.size(), 20u) << angle;
    // The internal force before the event (the updated pass's, as a step leaves it).
    for (auto& sigma : m.stress) sigma = 1e6 * Eigen::Vector3d(uniform(), uniform(), uniform());
    Eigen::VectorXd before(m.n_dofs());
    updated.internal_force(m, before);
    const Id elements0 = m.n_elements();
    const coupling::FractureChange change = coupling::apply_fracture(m, broken);
    ASSERT_GT(m.n_elements(), elements0) << angle;
    ASSERT_LT(change.changed_elements.size(), static_cast<size_t>(m.n_elements()) / 2) << "a local change";
    updated.take_changes();
    afresh.take_changes();
    std::vector<Id> changed = change.changed_elements;  // ascending, each once: as the stepper passes them
    std::sort(changed.begin(), changed.end());
    changed.erase(std::unique(changed.begin(), changed.end()), changed.end());
    updated.update(m, changed);
    afresh.setup(m);
    {
      ASSERT_TRUE(loads.follow_event(changed)) << angle;
      Eigen::VectorXd kept = Eigen::VectorXd::Zero(m.n_dofs()), fresh = kept;
      loads.add(0.0, kept);
      coupling::ExternalForce(m).add(0.0, fresh);
      EXPECT_GT(fresh.norm(), 0);
      expect_same(kept, fresh, "loads kept through the event");
      // A change on a loaded element asks for loads made again.
      std::vector<Id> with_loaded = changed;
      with_loaded.push_back(m.loads.front().pieces.front().element);
      std::sort(with_loaded.begin(), with_loaded.end());
      coupling::ExternalForce probe(m);
      EXPECT_FALSE(probe.follow_event(with_loaded)) << angle;
    }

    const auto cu = updated.take_changes(), ca = afresh.take_changes();
    ASSERT_EQ(cu.size(), ca.size()) << angle;
    for (size_t i = 0; i < cu.size(); ++i) {
      EXPECT_EQ(cu[i].element, ca[i].element);
      EXPECT_EQ(cu[i].old_dofs, ca[i].old_dofs);
    }
    for (Id e = 0; e < m.n_elements(); ++e) ASSERT_EQ(updated.dofs(e), afresh.dofs(e)) << "element " << e;
    for (Id d = 0; d < m.n_dofs(); ++d)
      ASSERT_TRUE(std::equal(updated.slots_begin(d), updated.slots_end(d), afresh.slots_begin(d), afresh.slots_end(d)))
          << "dof " << d;
    // After the event: only the changed elements' slots and dofs made again, from the
    // pass before (zero on the new dofs), the same bits as the whole model's pass.
    {
      Eigen::VectorXd fp = before, fa0(m.n_dofs());
      fp.conservativeResize(m.n_dofs());
      fp.tail(m.n_dofs() - before.size()).setZero();
      updated.internal_force_after_update(m, fp);
      afresh.internal_force(m, fa0);
      expect_same(fp, fa0, "internal force after the update");
    }
    for (auto& sigma : m.stress) sigma = 1e6 * Eigen::Vector3d(uniform(), uniform(), uniform());
    Eigen::VectorXd fu(m.n_dofs()), fa(m.n_dofs());
    updated.internal_force(m, fu);
    afresh.internal_force(m, fa);
    expect_same(fu, fa, "internal force");
    Eigen::VectorXd v(m.n_dofs());
    for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = uniform();
    fu.setZero();
    fa.setZero();
    updated.subtract_pnmm_viscous_force(v, 1e-6, fu);
    afresh.subtract_pnmm_viscous_force(v, 1e-6, fa);
    EXPECT_GT(fa.norm(), 0);
    expect_same(fu, fa, "fracture damping force");
  }
  // An update of undamped elements alone (as a conversion makes): their slots are made
  // again from their new stress, the rest kept.
  std::vector<Id> undamped;
  for (Id e = 0; e < m.n_elements() && undamped.size() < 5; e += 7)
    if (!updated.damped(e)) undamped.push_back(e);
  ASSERT_FALSE(undamped.empty());
  Eigen::VectorXd fp(m.n_dofs()), fa(m.n_dofs());
  updated.internal_force(m, fp);
  for (Id e : undamped) m.stress[e] = 1e6 * Eigen::Vector3d(uniform(), uniform(), uniform());
  updated.update(m, undamped);
  updated.internal_force_after_update(m, fp);
  afresh.setup(m);
  afresh.internal_force(m, fa);
  expect_same(fp, fa, "internal force after an update of undamped elements");
}

}  // namespace
}  // namespace nmmkit::testing
