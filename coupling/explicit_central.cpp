// The explicit central-difference scheme (stepper.hpp, explicit_system.hpp) for every
// model: NMM, PNMM with fracture, joints, cracks, particle contact and walls (docs/design.md
// "Fracture dynamics (explicit)"). Per step: v_{n+½} = v_n + h/2 a_n; d += h v_{n+½};
// stresses; contacts from the current configuration; forces; A* a_{n+1} = R − C v_{n+½};
// v_{n+1} = v_{n+½} + h/2 a_{n+1}; then the particles, link checks and splitting at
// D_{n+1}, v_{n+1} (after a fracture event the forces and a_{n+1} again, for the new
// topology). No open-close iteration and no factorisation in the loop (A* is diagonal
// but for the small boundary system).
//
// Step control. The stage's step Δ (the deck's dt, or 0.9 of the critical step when dt
// is omitted or "auto") is the grid of histories and VTK frames. Each grid step is taken
// in N 2^k sub-steps h = Δ / (N 2^k): N base sub-steps, fixed at the stage start (the
// fewest within 0.95 Δt_crit, or 1 where a fine region subcycles), and the smallest k
// with h ≤ 0.95 Δt_crit for the current contacts (the bound of the last evaluation;
// contacts found within the search margin count before they close). Sub-steps grow back
// when contacts let them.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/clock.hpp"
#include "common/format.hpp"
#include "coupling/damping_onset.hpp"
#include "coupling/progress.hpp"
#include "coupling/stepper.hpp"

namespace nmmkit::coupling {
namespace {

constexpr double kAutoFraction = 0.9;     // dt omitted: Δ = 0.9 Δt_crit at the stage start
constexpr double kSubstepFraction = 0.95;  // sub-steps: h ≤ 0.95 Δt_crit of the last evaluation
constexpr int kMaxSubstepLevels = 20;     // h ≥ Δ / 2^20
constexpr int kRescaleLevel = 3;          // contacts needing h < Δ / 4 trigger mass scaling
constexpr long kMaxDivisions = 1L << 12;  // Δ in at most 4096 base sub-steps (the rest in levels)
// The contacts' Gershgorin rows may add at most kContactCap ω_el² to a dof's ω² (the
// points' penalties are scaled down where they would, ContactSet::explicit_forces):
// light fragments (slivers split off by fracture) asked for sub-steps 100 times below
// the elastic step (the Brazilian disc: 1e-9 s against 1.2e-7 s), while contacts of
// whole bodies at the default kn = 10 E/hp add about 2.6 ω_el² and keep their kn (the
// mass-based contact stiffness of explicit codes, LS-DYNA's SOFT = 1, as a bound).
constexpr double kContactCap = 4.0;

/// 2/ω (√(1+ξ²) − ξ): the stable step of central differences with damping ratio ξ at ω
/// (damping taken at v_{n+½}).
double stable_step(double omega2, double xi) {
  if (!(omega2 > 0)) return 1e300;
  return 2 / std::sqrt(omega2) * (std::sqrt(1 + xi * xi) - xi);
}

}  // namespace

void Stepper::enter_explicit_mode(bool on, bool pattern) {
  const bool free = on && !pattern;
  if (explicit_mode_ == on && pattern_free_ == free) return;
  explicit_mode_ = on;
  set_pattern_free(free);
  setup_system();  // the pattern with or without the particle pairs, or none
}

void Stepper::set_pattern_free(bool free) {
  pattern_free_ = free;
  rows_.clear();  // made anew from the next packing on
  elements_.track_changes(free);
}

void Stepper::ensure_pattern() {
  if (!pattern_free_) return;
  set_pattern_free(false);
  setup_system();
}

void Stepper::ensure_lumped_mass() {
  if (!pattern_free_ || sys_.has_mlump) return sys_.ensure_lumped_mass(m_);
  rows_.update(m_, elements_);
  sys_.mlump = rows_.lumped_mass();
  sys_.has_mlump = true;
}

Eigen::VectorXd Stepper::element_row_sums() {
  if (!pattern_free_) return row_sums(sys_, sys_.kel0);
  rows_.update(m_, elements_);
  return rows_.row_sums();
}

FrequencyBound Stepper::element_bound(const Eigen::VectorXd& m, MassPowers* cache) {
  if (!pattern_free_) return gershgorin_bound(sys_, sys_.kel0, m, cache);
  rows_.update(m_, elements_);
  MassPowers local;
  return rows_.gershgorin(m, cache ? *cache : local);
}

void Stepper::explicit_masses(double max_added_mass) {
  ensure_assembled();
  ensure_lumped_mass();
  const Id n = m_.n_dofs();
  piece_rows_.setZero(n);
  pieces_.add_rows(m_, piece_rows_);
  if (contact_rows_.size() != n) contact_rows_.setZero(n);
  // The contacts of the last step count too: a sliver fragment in contact would
  // otherwise set the step through its contact springs alone.
  element_rows_ = element_row_sums();
  element_level_.clear();  // subcycling's levels follow the rows and masses
  const Eigen::VectorXd rows = element_rows_ + piece_rows_ + contact_rows_;
  const double plain_step = mesh_steps_.percentile(m_);  // h / c_p of the uncut mesh (1st percentile)
  scaling_ = scale_small_covers(sys_.mlump, rows, kMassScalingTarget * plain_step, max_added_mass);
  mexp_ = scaling_.mass;
  const FrequencyBound b = element_bound(mexp_, &mass_powers_);
  omega_el2_ = b.omega * b.omega;
  contacts_.masses_changed();
  // Cracks of split PNMM elements on light fragments: their penalties capped as the
  // contacts' (kContactCap).
  if (pieces_.cap_pnmm_cracks(m_, mexp_, kContactCap * omega_el2_) > 0) {
    piece_rows_.setZero(n);
    pieces_.add_rows(m_, piece_rows_);
  }
  refresh_spring_dofs();
  explicit_.invalidate();
}

void Stepper::refresh_spring_dofs() {
  const Id n = m_.n_dofs();
  auto nonzeros = [n](const Eigen::VectorXd& rows, std::vector<Id>& out) {
    out.clear();
    for (Id i = 0; i < std::min<Id>(n, static_cast<Id>(rows.size())); ++i)
      if (rows[i] != 0) out.push_back(i);
  };
  nonzeros(piece_rows_, piece_dofs_);
  nonzeros(contact_rows_, contact_dofs_);
  element_ratio_ = -1;
  if (static_cast<Id>(element_rows_.size()) == n && static_cast<Id>(mexp_.size()) == n) {
    double ratio = 0;
    for (Id i = 0; i < n; ++i) {
      const double r = element_rows_[i] / mexp_[i];
      if (r > ratio) ratio = r;
    }
    element_ratio_ = ratio;
  }
}

double Stepper::explicit_omega2() const {
  // Two bounds of λmax(K, M) for K = K_el + K_springs, the smaller taken: Weyl's
  // ω_el² + max_i s_i / m_i (s_i the springs' Gershgorin rows), and Gershgorin's on the
  // sum, max_i (e_i + s_i) / m_i (e_i the elements' rows: the row sums of |K| are at most
  // e_i + s_i). The first wins where a dof's own rows are light; the second where the
  // elements' largest rows and the springs' lie on different dofs, as after a split
  // (the shattered Brazilian disc: a 5 % larger step, enough for half the sub-steps).
  // Over the springs' dofs alone: elsewhere s_i = 0 adds nothing to the first bound, and
  // (e_i + 0) / m_i = e_i / m_i ≤ element_ratio_ to the second (the same bits as a pass
  // over every dof).
  const bool rows = element_ratio_ >= 0;
  double extra = 0, sum = rows ? element_ratio_ : 0;
  auto visit = [&](Id i) {
    const double s = piece_rows_[i] + contact_rows_[i];
    extra = std::max(extra, s / mexp_[i]);
    if (rows) sum = std::max(sum, (element_rows_[i] + s) / mexp_[i]);
  };
  for (Id i : piece_dofs_) visit(i);
  for (Id i : contact_dofs_) visit(i);
  return rows && extra > 0 ? std::min(omega_el2_ + extra, std::max(sum, omega_el2_)) : omega_el2_ + extra;
}

void Stepper::explicit_interface_forces(double t, Eigen::VectorXd& R) {
  explicit_totals_ = {};
  for (Id i : contact_dofs_) contact_rows_[i] = 0;  // the last call's, the only nonzeros
  contact_dofs_.clear();
  if (!has_interfaces()) return;
  const Eigen::VectorXd& d = force_displacement();
  const double zeta = m_.scene->contact.damping;
  pieces_.explicit_forces(m_, d, m_.velocity, zeta, R, explicit_totals_);
  const long capped = contacts_.explicit_forces(m_, d, m_.velocity, t, zeta, mexp_, kContactCap * omega_el2_, R,
                                               &contact_rows_, explicit_totals_, &contact_dofs_);
  max_capped_contacts_ = std::max(max_capped_contacts_, capped);
}

StageReport Stepper::explicit_central(const Stage& stage, const StepObserver& observe) {
  const auto t_stage = Clock::now();
  const bool resume = begin_stage_run();
  StageReport& report = run_.report;
  const double alpha = stage.damping_alpha, beta_r = stage.damping_beta;
  const double zeta = has_interfaces() || has_pnmm() ? m_.scene->contact.damping : 0.0;
  enter_explicit_mode(true, beta_r != 0);  // β K v needs the stiffness over the pattern
  // For this stage only (a throw included): fracture copies the parents' offsets to new
  // covers, so a zero offset stays zero; it is checked again after each event anyway.
  offset_zero_ = reset_offset_.isZero(0);
  struct OffsetGuard {
    bool& flag;
    ~OffsetGuard() { flag = false; }
  } offset_guard{offset_zero_};
  contact_damping_ = 0;  // Newmark's β_c K; the explicit contacts have their own dashpots
  last_mass_lumped_ = true;
  Eigen::VectorXd& d_v = m_.velocity;
  Eigen::VectorXd& d_a = m_.acceleration;
  double& beta_f = run_.beta_f;
  if (!resume) {
    report.kind = Stage::Kind::Dynamic;
    report.scheme = "explicit";
    report.mass = "lumped";
    report.dt_auto = stage.dt_auto;
    run_.t0 = m_.time;
    contact_time_ = m_.time;
    find_contacts(m_.time);  // in explicit mode the pattern holds no pairs: it never changes here
    max_capped_contacts_ = 0;
    explicit_masses(stage.max_added_mass);
    update_internal_force();
    // The contacts at the start give the first bound (and the initial acceleration).
    residual(m_.time, R_, false);
    explicit_interface_forces(m_.time, R_);
    // The PNMM elements' Kelvin–Voigt damping: ξ = fracture_damping at the elastic bound
    // ω_el of the stage start, β_f = 2 ξ / ω_el (s); resolved waves (ω ≪ ω_el) keep
    // ξ(ω) = β_f ω / 2.
    beta_f = has_pnmm() && stage.fracture_damping > 0 && omega_el2_ > 0
                 ? 2 * stage.fracture_damping / std::sqrt(omega_el2_)
                 : 0.0;
    report.fracture_damping_beta = beta_f;
  }
  // The fracture damping acts where it is on (damping_onset.hpp): checked on the stress
  // of each step's end before its damping force, so an element's force slots hold that
  // force from its first damped step on (a subcycled step's halo reads them: its active
  // elements are all damped, else it is taken as one step for all, so none comes on there).
  // With trigger 0 every element is on from the stage start (split ones from their split).
  auto damping_onsets_now = [&](bool start) {
    if (beta_f == 0 || (!start && stage.fracture_damping_trigger == 0)) return;
    elements_.damp(onsets_.check(m_, stage.fracture_damping_trigger));
  };
  onsets_.reset();  // a new stage, or a run resumed from its checkpoint
  if (!resume) damping_onsets_now(true);
  const double t0 = run_.t0;
  // The damping ratio of the highest mode ω (ω² ≤ w2): Rayleigh's β K gives at most
  // β ω / 2. The PNMM elements' β_f K_pnmm gives ξ = β_f φᵀK_pnmm φ / (2ω) with
  // φᵀK_pnmm φ ≤ ω_el² (unit modal mass), so above ω_el, where contacts and cracks carry
  // the mode, at most β_f ω_el² / (2ω); and 2/ω (√(1+ξ²) − ξ) with ξ = c/ω falls with ω,
  // so the highest mode sets the step. Contacts' and cracks' modes have their dashpots' ζ.
  // (Taking β_f ω / 2 there cut the Brazilian disc's steps after its split by 1.5.)
  auto critical_of = [&](double w2) {
    const double omega = std::sqrt(w2);
    const double xi = beta_r * omega / 2 + beta_f * std::min(w2, omega_el2_) / (2 * omega);
    return stable_step(w2, w2 > omega_el2_ ? std::max(xi, zeta) : xi);
  };
  auto critical = [&] { return critical_of(explicit_omega2()); };
  if (!resume) {
    const double crit0 = critical();
    report.critical_dt = crit0;
    double dt = stage.dt;
    if (stage.dt_auto) {
      dt = kAutoFraction * crit0;
      if (!(dt > 0) || dt > stage.time) dt = stage.time;
    }
    run_.n = step_count(stage.time, dt);
    run_.dt = stage.time / static_cast<double>(run_.n);
    report.steps = run_.n;
    report.dt = run_.dt;
    run_.divisions = 1;
  }
  const long n = run_.n;
  const double dt = run_.dt, crit0 = report.critical_dt;
  long& divisions = run_.divisions;  // set below at the stage's start
  double unit = dt / static_cast<double>(divisions);  // the base sub-step (= Δ for one division)
  // Subcycling needs the fine dofs' A* to be their mass alone: no Rayleigh damping.
  const bool subcycling = stage.subcycle && alpha == 0 && beta_r == 0;
  auto level_for = [&](double crit) {
    int k = 0;
    while (k < kMaxSubstepLevels && unit / static_cast<double>(1L << k) > kSubstepFraction * crit) ++k;
    return k;
  };
  // Each dof's own level: its elements' Gershgorin row over its mass (kept from one step
  // to the next while the masses and rows are; the dofs of contacts and pieces are all
  // fine, their springs' rows aside).
  auto build_element_levels = [&] {
    const Id nd = m_.n_dofs();
    ++element_level_builds_;
    element_level_.resize(static_cast<size_t>(nd));
    // Most dofs (the far field) are at level 0: below w0, the largest ω² found at level 0
    // by bisection (the level rises with ω²), less a margin far above the rounding of
    // critical_of, they are 0 without their two square roots (those were 6 % of the
    // production tunnel's burst, at each fracture event).
    double lo = 0, hi = 4 / (unit * unit);
    while (level_for(critical_of(hi)) == 0 && hi < 1e300) hi *= 4;
    for (int it = 0; it < 200 && hi - lo > 1e-12 * hi; ++it) {
      const double mid = 0.5 * (lo + hi);
      (level_for(critical_of(mid)) == 0 ? lo : hi) = mid;
    }
    const double w0 = lo * (1 - 1e-9);
    for (Id i = 0; i < nd; ++i) {
      const double w2 = element_rows_[i] / mexp_[i];
      element_level_[i] = w2 < w0 ? 0 : level_for(critical_of(w2));
    }
  };
  // The subcycling's coarse level for sub-steps of level `fine` (fine_region.hpp): each
  // dof at its own level, clamped to `fine`.
  auto select_coarse = [&](int fine) {
    dof_level_.resize(element_level_.size());
    for (size_t i = 0; i < dof_level_.size(); ++i) dof_level_[i] = std::min(fine, element_level_[i]);
    return fine_region_.select(m_, elements_, contacts_, dof_level_, fine, unit);
  };
  // A grid step above the critical one: its sub-steps are Δ / 2^k, the finest level the
  // bound asks for, where a fine region of a few dofs can take them alone (subcycling,
  // below, at the first step); else Δ is cut into N equal base sub-steps, the fewest
  // within 0.95 Δt_crit, each halved again as contacts ask. (Halvings alone stepped
  // examples/brazilian_disc, which never subcycles, at 0.53 of its critical step, Δ / 64
  // where Δ / 36 is within it: twice the steps the bound allows.)
  if (!resume && level_for(crit0) > 0) {
    const int fine = level_for(crit0);
    bool subcycles = false;
    if (subcycling && beta_f != 0) {  // an undamped fine region is taken as one step for all
      mark_coarse_only();
      build_element_levels();
      subcycles = select_coarse(fine) < fine &&
                  fine_region_.damped_active().size() == fine_region_.active_elements().size();
    }
    if (!subcycles) {
      const double ratio = dt / (kSubstepFraction * crit0);
      divisions = static_cast<long>(std::min<double>(std::ceil(ratio), kMaxDivisions));
      unit = dt / static_cast<double>(divisions);
      element_level_.clear();  // levels of the new base step
    }
  }
  if (!resume) report.base_substeps = divisions;
  // A step far below the mesh's own, with mass scaling at its bound: stiff interface
  // springs (a bonded joint, a crack, a contact) on small pieces set it. Runs, but slowly:
  // say what sets it and the cures (tests/extremes: a bonded joint cutting a 1 cm corner
  // off a 0.1 m element took the step to 0.05 of the mesh's).
  const double mesh_h = mesh_step(m_).second;
  if (log_ && !resume && crit0 < 0.25 * mesh_h && stage.max_added_mass > 0 &&
      scaling_.added >= stage.max_added_mass * (1 - 1e-6))
    log_(LogLevel::Warn,
         "explicit stage (line " + std::to_string(stage.line) + "): the critical step " + fmt_g(crit0) + " s is " +
             fmt_g(crit0 / mesh_h) + " of the mesh's own (h / c_p = " + fmt_g(mesh_h) +
             " s): joint, crack or contact springs on small pieces set it, and mass scaling stopped at "
             "max_added_mass = " + fmt_g(stage.max_added_mass) +
             ". The run is right but slow: raise max_added_mass (model.solve), or soften the springs there "
             "(joint.define kn, ks; contact.params kn)");
  if (log_ && resume) {
    log_(LogLevel::Info, "explicit stage (line " + std::to_string(stage.line) + "): continued from step " +
                             std::to_string(run_.step) + " of " + std::to_string(n) + " at t = " + fmt_g(m_.time) + " s");
  } else if (log_) {
    std::string scaled;
    if (scaling_.scaled_dofs > 0)
      scaled = "; mass scaling added " + fmt_g(100 * scaling_.added) + " % of the mass on " +
               std::to_string(scaling_.scaled_dofs) + " dofs of small covers (max_added_mass = " +
               fmt_g(stage.max_added_mass) + ")";
    log_(LogLevel::Info, "explicit stage (line " + std::to_string(stage.line) + "): dt = " + fmt_g(dt) + " s" +
                             (stage.dt_auto ? " (auto, " + fmt_g(kAutoFraction) + " of the critical step)" : "") +
                             ", critical " + fmt_g(crit0) + " s" +
                             (divisions > 1 ? " (each step in " + std::to_string(divisions) + " sub-steps of " +
                                                  fmt_g(unit) + " s)"
                                            : "") +
                             scaled +
                             (beta_f > 0 ? "; PNMM elements damped (fracture_damping = " + fmt_g(stage.fracture_damping) +
                                               ", beta = " + fmt_g(beta_f) + " s)"
                                         : ""));
  }
  long& rescaled_at = run_.rescaled_at;  // the grid step of the last mass scaling for contacts
  int& level = run_.level;  // sub-steps of Δ / (N 2^level)
  double& h = run_.h;
  if (!resume) {
    level = level_for(crit0);
    h = unit / static_cast<double>(1L << level);
  }
  setup_dynamic(stage, h, &report);
  const bool damped = alpha != 0 || beta_r != 0 || beta_f != 0 || sys_.has_cdash;
  // R −= C v with C = α M + β (K_el + K_pen) + β_f K_pnmm (the viscous boundaries'
  // C_dashpot apart; the contact dashpots are in the contact forces); β K_pen on the
  // springs' stretch rate v − ū̇, ū̇ over [ta, tb] (add_support_rate_damping).
  auto damping_force = [&](const Eigen::VectorXd& v, double ta, double tb, Eigen::VectorXd& R) {
    if (alpha != 0) R.array() -= alpha * mexp_.array() * v.array();
    if (beta_r != 0) sys_.multiply_add(sys_.kfull0, v, R, -beta_r), add_support_rate_damping(beta_r, ta, tb, R);
    if (beta_f != 0) elements_.subtract_pnmm_viscous_force(v, beta_f, R);
  };
  // The fixity springs act at the displacement the step will reach (explicit_system.hpp):
  // R += P(t + h) − P(t) − h K_pen v.
  auto forward_springs = [&](double t, const Eigen::VectorXd& v, Eigen::VectorXd& R) {
    if (!sys_.assembled || sys_.Kpen.nonZeros() == 0) return;
    sparse_add(sys_.Kpen, sys_.kpen_columns, v, R, -h);
    if (force_->has_pull()) {
      force_->add_pull(t + h, R);
      force_->add_pull(t, R, -1);
    }
  };
  // The budget (StageReport::Energy): works by the trapezoid rule over each step's Δd,
  // dissipation from each point's power (exact for the explicit part at v_{n+½}).
  StageReport::Energy& E = budget_;
  if (!resume) {
    forward_springs(t0, d_v, R_);
    if (damped) damping_force(d_v, t0, t0 + h, R_);
    if (sys_.has_cdash) sparse_add(sys_.Cdash, sys_.cdash_columns, d_v, R_, -1);
    explicit_.solve(R_, d_a);
    report.initial_acceleration = "solved";
    report.energy_start = total_energy();
    E = {};
    E.start = kinetic_energy() + explicit_totals_.stored + explicit_totals_.fracture + spring_energy();
  }
  // The fixity springs' energy ½ (D − ū)ᵀ K (D − ū) (spring_energy) counts their pull and
  // the force they held through reset_displacement; bc.displacement works on them by
  // −∫ Dᵀ dP + Δ(½ t ∫ k ū² ds), the moving supports' work.
  Eigen::VectorXd& f_ext = run_.f_ext;
  Eigen::VectorXd f_ext_prev, fint_prev;
  auto external_force = [&](double t, Eigen::VectorXd& f) {
    f.setZero(m_.n_dofs());
    force_->add_loads(t, f);
    m_.add_excavation_hold(t, f);  // its work is the strain energy the excavation releases
  };
  const bool pulled = force_->has_pull();
  Eigen::VectorXd& pull = run_.pull;
  Eigen::VectorXd pull_prev;
  double& pull_energy = run_.pull_energy;
  std::vector<Vec2>& wall_prev = run_.wall_prev;
  if (!resume) {
    external_force(t0, f_ext);
    pull.setZero(m_.n_dofs());
    if (pulled) force_->add_pull(t0, pull), pull_energy = force_->pull_energy(t0);
    wall_prev = m_.pnmm.wall_force;
  }
  // R_ at time t for the current state; the damping forces lag at v_lag (v_{n+½}). With
  // `count` the step's dissipation, the moving walls' work and the contacts' friction and
  // dashpot work enter the budget; without (the same instant again, after a fracture)
  // the walls' force is only the start of the next step's work.
  // Subcycled (dof_step given): each dof's dissipation over its own step, and the
  // contacts' and walls' work over the fine step h_fine (their dofs are all fine:
  // fine_region.hpp).
  auto forces_at = [&](double t, const Eigen::VectorXd& v_lag, bool count, const Eigen::VectorXd* dof_step = nullptr,
                       double h_fine = 0) {
    const double hc = dof_step ? h_fine : h;
    damping_onsets_now(false);
    residual(t, R_, false);
    explicit_interface_forces(t, R_);
    forward_springs(t, v_lag, R_);
    if (damped) {
      tmp_ = R_;
      damping_force(v_lag, t - h, t + h, R_);  // ū̇(t): A* puts β K_pen at v_{n+1}
      if (count && dof_step)
        E.damping += ((tmp_ - R_).array() * v_lag.array() * dof_step->array()).sum();
      else if (count)
        E.damping += (tmp_ - R_).dot(v_lag) * h;  // C v½ · v½ h
      if (sys_.has_cdash) {  // the viscous boundaries: what they radiate out
        tmp_ = R_;
        sparse_add(sys_.Cdash, sys_.cdash_columns, v_lag, R_, -1);
        if (count) E.radiated += (tmp_ - R_).dot(v_lag) * h;
      }
    }
    // Moving walls work on the model through their contacts: ½ (F_n + F_{n+1}) · v_W h.
    for (size_t w = 0; w < m_.pnmm.walls.size(); ++w) {
      if (count) E.external += 0.5 * (wall_prev[w] + m_.pnmm.wall_force[w]).dot(m_.pnmm.walls[w].velocity) * hc;
      wall_prev[w] = m_.pnmm.wall_force[w];
    }
    if (count) {
      E.friction += explicit_totals_.friction_work;
      E.contact_dashpots += explicit_totals_.dashpot_power * hc;
    }
  };
  const int solves0 = explicit_.stats().solves;
  if (!resume) report.min_explicit_substep = h;

  ProgressMeter meter(log_, "explicit", n, run_.step);
  for (long s = run_.step + 1; s <= n; ++s) {
    const double t_end = t0 + static_cast<double>(s) * dt;
    // Sub-steps in ticks of Δ / (N 2^kMaxSubstepLevels), so the grid is met exactly: a
    // base sub-step is `base` ticks, one of level k base >> k.
    const long base = 1L << kMaxSubstepLevels, ticks = divisions * base;
    for (long pos = 0; pos < ticks;) {
      auto tc = Clock::now();
      // The finest level the last bound asks for; coarser again only where it fits the grid.
      int want = level_for(critical());
      if (want > level && want >= kRescaleLevel && stage.max_added_mass > 0 && rescaled_at != s) {
        // Contacts ask for a much finer step: scale the masses again with them (at most
        // once per grid step; the added mass stays within max_added_mass).
        explicit_masses(stage.max_added_mass);
        setup_dynamic(stage, h, &report);
        rescaled_at = s;
        want = level_for(critical());
      }
      if (want > level) {
        level = want;
      } else {
        while (level > want && pos % (base >> (level - 1)) == 0) --level;
      }
      // Subcycling (fine_region.hpp): the coarse level of least cost for the dofs' own
      // levels, the finest one (`level`, the contacts') on the fine region alone.
      int coarse = level;
      long n_fine = 1;  // fine sub-steps of this step (1: not subcycled)
      if (subcycling && level > 0) {
        if (!fine_region_.has_coarse_only() ||
            (hold_in_mask_ && m_.excavation_hold && m_.excavation_hold->factor(m_.time) == 0))
          mark_coarse_only();
        const Id nd = m_.n_dofs();
        if (static_cast<Id>(element_level_.size()) != nd) build_element_levels();
        const SelectionKey key{level, element_level_builds_, coarse_only_builds_, contacts_.version(),
                               m_.interfaces.size(), m_.n_elements(), nd};
        if (!(key == no_gain_key_)) {
          coarse = select_coarse(level);
          no_gain_key_ = coarse == level ? key : SelectionKey{};
        }
        // Only a damped fine region subcycles: the halo's linear drift is weakly unstable
        // without damping (tests/pnmm_contact: an undamped collision's energy grew 1.5 % in
        // the 4 ms after the blocks parted, and the run diverged at 36 ms; with the
        // fracture damping of its PNMM elements, 0.05 or 0.15, it tracked one step for all
        // within 0.4 % over 80 ms).
        if (coarse < level && (beta_f == 0 || fine_region_.damped_active().size() < fine_region_.active_elements().size())) {
          coarse = level;
          ++report.subcycle_undamped;
          // With fracture_damping_trigger > 0: the region's PNMM elements are damped from
          // the end of this step on (their force slots then hold the damping force that
          // the next subcycled step's halo reads). The default tunnel with trigger 0.5
          // took 2400 of its 2821 steps for all, 1.5 times the run's cost, without this.
          if (beta_f != 0) elements_.damp(switch_on(m_, fine_region_.active_elements()));
        }
        // A whole coarse step, or (after one that ended early) what is left of it: the
        // coarse dofs take Hc = n_fine h_f, and the next step is on the coarse grid again.
        if (coarse < level) {
          const long coarse_len = base >> coarse, fine_len = base >> level;
          n_fine = (coarse_len - pos % coarse_len) / fine_len;
          if (n_fine > 1 && n_fine < (1L << (level - coarse)))
            fine_region_.set_coarse_step(unit / static_cast<double>(1L << level) * static_cast<double>(n_fine));
        }
        if (n_fine < 2) coarse = level, n_fine = 1;
      }
      const bool sub = n_fine > 1;
      long len = sub ? n_fine * (base >> level) : base >> coarse;
      const double step = sub ? unit / static_cast<double>(1L << level) * static_cast<double>(n_fine)
                              : unit / static_cast<double>(1L << coarse);
      if (step != h) {
        h = step;
        setup_dynamic(stage, h, &report);
      }
      const double hf = unit / static_cast<double>(1L << level);  // = h unless subcycled
      const long fine_len = base >> level;
      auto time_at = [&](long p) {
        return p == ticks ? t_end : t0 + (static_cast<double>(s - 1) + static_cast<double>(p) / ticks) * dt;
      };
      double t1 = time_at(pos + len);
      long n_taken = 1;             // sub-steps of this step (hf each when subcycled)
      double halo_correction = 0;   // s²: the halo's displacement correction per unit a_n (an early end)
      if (sub) {
        // v_{n+½} on every dof at its own step; the fine region's sub-steps, each one's
        // drift, then (but for the last) its link watch and forces; the closing sub-step
        // with the coarse dofs' whole step below.
        d_v.array() += 0.5 * fine_region_.step().array() * d_a.array();
        // The halo's force from the active elements at t_n (their slots may hold the
        // fracture damping's forces of the last step).
        if (halo_acc_.size() != m_.n_dofs()) halo_acc_.setZero(m_.n_dofs()), halo_f0_.setZero(m_.n_dofs());
        if (beta_f != 0) {
          // The damped active elements' fracture damping on the halo at t_n: their slots
          // still hold the last coarse end's damping force (the pass over every damped
          // element at v_{n−½}), which the halo's kicks took at the coarse step.
          if (halo_g0_.size() != m_.n_dofs()) halo_g0_.setZero(m_.n_dofs()), halo_gd_.setZero(m_.n_dofs());
          elements_.gather_active(fine_region_.halo_dofs(), fine_region_.damped_mark(), halo_g0_);
          for (Id c : fine_region_.halo_dofs()) halo_gd_[c] = 0;
        }
        elements_.refresh_elements(m_, fine_region_.active_elements());
        elements_.gather_active(fine_region_.halo_dofs(), fine_region_.active_mark(), halo_f0_);
        for (Id c : fine_region_.halo_dofs()) halo_acc_[c] = 0;
        if (has_pnmm()) fine_links_.select(m_, fine_region_.active_elements());
        for (;; ++n_taken) {
          fine_drift(hf);
          if (n_taken == n_fine) break;
          if (has_pnmm()) {
            if (fine_links_.any_fails(m_, fine_displacement(), hf)) break;  // fracture: end here
            fine_links_.commit(m_);
          }
          fine_forces(time_at(pos + n_taken * fine_len), hf, beta_f, f_ext, wall_prev, E);
        }
        if (n_taken < n_fine) {
          // The coarse step ends at sub-step n_taken, Hc = n_taken hf: the coarse dofs'
          // v_{n+½} becomes v_n + Hc/2 a_n, and the halo, drifted at the v_{n+½} of H,
          // moves back by Hc (H − Hc)/2 a_n.
          const double Hc = hf * static_cast<double>(n_taken);
          ++report.subcycle_early_ends;
          const std::vector<Id>& fine = fine_region_.fine_dofs();
          for (Id i = 0, k = 0; i < m_.n_dofs(); ++i) {
            if (k < static_cast<Id>(fine.size()) && fine[k] == i) {
              ++k;
              continue;
            }
            d_v[i] -= 0.5 * (h - Hc) * d_a[i];
          }
          halo_correction = -0.5 * Hc * (h - Hc);
          len = n_taken * fine_len;
          t1 = time_at(pos + len);
          h = Hc;
          setup_dynamic(stage, h, &report);
          fine_region_.set_coarse_step(Hc);
        }
        ++report.subcycled_steps;
        report.max_fine_dofs = std::max(report.max_fine_dofs, static_cast<long>(fine_region_.fine_dofs().size()));
        report.max_active_elements =
            std::max(report.max_active_elements, static_cast<long>(fine_region_.active_elements().size()));
      } else {
        d_v.noalias() += (h / 2) * d_a;  // v_{n+½}
      }
      dd_.noalias() = h * d_v;
      fint_prev = fint_;
      if (sub) {
        // The active elements' dofs have moved (the halo but for an early end's
        // correction); the rest move by the whole coarse step H v_{n+½} (dd_rest_).
        dd_rest_ = dd_;
        for (Id d : fine_region_.drift_dofs()) dd_[d] = 0;
        if (halo_correction != 0)
          for (Id c : fine_region_.halo_dofs()) dd_[c] = halo_correction * d_a[c];
        elements_.apply_split_increment(m_, dd_, dd_rest_, fine_region_.active_mark(), fint_);
        fint_valid_ = true;
        // The halo's impulse from the active elements, δ_c = T_fine − T_coarse of their
        // force over the step (trapezoids over the fine and the coarse step): the fine
        // dofs took T_fine of the same elements, so with it momentum is conserved across
        // the region's edge (the coarse ends alone would sample the fine dofs' ringing).
        // Applied to v_c after the closing kick.
        elements_.gather_active(fine_region_.halo_dofs(), fine_region_.active_mark(), sub_f_);
        for (Id c : fine_region_.halo_dofs()) {
          halo_acc_[c] -= 0.5 * (h - hf) * (halo_f0_[c] + sub_f_[c]);
          E.internal += dd_rest_[c] / h * halo_acc_[c];  // v½ δ_c: the stresses' work on c
        }
        // The work of each dof over its own step: the coarse ones' whole step, the fine
        // ones' last sub-step (the others are in E already).
        for (Id d : fine_region_.drift_dofs()) dd_[d] = dd_rest_[d];
        for (Id d : fine_region_.fine_dofs()) dd_[d] = sub_dd_[d];
      } else {
        apply_increment(dd_);
      }
      E.internal += 0.5 * dd_.dot(fint_prev + fint_);
      f_ext_prev.swap(f_ext);
      external_force(t1, f_ext);
      E.external += 0.5 * dd_.dot(f_ext_prev + f_ext);
      if (pulled) {
        pull_prev.swap(pull);
        pull.setZero(m_.n_dofs());
        force_->add_pull(t1, pull);
        const double pull_energy_prev = pull_energy;
        pull_energy = force_->pull_energy(t1);
        const Eigen::VectorXd& D = total();  // D_{n+1}; ½ (D_n + D_{n+1}) = D_{n+1} − ½ Δd
        E.external += pull_energy - pull_energy_prev - (D - 0.5 * dd_).dot(pull - pull_prev);
      }
      m_.time = t1;
      contact_time_ = t1;
      report.update_s += seconds_since(tc);
      tc = Clock::now();
      if (has_pnmm()) find_contacts(t1);
      forces_at(t1, d_v, true, sub ? &fine_region_.step() : nullptr, hf);
      if (sub && beta_f != 0) {
        // The same correction for the fracture damping of the damped active elements:
        // the fine dofs took it at each sub-step, the halo at the coarse ends only, so the
        // halo's closing kick gets δ = Σ h_f g_j − (H − h_f)/2 (g_0 + g_n) (else the
        // damped collision of tests/pnmm_contact lost 4e-4 of its momentum).
        elements_.gather_active(fine_region_.halo_dofs(), fine_region_.damped_mark(), halo_f_);
        for (Id c : fine_region_.halo_dofs()) {
          const double delta = halo_gd_[c] - 0.5 * (h - hf) * (halo_g0_[c] + halo_f_[c]);
          halo_acc_[c] += delta;
          E.damping += dd_rest_[c] / h * delta;
        }
      }
      report.rhs_s += seconds_since(tc);
      tc = Clock::now();
      explicit_.solve(R_, d_a);
      // A* holds the boundary terms' damping at v_{n+1} = v_{n+½} + h/2 a_{n+1}: the
      // budget has their part at v_{n+½} (forces_at), here the rest, h/2 C a_{n+1}.
      // (Without it a strip pulled by a bc.displacement with Rayleigh β closed with 9 %
      // of its work missing: the springs' β K_pen dragged through the start's ramp.)
      if (beta_r != 0 && sys_.Kpen.nonZeros() > 0) {
        tmp_.setZero();
        sparse_add(sys_.Kpen, sys_.kpen_columns, d_a, tmp_, beta_r * h / 2);
        E.damping += tmp_.dot(d_v) * h;
      }
      if (sys_.has_cdash) {
        tmp_.setZero();
        sparse_add(sys_.Cdash, sys_.cdash_columns, d_a, tmp_, h / 2);
        E.radiated += tmp_.dot(d_v) * h;
      }
      if (sub) {
        d_v.array() += 0.5 * fine_region_.step().array() * d_a.array();
        for (Id c : fine_region_.halo_dofs()) d_v[c] -= halo_acc_[c] / mexp_[c];
      } else
        d_v.noalias() += (h / 2) * d_a;
      report.solve_s += seconds_since(tc);
      report.explicit_substeps += n_taken;
      ++report.coarse_steps;
      report.min_explicit_substep = std::min(report.min_explicit_substep, hf);
      // Links are checked once the step is complete, at D_{n+1} with v_{n+1}: a fracture
      // changes the force field from this instant on, and the freed pieces' stiffer field
      // is first kicked by the next sub-step, at the finer step it asks for. Checked
      // before the closing kick, their new forces would get a kick of h/2 at the old,
      // coarser step: up to (ω h / 2)² times the energy those pieces can physically take
      // (tests/extremes: every link breaking at once made 2.4 kJ out of 1.4 kJ released).
      if (has_pnmm()) {
        tc = Clock::now();
        if (sub ? fracture_after_step(h, &fine_region_.active_mark(), hf) : fracture_after_step(h)) {
          offset_zero_ = reset_offset_.isZero(0);
          explicit_masses(stage.max_added_mass);
          update_internal_force_after_event();  // the split elements' stresses
          // The loads and the fixity pull at this instant on the new covers: the next
          // step's trapezoid work then starts from them. (Zero-extended, a pull that moved
          // onto new covers under a bc.displacement read as a jump in P at fixed D:
          // −D·ΔP, 90 J of spurious work in a 10 J pull of tests/adaptive's bar.)
          external_force(t1, f_ext);
          if (pulled) {
            pull.setZero(m_.n_dofs());
            force_->add_pull(t1, pull);
            pull_energy = force_->pull_energy(t1);
          }
          // a_{n+1} of the new topology; its damping lags at v_{n+½}, as in the step.
          v_half_ = d_v - (h / 2) * d_a;
          if (sub)  // the fine dofs' half kick was h_f / 2 (new covers, appended, take their parents' h / 2)
            for (Id d : fine_region_.fine_dofs()) v_half_[d] = d_v[d] - (hf / 2) * d_a[d];
          const int finer = level_for(critical());
          if (finer > level) level = finer, h = unit / static_cast<double>(1L << level);
          setup_dynamic(stage, h, &report);
          find_contacts(t1);
          forces_at(t1, v_half_, false);
          explicit_.solve(R_, d_a);
        }
        report.update_s += seconds_since(tc);
      }
      pos += len;
      check_bounded(stage, s, t1);
    }
    run_.step = s;
    const auto tc = Clock::now();
    if (observe) observe({s, n, m_.time, dt, 0, s == n});
    if (meter.due()) meter.report(s, m_.time, h, 0, total_energy(), converted_for_progress());
    report.observe_s += seconds_since(tc);
  }
  report.damped_elements = beta_f != 0 ? n_damped(m_) : 0;
  if (log_ && beta_f != 0)
    log_(LogLevel::Info, "explicit stage (line " + std::to_string(stage.line) + "): fracture damping on " +
                             std::to_string(report.damped_elements) + " elements at the end" +
                             (stage.fracture_damping_trigger > 0
                                  ? " (those whose stress reached fracture_damping_trigger = " +
                                        fmt_g(stage.fracture_damping_trigger) +
                                        " of their strength, a crack split or a fine region took)"
                                  : " (every PNMM element: fracture_damping_trigger = 0)"));
  report.capped_contacts = max_capped_contacts_;
  if (log_ && max_capped_contacts_ > 0)
    log_(LogLevel::Info, "explicit stage (line " + std::to_string(stage.line) + "): contact penalties capped on light "
                         "fragments so that they do not set the step (at most " +
                             std::to_string(max_capped_contacts_) + " points at once; summary.json capped_contact_points)");
  report.added_mass = scaling_.added;
  report.scaled_dofs = scaling_.scaled_dofs;
  report.solves += explicit_.stats().solves - solves0;
  report.energy_end = total_energy();
  E.kinetic = kinetic_energy();
  E.contact = explicit_totals_.stored;
  E.fracture = explicit_totals_.fracture;
  E.fixity = spring_energy();
  E.closing = energy_error();
  report.budget = E;
  report.time = m_.time;
  report.assemble_s = sys_.assemble_s;
  report.wall_s += seconds_since(t_stage);
  run_.active = false;
  return report;
}

void Stepper::mark_coarse_only() {
  std::vector<char> mask(static_cast<size_t>(m_.n_dofs()), 0);
  // The boundary system's dofs (ExplicitSystem): fixity springs and viscous dashpots.
  for (const Id j : sys_.kpen_columns)
    for (Eigen::SparseMatrix<double>::InnerIterator it(sys_.Kpen, j); it; ++it) mask[it.row()] = mask[it.col()] = 1;
  sys_.ensure_dashpots(m_);
  if (sys_.has_cdash)
    for (const Id j : sys_.cdash_columns)
      for (Eigen::SparseMatrix<double>::InnerIterator it(sys_.Cdash, j); it; ++it) mask[it.row()] = mask[it.col()] = 1;
  force_->mark_time_dependent(mask);
  hold_in_mask_ = m_.excavation_hold && m_.excavation_hold->factor(m_.time) > 0;
  if (hold_in_mask_) {
    const Eigen::VectorXd& hold = m_.excavation_hold->force;
    for (Eigen::Index d = 0; d < hold.size(); ++d)
      if (hold[d] != 0) mask[d] = 1;
  }
  fine_region_.set_coarse_only(std::move(mask));
  ++coarse_only_builds_;
}

void Stepper::fine_drift(double h) {
  const Id n = m_.n_dofs();
  if (sub_dd_.size() != n) sub_dd_.setZero(n), sub_r_.setZero(n), sub_f_.setZero(n), halo_f_.setZero(n);
  Eigen::VectorXd& d = m_.displacement;
  const Eigen::VectorXd& v = m_.velocity;
  // The fine dofs at v_{n+½} of this sub-step, the coarse ones of the active elements at
  // their v_{n+½} of the coarse step (linear in time).
  for (Id i : fine_region_.drift_dofs()) {
    sub_dd_[i] = h * v[i];
    d[i] += sub_dd_[i];
  }
  // fine_displacement(): the interfaces and the link watch read the active elements'
  // dofs only; the others' total displacement is as the last total() left it.
  if (!offset_zero_)
    for (Id i : fine_region_.drift_dofs()) dtot_[i] = d[i] + reset_offset_[i];
  elements_.update_elements(m_, sub_dd_, fine_region_.active_elements());
}

void Stepper::fine_forces(double t1, double h, double beta_f, const Eigen::VectorXd& f_ext,
                          std::vector<Vec2>& wall_prev, StageReport::Energy& E) {
  const std::vector<Id>& fine = fine_region_.fine_dofs();
  Eigen::VectorXd& v = m_.velocity;
  Eigen::VectorXd& a = m_.acceleration;
  elements_.gather_dofs(fine, sub_f_);
  elements_.gather_active(fine_region_.halo_dofs(), fine_region_.active_mark(), halo_f_);
  for (Id c : fine_region_.halo_dofs()) halo_acc_[c] += h * halo_f_[c];  // Σ h f_a,c(t_j)
  for (Id i : fine) {
    E.internal += 0.5 * sub_dd_[i] * (fint_[i] + sub_f_[i]);
    E.external += sub_dd_[i] * f_ext[i];  // constant on F (fine_region.hpp)
    fint_[i] = sub_f_[i];
    sub_r_[i] = m_.locked_penalty_force[i] + f_ext[i] - fint_[i];
  }
  m_.time = t1;
  contact_time_ = t1;
  // Joints, cracks and contacts: their dofs are all in F, so they write into F alone.
  nmm::ExplicitTotals totals;
  const Eigen::VectorXd& dc = fine_displacement();
  const double zeta = m_.scene->contact.damping;
  pieces_.explicit_forces(m_, dc, v, zeta, sub_r_, totals);
  const long capped =
      contacts_.explicit_forces(m_, dc, v, t1, zeta, mexp_, kContactCap * omega_el2_, sub_r_, nullptr, totals);
  max_capped_contacts_ = std::max(max_capped_contacts_, capped);
  E.friction += totals.friction_work;
  E.contact_dashpots += totals.dashpot_power * h;
  for (size_t w = 0; w < m_.pnmm.walls.size(); ++w) {
    E.external += 0.5 * (wall_prev[w] + m_.pnmm.wall_force[w]).dot(m_.pnmm.walls[w].velocity) * h;
    wall_prev[w] = m_.pnmm.wall_force[w];
  }
  if (beta_f != 0) {
    for (Id i : fine) sub_f_[i] = sub_r_[i];
    elements_.subtract_pnmm_viscous_force_on(v, beta_f, fine_region_.damped_active(), fine, sub_r_);
    for (Id i : fine) E.damping += (sub_f_[i] - sub_r_[i]) * v[i] * h;
    // The halo's share of the same damping forces, Σ h g_j (its correction at the coarse end).
    elements_.gather_active(fine_region_.halo_dofs(), fine_region_.damped_mark(), halo_f_);
    for (Id c : fine_region_.halo_dofs()) halo_gd_[c] += h * halo_f_[c];
  }
  // a_F, and v_F += h a_F: this sub-step's closing half kick and the next one's opening.
  for (Id i : fine) {
    a[i] = sub_r_[i] / mexp_[i];
    v[i] += h * a[i];
    sub_r_[i] = 0;
  }
}

}  // namespace nmmkit::coupling
