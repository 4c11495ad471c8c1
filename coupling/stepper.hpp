#pragma once
// Runs the stages of a model. Incremental form (DESIGN.md "Time integration"): each
// solve finds the displacement increment from the out-of-balance force
//   R = F_ext(t) − ∫ Bᵀ σ dA·t + F_penalty(t) − K_penalty d + F_locked − f_joint(d_total),
// so an initial stress, a previous stage's stress and reset displacements all chain.
// f_joint is the interface force of the joints (nmm/interface.hpp) at the total
// displacement for the trial open / stick / slide states; K and K_eff carry their
// stiffness, and each static stage and Newmark step iterates open-close (see the
// private section). The explicit scheme refuses models with joints.
//
// Dynamic stages (model.solve{time, dt, scheme}) integrate M a + C v + (internal and
// spring forces) = F_ext(t) from the state the previous stage left (stress, displacement,
// velocity, acceleration):
//
// * Newmark (β, γ), consistent or lumped M, in incremental form: with loads at t_{n+1},
//     K_eff Δd = R_n(t_{n+1}) + M (v_n/(βΔt) + (1/(2β) − 1) a_n)
//                − C ((1 − γ/β) v_n + Δt (1 − γ/(2β)) a_n),
//     K_eff = K + γ/(βΔt) C + 1/(βΔt²) M,
//   then a_{n+1}, v_{n+1} from Newmark's relations. K_eff is factorised once per stage
//   (linear, fixed Δt) and reused by every step; a following stage with the same matrix
//   reuses it too.
//
// * Explicit central difference (velocity form) with lumped M:
//     v_{n+½} = v_n + Δt/2 a_n,  d_{n+1} = d_n + Δt v_{n+½},
//     A* a_{n+1} = R_{n+1} − C v_{n+½},   v_{n+1} = v_{n+½} + Δt/2 a_{n+1},
//     A* = M + Δt/2 C_b + Δt²/4 K_penalty.
//   The boundary terms (penalty springs of bc.fix / bc.displacement, Lysmer dashpots,
//   and the β K part of Rayleigh damping on the springs) are integrated implicitly, as
//   in an implicit-explicit partition (Hughes & Liu 1978): springs by the average
//   acceleration rule (unconditionally stable), dashpots at v_{n+1}. A* is diagonal
//   except on the few dofs those terms couple, which form one small system factorised
//   once per stage. So the penalty (1e4 E/h) does not limit the time step; the elastic
//   stiffness does: Δt ≤ Δt_crit = 2/ω (√(1+ξ²) − ξ), ξ = β ω / 2, with ω bounded by
//   Gershgorin on the assembled lumped system, scaled: ω² ≤ min_p max_i m_i^(p−1) Σ_j
//   |K_el,ij| m_j^(−p) (p = 0, ¼, ½, ¾, 1; each a similarity of M⁻¹K), which is never
//   below the true highest frequency: Δt_crit is safe as it stands (measured 1.0–1.15
//   times below the true limit on the tests' models).
#include <Eigen/Core>
#include <Eigen/Sparse>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "coupling/external_force.hpp"
#include "coupling/model.hpp"
#include "nmm/linear_solver.hpp"
#include "nmm/sparse_assembler.hpp"

namespace nmmkit::coupling {

struct StageReport {
  Stage::Kind kind;
  double time = 0;                // model time at the end of the stage, s
  double residual_ratio = 0;      // static: ‖R‖ / ‖F_ext + F_penalty‖ after the stage
  double assemble_s = 0, stress_s = 0;

  // Dynamic stages.
  std::string scheme, mass;
  long steps = 0;
  double dt = 0;                  // the step used, s (time / steps)
  double critical_dt = 0;         // explicit: the stable limit, s
  int factorizations = 0, solves = 0;  // in this stage (main solver and explicit system)
  bool factor_reused = false;     // the effective matrix was factorised by an earlier stage
  std::string initial_acceleration;  // "at rest", "kept", "solved"
  double rhs_s = 0, solve_s = 0, update_s = 0, observe_s = 0, wall_s = 0;
  double energy_start = 0, energy_end = 0;  // kinetic + strain + spring energy, J
  int max_open_close = 0;         // most open-close iterations of one step (static: of the stage)
  long total_open_close = 0;      // summed over the steps (0 without joints)
  // Newmark: steps redone as two half steps because their contact states did not settle,
  // the sub-steps taken in all, and the smallest sub-step (s; dt when none was cut).
  long step_cuts = 0, substeps = 0;
  double min_substep = 0;
};

/// What a dynamic stage tells its observer after every step.
struct StepInfo {
  long step = 0, steps = 0;  // 1 .. steps within the stage
  double time = 0, dt = 0;   // model time after the step, s
  int open_close = 0;        // open-close iterations of the step (0 without joints)
  bool last = false;
};
using StepObserver = std::function<void(const StepInfo&)>;

/// The stable step of the explicit scheme and where it comes from.
struct CriticalStep {
  double dt = 0;          // s
  double omega_max = 0;   // the bound on the highest angular frequency, rad/s
  Id element = -1;        // the element that limits it
  Vec2 centroid{0, 0};
  double h_over_cp = 0;   // min over elements of (smallest triangle altitude / c_p), s: for comparison
};

class Stepper {
 public:
  Stepper(Model& model, const Logger& log, nmm::SolverParams solver = {});
  ~Stepper();

  /// Assembles and factorises the stiffness; throws std::runtime_error for a model with
  /// a rigid-body mode. Called by the first stage if not before.
  void prepare();
  /// What a stage needs before anything is written: prepare() for a static stage; for a
  /// dynamic one the checks of check_stage and the factorisation of its effective
  /// matrix (which a dynamic_stage with the same settings then reuses).
  void prepare_stage(const Stage& stage);
  /// Input checks of a stage that need the model: a dynamic stage needs rho > 0
  /// everywhere; an explicit one a dt at most the critical step. Throws InputError with
  /// the deck line of the stage (or of the material).
  void check_stage(const Stage& stage);
  /// After a dynamic step: throws std::runtime_error when the velocities show that the
  /// solution diverged (check_bounded in stepper.cpp), naming the step, the time, where
  /// and the usual cause, so a run stops instead of writing overflowing or NaN fields.
  void check_bounded(const Stage& stage, long step, double t);

  StageReport static_stage();
  /// Runs a dynamic stage from the current state; `observe` is called after each step.
  StageReport dynamic_stage(const Stage& stage, const StepObserver& observe = {});
  /// Keeps stresses; zeroes displacements, velocities and accelerations, and keeps the
  /// fixity spring forces that held the old displacement so the state stays in
  /// equilibrium.
  void reset_displacement();

  /// The explicit scheme's stable step with Rayleigh stiffness damping β (s).
  CriticalStep critical_time_step(double damping_beta = 0);

  const nmm::SolverStats& solver_stats() const { return solver_.stats(); }
  /// The solver with the factor the last stage used (K, or a Newmark stage's K_eff):
  /// for benchmarks that time bare solves with the same factor.
  nmm::LinearSolver& solver() { return solver_; }
  /// The small system of the explicit scheme's implicit boundary terms (0 when unused).
  const nmm::SolverStats& boundary_solver_stats() const { return boundary_solver_.stats(); }
  double assemble_seconds() const { return assemble_s_; }
  /// The committed open / stick / slide states of the joint interfaces, one per
  /// Model::interfaces piece (empty without joints).
  const std::vector<nmm::InterfaceState>& interface_states() const { return committed_; }
  /// Particle contacts of the last step and their committed states.
  const std::vector<pnmm::ContactPoint>& contacts() const { return contacts_; }
  const std::vector<pnmm::ContactState>& contact_states() const { return contact_committed_; }
  /// Fracture events (steps in which links broke) so far.
  long fracture_events() const { return fracture_events_; }
  /// PNMM steps accepted although the open-close iteration had not settled.
  long unsettled_contact_steps() const { return unsettled_steps_; }

  /// Whole-model and point quantities for history.add.
  double probe(const HistoryProbe& p) const;
  double strain_energy() const;   // ½ Σ εᵀ D ε A t over the displacement since the last reset, J
  double kinetic_energy() const;  // ½ vᵀ M v with the mass of the last dynamic stage, J
  double spring_energy() const;   // ½ dᵀ K_penalty d: the fixity springs, J
  double total_energy() const { return kinetic_energy() + strain_energy() + spring_energy(); }
  /// The displacement since the model was built: the current one plus those that
  /// reset_displacement took away (m).
  void total_displacement(Eigen::VectorXd& out) const { out = m_.displacement + reset_offset_; }

 private:
  struct Effective;  // the settings a factorised effective matrix was made for
  enum class Held { None, Stiffness, Effective, Mass };

  Model& m_;
  Logger log_;
  std::unique_ptr<ExternalForce> force_;  // remade when fracture adds covers
  nmm::SparseAssembler K_;         // assembly scratch; its pattern is the global one
  Eigen::SparseMatrix<double> A_;  // the matrix handed to the solver (same pattern)
  std::vector<int> diagonal_;      // value index of (i, i) in the pattern
  Eigen::VectorXd kel_, kfull_, mcons_, cdash_;  // value arrays over the pattern
  Eigen::VectorXd mlump_;                        // lumped mass per dof, kg
  Eigen::SparseMatrix<double> Kpen_;             // penalty springs only (boundary dofs)
  Eigen::SparseMatrix<double> Cdash_;            // dashpots only (boundary dofs)
  Eigen::SparseMatrix<double> Mcover_;           // consistent mass per cover pair (same in x and y)
  std::vector<std::array<Id, 6>> edofs_;         // element dofs, cached for the step loops
  /// What the per-step element pass reads, packed (about 90 bytes an element instead of
  /// the cover space's and the model's scattered arrays): ∇w_k, t·A and the index of the
  /// element's D among the distinct ones.
  struct ElementPack {
    double g[6];  // (∂w_k/∂x, ∂w_k/∂y) for k = 0..2, 1/m
    double tA;    // thickness × area, m³
    int d;        // index into pack_D_
  };
  std::vector<ElementPack> pack_;
  std::vector<Eigen::Matrix3d> pack_D_;
  Eigen::VectorXd fint_;                         // ∫ Bᵀ σ dA·t for the current stress
  Eigen::VectorXd reset_offset_;                 // displacement removed by reset_displacement
  bool fint_valid_ = false;
  nmm::LinearSolver solver_;
  nmm::LinearSolver boundary_solver_;
  bool assembled_ = false, has_mcons_ = false, has_mlump_ = false, has_cdash_ = false;
  Held held_ = Held::None;
  std::unique_ptr<Effective> effective_;      // what solver_ holds when held_ == Effective
  std::unique_ptr<Effective> explicit_key_;   // what boundary_solver_ / inv_diag_ are for
  std::vector<Id> coupled_;                    // explicit: dofs of the boundary system
  Eigen::VectorXd inv_diag_, xb_;              // explicit: 1 / A*_ii, boundary rhs
  bool last_mass_lumped_ = false;  // for kinetic_energy
  double assemble_s_ = 0;
  double critical_omega_ = -1;     // cached Gershgorin bound
  Id critical_dof_ = -1;

  // Work vectors of the step loops, sized once.
  Eigen::VectorXd R_, w_, u_, dd_, tmp_;

  /// Dof sets, pattern, packed element data and work vectors for the current elements,
  /// covers, interface pieces and particle contacts (constructor, and after fracture or
  /// a new set of particle-contact pairs changed the pattern: then the symbolic analysis
  /// is redone and every matrix reassembled).
  void setup_system();
  void ensure_assembled();
  void assemble_stiffness();
  void ensure_consistent_mass();
  void ensure_lumped_mass();
  void ensure_dashpots();
  void factorize_held(Held what);
  /// Makes the system matrix of a dynamic stage for a step dt (Newmark: K_eff, factorised
  /// unless the held factor was made for the same settings; explicit: A*).
  void setup_dynamic(const Stage& stage, double dt, StageReport* report);

  /// R = out-of-balance force at time t for the current state; no allocation.
  void residual(double t, Eigen::VectorXd& R) const;
  Eigen::VectorXd out_of_balance(double t) const;
  /// d += dd and σ_e += D_e B_e dd_e, and the internal force of the new stress (one
  /// pass over the elements).
  void apply_increment(const Eigen::VectorXd& dd);
  void update_internal_force();
  /// f_int = ∫ Bᵀ σ dA·t (N) into f; no allocation.
  void internal_force(Eigen::VectorXd& f) const;
  /// y += s · A(values) x over the global pattern (full symmetric storage).
  void multiply_add(const Eigen::VectorXd& values, const Eigen::VectorXd& x, Eigen::VectorXd& y, double s) const;
  /// y += s · M x (the mass of the stage).
  void mass_times_add(bool lumped, const Eigen::VectorXd& x, Eigen::VectorXd& y, double s) const;
  /// y += s · C x with C = α M + β K + C_dashpot.
  void damping_times_add(bool lumped, double alpha, double beta, const Eigen::VectorXd& x, Eigen::VectorXd& y,
                         double s) const;
  /// a = A*⁻¹ r for the explicit scheme (diagonal, plus the small boundary system).
  void explicit_solve(const Eigen::VectorXd& r, Eigen::VectorXd& a);

  StageReport newmark(const Stage& stage, const StepObserver& observe);
  StageReport explicit_central(const Stage& stage, const StepObserver& observe);

  // --- Joint interfaces (nmm/interface.hpp; Model::interfaces, Model::interface_laws). ---
  // Their dof sets join the pattern in the constructor (slot iface_slot_ + i for piece
  // i); their stiffness for the trial modes is part of kel_ / kfull_ (so of K and K_eff);
  // their internal force at the TOTAL displacement (total_displacement()) enters R in
  // residual(). Each static stage and each Newmark step iterates open-close: solve,
  // update the trial states from the committed ones and the trial total displacement;
  // while a mode changed, refresh the interface part of the values, refactorise
  // (numerically: the pattern is fixed) and re-solve; then commit. The count is bounded
  // (interface_iteration_limit) and a step that does not settle throws. While no mode
  // changes, nothing is refactorised. The explicit scheme refuses joints (check_stage).
  Id iface_slot_ = -1;
  std::vector<nmm::InterfaceState> committed_, trial_;
  Eigen::VectorXd kel0_, kfull0_;  // kel_ / kfull_ without the interface terms
  mutable Eigen::VectorXd dtot_;   // total displacement scratch
  Eigen::VectorXd dtrial_, prev_dd_;

  bool has_interfaces() const { return !m_.interfaces.empty() || !contacts_.empty(); }

  // --- PNMM (coupling/fracture.hpp, pnmm/contact.hpp). ---------------------------------
  // After each accepted step (and static stage) the particles' stresses are updated, the
  // links checked and the topology changed; a changed pattern re-runs setup_system.
  // Particle contacts (walls; particles of other blocks) are contact points found at the
  // start of each step and iterated open-close together with the interfaces: a wall
  // contact adds to its element's dof set, a particle pair has a 12-dof set of its own
  // (contact_slot_ + i), so a new set of pairs changes the pattern.
  std::vector<pnmm::ContactPoint> contacts_;
  std::vector<pnmm::ContactState> contact_committed_, contact_trial_;
  std::vector<Id> pair_keys_a_, pair_keys_b_;  // particle pairs in the pattern
  Id contact_slot_ = -1;
  double contact_time_ = 0;  // time at which walls are placed in the current iteration
  double contact_kn_ = 0;
  nmm::InterfaceLaw contact_law_;
  Eigen::VectorXd d_at_pairs_;  // displacement when the pair candidates were last searched
  bool pairs_searched_ = false;
  std::map<std::pair<Id, Id>, double> pair_offset_;  // initial disc overlap of a pair (m)
  long fracture_events_ = 0;
  long unsettled_steps_ = 0;  // PNMM (sub-)steps accepted with contact states still changing
  double runaway_speed_ = -1;  // m/s, check_bounded's limit; < 0: not yet computed
  double contact_damping_ = 0;  // β_c (s) of the contact dashpots β_c K_contact (Newmark)

  bool has_pnmm() const { return !m_.pnmm.empty(); }
  /// Finds the contact points for the state at the start of a step at time t (walls
  /// every step; particle pairs when some cover moved by more than a quarter of the
  /// search margin since the last search). Returns true if the pattern must change.
  bool find_contacts(double t);
  /// Step 1–3 of coupling/fracture.hpp after a step of length dt (0: static) at the
  /// model time; returns true if the system was rebuilt.
  bool fracture_after_step(double dt);
  void record_wall_forces();
  /// R −= β_c ∂f/∂t of the wall contacts: their dashpots act on the velocity relative to
  /// the wall (Newmark with contact damping).
  void add_wall_dashpot_loads(Eigen::VectorXd& R) const;
  void add_interface_stiffness(nmm::SparseAssembler& K);
  void add_interface_forces(Eigen::VectorXd& R) const;
  /// Re-assembles the interface part of kel_ / kfull_ for the trial modes and drops the
  /// held factor (the next prepare() / setup_dynamic refactorises).
  void refresh_interface_stiffness();
  /// Points whose mode changed, and sliding points whose τ changed (nmm::traction_changed).
  struct StateChanges {
    int modes = 0, tractions = 0;
    // The largest ω = sqrt(k / m) (rad/s) among the points that changed: contact stiffness
    // against the lighter particle's (or element's) mass, a lower bound of the mass the
    // point moves, so an upper bound of ω (contact_omega, interface_omega).
    double omega = 0;
    bool none() const { return modes == 0 && tractions == 0; }
  };
  /// Trial states from the committed ones at total displacement (current + dd).
  StateChanges update_interface_states(const Eigen::VectorXd& dd);
  /// ρ A t of particle p (kg).
  double particle_mass(Id p) const;
  /// ω = sqrt(kn · area / m) of contact i (rad/s), m the mass of its lighter particle.
  double contact_omega(size_t i) const;
  /// The same for interface piece i (kn · length · t, the lighter element's mass); +inf
  /// in a model without PNMM.
  double interface_omega(size_t i) const;
  /// Open-close iterations allowed per step: contact.params max_open_close for dynamic
  /// steps, at least 32 for a static stage (which may start far from its final states).
  int interface_iteration_limit(bool static_stage) const;
  /// Whether the increment dd of a re-solve equals the previous one prev_dd_ to rounding
  /// (1e-8 of max(|dd|, |total trial displacement|)): then points flip only on rounding
  /// (δn ≈ 0 on a closed crack that carries nothing) and the iteration is settled. The
  /// caller refreshes K for the latest states so that the next step starts consistent.
  bool same_solution(const Eigen::VectorXd& dd) const;
};

}  // namespace nmmkit::coupling
