#pragma once
// Runs the stages of a model: the stage driver over the parts in their own files
//   system_matrices   the global pattern and its value arrays (K, M, dashpots),
//   element_forces    the per-step stress update and internal force,
//   piece_states      joint and crack interface states,  contact_set  particle contacts,
//   explicit_system   the explicit scheme's A*,  critical_step  its stable step,
//   divergence_guard  the stop for a solution that blows up,
// and the integrators: static_stage.cpp, newmark.cpp, explicit_central.cpp (with the
// open-close iteration in open_close.cpp and the checks in stage_checks.cpp).
//
// Incremental form (docs/design.md "Time integration"): each solve finds the displacement
// increment from the out-of-balance force
//   R = F_ext(t) − ∫ Bᵀ σ dA·t + F_penalty(t) − K_penalty d + F_locked − f_joint(d_total),
// so an initial stress, a previous stage's stress and reset displacements all chain.
// f_joint is the interface force of the joints and contacts at the total displacement
// for the trial open / stick / slide states.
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
//   reuses it too. Joints and contacts iterate open-close within each step.
//
// * Explicit central difference (velocity form) with lumped M:
//     v_{n+½} = v_n + Δt/2 a_n,  d_{n+1} = d_n + Δt v_{n+½},
//     A* a_{n+1} = R_{n+1} − C v_{n+½},   v_{n+1} = v_{n+½} + Δt/2 a_{n+1}
//   (coupling/explicit_system.hpp for A*, coupling/critical_step.hpp for the step).
#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/archive.hpp"
#include "coupling/contact_set.hpp"
#include "coupling/critical_step.hpp"
#include "coupling/damping_onset.hpp"
#include "coupling/divergence_guard.hpp"
#include "coupling/element_forces.hpp"
#include "coupling/element_rows.hpp"
#include "coupling/explicit_system.hpp"
#include "coupling/external_force.hpp"
#include "coupling/fine_links.hpp"
#include "coupling/fine_region.hpp"
#include "coupling/model.hpp"
#include "coupling/piece_states.hpp"
#include "coupling/step_settings.hpp"
#include "coupling/system_matrices.hpp"
#include "nmm/linear_solver.hpp"
#include "pnmm/link_measures.hpp"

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
  // Explicit: the step of the output grid (the deck's dt, or the chosen one), the smallest
  // sub-step contacts needed, and the mass scaling of small covers.
  bool dt_auto = false;
  long explicit_substeps = 0;      // sub-steps taken in all (= steps × base_substeps when none was cut)
  long base_substeps = 1;          // each grid step's sub-steps at the stage's start bound
  double min_explicit_substep = 0;  // s
  double added_mass = 0;            // added / model mass
  long scaled_dofs = 0;
  double fracture_damping_beta = 0;  // s: β_f of the PNMM elements' damping (0: none)
  long damped_elements = 0;          // elements whose fracture damping was on at the end (damping_onset.hpp)
  long capped_contacts = 0;          // most contact points at once with their penalty capped
  // Subcycling (coupling/fine_region.hpp): the coarse steps whose fine region took m fine
  // sub-steps alone, and the most fine dofs and active elements at once.
  long subcycled_steps = 0, max_fine_dofs = 0, max_active_elements = 0;
  long subcycle_early_ends = 0;  // subcycled steps ended at a fine sub-step where a link failed
  long subcycle_undamped = 0;    // steps that would have subcycled, taken as one step for all: undamped elements in the fine region
  long coarse_steps = 0;         // explicit steps of all kinds (a subcycled one counts once)
  // Explicit: the energy budget of the stage (J). Stored: kinetic, internal (the work of
  // the stresses, the initial stress included), contact and joint springs, fixity springs;
  // taken out: friction, contact dashpots, viscous boundaries and Rayleigh damping; put in:
  // the external loads. closing = start + external − (stored + taken out) at the end.
  struct Energy {
    double kinetic = 0, internal = 0, contact = 0, fixity = 0;
    double friction = 0, contact_dashpots = 0, damping = 0, external = 0, start = 0;
    double radiated = 0;  // J: through the viscous boundaries (their dashpots' work; not in damping)
    // J: what the cracks' softening has dissipated (nmm/cohesive_law.hpp), in all at the
    // end; `start` holds its value at the stage start, as it holds the springs' energy.
    double fracture = 0;
    double closing = 0;  // J
  } budget;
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

class Stepper {
 public:
  Stepper(Model& model, const Logger& log, nmm::SolverParams solver = {});
  ~Stepper();

  /// Assembles and factorises the stiffness; throws std::runtime_error for a model with
  /// a rigid-body mode. Called by the first stage if not before.
  void prepare();
  /// What a stage needs before anything is written: prepare() for a static stage; for a
  /// dynamic one the checks of check_stage and the assembled matrices.
  void prepare_stage(const Stage& stage);
  /// Input checks of a stage that need the model: a dynamic stage needs rho > 0
  /// everywhere; an explicit one a dt at most the critical step. Throws InputError with
  /// the deck line of the stage (or of the material).
  void check_stage(const Stage& stage);
  /// After a dynamic step: throws std::runtime_error when the velocities show that the
  /// solution diverged (coupling/divergence_guard.hpp), naming the step, the time, where
  /// and the usual cause, so a run stops instead of writing overflowing or NaN fields.
  void check_bounded(const Stage& stage, long step, double t);

  StageReport static_stage();
  /// Runs a dynamic stage from the current state; `observe` is called after each step.
  StageReport dynamic_stage(const Stage& stage, const StepObserver& observe = {});
  /// Keeps stresses; zeroes displacements, velocities and accelerations, and keeps the
  /// fixity spring forces that held the old displacement so the state stays in
  /// equilibrium.
  void reset_displacement();
  /// Before stage `index` of Scene::stages: the conditions whose stage window starts or
  /// ends here (bc.* after a model.solve, handle:remove()) are switched on or off. A
  /// removed bc.fix / bc.displacement leaves the force its springs carry as a constant
  /// load (keep_reaction), so a model in equilibrium stays so; or takes it away with it
  /// (release). Returns the number of conditions switched (the system is rebuilt then).
  int enter_stage(int index);

  /// The explicit scheme's stable step with Rayleigh stiffness damping β (s), for the
  /// elements and interface pieces (contacts add to it during a stage) with small covers
  /// mass-scaled within max_added_mass (a fraction of the model's mass; 0: none).
  CriticalStep critical_time_step(double damping_beta = 0, double max_added_mass = 0);
  /// The stage as it runs: the scheme the deck left to the stepper chosen (explicit for
  /// models with PNMM zones, joints or walls; Newmark with numerical damping when a PNMM
  /// model names Newmark without gamma and beta).
  Stage resolved(const Stage& stage) const;

  const nmm::SolverStats& solver_stats() const { return solver_.stats(); }
  /// The solver with the factor the last stage used (K, or a Newmark stage's K_eff):
  /// for benchmarks that time bare solves with the same factor.
  nmm::LinearSolver& solver() { return solver_; }
  /// The small system of the explicit scheme's implicit boundary terms (0 when unused).
  nmm::SolverStats boundary_solver_stats() const { return explicit_.stats(); }
  double assemble_seconds() const { return sys_.assemble_s; }
  /// The committed open / stick / slide states of the joint interfaces, one per
  /// Model::interfaces piece (empty without joints).
  const std::vector<nmm::InterfaceState>& interface_states() const { return pieces_.committed(); }
  /// Particle contacts of the last step and their committed states.
  const std::vector<pnmm::ContactPoint>& contacts() const { return contacts_.points(); }
  const std::vector<pnmm::ContactState>& contact_states() const { return contacts_.committed(); }
  /// Fracture events (steps in which links broke) so far.
  long fracture_events() const { return fracture_events_; }
  /// PNMM steps accepted although the open-close iteration had not settled.
  long unsettled_contact_steps() const { return unsettled_steps_; }

  /// Whole-model and point quantities for history.add.
  double probe(const HistoryProbe& p) const;
  double strain_energy() const;   // ½ Σ εᵀ D ε A t over the displacement since the last reset, J
  double kinetic_energy() const;  // ½ vᵀ M v with the mass of the last dynamic stage, J
  double spring_energy() const;   // ½ (d − ū)ᵀ K_penalty (d − ū): the fixity springs, J
  double total_energy() const { return kinetic_energy() + strain_energy() + spring_energy(); }
  /// The running energy budget of the current (or last) explicit stage, closed at the
  /// current state: start + external − (kinetic + internal + contact + fixity + friction
  /// + contact dashpots + damping), J. Zero before any explicit stage.
  double energy_error() const;
  /// The displacement since the model was built: the current one plus those that
  /// reset_displacement took away (m).
  void total_displacement(Eigen::VectorXd& out) const { out = m_.displacement + reset_offset_; }
  /// What reset_displacement took away (m per dof); set by an excavation that carries a
  /// state into a new model (coupling/excavation.hpp).
  const Eigen::VectorXd& reset_offset() const { return reset_offset_; }
  void set_reset_offset(const Eigen::VectorXd& offset) { reset_offset_ = offset; }
  /// F += −K_p d summed over the active fixities and prescribed displacements.
  void add_active_spring_forces(const Eigen::VectorXd& d, Eigen::VectorXd& F) const {
    for (const auto& p : m_.penalties)
      if (p.active) add_spring_force(p, d, F);
  }
  /// The out-of-balance force at time t for the current state (N per dof): loads, the
  /// internal force of the stress, fixity springs and interface forces.
  Eigen::VectorXd out_of_balance(double t) const;

  /// Checkpoints (coupling/stepper_state.cpp): everything a run carries from one step to
  /// the next that the model does not hold (interface and contact states, the explicit
  /// masses and energy budget, the matrices' values, and a dynamic stage under way with
  /// its step control), so that a restart continues with the very same bits.
  void save_state(ArchiveWriter& out) const;
  /// Into a stepper made on the model as the deck builds it, after the model's state
  /// (coupling/model_state.hpp) was restored. A dynamic stage that was under way is
  /// continued by the next dynamic_stage call, from the step after the checkpoint.
  /// Throws std::runtime_error when the data do not fit the model.
  void load_state(ArchiveReader& in);
  /// A dynamic stage is under way: called from its step observer, or restored by
  /// load_state and not yet continued.
  bool in_stage() const { return run_.active; }

 private:
  enum class Held { None, Stiffness, Effective, Mass };  // what solver_ holds a factor of

  /// F += −K_p d: the spring force of penalty condition p at displacement d.
  void add_spring_force(const PenaltyCondition& p, const Eigen::VectorXd& d, Eigen::VectorXd& F) const;

  Model& m_;
  Logger log_;
  std::unique_ptr<ExternalForce> force_;  // remade when fracture adds covers
  SystemMatrices sys_;
  ElementForces elements_;
  PieceStates pieces_;
  ContactSet contacts_;
  nmm::LinearSolver solver_;
  ExplicitSystem explicit_;
  DivergenceGuard guard_;
  Held held_ = Held::None;
  std::optional<StepSettings> effective_;   // what solver_ holds when held_ == Effective
  std::optional<FrequencyBound> frequency_;  // cached Gershgorin bound of kel, mlump
  Eigen::VectorXd fint_;                     // ∫ Bᵀ σ dA·t for the current stress
  bool fint_valid_ = false;
  Eigen::VectorXd reset_offset_;             // displacement removed by reset_displacement
  bool last_mass_lumped_ = false;            // for kinetic_energy
  double contact_time_ = 0;    // time at which walls are placed in the current iteration
  double contact_damping_ = 0;  // β_c (s) of the contact dashpots β_c K_contact (Newmark)
  long fracture_events_ = 0;
  long unsettled_steps_ = 0;  // PNMM (sub-)steps accepted with contact states still changing

  // The dynamic stage under way: what its step loop carries from one grid step to the
  // next beyond the model's state, kept here so that a checkpoint holds it.
  struct StageRun {
    bool active = false;  // a dynamic stage is under way
    bool resume = false;  // restored by load_state: the next dynamic_stage continues it
    long step = 0;        // grid steps done
    StageReport report;   // so far
    double t0 = 0, dt = 0, h = 0;  // the stage's start (s), its grid step and the step in use
    long n = 0;           // grid steps of the stage
    // Explicit: the sub-step level, the grid step of the last mass scaling for contacts,
    // the PNMM elements' damping, and the budget's loads, fixity pull and wall forces
    // at the last step.
    int level = 0;
    long divisions = 1;  // the grid step's base sub-steps: h = Δ / (divisions 2^level)
    long rescaled_at = -1;
    double beta_f = 0;
    Eigen::VectorXd f_ext, pull;
    double pull_energy = 0;
    std::vector<Vec2> wall_prev;
    // Newmark: the step cut in use and the settled sub-steps since the last change.
    int cut = 0, settled_run = 0;
  } run_;
  /// At a dynamic stage's start: true when it continues the stage a checkpoint restored
  /// (from its step run_.step, with everything the loop carries), else run_ starts anew.
  bool begin_stage_run() {
    const bool resume = run_.resume;
    if (!resume) run_ = StageRun{};
    run_.active = true;
    run_.resume = false;
    return resume;
  }

  // Work vectors of the step loops, sized once per pattern.
  Eigen::VectorXd R_, w_, u_, dd_, tmp_, dtrial_, prev_dd_, v_half_;
  mutable Eigen::VectorXd dtot_;  // total displacement scratch
  DampingOnsets onsets_;  // the elements whose fracture damping may still come on
  mutable Eigen::VectorXd pull_;  // penalty pull P(t) scratch (spring_energy)
  mutable pnmm::LinkMeasureCache link_measures_;  // probe's crack measures

  bool has_pnmm() const { return !m_.pnmm.empty(); }
  /// For the progress line: the elements a zone.adaptive converted (-1 without one).
  long converted_for_progress() const {
    const auto& a = m_.pnmm.adaptive;
    return a.converted > 0 || a.any_waiting() ? a.converted : -1;
  }
  bool has_interfaces() const { return !m_.interfaces.empty() || !contacts_.empty(); }

  /// Pattern, packed element data and work vectors for the current elements, covers,
  /// interface pieces and particle contacts (constructor, and after fracture or a new
  /// set of particle-contact pairs changed the pattern: then the symbolic analysis is
  /// redone and every matrix reassembled).
  /// changed_elements: after a fracture event, the elements it changed (ElementForces::update).
  void setup_system(const std::vector<Id>* changed_elements = nullptr);
  void ensure_assembled();
  void ensure_matrices(bool lumped);
  void factorize_held(Held what);
  /// Makes the system matrix of a dynamic stage for a step dt (Newmark: K_eff, factorised
  /// unless the held factor was made for the same settings; explicit: A*).
  void setup_dynamic(const Stage& stage, double dt, StageReport* report);

  /// R = out-of-balance force at time t for the current state; no allocation. The
  /// interface and contact forces of the trial states are included unless `interfaces`
  /// is false (the explicit scheme adds its own).
  void residual(double t, Eigen::VectorXd& R, bool interfaces = true) const;
  /// d += dd and σ_e += D_e B_e dd_e, and the internal force of the new stress.
  void apply_increment(const Eigen::VectorXd& dd);
  void update_internal_force();
  /// The same after a fracture or conversion event (ElementForces::internal_force_after_update).
  void update_internal_force_after_event();
  /// y += s · C x with C = α M + β K + C_dashpot (+ β_c K_contact).
  void damping_times_add(bool lumped, double alpha, double beta, const Eigen::VectorXd& x, Eigen::VectorXd& y,
                         double s) const;
  /// R += β (P(t1) − P(t0)) / (t1 − t0): Rayleigh's β K_pen acts on the fixity springs'
  /// stretch rate v − ū̇, not on v alone (K_pen ū̇ = Ṗ, P the pull of bc.displacement).
  /// Without it a moving support dragged the model by β K_pen ū̇: a strip pulled at
  /// 0.1 m/s with β = 1e-6 s lost 80 kJ to damping instead of 0.11 J.
  void add_support_rate_damping(double beta, double t0, double t1, Eigen::VectorXd& R) const;
  /// The total displacement into dtot_ (and a reference to it).
  const Eigen::VectorXd& total() const;
  /// The total displacement for the explicit step's contact and interface forces: the
  /// displacement itself while reset_offset_ is zero (offset_zero_), which saves two
  /// passes over every dof per sub-step (d + 0 is d).
  const Eigen::VectorXd& force_displacement() const { return offset_zero_ ? m_.displacement : total(); }
  bool offset_zero_ = false;  // set by explicit_central for its stage
  /// The same within a subcycled step's fine sub-steps: dtot_ is kept up to date on the
  /// active elements' dofs only (fine_drift), which is all its readers take.
  const Eigen::VectorXd& fine_displacement() const { return offset_zero_ ? m_.displacement : dtot_; }

  StageReport newmark(const Stage& stage, const StepObserver& observe);
  void newmark_start(const Stage& stage, bool lumped, bool damped, StageReport& report);
  void warn_if_waves_unresolved(const Stage& stage, double dt) const;  // newmark.cpp
  void warn_if_loads_unresolved(const Stage& stage, double t0, double dt) const;  // newmark.cpp
  StageReport explicit_central(const Stage& stage, const StepObserver& observe);

  // --- Explicit scheme (explicit_central.cpp) --------------------------------------------
  // No matrix and no iteration in the step: joints, cracks and contacts take their force
  // from the current displacement (return mapping onto Coulomb, committed at once), and
  // the step is bounded by ω² ≤ ω_el² + max_i (pieces_i + contacts_i) / m_i (Weyl:
  // λmax(A + B) ≤ λmax(A) + λmax(B)), ω_el from Gershgorin on the elements' stiffness.
  bool explicit_mode_ = false;     // the pattern holds no particle pairs; K no interfaces
  // Explicit mode without a global pattern (no Rayleigh β K): the bounds come from rows_,
  // so a fracture event costs no symbolic analysis and no assembly of the whole model.
  bool pattern_free_ = false;
  ElementRows rows_;
  Eigen::VectorXd mexp_;           // lumped mass with the small covers scaled, kg
  Eigen::VectorXd piece_rows_;     // Gershgorin rows of the interface pieces, N/m
  long max_capped_contacts_ = 0;   // explicit: most contact points capped in one step
  Eigen::VectorXd contact_rows_;   // ... of the contacts of the current step, N/m
  // explicit_omega2's inputs, so that it reads the springs' dofs alone (a pass over every
  // dof at each sub-step was 4 % of the default tunnel's burst): the dofs where
  // piece_rows_ and contact_rows_ may be nonzero, and max_i e_i / m_i of the elements'
  // rows (1/s², -1: none), all made with the masses (refresh_spring_dofs).
  std::vector<Id> piece_dofs_, contact_dofs_;
  double element_ratio_ = -1;
  void refresh_spring_dofs();
  double omega_el2_ = -1;          // (rad/s)², from kel0 and mexp_
  MassScaling scaling_;
  // Of mexp_, kept across fracture events. One cache serves both modes: a switch remakes
  // rows_, whose new column versions make every cached ratio stale.
  MassPowers mass_powers_;
  MeshStepCache mesh_steps_;       // the mass scaling's target step
  nmm::ExplicitTotals explicit_totals_;  // of the last force evaluation
  // The explicit stage's energy budget as it runs (the history quantities external_work,
  // energy_error, ...); zero outside explicit stages.
  StageReport::Energy budget_;
  /// Masses, scaling and the elements' bound for the current pattern (stage start, and
  /// after every fracture event that rebuilt the system).
  void explicit_masses(double max_added_mass);
  /// R −= f of pieces and contacts at the current state and time t; refreshes
  /// contact_rows_ and the wall forces.
  void explicit_interface_forces(double t, Eigen::VectorXd& R);
  /// The bound on ω² with the current contacts (rad²/s²).
  double explicit_omega2() const;
  // Subcycling (coupling/fine_region.hpp): the fine region of the coarse step under way
  // and the fine sub-steps' scratch (the increment, the forces; zero outside F).
  FineRegion fine_region_;
  FineLinks fine_links_;
  bool hold_in_mask_ = false;  // the coarse-only mask holds an excavation's hold
  Eigen::VectorXd sub_dd_, sub_r_, sub_f_, dd_rest_;
  // The halo's force from the active elements at the coarse step's start, at the fine
  // sub-steps (scratch), and its fine-step impulse (then its correction δ_c), N and N·s.
  Eigen::VectorXd halo_f0_, halo_f_, halo_acc_;
  // The same for the damped active elements' fracture damping: at the step's start, and its
  // fine-step impulse Σ h_f g_j (N, N·s).
  Eigen::VectorXd halo_g0_, halo_gd_;
  Eigen::VectorXd element_rows_;  // the elements' Gershgorin rows (N/m) of the last explicit_masses
  std::vector<int> element_level_;  // the sub-step level each dof's elements' row asks for
  std::vector<int> dof_level_;      // ... clamped to the step's, contact and piece dofs raised
  // FineRegion::select's inputs where it last found no subcycling worth its cost: the
  // step's level, element_level_ and the coarse-only dofs (by the count of their
  // rebuilds), and the contact and piece elements (the contacts' version, the pieces, the
  // model's size). With the same inputs it finds none again, so it is not asked (its
  // passes over every dof at each step were 3 % of examples/brazilian_disc's run).
  struct SelectionKey {
    int level = -1;
    long element_levels = 0, coarse_only = 0;
    std::uint64_t contacts = 0;
    size_t interfaces = 0;
    Id elements = 0, dofs = 0;
    bool operator==(const SelectionKey& o) const {
      return level == o.level && element_levels == o.element_levels && coarse_only == o.coarse_only &&
             contacts == o.contacts && interfaces == o.interfaces && elements == o.elements && dofs == o.dofs;
    }
  };
  SelectionKey no_gain_key_;
  long element_level_builds_ = 0, coarse_only_builds_ = 0;
  /// The coarse-only dofs (fine_region.hpp) for the current system.
  void mark_coarse_only();
  /// A fine sub-step of length h on the fine region: the drift of the active elements'
  /// dofs (fine ones at their own v_{n+½}, the halo at the coarse step's) and their
  /// stresses; then, but for the closing sub-step, fine_forces at its end t1: the forces
  /// on F (constant loads f_ext, elements, interfaces, fracture damping), a_F, and v_F
  /// += h a_F (this sub-step's closing and the next one's opening half kick), with the
  /// budget's terms into E.
  void fine_drift(double h);
  void fine_forces(double t1, double h, double beta_f, const Eigen::VectorXd& f_ext, std::vector<Vec2>& wall_prev,
                   StageReport::Energy& E);
  /// The explicit scheme's pattern: none (`pattern` false) unless a product with the
  /// stiffness needs it (Rayleigh β K).
  void enter_explicit_mode(bool on, bool pattern = true);
  /// The global pattern back where a stage needs it (a static stage after an explicit one).
  void ensure_pattern();
  /// pattern_free_, with rows_ dropped and the element pass tracking its changes for them.
  void set_pattern_free(bool free);
  /// sys_.mlump for the current elements (without a pattern from rows_, updated).
  void ensure_lumped_mass();
  /// The elements' Gershgorin row sums (of kel0) and bound for masses m.
  Eigen::VectorXd element_row_sums();
  FrequencyBound element_bound(const Eigen::VectorXd& m, MassPowers* cache);

  // --- Open-close (open_close.cpp) ------------------------------------------------------
  // Interfaces and contacts have their stiffness for the trial modes in kel / kfull (so in
  // K and K_eff) and their force at the TOTAL displacement in R. Each static stage and
  // each Newmark step iterates: solve, update the trial states from the committed ones
  // and the trial total displacement; while a mode changed, refresh the interface part of
  // the values, refactorise (numerically: the pattern is fixed) and re-solve; then commit.
  void add_interface_stiffness(nmm::SparseAssembler& K) const;
  void add_interface_forces(Eigen::VectorXd& R) const;
  /// Re-assembles the interface part of kel / kfull for the trial modes and drops the
  /// held factor (the next prepare() / setup_dynamic refactorises).
  void refresh_interface_stiffness();
  /// Points whose mode changed, and sliding points whose τ changed (nmm::traction_changed).
  struct StateChanges {
    int modes = 0, tractions = 0;
    // The largest ω = sqrt(k / m) (rad/s) among the points that changed: contact stiffness
    // against the lighter particle's (or element's) mass, a lower bound of the mass the
    // point moves, so an upper bound of ω.
    double omega = 0;
    bool none() const { return modes == 0 && tractions == 0; }
  };
  /// Trial states from the committed ones at total displacement (current + dd).
  StateChanges update_interface_states(const Eigen::VectorXd& dd);
  void commit_interface_states();
  void reset_interface_states();
  /// Open-close iterations allowed per step: contact.params max_open_close for dynamic
  /// steps, at least 32 for a static stage (which may start far from its final states).
  int interface_iteration_limit(bool static_stage) const;
  /// Whether the increment dd of a re-solve equals the previous one prev_dd_ to rounding
  /// (1e-8 of max(|dd|, |total trial displacement|)): then points flip only on rounding
  /// (δn ≈ 0 on a closed crack that carries nothing) and the iteration is settled.
  bool same_solution(const Eigen::VectorXd& dd) const;

  // --- PNMM (coupling/fracture.hpp, coupling/contact_set.hpp) ---------------------------
  /// Finds the contact points for the state at time t. Returns true if the pattern must
  /// change (a new set of particle pairs).
  bool find_contacts(double t);
  /// Particle update, link checks and topology change after a step of length dt (0:
  /// static) at the model time; returns true if the system was rebuilt. `fine` marks
  /// the elements whose particles were last updated fine_dt ago (update_particles).
  bool fracture_after_step(double dt, const std::vector<char>* fine = nullptr, double fine_dt = 0);
};

}  // namespace nmmkit::coupling
