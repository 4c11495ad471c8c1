#pragma once
// Multi-rate explicit stepping (subcycling): the part of a model that takes the fine
// sub-steps contacts ask for, while the rest takes the coarse step its elements allow.
//
// A fracture run's step is set by a few light pieces: the contact and crack springs on
// fragments, and the small covers that splitting leaves (mass scaling stops at its
// max_added_mass). With one step for all, the far field's elements pay for them too (the
// default tunnel's burst: sub-steps of an eighth of the elastic step on 130 000
// elements). Here, as in the nodal subcycling of explicit codes (Belytschko, Yen &
// Mullen 1979; LS-DYNA's power-of-two subcycling), a coarse step H = m h is split:
//   * the fine dofs F take m kick-drift-kick sub-steps h: those whose own Gershgorin row
//     (elements, pieces and contacts over the dof's mass) asks for a step below H, and
//     every dof of a contact point or an interface piece, so that no contact or crack
//     spring acts on a coarse dof;
//   * the coarse dofs keep v_{n+½} through the step, so they move linearly in time: the
//     active elements (those with a dof in F) see their coarse dofs drift by h v_{n+½}
//     each sub-step (Belytschko's linear interpolation of the coarse displacement);
//   * the other elements, and the forces on coarse dofs, are evaluated once, at the
//     coarse step's end, where every dof is at the same time again.
// Why each part is stable at its step: for the coarse dofs C, λmax(K_CC, M_CC) ≤
// max_{i∈C} Σ_j |K_ij| / m_i (Gershgorin), which the coarse level respects; for F,
// λmax(K_FF, M_FF) ≤ λmax(K, M) (Cauchy interlacing), which the fine level respects as
// the one step for all did. The coarse level is the one of least estimated cost,
//   2^k · 2 n + (2^fine − 2^k) · 4 |F_k|   (per grid step, in dof passes),
// one more pass per coarse step for the selection, and the factor 4 for the fine
// sub-step's scattered passes (fine_region.cpp).
//
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "coupling/contact_set.hpp"
#include "coupling/element_forces.hpp"
#include "coupling/model.hpp"

namespace nmmkit::coupling {

class FineRegion {
 public:
  /// The dofs that must take the coarse step (mask[d] = 1); see above.
  void set_coarse_only(std::vector<char> mask) { coarse_only_ = std::move(mask); }
  bool has_coarse_only() const { return !coarse_only_.empty(); }
  /// The system changed: the coarse-only dofs are marked again (the last selection stays
  /// readable until the next select: new dofs are appended).
  void clear() { coarse_only_.clear(); }

  /// Chooses the coarse level of a step whose finest level is `fine` and selects its
  /// fine region: dof_level[i] is the level dof i's elements' row asks for (≤ fine);
  /// the dofs of contact points and interface pieces are raised to `fine` (their
  /// springs' rows need not be in it). Returns the
  /// coarse level, `fine` when the step is not subcycled (no level pays, or a fine dof
  /// is coarse-only).
  int select(const Model& m, const ElementForces& elements, const ContactSet& contacts, std::vector<int>& dof_level,
             int fine, double dt_grid);

  const std::vector<Id>& fine_dofs() const { return fine_; }
  /// Every dof of an active element (F and the coarse dofs beside it): drifted each sub-step.
  const std::vector<Id>& drift_dofs() const { return drift_; }
  const std::vector<Id>& active_elements() const { return active_; }
  /// The coarse dofs of active elements (drift_dofs() less F).
  const std::vector<Id>& halo_dofs() const { return halo_; }
  /// The active elements that fracture damping damps.
  const std::vector<Id>& damped_active() const { return damped_active_; }
  /// 1 for an active element, by element.
  const std::vector<char>& active_mark() const { return is_active_; }
  /// 1 for the active elements that the fracture damping damps (damped_active()).
  const std::vector<char>& damped_mark() const { return damped_mark_; }
  /// The step of each dof: h on F, H elsewhere (s).
  const Eigen::VectorXd& step() const { return step_; }
  /// A coarse step shorter than the coarse level's (one that ends where a link fails, or
  /// the rest of one after it): Hc off F.
  void set_coarse_step(double Hc);

 private:
  std::vector<char> coarse_only_;
  struct RaisedKey {
    std::uint64_t contacts = ~std::uint64_t{0};
    size_t interfaces = 0;
    Id elements = 0, dofs = 0;
    bool operator==(const RaisedKey& o) const {
      return contacts == o.contacts && interfaces == o.interfaces && elements == o.elements && dofs == o.dofs;
    }
  } raised_key_;
  std::vector<Id> raised_;  // the elements of the contact points and pieces
  std::vector<Id> fine_, drift_, halo_, active_, damped_active_;
  std::vector<char> damped_mark_;
  std::vector<char> is_active_, in_drift_;  // 1 for the elements of active_, the dofs of drift_
  Eigen::VectorXd step_;
  double step_off_fine_ = 0;        // s: the step of step_ off F
  std::vector<Id> stepped_fine_;    // the dofs step_ holds the fine step on
  /// step_ = H off F, h on F (n dofs).
  void set_steps(Id n, double H, double h);
};

}  // namespace nmmkit::coupling
