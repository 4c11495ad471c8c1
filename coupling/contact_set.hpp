#pragma once
// The particle contacts of a PNMM model during a run (pnmm/contact.hpp): wall contacts
// and pairs of particles of different blocks, each with a committed state (the last
// accepted step) and a trial state (the step in progress). Contacts are found for the
// state at the start of each step: walls every step; particle pairs from a Verlet list of
// unlinked pairs within the margin (pnmm::contact_candidates), searched again when some
// cover moved by more than a quarter of the margin since the last search, and filtered
// again by block when a crack separates blocks. A point found again (wall: the same
// particle, wall and vertex; pair: the same particles) keeps its states. Points are
// ordered pairs first (by particles), then walls.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <map>
#include <tuple>
#include <utility>
#include <vector>

#include "common/archive.hpp"
#include "coupling/model.hpp"
#include "nmm/sparse_assembler.hpp"
#include "pnmm/contact.hpp"
#include "pnmm/topology.hpp"

namespace nmmkit::coupling {

/// ρ A t of particle p (kg).
double particle_mass(const Model& m, Id p);
/// ρ A t of element e with its material's density (kg).
double element_mass(const Model& m, Id e);

/// An open contact within this many particle sizes counts for the explicit step (it may
/// close in it) and is evaluated every call; farther ones are only tested. 0.02 hp is
/// 0.1 mm in the Brazilian disc: a fragment at 10 m/s takes about 250 sub-steps to cross it.
inline constexpr double kContactSkin = 0.02;
/// The skin is at least this many times the last call's largest jump move (a call's
/// moves differ from the last one's by the change of velocity, or a sub-step halved or
/// doubled).
inline constexpr double kSkinMotion = 4.0;

class ContactSet {
 public:
  ContactSet() = default;
  /// The contact law of the model: kn from contact.params or particle_contact_kn, ks = kn
  /// unless given, the contact friction angle.
  explicit ContactSet(const Model& m);

  const std::vector<pnmm::ContactPoint>& points() const { return points_; }
  const std::vector<pnmm::ContactState>& committed() const { return committed_; }
  const std::vector<pnmm::ContactState>& trial() const { return trial_; }
  std::vector<pnmm::ContactState>& trial() { return trial_; }
  const nmm::InterfaceLaw& law() const { return law_; }
  bool empty() const { return points_.empty(); }
  /// Changes whenever the points or their elements may have changed (a find that found
  /// others, a split, links or masses changed).
  std::uint64_t version() const { return version_; }
  size_t size() const { return points_.size(); }

  struct Found {
    bool pattern_changed = false;  // the set of particle pairs changed
    bool points_changed = false;   // some point is new or gone (the stiffness values change)
  };
  /// The contacts at total displacement d_total and time t (refreshes the blocks).
  Found find(Model& m, const Eigen::VectorXd& d_total, double t);
  /// After a fracture event: points follow their particles into the split elements, and
  /// the new covers (copies of their parents) join the search criterion's reference.
  void follow_split(const Model& m, const std::vector<pnmm::TopologyChange::NewCover>& new_covers);

  /// Links broke: the free edges (wall contact candidates) are found again.
  void links_changed() { free_valid_ = false, cache_valid_ = false, ++version_; }
  /// Particles were added (an adaptive zone converted elements): the candidate pairs are
  /// searched again.
  void particles_added() { links_changed(), pairs_searched_ = false; }
  /// The explicit masses (or the cap) changed: the points' cached dashpots and the cap's input are made again.
  void masses_changed() { cache_valid_ = false, ++version_; }

  void commit() { committed_ = trial_; }
  void reset_trial() { trial_ = committed_; }

  /// Adds the stiffness of every contact for its trial state: a wall contact to its
  /// element's slot, pair k to slot pair_slot + k.
  void add_stiffness(const Model& m, const Eigen::VectorXd& d_total, double t, Id pair_slot,
                     nmm::SparseAssembler& K) const;
  /// R −= f (the contacts' internal force for the trial states).
  void add_forces(const Model& m, const Eigen::VectorXd& d_total, double t, Eigen::VectorXd& R) const;
  /// R −= β_c ∂f/∂t of the wall contacts (Newmark contact dashpots β_c K: they act on the
  /// velocity relative to the wall, so a moving wall's velocity enters as a load).
  void add_wall_dashpot_loads(const Model& m, const Eigen::VectorXd& d_total, double t, double beta_c,
                              Eigen::VectorXd& R) const;
  /// PnmmState::wall_force from the committed states (N, the walls' force on the model).
  void record_wall_forces(Model& m, const Eigen::VectorXd& d_total, double t) const;

  /// Trial state of contact i from its committed one at d_total, t; returns 1 if its
  /// mode changed (pnmm::update_contact), and counts a changed sliding τ in *tractions.
  int update(const Model& m, size_t i, const Eigen::VectorXd& d_total, double t, int* tractions);
  /// ω = sqrt(k · area / m) of contact i (rad/s), k = max(kn, ks), m the mass of its
  /// lighter particle: an upper bound of the frequency of the point.
  double omega(const Model& m, size_t i) const;

  /// Explicit scheme: R −= f of every contact at total displacement d, velocity v and time
  /// t, the committed states updated at once (pnmm::explicit_contact_force) with a normal
  /// dashpot of `damping` × the critical one (kn · area on the lighter particle). Also the
  /// walls' forces (PnmmState::wall_force), the energies into totals, and the Gershgorin
  /// row bound of each contact that is closed or open within kContactSkin particle sizes
  /// into *rows (N/m per dof; left out when null), and the dofs it added to into *row_dofs
  /// (repeats and all): the others cannot close before the next call, which tests them
  /// again.
  /// An open point farther than the skin (kContactSkin particle sizes, or kSkinMotion
  /// times the largest move of a jump since the last call if more) is only tested with
  /// pnmm::contact_gap, not evaluated: the law would leave it open with no force. In the
  /// shattered Brazilian disc 99.99 % of the 56 000 points are open, most of them by more
  /// than a tenth of a particle. Which points are near is a function of the current
  /// state alone, so restarts and thread counts give the same bits.
  /// With `mass` (kg per dof, the explicit lumped mass) and omega2_cap > 0, the penalties
  /// of open near points are scaled down where the near points' Gershgorin rows at the
  /// deck's kn would give a dof row_i / m_i > omega2_cap: each point by the least
  /// s_i = omega2_cap m_i / row_i of its dofs (ContactState::kn_scale). A point keeps the
  /// factor it closed with until it opens, so no spring changes its stiffness while it
  /// carries a force. Light fragments (slivers split off by fracture) then cannot set the
  /// step far below the elastic one; bodies of normal size keep the deck's kn. (A cap
  /// over every candidate in the search margin, as before, scaled down 51 910 of the
  /// shattered disc's 56 506 points, nearly all of them far from touching.) Returns the
  /// number of near points capped.
  long explicit_forces(Model& m, const Eigen::VectorXd& d, const Eigen::VectorXd& v, double t, double damping,
                       const Eigen::VectorXd& mass, double omega2_cap, Eigen::VectorXd& R, Eigen::VectorXd* rows,
                       nmm::ExplicitTotals& totals, std::vector<Id>* row_dofs = nullptr);

  /// Checkpoints: the points, their states and the search's memory (the Verlet list, the
  /// displacement it was made at, the pairs' initial overlaps). Caches are made again.
  void save(ArchiveWriter& out) const;
  void load(ArchiveReader& in);

 private:
  std::vector<pnmm::ContactPoint> points_;
  std::vector<pnmm::ContactState> committed_, trial_;
  // find's scratch: the last wall points' states by (particle, wall, vertex).
  using WallKey = std::tuple<Id, Id, double, double>;
  std::vector<std::pair<WallKey, pnmm::ContactState>> old_walls_;
  nmm::InterfaceLaw law_;
  size_t n_pairs_ = 0;                              // points_[0, n_pairs_) are particle pairs
  std::vector<std::pair<Id, Id>> candidates_;       // the Verlet list of the last pair search
  Id blocks_at_filter_ = 0;                         // n_blocks when the pairs were last taken
  Eigen::VectorXd d_at_pairs_;                      // displacement at the last pair search
  bool pairs_searched_ = false;
  std::map<std::pair<Id, Id>, double> pair_offset_;  // initial disc overlap of a pair (m)
  pnmm::FreeEdges free_;  // kept between fracture events
  // The explicit scheme's per-point data (make_explicit_cache), kept while valid.
  struct PointCache {
    pnmm::ContactGeometry geometry;
    double dashpot_unit = 0;  // the normal dashpot over sqrt(kn) (Pa·s/m per sqrt(Pa/m))
  };
  void make_explicit_cache(const Model& m, double damping, const Eigen::VectorXd& mass);
  /// The skin of this call (m), from the move since the last one; remembers d and t.
  double skin_for_call(const Model& m, const Eigen::VectorXd& d, double t);
  std::vector<PointCache> cache_;
  Eigen::VectorXd raw_rows_;  // the near points' rows at the deck's kn (the cap's input; zero between calls)
  double cache_spread_ = 1;   // the largest Σ|w_a| + Σ|w_b| of a point
  double cache_damping_ = -1;
  bool cache_valid_ = false;
  std::uint64_t version_ = 0;
  struct PointWork {  // one point's step (scratch, reused)
    nmm::Vector12d force;
    nmm::ExplicitPoint point;
  };
  std::vector<PointWork> work_;
  enum class Reach : std::uint8_t { Skipped, Tested, Near };  // a point's lot in the last call
  std::vector<Reach> reach_;
  std::vector<double> wake_;   // per point: moved_ + its gap when last tested (m)
  std::vector<long> evaluated_;  // the points the last call evaluated, in order
  double moved_ = 0;           // the jumps' largest move since the calls began testing every point (m)
  bool test_all_ = true;       // this call tests every open point (the move since the last one is unknown)
  Eigen::VectorXd skin_d_;  // d at the last call (m)
  double skin_t_ = 0;
  bool skin_known_ = false;  // false: the next call evaluates every point
  bool free_valid_ = false;
  pnmm::EdgePartners partners_;  // kept while the particles are the same (their count)
};

}  // namespace nmmkit::coupling
