#pragma once
// The per-step element pass (docs/design.md "Integration": order-0 covers, constant strain
// per element): stress update and internal force, the hot loop of every dynamic scheme.
// With B from the element's weight gradients g_k = ∇w_k,
//   Δε = (Σ gx Δu, Σ gy Δv, Σ gy Δu + gx Δv),   σ_e += D_e Δε,
//   f_k = t A (gx σxx + gy σxy, gy σyy + gx σxy)   (f_int = ∫ Bᵀ σ dA·t).
// The data it reads are packed per element (about 90 bytes instead of the cover space's
// and the model's scattered arrays). Threads: each element writes its stress and its six
// force entries into its own slots, then each dof sums its slots in element order (a
// gather over a dof → slot list): the same sums in the same order as a serial scatter,
// so the result is the same bits for any number of threads.
#include <Eigen/Core>
#include <array>
#include <utility>
#include <vector>

#include "coupling/model.hpp"

namespace nmmkit::coupling {

class ElementForces {
 public:
  /// Packs the model's current elements (after a build or a fracture event).
  void setup(const Model& m);
  /// After a fracture event: packs again only the `changed` elements (those whose covers,
  /// particles, area or D̄ changed, and the new ones) and remakes the dof → slot lists; the
  /// same packing as setup(m) when every changed element is listed (tests/pnmm_model
  /// element_rows). A per-event setup of every element was 15 % of the default tunnel's
  /// burst.
  void update(const Model& m, const std::vector<Id>& changed);

  /// d += dd, σ_e += D_e B_e dd_e for every element, and f = ∫ Bᵀ σ dA·t of the new
  /// stress (N), in one pass; no allocation.
  void apply_increment(Model& m, const Eigen::VectorXd& dd, Eigen::VectorXd& f) const;
  /// The closing pass of a subcycled step (coupling/fine_region.hpp): d += dd, σ_e +=
  /// D_e B_e (active[e] ? dd : dd_rest)_e, and f of the new stress over every dof. The
  /// active elements took the fine sub-steps (their dofs' last increment is dd); the rest
  /// move by the whole coarse step's dd_rest, which equals dd on their dofs but for the
  /// coarse dofs of active elements (those drifted in the fine sub-steps already).
  void apply_split_increment(Model& m, const Eigen::VectorXd& dd, const Eigen::VectorXd& dd_rest,
                             const std::vector<char>& active, Eigen::VectorXd& f) const;
  /// σ_e += D_e B_e dd_e and the force slots of the listed elements only (m.displacement
  /// is the caller's); no allocation.
  void update_elements(Model& m, const Eigen::VectorXd& dd, const std::vector<Id>& elements) const;
  /// out[d] = f_d for the listed dofs, every element on them among those updated last.
  void gather_dofs(const std::vector<Id>& dofs, Eigen::VectorXd& out) const;
  /// out[d] = Σ over the elements e on d with active[e] of their force on d (N).
  void gather_active(const std::vector<Id>& dofs, const std::vector<char>& active, Eigen::VectorXd& out) const;
  /// The listed elements' force slots from their current stress (after a viscous pass
  /// overwrote them); no allocation.
  void refresh_elements(const Model& m, const std::vector<Id>& elements) const;
  /// R_d −= β ∫ Bᵀ D B v dA·t for the listed dofs, summed over their damped elements
  /// (`elements` must hold every damped element on them; their slots are overwritten).
  void subtract_pnmm_viscous_force_on(const Eigen::VectorXd& v, double beta, const std::vector<Id>& elements,
                                      const std::vector<Id>& dofs, Eigen::VectorXd& R) const;
  bool damped(Id e) const { return damped_mark_[e] != 0; }
  /// The listed elements are damped from now on (their damping came on:
  /// coupling/damping_onset.hpp). Their force slots hold their elastic force until the
  /// next viscous pass.
  void damp(const std::vector<Id>& elements);
  /// R −= β ∫ Bᵀ D B v dA·t over the damped elements (N): the PNMM elements and those
  /// waiting in zone.adaptive ranges whose fracture damping is on (PnmmState::damped at
  /// the setup, and those damp() added since): Kelvin–Voigt damping of the fracture zone
  /// (the stress β D ε̇ damps, it does not load the links); no allocation.
  void subtract_pnmm_viscous_force(const Eigen::VectorXd& v, double beta, Eigen::VectorXd& R) const;
  /// f = ∫ Bᵀ σ dA·t (N) of the model's current stress; no allocation.
  void internal_force(const Model& m, Eigen::VectorXd& f);
  /// The same after an update, where f holds the internal force before it (the last
  /// pass's gather, zero on new dofs): only the updated and the damped elements' slots
  /// are made again (the viscous pass left the damped ones' holding their damping), and
  /// only their dofs and the updated elements' old ones gathered, the same bits as
  /// internal_force (which it is after a full index_slots). The whole model's pass after
  /// each fracture event was 7 % of the production tunnel's burst.
  void internal_force_after_update(const Model& m, Eigen::VectorXd& f);

  const std::array<Id, 6>& dofs(Id e) const { return dofs_[e]; }

  /// An element whose stiffness or mass inputs (dofs, weight gradients, t·A, D, method)
  /// changed in a setup, or a new one, with the dofs it had before (all −1 for a new one).
  struct Change {
    Id element;
    std::array<Id, 6> old_dofs;
  };
  /// Record changes from the next setup on (ElementRows reads them), or stop and forget.
  void track_changes(bool on) {
    tracking_ = on;
    changes_.clear();
  }
  /// The changes of the setups since the last call (those before tracking began aside).
  std::vector<Change> take_changes() { return std::exchange(changes_, {}); }
  /// The slots 6 e + k of the elements on dof d (k: d's place in e's dofs), in element order.
  const int* slots_begin(Id d) const { return dof_slots_.data() + dof_begin_[d]; }
  const int* slots_end(Id d) const { return dof_slots_.data() + dof_end_[d]; }

 private:
  struct Pack {
    double g[6];  // (∂w_k/∂x, ∂w_k/∂y) for k = 0..2, 1/m
    double tA;    // thickness × area, m³
    int d;        // index into D_
    int method;   // Model::element_method (its lumped mass is a particle sum when 1)
  };
  void pack_element(const Model& m, Id e);
  /// Records e as changed unless its inputs equal `before`'s (with D_before[before->d]).
  void track(Id e, const Pack* before, const std::array<Id, 6>* dofs_before, const std::vector<Eigen::Matrix3d>& D_before);
  /// The dof → slot lists and the damped lists from dofs_ and damped_mark_.
  void index_slots(const Model& m);
  /// The same after the elements `changed` (ascending; the new ones among them) got new
  /// dofs (`dofs_before[i]` of changed[i], all −1 for a new element): their slots leave
  /// their old dofs' lists and join their new ones' in element order, so every list is
  /// what index_slots would make, in a fraction of its time (index_slots at each fracture
  /// event was 5 % of the production tunnel's burst). The slots of the changed elements
  /// hold nothing until their next pass. False (nothing done) when the lists' spare room
  /// has run out: index_slots then.
  bool reindex_slots(const Model& m, const std::vector<Id>& changed, const std::vector<std::array<Id, 6>>& dofs_before);
  /// The damped lists from damped_mark_ and the slots.
  void index_damped(const Model& m);
  /// Σ of d's damped elements' slots, in element order (the slot's element by an
  /// unsigned division: the signed one's sign fix-up was 8 % of
  /// examples/brazilian_disc's adaptive run).
  double damped_sum(Id d) const;
  /// out[d] = Σ of dof d's slots, in element order (the same bits for any thread count).
  void gather(double scale, Eigen::VectorXd& out, bool add) const;
  /// σ_e += D_e B_e x_e and e's force slots (N).
  void element_pass(Model& m, Id e, const double* x) const;
  /// e's slots from its stress (N).
  void refresh_element(const Model& m, Id e) const;
  /// e's slots = β t A Bᵀ D B v_e (N).
  void viscous_pass(Id e, const double* v, double beta) const;
  std::vector<Pack> pack_;
  std::vector<std::array<Id, 6>> dofs_;
  std::vector<Eigen::Matrix3d> D_;  // the distinct material matrices
  std::vector<int> nmm_d_;          // the D_ entries of NMM elements (searched by the next ones)
  // The packing of the setup before (tracking_: compared with, then reused as storage).
  std::vector<Pack> old_pack_;
  std::vector<std::array<Id, 6>> old_dofs_;
  std::vector<Eigen::Matrix3d> old_D_;
  bool tracking_ = false;
  std::vector<Change> changes_;
  // 6 per element: its force entries (N), stored by dof: dof d's are slot_force_[
  // dof_begin_[d] .. dof_end_[d]), in element order, so the gather streams through
  // them; element e's entry k is at slot_position_[6 e + k]. (Stored by element, the
  // gather's scattered reads took as long as the element pass itself.) Each dof's list
  // has room up to dof_room_[d]; a list that outgrows it moves to the end of the arrays.
  mutable std::vector<double> slot_force_;
  std::vector<int> dof_begin_, dof_end_, dof_room_, dof_slots_;  // dof_slots_[q] = 6 e + k of position q
  std::vector<int> slot_position_;
  // Since the last internal_force: every slot stale (a full index_slots), or the updated
  // elements' and the dofs whose lists changed.
  bool all_stale_ = true;
  std::vector<Id> stale_elements_, stale_dofs_;
  // The damped elements alone (ascending), and their dofs (ascending): the fracture
  // damping's pass costs the near field, not the whole model (a gather over every dof of
  // the far field took 6 % of the default tunnel's run). Kept by merging as damping comes
  // on (a rebuild over every slot at each onset was 2 % of the tunnel's burst).
  std::vector<Id> damped_;
  std::vector<char> damped_mark_;      // 1 for an element the fracture damping damps
  std::vector<Id> damped_dofs_;
  std::vector<char> damped_dof_mark_;  // 1 for a dof in damped_dofs_
  std::vector<int> fill_;              // setup's scratch: the next slot of each dof
  std::vector<char> dof_mark_;         // internal_force_after_update's scratch: all 0 between calls
};

}  // namespace nmmkit::coupling
