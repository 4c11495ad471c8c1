#include "coupling/stepper.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "common/clock.hpp"
#include "coupling/adaptive.hpp"
#include "coupling/fracture.hpp"
#include "nmm/boundary_integrals.hpp"
#include "nmm/element_integrals.hpp"

namespace nmmkit::coupling {

Stepper::Stepper(Model& model, const Logger& log, nmm::SolverParams solver)
    : m_(model), log_(log), solver_(solver), explicit_(solver) {
  reset_offset_.setZero(m_.n_dofs());
  if (has_pnmm()) contacts_ = ContactSet(m_);
  setup_system();
}

Stepper::~Stepper() = default;

void Stepper::setup_system(const std::vector<Id>* changed_elements) {
  const Id n = m_.n_dofs();
  if (!(changed_elements && force_ && force_->follow_event(*changed_elements))) force_ = std::make_unique<ExternalForce>(m_);
  if (changed_elements)
    elements_.update(m_, *changed_elements);
  else
    elements_.setup(m_);
  pieces_.resize(m_.interfaces.size());  // keeps the states of the pieces that existed
  // The explicit scheme needs no matrix entries for interfaces or particle pairs (no solve
  // couples them).
  if (pattern_free_) {
    // The dashpots stay unless the event changed an element of a viscous piece (its dofs,
    // or the piece moved to a child).
    bool keep_dashpots = changed_elements != nullptr;
    for (size_t c = 0; keep_dashpots && c < m_.viscous.size(); ++c)
      for (const auto& piece : m_.viscous[c].pieces)
        if (std::binary_search(changed_elements->begin(), changed_elements->end(), piece.element)) {
          keep_dashpots = false;
          break;
        }
    sys_.drop_pattern(keep_dashpots ? &m_ : nullptr);
  } else {
    sys_.set_pattern(m_, explicit_mode_ ? std::vector<pnmm::ContactPoint>{} : contacts_.points(), !explicit_mode_);
  }
  // The explicit scheme writes each work vector before it reads it: after its fracture
  // events they are only grown (zeroing nine vectors of the whole model per event was
  // 3.5 % of the default tunnel's burst). The implicit schemes get them zeroed.
  for (auto* v : {&R_, &w_, &u_, &dd_, &tmp_, &fint_, &dtot_, &dtrial_, &prev_dd_}) {
    const Eigen::Index old = v->size();
    if (!pattern_free_ || old > n) {
      v->setZero(n);
    } else if (old < n) {
      v->conservativeResize(n);
      v->tail(n - old).setZero();
    }
  }
  if (reset_offset_.size() != n) reset_offset_.conservativeResize(n);  // grown by fracture_after_step
  if (m_.velocity.size() != n) m_.velocity = Eigen::VectorXd::Zero(n);
  if (m_.acceleration.size() != n) m_.acceleration = Eigen::VectorXd::Zero(n);
  fint_valid_ = false;
  held_ = Held::None;
  effective_.reset();
  explicit_.invalidate();
  frequency_.reset();
  fine_region_.clear();  // the coarse-only dofs are found again for the new system
  ++coarse_only_builds_;
}

// ---------------------------------------------------------------------------------------
// Matrices

void Stepper::ensure_assembled() {
  if (sys_.assembled) return;
  sys_.assemble_stiffness(m_, [this](nmm::SparseAssembler& K) { add_interface_stiffness(K); });
  frequency_.reset();
}

void Stepper::ensure_matrices(bool lumped) {
  ensure_assembled();
  if (lumped)
    ensure_lumped_mass();
  else
    sys_.ensure_consistent_mass(m_);
  sys_.ensure_dashpots(m_);
}

void Stepper::factorize_held(Held what) {
  if (held_ == what) return;
  held_ = Held::None;
  Eigen::Map<Eigen::VectorXd> values(sys_.A.valuePtr(), sys_.A.nonZeros());
  values = what == Held::Stiffness ? sys_.kfull : sys_.mcons;
  solver_.factorize(sys_.A);
  held_ = what;
}

void Stepper::damping_times_add(bool lumped, double alpha, double beta, const Eigen::VectorXd& x,
                                Eigen::VectorXd& y, double s) const {
  if (alpha != 0) sys_.mass_times_add(lumped, x, y, s * alpha);
  if (beta != 0) sys_.multiply_add(sys_.kfull, x, y, s * beta);
  if (sys_.has_cdash) sparse_add(sys_.Cdash, sys_.cdash_columns, x, y, s);
  if (contact_damping_ > 0) {  // β_c (K_interface) = β_c (kel − kel0)
    sys_.multiply_add(sys_.kel, x, y, s * contact_damping_);
    sys_.multiply_add(sys_.kel0, x, y, -s * contact_damping_);
  }
}

void Stepper::add_support_rate_damping(double beta, double t0, double t1, Eigen::VectorXd& R) const {
  if (beta == 0 || !force_->has_pull() || !(t1 > t0)) return;
  force_->add_pull(t1, R, beta / (t1 - t0));
  force_->add_pull(t0, R, -beta / (t1 - t0));
}

// ---------------------------------------------------------------------------------------
// Forces and state

const Eigen::VectorXd& Stepper::total() const {
  dtot_ = m_.displacement + reset_offset_;
  return dtot_;
}

void Stepper::residual(double t, Eigen::VectorXd& R, bool interfaces) const {
  const double thick = m_.scene->thickness;
  const auto& space = *m_.space;
  // Internal force −∫ Bᵀ σ dA·t: kept up to date by apply_increment.
  if (fint_valid_) {
    R = m_.locked_penalty_force - fint_;
  } else {
    R = m_.locked_penalty_force;
    for (Id e = 0; e < m_.n_elements(); ++e)
      nmm::scatter_add(R, elements_.dofs(e), nmm::initial_stress_force(space, e, m_.stress[e], thick));
  }
  force_->add(t, R);
  m_.add_excavation_hold(t, R);
  // Penalty springs: −K_pen d (their pull toward ū is in force_).
  if (sys_.assembled) {
    sparse_add(sys_.Kpen, sys_.kpen_columns, m_.displacement, R, -1);
  } else {
    for (const auto& p : m_.penalties)
      if (p.active) add_spring_force(p, m_.displacement, R);
  }
  if (interfaces) add_interface_forces(R);
}

Eigen::VectorXd Stepper::out_of_balance(double t) const {
  Eigen::VectorXd R(m_.n_dofs());
  residual(t, R);
  return R;
}

void Stepper::apply_increment(const Eigen::VectorXd& dd) {
  elements_.apply_increment(m_, dd, fint_);
  fint_valid_ = true;
}

void Stepper::update_internal_force() {
  elements_.internal_force(m_, fint_);
  fint_valid_ = true;
}

void Stepper::update_internal_force_after_event() {
  // Without a pattern the work vectors are only grown at an event (setup_system), so
  // fint_ still holds the step's gather; with one they were zeroed.
  if (pattern_free_)
    elements_.internal_force_after_update(m_, fint_);
  else
    elements_.internal_force(m_, fint_);
  fint_valid_ = true;
}

// ---------------------------------------------------------------------------------------
// Stages

void Stepper::prepare() {
  ensure_pattern();
  if (held_ == Held::Stiffness) return;
  ensure_assembled();
  try {
    factorize_held(Held::Stiffness);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string(e.what()) +
                             " (a static stage needs every block held by bc.fix or bc.displacement)");
  }
}

void Stepper::prepare_stage(const Stage& deck_stage) {
  const Stage stage = resolved(deck_stage);
  if (stage.kind == Stage::Kind::Static) {
    prepare();
    return;
  }
  if (stage.kind != Stage::Kind::Dynamic) return;
  check_stage(stage);
  ensure_assembled();
  // The effective matrix M/(βΔt²) + ... is positive definite whenever M is (rho > 0), so
  // nothing can fail later; it is factorised by dynamic_stage, after a possible
  // factorisation of M for the initial acceleration.
}

StageReport Stepper::dynamic_stage(const Stage& deck_stage, const StepObserver& observe) {
  if (deck_stage.kind != Stage::Kind::Dynamic) throw std::logic_error("dynamic_stage: not a dynamic stage");
  const Stage stage = resolved(deck_stage);
  if (!run_.resume) check_stage(stage);  // a stage continued from a checkpoint was checked at its start
  if (stage.scheme == "explicit") return explicit_central(stage, observe);
  enter_explicit_mode(false);
  return newmark(stage, observe);
}

Stage Stepper::resolved(const Stage& deck_stage) const {
  Stage s = deck_stage;
  if (s.kind != Stage::Kind::Dynamic) return s;
  if (!s.scheme_given) {
    // Fracture, joints and contact run explicitly (docs/design.md "Fracture dynamics (explicit)"): no
    // open-close iteration, no factorisation per state change.
    const bool contact_model = has_pnmm() || !m_.interfaces.empty() || !m_.pnmm.walls.empty();
    s.scheme = contact_model ? "explicit" : "newmark";
    if (contact_model) s.mass = "lumped";
  }
  if (s.scheme == "newmark" && has_pnmm() && !s.newmark_params_given) {
    // Fragments in contact and penalty supports ring undamped at γ = ½ and break links
    // spuriously: PNMM models get Newmark's numerical damping unless the deck sets it.
    s.gamma = 0.6;
    s.beta = 0.3025;
  }
  return s;
}

void Stepper::setup_dynamic(const Stage& stage, double dt, StageReport* report) {
  const StepSettings key = StepSettings::of(stage, dt);
  ensure_matrices(key.lumped);
  if (key.expl) {
    const int before = explicit_.stats().factorizations;
    if (mexp_.size() != m_.n_dofs()) explicit_masses(stage.max_added_mass);
    if (!explicit_.setup(m_, sys_, mexp_, key)) report->factor_reused = true;
    report->factorizations += explicit_.stats().factorizations - before;
    return;
  }
  if (held_ == Held::Effective && effective_ && *effective_ == key) {
    report->factor_reused = true;
    return;
  }
  // K_eff = (1 + c1 β) K + (c0 + c1 α) M + c1 C_dashpot, c0 = 1/(βΔt²), c1 = γ/(βΔt).
  const double alpha = stage.damping_alpha, beta_r = stage.damping_beta;
  const double c0 = 1 / (key.beta * dt * dt), c1 = key.gamma / (key.beta * dt);
  Eigen::Map<Eigen::VectorXd> values(sys_.A.valuePtr(), sys_.A.nonZeros());
  held_ = Held::None;
  values = (1 + c1 * beta_r) * sys_.kfull;
  if (contact_damping_ > 0) values += (c1 * contact_damping_) * (sys_.kel - sys_.kel0);
  if (sys_.has_cdash) values += c1 * sys_.cdash;
  if (key.lumped)
    for (Id i = 0; i < m_.n_dofs(); ++i) values[sys_.diagonal[i]] += (c0 + c1 * alpha) * sys_.mlump[i];
  else
    values += (c0 + c1 * alpha) * sys_.mcons;
  const int before = solver_.stats().factorizations;
  solver_.factorize(sys_.A);
  report->factorizations += solver_.stats().factorizations - before;
  held_ = Held::Effective;
  effective_ = key;
}

void Stepper::add_spring_force(const PenaltyCondition& p, const Eigen::VectorXd& d, Eigen::VectorXd& F) const {
  const double thick = m_.scene->thickness;
  const auto& space = *m_.space;
  for (size_t i = 0; i < p.pieces.size(); ++i) {
    const auto& piece = p.pieces[i];
    const nmm::Matrix6d Kp = nmm::segment_penalty(space, piece.element, piece.a, piece.b, p.stiffness[i], p.x, p.y, thick);
    nmm::scatter_add(F, space.dofs(piece.element), -(Kp * space.gather(piece.element, d)));
  }
}

int Stepper::enter_stage(int index) {
  int switched = 0;
  auto note = [&](const char* what, int line, const char* how) {
    ++switched;
    if (log_)
      log_(LogLevel::Info, "stage " + std::to_string(index + 1) + ": " + what + " (line " + std::to_string(line) +
                               ") " + how);
  };
  for (auto& p : m_.penalties) {
    const bool want = p.window.contains(index);
    if (want == p.active) continue;
    const char* what = p.ux || p.uy ? "bc.displacement" : "bc.fix";
    if (!want && p.window.keep_reaction) {
      // Its springs' force −K_p d + P_p(t) since the last reset stays (the part before
      // it is in locked_penalty_force already).
      add_spring_force(p, m_.displacement, m_.locked_penalty_force);
      add_condition_pull(m_, p, m_.time, m_.locked_penalty_force);
      note(what, p.line, "removed; the force it carried stays as a load");
    } else if (!want) {
      // Released: its share of the locked force goes too (active since stage 0, the deck
      // checks, so it held through every reset: −K_p reset_offset).
      Eigen::VectorXd share = Eigen::VectorXd::Zero(m_.n_dofs());
      add_spring_force(p, reset_offset_, share);
      m_.locked_penalty_force -= share;
      note(what, p.line, "removed with the force it carried (released)");
    } else {
      note(what, p.line, "starts");
    }
    p.active = want;
  }
  for (auto& l : m_.loads) {
    const bool want = l.window.contains(index);
    if (want == l.active) continue;
    l.active = want;
    note("a boundary load", l.line, want ? "starts" : "removed");
  }
  for (auto& v : m_.viscous) {
    const bool want = v.window.contains(index);
    if (want == v.active) continue;
    v.active = want;
    note("bc.viscous", v.line, want ? "starts" : "removed");
  }
  if (switched > 0) setup_system();
  return switched;
}

void Stepper::reset_displacement() {
  // The springs' force k ∫ w (0 − u) ds at the old displacement keeps acting.
  for (const auto& p : m_.penalties)
    if (p.active) add_spring_force(p, m_.displacement, m_.locked_penalty_force);
  reset_offset_ += m_.displacement;
  m_.displacement.setZero();
  m_.velocity.setZero();
  m_.acceleration.setZero();
}

CriticalStep Stepper::critical_time_step(double damping_beta, double max_added_mass) {
  ensure_assembled();
  ensure_lumped_mass();
  if (max_added_mass <= 0 && !has_interfaces()) {
    // kel is kel0 here: no interface terms.
    if (!frequency_) frequency_ = pattern_free_ ? element_bound(sys_.mlump, nullptr)
                                                : gershgorin_bound(sys_, sys_.kel, sys_.mlump);
    return critical_step(m_, *frequency_, damping_beta);
  }
  // As an explicit stage sees it: the elements' bound on the scaled mass plus the pieces'.
  explicit_masses(max_added_mass);
  FrequencyBound b = element_bound(mexp_, nullptr);
  b.omega = std::sqrt(explicit_omega2());
  return critical_step(m_, b, damping_beta);
}

// ---------------------------------------------------------------------------------------
// PNMM: contacts and fracture

bool Stepper::find_contacts(double t) {
  if (!has_pnmm()) return false;
  const ContactSet::Found found = contacts_.find(m_, force_displacement(), t);
  if (explicit_mode_) return false;  // no pair in the pattern, no contact stiffness in K
  // Wall contacts add to element dof sets, so only pairs change the pattern; but the
  // stiffness values change with the set of points (not when the same points and states
  // carry over, the usual case from one step to the next).
  if (!found.pattern_changed && sys_.assembled && found.points_changed) refresh_interface_stiffness();
  return found.pattern_changed;
}

bool Stepper::fracture_after_step(double dt, const std::vector<char>* fine, double fine_dt) {
  if (!has_pnmm()) return false;
  const Eigen::VectorXd& d_total = total();
  update_particles(m_, d_total, dt, fine, fine_dt);
  // zone.adaptive: elements near failure become PNMM before their links are checked, so
  // a link is never checked on a stress the element's particles did not carry.
  auto& adaptive = m_.pnmm.adaptive;
  const Eigen::VectorXd* velocity = dt > 0 && m_.velocity.size() == m_.n_dofs() ? &m_.velocity : nullptr;
  Id converted = 0;
  std::vector<ConvertedElement> replaced;
  // Each topology change is logged (PnmmState::events) for a restart to make again.
  auto convert = [&](const std::vector<Id>& seeds) {
    const Id n = convert_elements(m_, seeds, d_total, velocity, &replaced);
    if (n > 0) m_.pnmm.events.push_back({TopologyEvent::Kind::Convert, seeds, {}});
    return n;
  };
  if (adaptive.any_waiting()) {
    std::vector<Id> seeds = triggered_elements(m_, velocity);
    const std::vector<Id> walled = wall_reached_elements(m_, d_total, m_.time);
    seeds.insert(seeds.end(), walled.begin(), walled.end());
    converted += convert(seeds);
  }
  const std::vector<Id> broken = fail_links(m_, m_.time);
  if (!broken.empty()) {
    // A crack that reaches an NMM element converts it (inside an adaptive range) before
    // the covers are split, or stops there (outside one), said once per element.
    const CrackFront front = crack_front(m_, broken);
    if (!front.convert.empty()) converted += convert(front.convert);
    if (log_ && !front.stopped.empty() && adaptive.crack_stops == static_cast<long>(front.stopped.size()))
      log_(LogLevel::Warn, crack_stop_message(m_, front.stopped.front()) +
                               " (further stops are counted in summary.json crack_stops)");
  }
  if (broken.empty() && converted == 0) return false;
  if (converted > 0) {
    contacts_.particles_added();
    if (log_) {
      char buf[200];
      std::snprintf(buf, sizeof buf, "t = %.6g s: %d elements became PNMM (%ld in all, %zu still waiting)",
                    m_.time, static_cast<int>(converted), adaptive.converted, adaptive.waiting.size());
      log_(LogLevel::Debug, buf);
    }
  }
  FractureChange change;
  if (!broken.empty()) {
    ++fracture_events_;
    contacts_.links_changed();
    TopologyEvent event{TopologyEvent::Kind::Fracture, broken, {}};
    for (Id l : broken) event.modes.push_back(m_.pnmm.links.state[l]);
    m_.pnmm.events.push_back(std::move(event));
    change = apply_fracture(m_, broken);
  }
  if (!change.pattern_changed()) {
    if (converted == 0) return false;
    // Conversions alone keep the pattern, the masses and the loads (adaptive.hpp): the
    // element pass and the stiffness values follow the new D̄, in place. (A rebuild per
    // conversion event cost a symbolic analysis of the whole model: the tunnel's adaptive
    // ring ran at half the speed of the ring drawn in advance.)
    std::vector<Id> touched;
    for (const auto& r : replaced) touched.push_back(r.element);
    std::sort(touched.begin(), touched.end());
    elements_.update(m_, touched);
    for (const auto& r : replaced) sys_.update_element_stiffness(m_, r.element, r.D_before);
    frequency_.reset();
    if (held_ != Held::Mass) held_ = Held::None;
    effective_.reset();
    return true;
  }
  const Id n = m_.n_dofs();
  const Eigen::Index old = reset_offset_.size();
  reset_offset_.conservativeResize(n);
  reset_offset_.tail(n - old).setZero();
  for (const auto& c : change.new_covers) reset_offset_.segment<2>(2 * c.cover) = reset_offset_.segment<2>(2 * c.parent);
  contacts_.follow_split(m_, change.new_covers);
  // The elements the event changed: the fracture's and those converted before it.
  std::vector<Id> touched = std::move(change.changed_elements);
  for (const auto& r : replaced) touched.push_back(r.element);
  std::sort(touched.begin(), touched.end());
  touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
  setup_system(&touched);
  if (log_ && change.new_covers.size() + change.new_elements > 0) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "t = %.4g s: %zu links broke; %d elements and %zu covers split (%d dofs)",
                  m_.time, broken.size(), static_cast<int>(change.new_elements), change.new_covers.size(),
                  static_cast<int>(n));
    log_(LogLevel::Debug, buf);
  }
  return true;
}

}  // namespace nmmkit::coupling
