#include "coupling/stepper.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <stdexcept>
#include <tuple>

#include "coupling/fracture.hpp"
#include "coupling/pnmm_build.hpp"
#include "coupling/progress.hpp"
#include "pnmm/particle_integrals.hpp"
#include "geometry/error.hpp"
#include "nmm/boundary_integrals.hpp"
#include "nmm/element_integrals.hpp"

namespace nmmkit::coupling {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

void scatter(Eigen::VectorXd& F, const std::array<Id, 6>& dofs, const nmm::Vector6d& f) {
  for (int i = 0; i < 6; ++i) F[dofs[i]] += f[i];
}

/// y += s · A x for a compressed column matrix A.
void sparse_add(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& x, Eigen::VectorXd& y, double s) {
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  const double* v = A.valuePtr();
  for (Eigen::Index j = 0; j < A.outerSize(); ++j) {
    if (outer[j] == outer[j + 1]) continue;
    const double xj = s * x[j];
    for (int p = outer[j]; p < outer[j + 1]; ++p) y[inner[p]] += v[p] * xj;
  }
}

/// The nonzero entries of a value array over the pattern of P, as a compact matrix.
Eigen::SparseMatrix<double> pruned(const Eigen::SparseMatrix<double>& P, const Eigen::VectorXd& values) {
  std::vector<Eigen::Triplet<double>> t;
  for (Eigen::Index j = 0; j < P.outerSize(); ++j)
    for (int p = P.outerIndexPtr()[j]; p < P.outerIndexPtr()[j + 1]; ++p)
      if (values[p] != 0) t.emplace_back(P.innerIndexPtr()[p], static_cast<int>(j), values[p]);
  Eigen::SparseMatrix<double> A(P.rows(), P.cols());
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  return A;
}

std::string fmt_g(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

std::string fmt_point(const Vec2& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.4g, %.4g)", p.x(), p.y());
  return buf;
}

/// Steps of a stage: time / dt rounded up (a dt that does not divide the stage is made
/// slightly smaller so the stage ends exactly at its time).
long step_count(const Stage& s) {
  return std::max(1L, static_cast<long>(std::ceil(s.time / s.dt * (1 - 1e-12))));
}

bool is_explicit(const Stage& s) { return s.scheme == "explicit"; }

}  // namespace

// The settings an effective matrix (or the explicit system) was built for.
struct Stepper::Effective {
  bool expl = false, lumped = false;
  double dt = 0, beta = 0, gamma = 0, alpha = 0, beta_r = 0;
  static Effective of(const Stage& s, double dt) {
    Effective e;
    e.expl = is_explicit(s);
    e.lumped = e.expl || s.mass == "lumped";
    e.dt = dt;
    e.beta = e.expl ? 0 : s.beta;
    e.gamma = e.expl ? 0.5 : s.gamma;
    e.alpha = s.damping_alpha;
    e.beta_r = s.damping_beta;
    return e;
  }
  bool operator==(const Effective& o) const {
    return expl == o.expl && lumped == o.lumped && dt == o.dt && beta == o.beta && gamma == o.gamma &&
           alpha == o.alpha && beta_r == o.beta_r;
  }
};

Stepper::Stepper(Model& model, const Logger& log, nmm::SolverParams solver)
    : m_(model), log_(log), solver_(solver), boundary_solver_(solver) {
  reset_offset_.setZero(m_.n_dofs());
  if (has_pnmm()) {
    contact_kn_ = particle_contact_kn(m_);
    contact_law_ = nmm::crack_law(contact_kn_, m_.scene->contact.ks.value_or(contact_kn_), m_.scene->contact.friction);
  }
  setup_system();
}

void Stepper::setup_system() {
  const Id n = m_.n_dofs();
  force_ = std::make_unique<ExternalForce>(m_);
  nmm::DofSets sets;
  sets.reserve(m_.n_elements(), 6 * static_cast<size_t>(m_.n_elements()));
  edofs_.resize(m_.n_elements());
  pack_.resize(m_.n_elements());
  pack_D_.clear();
  for (Id e = 0; e < m_.n_elements(); ++e) {
    edofs_[e] = m_.space->dofs(e);
    sets.add(edofs_[e]);
    ElementPack& p = pack_[e];
    const auto& g = m_.space->weight_gradients(e);
    for (int k = 0; k < 3; ++k) p.g[2 * k] = g(k, 0), p.g[2 * k + 1] = g(k, 1);
    p.tA = m_.scene->thickness * m_.space->area(e);
    p.d = -1;
    // NMM elements share the few distinct material matrices; a PNMM element has its
    // own particle mean D̄ (Weibull makes each different), so no search for those.
    if (m_.element_method[e] == 0)
      for (size_t i = 0; i < pack_D_.size() && p.d < 0; ++i)
        if (pack_D_[i] == m_.element_D[e]) p.d = static_cast<int>(i);
    if (p.d < 0) {
      p.d = static_cast<int>(pack_D_.size());
      pack_D_.push_back(m_.element_D[e]);
    }
  }
  // Joint and crack interfaces: one 12-dof set per piece (the dofs of both elements).
  iface_slot_ = nmm::add_interface_dof_sets(*m_.space, m_.interfaces, sets);
  {
    // Keep the states of the pieces that existed (joints and older cracks).
    std::vector<nmm::InterfaceState> keep = committed_;
    keep.resize(m_.interfaces.size());
    committed_ = keep;
    trial_ = committed_;
  }
  // Particle pairs in contact: a 12-dof set each.
  contact_slot_ = sets.count();
  for (const auto& c : contacts_)
    if (c.element_b >= 0) sets.add(pnmm::contact_dofs(*m_.space, c));
  K_ = nmm::SparseAssembler(n, sets);
  A_ = K_.matrix();
  diagonal_.resize(n);
  for (Id j = 0; j < n; ++j) {
    const int* first = A_.innerIndexPtr() + A_.outerIndexPtr()[j];
    const int* last = A_.innerIndexPtr() + A_.outerIndexPtr()[j + 1];
    diagonal_[j] = static_cast<int>(std::lower_bound(first, last, j) - A_.innerIndexPtr());
  }
  for (auto* v : {&R_, &w_, &u_, &dd_, &tmp_, &fint_, &dtot_, &dtrial_, &prev_dd_}) v->setZero(n);
  if (reset_offset_.size() != n) reset_offset_.conservativeResize(n);  // grown by fracture_after_step
  if (m_.velocity.size() != n) m_.velocity = Eigen::VectorXd::Zero(n);
  if (m_.acceleration.size() != n) m_.acceleration = Eigen::VectorXd::Zero(n);
  assembled_ = has_mcons_ = has_mlump_ = has_cdash_ = false;
  fint_valid_ = false;
  held_ = Held::None;
  effective_.reset();
  explicit_key_.reset();
  critical_omega_ = -1;
}

Stepper::~Stepper() = default;

// ---------------------------------------------------------------------------------------
// Matrices

void Stepper::add_interface_stiffness(nmm::SparseAssembler& K) {
  if (!has_interfaces()) return;
  dtot_ = m_.displacement + reset_offset_;
  const double thick = m_.scene->thickness;
  for (size_t i = 0; i < m_.interfaces.size(); ++i) {
    const auto& p = m_.interfaces[i];
    const nmm::InterfaceTangent t =
        nmm::interface_terms(*m_.space, p, m_.interface_laws[p.curve], trial_[i], dtot_, thick);
    K.add(iface_slot_ + static_cast<Id>(i), t.stiffness);
  }
  Id pair = 0;
  for (size_t i = 0; i < contacts_.size(); ++i) {
    const auto& c = contacts_[i];
    const pnmm::ContactTerms t =
        pnmm::contact_terms(*m_.space, c, contact_law_, contact_trial_[i], dtot_, m_.pnmm.walls, contact_time_);
    if (c.element_b < 0)
      K.add(c.element_a, nmm::Matrix6d(t.stiffness.topLeftCorner<6, 6>()));
    else
      K.add(contact_slot_ + pair++, t.stiffness);
  }
}

void Stepper::add_interface_forces(Eigen::VectorXd& R) const {
  if (!has_interfaces()) return;
  dtot_ = m_.displacement + reset_offset_;
  const double thick = m_.scene->thickness;
  for (size_t i = 0; i < m_.interfaces.size(); ++i) {
    const auto& p = m_.interfaces[i];
    const nmm::InterfaceTangent t =
        nmm::interface_terms(*m_.space, p, m_.interface_laws[p.curve], trial_[i], dtot_, thick);
    const auto dofs = nmm::interface_dofs(*m_.space, p);
    for (int k = 0; k < 12; ++k) R[dofs[k]] -= t.force[k];
  }
  for (size_t i = 0; i < contacts_.size(); ++i) {
    const auto& c = contacts_[i];
    const pnmm::ContactTerms t =
        pnmm::contact_terms(*m_.space, c, contact_law_, contact_trial_[i], dtot_, m_.pnmm.walls, contact_time_);
    const auto dofs = pnmm::contact_dofs(*m_.space, c);
    const int nk = c.element_b < 0 ? 6 : 12;
    for (int k = 0; k < nk; ++k) R[dofs[k]] -= t.force[k];
  }
}

void Stepper::refresh_interface_stiffness() {
  const auto t0 = Clock::now();
  K_.zero();
  add_interface_stiffness(K_);
  const Eigen::Map<const Eigen::VectorXd> kif(K_.matrix().valuePtr(), K_.matrix().nonZeros());
  kel_ = kel0_ + kif;
  kfull_ = kfull0_ + kif;
  held_ = Held::None;
  critical_omega_ = -1;
  assemble_s_ += seconds_since(t0);
}

Stepper::StateChanges Stepper::update_interface_states(const Eigen::VectorXd& dd) {
  dtrial_ = m_.displacement + reset_offset_ + dd;
  StateChanges c;
  for (size_t i = 0; i < m_.interfaces.size(); ++i) {
    const nmm::InterfacePiece& piece = m_.interfaces[i];
    const int tractions = c.tractions;
    const int modes = nmm::update_state(*m_.space, piece, m_.interface_laws.at(piece.curve), committed_[i], dtrial_,
                                        trial_[i], &c.tractions);
    c.modes += modes;
    if (modes > 0 || c.tractions > tractions) c.omega = std::max(c.omega, interface_omega(i));
  }
  for (size_t i = 0; i < contacts_.size(); ++i) {
    const int tractions = c.tractions;
    const int modes = pnmm::update_contact(*m_.space, contacts_[i], contact_law_, contact_committed_[i], dtrial_,
                                           m_.pnmm.walls, contact_time_, contact_trial_[i], &c.tractions);
    c.modes += modes;
    if (modes > 0 || c.tractions > tractions) c.omega = std::max(c.omega, contact_omega(i));
  }
  return c;
}

double Stepper::interface_omega(size_t i) const {
  // A joint or crack piece: kn · length · t against the lighter element's mass (its
  // particles' for a PNMM element). Joints of NMM models are cut to the floor anyway.
  if (!has_pnmm()) return std::numeric_limits<double>::infinity();
  const nmm::InterfacePiece& piece = m_.interfaces[i];
  const double thick = m_.scene->thickness;
  auto mass = [&](Id e) {
    if (m_.element_method[e] != 1) return m_.element_material[e]->rho * m_.space->area(e) * thick;
    double sum = 0;
    for (Id p : m_.pnmm.topology.element_particles[e]) sum += particle_mass(p);
    return sum;
  };
  const nmm::InterfaceLaw& law = m_.interface_laws.at(piece.curve);
  const double k = std::max(law.kn, law.ks) * (piece.q - piece.p).norm() * thick;  // N/m
  return std::sqrt(k / std::min(mass(piece.element_a), mass(piece.element_b)));
}

double Stepper::particle_mass(Id p) const {
  return m_.pnmm.rho[p] * m_.pnmm.particles.area[p] * m_.scene->thickness;
}

double Stepper::contact_omega(size_t i) const {
  const auto& c = contacts_[i];
  double m = particle_mass(c.particle_a);
  if (c.particle_b >= 0) m = std::min(m, particle_mass(c.particle_b));
  const double k = std::max(contact_law_.kn, contact_law_.ks) * c.area;  // N/m
  return std::sqrt(k / m);
}

bool Stepper::same_solution(const Eigen::VectorXd& dd) const {
  return (dd - prev_dd_).norm() <= 1e-8 * std::max(dd.norm(), dtrial_.norm());
}

int Stepper::interface_iteration_limit(bool static_stage) const {
  const int n = std::max(1, m_.scene->contact.max_open_close);
  return static_stage ? std::max(n, 32) : n;
}

void Stepper::assemble_stiffness() {
  const auto t0 = Clock::now();
  const double thick = m_.scene->thickness;
  const auto nnz = static_cast<Eigen::Index>(K_.matrix().nonZeros());
  K_.zero();
  for (Id e = 0; e < m_.n_elements(); ++e) K_.add(e, nmm::stiffness(*m_.space, e, m_.element_D[e], thick));
  kel0_ = Eigen::Map<const Eigen::VectorXd>(K_.matrix().valuePtr(), nnz);
  add_interface_stiffness(K_);
  kel_ = Eigen::Map<const Eigen::VectorXd>(K_.matrix().valuePtr(), nnz);
  std::vector<Eigen::Triplet<double>> pen;
  for (const auto& p : m_.penalties)
    for (size_t i = 0; i < p.pieces.size(); ++i) {
      const auto& piece = p.pieces[i];
      const nmm::Matrix6d Kp =
          nmm::segment_penalty(*m_.space, piece.element, piece.a, piece.b, p.stiffness[i], p.x, p.y, thick);
      K_.add(piece.element, Kp);
      const auto dofs = m_.space->dofs(piece.element);
      for (int c = 0; c < 6; ++c)
        for (int r = 0; r < 6; ++r)
          if (Kp(r, c) != 0) pen.emplace_back(dofs[r], dofs[c], Kp(r, c));
    }
  kfull_ = Eigen::Map<const Eigen::VectorXd>(K_.matrix().valuePtr(), nnz);
  kfull0_ = kfull_ - (kel_ - kel0_);
  Kpen_.resize(m_.n_dofs(), m_.n_dofs());
  Kpen_.setFromTriplets(pen.begin(), pen.end());
  Kpen_.makeCompressed();
  assembled_ = true;
  critical_omega_ = -1;
  assemble_s_ += seconds_since(t0);
}

void Stepper::ensure_assembled() {
  if (!assembled_) assemble_stiffness();
}

void Stepper::ensure_consistent_mass() {
  if (has_mcons_) return;
  const auto t0 = Clock::now();
  const double thick = m_.scene->thickness;
  K_.zero();
  const auto& z = m_.pnmm;
  for (Id e = 0; e < m_.n_elements(); ++e) {
    if (m_.element_method[e] == 1)  // particle sum (not exact: see particle_integrals.hpp)
      K_.add(e, pnmm::particle_consistent_mass(*m_.space, e, z.topology.element_particles[e], z.particles, z.rho, thick));
    else
      K_.add(e, nmm::consistent_mass(*m_.space, e, m_.element_material[e]->rho, thick));
  }
  mcons_ = Eigen::Map<const Eigen::VectorXd>(K_.matrix().valuePtr(), K_.matrix().nonZeros());
  // M = W ⊗ I₂ (the same weight products in x and y): keep W over covers for products.
  std::vector<Eigen::Triplet<double>> t;
  const auto& P = K_.matrix();
  for (Eigen::Index j = 0; j < P.outerSize(); j += 2)
    for (int p = P.outerIndexPtr()[j]; p < P.outerIndexPtr()[j + 1]; ++p) {
      const int i = P.innerIndexPtr()[p];
      if (i % 2 == 0 && mcons_[p] != 0) t.emplace_back(i / 2, static_cast<int>(j / 2), mcons_[p]);
    }
  Mcover_.resize(m_.n_dofs() / 2, m_.n_dofs() / 2);
  Mcover_.setFromTriplets(t.begin(), t.end());
  Mcover_.makeCompressed();
  has_mcons_ = true;
  assemble_s_ += seconds_since(t0);
}

void Stepper::ensure_lumped_mass() {
  if (has_mlump_) return;
  const double thick = m_.scene->thickness;
  mlump_ = Eigen::VectorXd::Zero(m_.n_dofs());
  const auto& z = m_.pnmm;
  for (Id e = 0; e < m_.n_elements(); ++e)
    scatter(mlump_, m_.space->dofs(e),
            m_.element_method[e] == 1
                ? pnmm::particle_lumped_mass(*m_.space, e, z.topology.element_particles[e], z.particles, z.rho, thick)
                : nmm::lumped_mass(*m_.space, e, m_.element_material[e]->rho, thick));
  has_mlump_ = true;
}

void Stepper::ensure_dashpots() {
  if (has_cdash_ || m_.viscous.empty()) return;
  const auto t0 = Clock::now();
  const double thick = m_.scene->thickness;
  K_.zero();
  for (const auto& v : m_.viscous)
    for (size_t i = 0; i < v.pieces.size(); ++i) {
      const auto& p = v.pieces[i];
      K_.add(p.element, nmm::segment_dashpot(*m_.space, p.element, p.a, p.b, v.normal_impedance[i],
                                             v.shear_impedance[i], thick));
    }
  cdash_ = Eigen::Map<const Eigen::VectorXd>(K_.matrix().valuePtr(), K_.matrix().nonZeros());
  Cdash_ = pruned(K_.matrix(), cdash_);
  has_cdash_ = true;
  assemble_s_ += seconds_since(t0);
}

void Stepper::factorize_held(Held what) {
  if (held_ == what) return;
  held_ = Held::None;
  Eigen::Map<Eigen::VectorXd> values(A_.valuePtr(), A_.nonZeros());
  values = what == Held::Stiffness ? kfull_ : mcons_;
  solver_.factorize(A_);
  held_ = what;
}

void Stepper::multiply_add(const Eigen::VectorXd& values, const Eigen::VectorXd& x, Eigen::VectorXd& y,
                           double s) const {
  const int* outer = A_.outerIndexPtr();
  const int* inner = A_.innerIndexPtr();
  const double* v = values.data();
  const Eigen::Index n = A_.cols();
  for (Eigen::Index j = 0; j < n; ++j) {
    const double xj = s * x[j];
    if (xj == 0) continue;
    for (int p = outer[j]; p < outer[j + 1]; ++p) y[inner[p]] += v[p] * xj;
  }
}

void Stepper::mass_times_add(bool lumped, const Eigen::VectorXd& x, Eigen::VectorXd& y, double s) const {
  if (lumped) {
    y.array() += s * mlump_.array() * x.array();
    return;
  }
  const int* outer = Mcover_.outerIndexPtr();
  const int* inner = Mcover_.innerIndexPtr();
  const double* v = Mcover_.valuePtr();
  for (Eigen::Index j = 0; j < Mcover_.outerSize(); ++j) {
    const double xj = s * x[2 * j], yj = s * x[2 * j + 1];
    for (int p = outer[j]; p < outer[j + 1]; ++p) {
      y[2 * inner[p]] += v[p] * xj;
      y[2 * inner[p] + 1] += v[p] * yj;
    }
  }
}

void Stepper::damping_times_add(bool lumped, double alpha, double beta, const Eigen::VectorXd& x,
                                Eigen::VectorXd& y, double s) const {
  if (alpha != 0) mass_times_add(lumped, x, y, s * alpha);
  if (beta != 0) multiply_add(kfull_, x, y, s * beta);
  if (has_cdash_) sparse_add(Cdash_, x, y, s);
  if (contact_damping_ > 0) {  // β_c (K_interface) = β_c (kel_ − kel0_)
    multiply_add(kel_, x, y, s * contact_damping_);
    multiply_add(kel0_, x, y, -s * contact_damping_);
  }
}

// ---------------------------------------------------------------------------------------
// Forces and state

void Stepper::internal_force(Eigen::VectorXd& f) const {
  const double thick = m_.scene->thickness;
  const auto& space = *m_.space;
  f.setZero();
  for (Id e = 0; e < m_.n_elements(); ++e)
    scatter(f, edofs_[e], -nmm::initial_stress_force(space, e, m_.stress[e], thick));
}

void Stepper::residual(double t, Eigen::VectorXd& R) const {
  const double thick = m_.scene->thickness;
  const auto& space = *m_.space;
  // Internal force −∫ Bᵀ σ dA·t: kept up to date by apply_increment.
  if (fint_valid_) {
    R = m_.locked_penalty_force - fint_;
  } else {
    R = m_.locked_penalty_force;
    for (Id e = 0; e < m_.n_elements(); ++e)
      scatter(R, edofs_[e], nmm::initial_stress_force(space, e, m_.stress[e], thick));
  }
  force_->add(t, R);
  // Penalty springs: −K_pen d (their pull toward ū is in force_).
  if (assembled_) {
    sparse_add(Kpen_, m_.displacement, R, -1);
  } else {
    for (const auto& p : m_.penalties)
      for (size_t i = 0; i < p.pieces.size(); ++i) {
        const auto& piece = p.pieces[i];
        const nmm::Matrix6d Kp =
            nmm::segment_penalty(space, piece.element, piece.a, piece.b, p.stiffness[i], p.x, p.y, thick);
        scatter(R, edofs_[piece.element], -(Kp * space.gather(piece.element, m_.displacement)));
      }
  }
  add_interface_forces(R);
}

Eigen::VectorXd Stepper::out_of_balance(double t) const {
  Eigen::VectorXd R(m_.n_dofs());
  residual(t, R);
  return R;
}

void Stepper::apply_increment(const Eigen::VectorXd& dd) {
  m_.displacement += dd;
  fint_.setZero();
  // σ_e += D_e B_e dd_e and f_int,e = t A B_eᵀ σ_e with B from the weight gradients:
  // ε = (Σ gx u, Σ gy v, Σ gy u + gx v), f_k = tA (gx σxx + gy σxy, gy σyy + gx σxy).
  const double* x = dd.data();
  double* f = fint_.data();
  for (Id e = 0; e < m_.n_elements(); ++e) {
    const ElementPack& p = pack_[e];
    const Id* dofs = edofs_[e].data();
    double exx = 0, eyy = 0, gxy = 0;
    for (int k = 0; k < 3; ++k) {
      const double u = x[dofs[2 * k]], v = x[dofs[2 * k + 1]];
      exx += p.g[2 * k] * u;
      eyy += p.g[2 * k + 1] * v;
      gxy += p.g[2 * k + 1] * u + p.g[2 * k] * v;
    }
    Eigen::Vector3d& sigma = m_.stress[e];
    sigma += pack_D_[p.d] * Eigen::Vector3d(exx, eyy, gxy);
    const double sxx = p.tA * sigma[0], syy = p.tA * sigma[1], sxy = p.tA * sigma[2];
    for (int k = 0; k < 3; ++k) {
      const double gx = p.g[2 * k], gy = p.g[2 * k + 1];
      f[dofs[2 * k]] += gx * sxx + gy * sxy;
      f[dofs[2 * k + 1]] += gy * syy + gx * sxy;
    }
  }
  fint_valid_ = true;
}

void Stepper::update_internal_force() {
  internal_force(fint_);
  fint_valid_ = true;
}

// ---------------------------------------------------------------------------------------
// Static stages

void Stepper::prepare() {
  if (held_ == Held::Stiffness) return;
  ensure_assembled();
  try {
    factorize_held(Held::Stiffness);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string(e.what()) +
                             " (a static stage needs every block held by bc.fix or bc.displacement)");
  }
}

StageReport Stepper::static_stage() {
  StageReport report;
  report.kind = Stage::Kind::Static;
  contact_time_ = m_.time;
  if (has_pnmm() && find_contacts(m_.time)) setup_system();
  double scale = 0;
  // A static stage with fracture is a quasi-static cascade: solve, break the links the
  // new state overloads, split, and solve again with the new topology until no link
  // fails (bounded; each pass is a full solve).
  constexpr int kMaxFracturePasses = 200;
  for (int pass = 0;; ++pass) {
    prepare();
    update_internal_force();  // the stress may have been set from outside since
    Eigen::VectorXd R = out_of_balance(m_.time);
    if (pass == 0) scale = std::max(R.norm(), 1e-300);
    solver_.solve_in_place(R);  // R now holds the increment Δd
    if (has_interfaces()) {
      // Open-close: re-solve with the new trial modes until none changes.
      const int limit = interface_iteration_limit(true);
      int iterations = 1;
      for (;; ++iterations) {
        const StateChanges changed = update_interface_states(R);
        if (changed.none()) break;
        if (iterations > 1 && same_solution(R)) {  // flips on rounding only: settled
          if (changed.modes > 0) refresh_interface_stiffness();  // K for the latest states (next prepare)
          break;
        }
        if (iterations >= limit)
          throw std::runtime_error("static stage at t = " + fmt_g(m_.time) + " s: the joint states did not settle in " +
                                   std::to_string(limit) + " open-close iterations (" + std::to_string(changed.modes) +
                                   " interface points still changing between open, stick and slide, " +
                                   std::to_string(changed.tractions) +
                                   " sliding with a changing friction); the load may exceed what the joints can "
                                   "carry, or apply it in smaller stages");
        prev_dd_ = R;
        if (changed.modes > 0) refresh_interface_stiffness();  // only τ changed: same K
        prepare();
        R = out_of_balance(m_.time);
        solver_.solve_in_place(R);
      }
      committed_ = trial_;
      contact_committed_ = contact_trial_;
      report.max_open_close = std::max(report.max_open_close, iterations);
      report.total_open_close += iterations;
    }
    const auto t0 = Clock::now();
    apply_increment(R);
    report.stress_s += seconds_since(t0);
    if (!has_pnmm()) break;
    record_wall_forces();
    if (!fracture_after_step(0)) break;
    if (pass + 1 >= kMaxFracturePasses) {
      if (log_)
        log_(LogLevel::Warn, "static stage: fracture still spreading after " + std::to_string(kMaxFracturePasses) +
                                 " passes; the stage ends with the last state (apply the load in smaller stages)");
      break;
    }
    if (find_contacts(m_.time)) setup_system();
  }
  m_.velocity.setZero();  // equilibrium: at rest
  m_.acceleration.setZero();
  report.residual_ratio = out_of_balance(m_.time).norm() / scale;
  report.time = m_.time;
  report.assemble_s = assemble_s_;
  return report;
}

// ---------------------------------------------------------------------------------------
// PNMM: contacts and fracture

bool Stepper::find_contacts(double t) {
  if (!has_pnmm()) return false;
  refresh_blocks(m_);
  const auto& z = m_.pnmm;
  const double thick = m_.scene->thickness;
  const double margin = 0.5 * z.particle_size;
  dtot_ = m_.displacement + reset_offset_;
  // Old states by key: wall contacts by (particle, wall, point), pairs by particles.
  using Key = std::tuple<Id, Id, double, double>;
  auto key_of = [](const pnmm::ContactPoint& c) -> Key {
    if (c.element_b < 0) return {c.particle_a, -1 - c.wall, c.xa.x(), c.xa.y()};
    return {c.particle_a, c.particle_b, 0.0, 0.0};
  };
  std::map<Key, pnmm::ContactState> old;
  for (size_t i = 0; i < contacts_.size(); ++i) old[key_of(contacts_[i])] = contact_committed_[i];
  std::vector<pnmm::ContactPoint> next;
  if (!z.walls.empty()) next = pnmm::wall_contacts(*m_.space, z.particles, z.links, z.walls, dtot_, t, margin, thick);
  bool pattern = false;
  std::vector<pnmm::ContactPoint> pairs;
  if (z.n_blocks > 1) {
    const bool search =
        !pairs_searched_ || d_at_pairs_.size() != dtot_.size() || (dtot_ - d_at_pairs_).cwiseAbs().maxCoeff() > margin / 4;
    if (search) {
      pairs = pnmm::particle_contacts(*m_.space, z.particles, z.links, dtot_, margin, thick);
      // Discs of particles that were neighbours before a crack separated them overlap
      // (a disc is a rough stand-in for a triangle): a pair's overlap when it is first
      // found is its reference, so contact pushes only against further approach. Blocks
      // that meet from apart are first found at a positive gap (within the margin), so
      // their offset is zero.
      for (auto& c : pairs) {
        const auto key = std::make_pair(c.particle_a, c.particle_b);
        auto it = pair_offset_.find(key);
        if (it == pair_offset_.end()) {
          const Vec2 du = m_.space->displacement(c.element_b, c.xb, dtot_) - m_.space->displacement(c.element_a, c.xa, dtot_);
          it = pair_offset_.emplace(key, std::max(0.0, -(c.gap0 + c.n.dot(du)))).first;
        }
        c.gap0 += it->second;
      }
      d_at_pairs_ = dtot_;
      pairs_searched_ = true;
      std::vector<Id> ka, kb;
      for (const auto& c : pairs) ka.push_back(c.particle_a), kb.push_back(c.particle_b);
      pattern = ka != pair_keys_a_ || kb != pair_keys_b_;
      pair_keys_a_ = std::move(ka);
      pair_keys_b_ = std::move(kb);
    } else {
      // The same pairs (fracture_after_step moved their points into split elements).
      for (const auto& c : contacts_)
        if (c.element_b >= 0) pairs.push_back(c);
    }
  } else if (!pair_keys_a_.empty()) {
    pair_keys_a_.clear();
    pair_keys_b_.clear();
    pattern = true;
  }
  next.insert(next.end(), pairs.begin(), pairs.end());
  contacts_ = std::move(next);
  contact_committed_.assign(contacts_.size(), pnmm::ContactState{});
  bool same = contacts_.size() == old.size();  // the same points carry over their states
  for (size_t i = 0; i < contacts_.size(); ++i) {
    const auto& c = contacts_[i];
    const auto it = old.find(key_of(c));
    same = same && it != old.end();
    contact_committed_[i] = it != old.end() ? it->second
                                            : pnmm::new_contact_state(*m_.space, c, dtot_, z.walls, t);
  }
  contact_trial_ = contact_committed_;
  // Wall contacts add to element dof sets, so only pairs change the pattern; but the
  // stiffness values change with the set of points (not when the same points and states
  // carry over, the usual case from one step to the next).
  if (!pattern && assembled_ && !same) refresh_interface_stiffness();
  return pattern;
}

void Stepper::add_wall_dashpot_loads(Eigen::VectorXd& R) const {
  // The contact dashpot β_c K_contact acts on K v: for a wall contact that is the
  // particle's velocity alone. Its force must use the velocity relative to the wall,
  // β_c (K v + ∂g/∂t) with g the part of the contact force the wall's motion carries
  // (linear in t: ∂g/∂t = f(d, t + 1) − f(d, t)), so the wall's velocity enters as a load.
  // Without it a moving platen was damped like a support (a Brazilian disc's top wall
  // reported v Δt K more force than the bottom one carried).
  const auto& z = m_.pnmm;
  dtot_ = m_.displacement + reset_offset_;
  for (size_t i = 0; i < contacts_.size(); ++i) {
    const auto& c = contacts_[i];
    if (c.element_b >= 0 || c.wall < 0 || z.walls[c.wall].velocity.squaredNorm() == 0 ||
        contact_trial_[i].mode == nmm::InterfaceState::Open)  // an open contact carries nothing
      continue;
    const pnmm::ContactTerms now =
        pnmm::contact_terms(*m_.space, c, contact_law_, contact_trial_[i], dtot_, z.walls, contact_time_);
    const pnmm::ContactTerms later =
        pnmm::contact_terms(*m_.space, c, contact_law_, contact_trial_[i], dtot_, z.walls, contact_time_ + 1);
    const auto dofs = pnmm::contact_dofs(*m_.space, c);
    for (int k = 0; k < 6; ++k) R[dofs[k]] -= contact_damping_ * (later.force[k] - now.force[k]);
  }
}

void Stepper::record_wall_forces() {
  auto& z = m_.pnmm;
  std::fill(z.wall_force.begin(), z.wall_force.end(), Vec2(0, 0));
  dtot_ = m_.displacement + reset_offset_;
  for (size_t i = 0; i < contacts_.size(); ++i) {
    const auto& c = contacts_[i];
    if (c.element_b >= 0 || c.wall < 0) continue;
    const pnmm::ContactTerms t =
        pnmm::contact_terms(*m_.space, c, contact_law_, contact_committed_[i], dtot_, z.walls, contact_time_);
    z.wall_force[c.wall] += pnmm::force_on_model(t, c);
  }
}

bool Stepper::fracture_after_step(double dt) {
  if (!has_pnmm()) return false;
  dtot_ = m_.displacement + reset_offset_;
  update_particles(m_, dtot_, dt);
  const std::vector<Id> broken = fail_links(m_, m_.time);
  if (broken.empty()) return false;
  ++fracture_events_;
  const FractureChange change = apply_fracture(m_, broken);
  if (!change.pattern_changed()) return false;
  const Id n = m_.n_dofs();
  const Eigen::Index old = reset_offset_.size();
  reset_offset_.conservativeResize(n);
  reset_offset_.tail(n - old).setZero();
  for (const auto& c : change.new_covers) reset_offset_.segment<2>(2 * c.cover) = reset_offset_.segment<2>(2 * c.parent);
  // Contact points follow their particles into the split elements and keep their states.
  // (They used to be dropped and found again as new, open, unloaded contacts: every
  // fracture event then released the friction that held a Brazilian disc between its
  // walls for one step, and a cracking disc gained 8e6 J in 5 µs.)
  const auto& element_of = m_.pnmm.particles.element;
  for (auto& c : contacts_) {
    c.element_a = element_of[c.particle_a];
    if (c.element_b >= 0) c.element_b = element_of[c.particle_b];
  }
  setup_system();
  if (log_ && change.new_covers.size() + change.new_elements > 0) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "t = %.4g s: %zu links broke; %d elements and %zu covers split (%d dofs)",
                  m_.time, broken.size(), static_cast<int>(change.new_elements), change.new_covers.size(),
                  static_cast<int>(n));
    log_(LogLevel::Debug, buf);
  }
  return true;
}

void Stepper::reset_displacement() {
  // The springs' force k ∫ w (0 − u) ds at the old displacement keeps acting.
  const double thick = m_.scene->thickness;
  const auto& space = *m_.space;
  for (const auto& p : m_.penalties)
    for (size_t i = 0; i < p.pieces.size(); ++i) {
      const auto& piece = p.pieces[i];
      const nmm::Matrix6d Kp =
          nmm::segment_penalty(space, piece.element, piece.a, piece.b, p.stiffness[i], p.x, p.y, thick);
      scatter(m_.locked_penalty_force, space.dofs(piece.element), -(Kp * space.gather(piece.element, m_.displacement)));
    }
  reset_offset_ += m_.displacement;
  m_.displacement.setZero();
  m_.velocity.setZero();
  m_.acceleration.setZero();
}

// ---------------------------------------------------------------------------------------
// Dynamic stages: checks and the critical step

CriticalStep Stepper::critical_time_step(double damping_beta) {
  ensure_assembled();
  ensure_lumped_mass();
  const auto& space = *m_.space;
  if (critical_omega_ < 0) {
    // Gershgorin on D⁻¹ (M⁻¹K) D for D = M^(−p): every eigenvalue of M⁻¹K (ω²) lies in
    // a disc of radius Σ_{j≠i} |K_ij| m_i^(p−1) m_j^(−p) about K_ii/m_i, so
    //   ω² ≤ max_i m_i^(p−1) Σ_j |K_ij| m_j^(−p)   for every p.
    // p = 0 is the plain row sum; p = 1/2 the symmetric scaling, much tighter next to
    // covers cut to a small piece (small m_i). The least of p = 0, ¼, ½, ¾, 1 is kept:
    // each is a rigorous bound, so their minimum is one too.
    const int* outer = A_.outerIndexPtr();
    const int* inner = A_.innerIndexPtr();
    critical_omega_ = -1;
    for (const double p : {0.0, 0.25, 0.5, 0.75, 1.0}) {
      const Eigen::VectorXd mp = mlump_.array().pow(-p);  // m_j^(−p)
      double worst = 0;
      Id worst_dof = 0;
      for (Id j = 0; j < m_.n_dofs(); ++j) {  // column j = row j (symmetric)
        double s = 0;
        for (int q = outer[j]; q < outer[j + 1]; ++q) s += std::abs(kel_[q]) * mp[inner[q]];
        const double r = s / (mlump_[j] * mp[j]);  // m_j^(p−1) = 1 / (m_j · m_j^(−p))
        if (r > worst) worst = r, worst_dof = j;
      }
      if (critical_omega_ < 0 || std::sqrt(worst) < critical_omega_) {
        critical_omega_ = std::sqrt(worst);
        critical_dof_ = worst_dof;
      }
    }
  }
  CriticalStep c;
  c.omega_max = critical_omega_;
  // Rayleigh stiffness damping acts explicitly (at v_{n+½}): Δt = 2/ω (√(1+ξ²) − ξ).
  const double xi = damping_beta * c.omega_max / 2;
  c.dt = c.omega_max > 0 ? 2 / c.omega_max * (std::sqrt(1 + xi * xi) - xi) : 1e300;
  // The limiting element: of the elements on that dof, the one adding most to its row.
  double best = -1;
  const double thick = m_.scene->thickness;
  for (Id e = 0; e < m_.n_elements(); ++e) {
    const auto dofs = space.dofs(e);
    for (int l = 0; l < 6; ++l)
      if (dofs[l] == critical_dof_) {
        const nmm::Matrix6d Ke = nmm::stiffness(space, e, m_.element_D[e], thick);
        const double s = Ke.row(l).cwiseAbs().sum();
        if (s > best) best = s, c.element = e;
      }
  }
  if (c.element >= 0) c.centroid = m_.element_centroid(c.element);
  // For comparison: the usual CST rule h_min / c_p with h_min the smallest altitude.
  c.h_over_cp = 1e300;
  const auto& mesh = m_.cut.mesh;
  for (Id e = 0; e < m_.n_elements(); ++e) {
    const auto& tri = mesh.triangles[space.triangle(e)];
    const Vec2 &p0 = mesh.nodes[tri[0]], &p1 = mesh.nodes[tri[1]], &p2 = mesh.nodes[tri[2]];
    const Vec2 a = p1 - p0, b = p2 - p0;
    const double area2 = std::abs(a.x() * b.y() - a.y() * b.x());
    const double longest = std::max({(p1 - p0).norm(), (p2 - p1).norm(), (p0 - p2).norm()});
    const double cp = p_wave_speed(*m_.element_material[e], m_.scene->plane);
    if (cp > 0) c.h_over_cp = std::min(c.h_over_cp, area2 / longest / cp);
  }
  return c;
}

void Stepper::check_stage(const Stage& stage) {
  if (stage.kind != Stage::Kind::Dynamic) return;
  for (Id e = 0; e < m_.n_elements(); ++e) {
    const Material& mat = *m_.element_material[e];
    if (!(mat.rho > 0))
      throw InputError("material '" + mat.name + "' has rho = 0, but the dynamic stage at line " +
                           std::to_string(stage.line) + " needs a density: give it rho (kg/m^3)",
                       mat.line);
  }
  if (!is_explicit(stage)) return;
  if (has_pnmm())
    throw InputError("the explicit stage at line " + std::to_string(stage.line) +
                         " cannot run a model with a PNMM zone yet (fracture adds crack contact, which needs the "
                         "open-close iteration of an implicit step): use scheme = \"newmark\"",
                     stage.line);
  if (has_interfaces())
    throw InputError("the explicit stage at line " + std::to_string(stage.line) +
                         " cannot run a model with joints (interface springs and crack contact need the "
                         "open-close iteration of an implicit step): use scheme = \"newmark\"",
                     stage.line);
  const CriticalStep c = critical_time_step(stage.damping_beta);
  if (stage.dt > c.dt)
    throw InputError("dt = " + fmt_g(stage.dt) + " s is above the critical time step " + fmt_g(c.dt) +
                         " s of the explicit scheme (element at " + fmt_point(c.centroid) +
                         "); use dt <= " + fmt_g(c.dt * (1 - 5e-4)) + " or scheme = \"newmark\"",
                     stage.line);
}

void Stepper::check_bounded(const Stage& stage, long step, double t) {
  // No material point of a solid moves faster than its P-wave speed c_p: a spall fragment
  // flies at about 2 σ / (ρ c_p), tens of m/s for rock, and even a particle struck by a
  // rigid wall takes the wall's speed. A velocity above kRunaway c_p (the factor covers
  // Weibull moduli above the mean) is a numerical blow-up, which from there grows by
  // orders of magnitude per step into overflow and NaN (the Brazilian disc once
  // one-particle fragments formed).
  constexpr double kRunaway = 2;
  if (runaway_speed_ < 0) {
    double cp = 0;
    for (const Material* mat : m_.element_material)
      if (mat) cp = std::max(cp, p_wave_speed(*mat, m_.scene->plane));
    runaway_speed_ = cp > 0 ? kRunaway * cp : std::numeric_limits<double>::infinity();
  }
  // The velocity of the material: at the particle centroids of PNMM elements, at the
  // ring vertices of NMM ones. Cover values themselves are no velocities: a cover of a
  // small fragment whose node lies far outside it may take a large value that its
  // near-zero weight there cancels (seen in tests/pnmm_contact, split_on_wall). But the
  // weights are non-negative and sum to one in an element, so no material point is
  // faster than the fastest cover: the O(n_dofs) test of the covers settles the usual
  // step.
  const Eigen::VectorXd& v = m_.velocity;
  if (v.size() == 0 || (v.allFinite() && v.cwiseAbs().maxCoeff() <= runaway_speed_ / std::sqrt(2.0))) return;
  double vmax = 0;
  Vec2 worst{0, 0};
  auto take = [&](Id e, const Vec2& x) {
    const double a = m_.space->displacement(e, x, v).norm();
    if (!(a <= vmax)) vmax = a, worst = x;  // a NaN is taken and stays the worst
  };
  const auto& z = m_.pnmm;
  for (Id e = 0; e < m_.n_elements() && !std::isnan(vmax); ++e) {
    if (m_.element_method[e] == 1) {
      for (Id p : z.topology.element_particles[e]) take(e, z.particles.centroid[p]);
    } else if (e < static_cast<Id>(m_.cut.elements.size())) {
      for (Id a : m_.cut.elements[e].atoms)
        for (const Vec2& x : m_.cut.atoms[a].ring) take(e, x);
    }
  }
  if (vmax <= runaway_speed_) return;
  const std::string where = " at " + fmt_point(worst) + " m";
  std::string hint = "reduce dt";
  if (has_pnmm())
    hint = "in PNMM models this is contact on very small fragments (" + std::to_string(unsettled_steps_) +
           " steps so far did not settle, summary.json unsettled_contact_steps; the build log counts the small "
           "particles): use a particle_size no larger than the cover size, a softer contact.params{ kn = ... }, "
           "more contact.params{ max_step_halvings = ... }, or end the stage before the blow-up";
  throw std::runtime_error(std::string(is_explicit(stage) ? "explicit" : "newmark") + " stage (line " +
                           std::to_string(stage.line) + "): the solution diverged at step " +
                           std::to_string(step) + ", t = " + fmt_g(t) + " s: a velocity of " + fmt_g(vmax) +
                           " m/s" + where + " exceeds " + fmt_g(kRunaway) + " times the largest P-wave speed (" +
                           fmt_g(runaway_speed_ / kRunaway) + " m/s); nothing in the solid moves that fast, so the "
                           "integration is unstable: " + hint);
}

void Stepper::prepare_stage(const Stage& stage) {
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

void Stepper::setup_dynamic(const Stage& stage, double dt, StageReport* report) {
  ensure_assembled();
  const Effective key = Effective::of(stage, dt);
  if (key.lumped)
    ensure_lumped_mass();
  else
    ensure_consistent_mass();
  ensure_dashpots();
  const double alpha = stage.damping_alpha, beta_r = stage.damping_beta;

  if (!key.expl) {
    if (held_ == Held::Effective && effective_ && *effective_ == key) {
      report->factor_reused = true;
      return;
    }
    // K_eff = (1 + c1 β) K + (c0 + c1 α) M + c1 C_dashpot, c0 = 1/(βΔt²), c1 = γ/(βΔt).
    const double c0 = 1 / (key.beta * dt * dt), c1 = key.gamma / (key.beta * dt);
    Eigen::Map<Eigen::VectorXd> values(A_.valuePtr(), A_.nonZeros());
    held_ = Held::None;
    values = (1 + c1 * beta_r) * kfull_;
    if (contact_damping_ > 0) values += (c1 * contact_damping_) * (kel_ - kel0_);
    if (has_cdash_) values += c1 * cdash_;
    if (key.lumped)
      for (Id i = 0; i < m_.n_dofs(); ++i) values[diagonal_[i]] += (c0 + c1 * alpha) * mlump_[i];
    else
      values += (c0 + c1 * alpha) * mcons_;
    const int before = solver_.stats().factorizations;
    solver_.factorize(A_);
    report->factorizations += solver_.stats().factorizations - before;
    held_ = Held::Effective;
    effective_ = std::make_unique<Effective>(key);
    return;
  }

  if (explicit_key_ && *explicit_key_ == key) {
    report->factor_reused = true;
    return;
  }
  // A* = M (1 + α Δt/2) + Δt/2 (C_dashpot + β K_pen) + Δt²/4 K_pen: diagonal except on the
  // dofs the springs and dashpots couple.
  const Id n = m_.n_dofs();
  inv_diag_ = ((1 + alpha * dt / 2) * mlump_).cwiseInverse();
  std::vector<Eigen::Triplet<double>> trip;
  const double ck = dt * dt / 4 + dt / 2 * beta_r;
  for (Eigen::Index j = 0; j < Kpen_.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(Kpen_, j); it; ++it)
      trip.emplace_back(static_cast<int>(it.row()), static_cast<int>(it.col()), ck * it.value());
  const double thick = m_.scene->thickness;
  for (const auto& v : m_.viscous)
    for (size_t i = 0; i < v.pieces.size(); ++i) {
      const auto& p = v.pieces[i];
      const nmm::Matrix6d C = nmm::segment_dashpot(*m_.space, p.element, p.a, p.b, v.normal_impedance[i],
                                                   v.shear_impedance[i], thick);
      const auto dofs = m_.space->dofs(p.element);
      for (int c = 0; c < 6; ++c)
        for (int r = 0; r < 6; ++r)
          if (C(r, c) != 0) trip.emplace_back(dofs[r], dofs[c], dt / 2 * C(r, c));
    }
  std::vector<Id> local(n, -1);
  coupled_.clear();
  for (const auto& t : trip)
    for (Id d : {static_cast<Id>(t.row()), static_cast<Id>(t.col())})
      if (local[d] < 0) {
        local[d] = static_cast<Id>(coupled_.size());
        coupled_.push_back(d);
      }
  for (auto& t : trip) t = Eigen::Triplet<double>(local[t.row()], local[t.col()], t.value());
  for (size_t l = 0; l < coupled_.size(); ++l) {
    const Id d = coupled_[l];
    trip.emplace_back(static_cast<int>(l), static_cast<int>(l), (1 + alpha * dt / 2) * mlump_[d]);
  }
  xb_.setZero(static_cast<Eigen::Index>(coupled_.size()));
  if (!coupled_.empty()) {
    Eigen::SparseMatrix<double> B(static_cast<Eigen::Index>(coupled_.size()),
                                  static_cast<Eigen::Index>(coupled_.size()));
    B.setFromTriplets(trip.begin(), trip.end());
    B.makeCompressed();
    const int before = boundary_solver_.stats().factorizations;
    boundary_solver_.factorize(B);
    report->factorizations += boundary_solver_.stats().factorizations - before;
  }
  explicit_key_ = std::make_unique<Effective>(key);
}

void Stepper::explicit_solve(const Eigen::VectorXd& r, Eigen::VectorXd& a) {
  a.array() = r.array() * inv_diag_.array();
  if (coupled_.empty()) return;
  for (size_t l = 0; l < coupled_.size(); ++l) xb_[static_cast<Eigen::Index>(l)] = r[coupled_[l]];
  boundary_solver_.solve_in_place(xb_);
  for (size_t l = 0; l < coupled_.size(); ++l) a[coupled_[l]] = xb_[static_cast<Eigen::Index>(l)];
}

StageReport Stepper::dynamic_stage(const Stage& stage, const StepObserver& observe) {
  if (stage.kind != Stage::Kind::Dynamic) throw std::logic_error("dynamic_stage: not a dynamic stage");
  check_stage(stage);
  return is_explicit(stage) ? explicit_central(stage, observe) : newmark(stage, observe);
}

StageReport Stepper::newmark(const Stage& stage, const StepObserver& observe) {
  const auto t_stage = Clock::now();
  StageReport report;
  report.kind = Stage::Kind::Dynamic;
  report.scheme = "newmark";
  report.mass = stage.mass;
  const long n = step_count(stage);
  const double dt = stage.time / static_cast<double>(n);
  report.steps = n;
  report.dt = dt;
  const bool lumped = stage.mass == "lumped";
  const double alpha = stage.damping_alpha, beta_r = stage.damping_beta;
  auto ensure_matrices = [&] {
    ensure_assembled();
    if (lumped)
      ensure_lumped_mass();
    else
      ensure_consistent_mass();
    ensure_dashpots();
  };
  ensure_matrices();
  last_mass_lumped_ = lumped;
  // PNMM crack and particle contacts: a dashpot β_c K_contact with β_c = Δt on every
  // closed contact. Contacts between fragments of a few particles are stiff springs on
  // small masses (ω Δt ≫ 1); without dissipation the open-close switching of hundreds of
  // them pumped energy into a fractured bar without bound (tension bar, 2316 particles:
  // kinetic + strain energy 88 J -> 5e6 J in 200 steps); with it the energy decays. The
  // ratio of this damping at frequency ω is ξ = ω Δt / 2: critical and above only for
  // modes the step does not resolve anyway.
  contact_damping_ = has_pnmm() ? dt : 0.0;  // β_c = Δt of the stage, sub-steps too
  const bool damped = alpha != 0 || beta_r != 0 || has_cdash_ || contact_damping_ > 0;
  const int solves0 = solver_.stats().solves;
  const double t0 = m_.time;
  Eigen::VectorXd& d_v = m_.velocity;
  Eigen::VectorXd& d_a = m_.acceleration;
  update_internal_force();

  // Initial acceleration: M a0 = R(t0) − C v0, unless the state already satisfies it (at
  // rest in equilibrium, or continuing a stage with the same mass).
  residual(t0, R_);
  if (damped) damping_times_add(lumped, alpha, beta_r, d_v, R_, -1);
  w_ = R_;
  mass_times_add(lumped, d_a, w_, -1);
  double scale = fint_.norm();
  tmp_.setZero();
  force_->add(t0, tmp_);
  scale += tmp_.norm() + R_.norm();
  if (w_.norm() <= 1e-9 * scale) {
    report.initial_acceleration = d_v.isZero(0) && d_a.isZero(0) ? "at rest" : "kept";
  } else {
    report.initial_acceleration = "solved";
    if (lumped) {
      d_a.array() = R_.array() / mlump_.array();
    } else {
      const int before = solver_.stats().factorizations;
      factorize_held(Held::Mass);
      report.factorizations += solver_.stats().factorizations - before;
      d_a = R_;
      solver_.solve_in_place(d_a);
    }
  }
  double h = dt;  // the step in use: dt, or dt / 2^cut while contact states do not settle
  setup_dynamic(stage, h, &report);
  report.energy_start = total_energy();

  const double b = stage.beta, g = stage.gamma;
  if (has_pnmm() && g <= 0.5 && log_)
    log_(LogLevel::Warn, "newmark stage (line " + std::to_string(stage.line) +
                             "): a PNMM model with gamma = 0.5 has no numerical damping; penalty supports and "
                             "fragments in contact then ring undamped and can break links spuriously: consider "
                             "gamma = 0.6, beta = 0.3025");
  if (2 * b < g && log_) {  // conditionally stable: ω Δt ≤ (γ/2 − β)^(−1/2)
    const double omega = critical_time_step().omega_max;
    const double limit = 1 / (omega * std::sqrt(g / 2 - b));
    if (dt > limit)
      log_(LogLevel::Warn, "newmark stage (line " + std::to_string(stage.line) + "): beta = " + fmt_g(b) +
                               " < gamma/2 is stable only for dt <= " + fmt_g(limit) + " s here, and dt = " +
                               fmt_g(dt) + " s; use beta >= gamma/2 (e.g. the default 0.25, 0.5)");
  }
  const double a2 = 1 / (2 * b) - 1, a3 = 1 - g / b;
  const int oc_limit = interface_iteration_limit(false);
  // Time-step control (as DDA's): a step whose contact states do not settle in oc_limit
  // open-close iterations is redone from its start as two half steps, down to
  // dt / 2^max_cuts, or until ω h ≤ 1 for the points still changing: only then is a
  // PNMM step accepted unsettled (an NMM joint model stops at the floor). An unsettled
  // step accepts states its displacement does not satisfy: a point
  // left open while it penetrates, a slide whose τmax lags σn. That lag is an explicit
  // coupling of the contact stiffness k; on a fragment of mass m it grows like
  // (ω h)² per step, ω² = k/m, and a one-particle fragment under a Brazilian disc's
  // platen (ω dt ≈ 70 at dt = 5 µs) blew up within a few steps. Smaller steps settle:
  // the inertia term M/(β h²) dominates K_eff, so each contact point decouples from the
  // others, and where they still chatter the lag is harmless once ω h ≤ 1 (cutting on to
  // the floor cost 130 s per step in the fragmenting disc). Sub-steps are counted in
  // ticks of dt / 2^max_cuts; after two settled sub-steps the step doubles again where
  // the coarser grid allows. Links are checked after every sub-step: a crack runs at a
  // good fraction of the wave speed, and checked once per Δt the Brazilian disc's main
  // crack came out as a diffuse band (the first 100 links spanned 0.29 D, not 0.45 D).
  const int max_cuts = has_pnmm() || !m_.interfaces.empty() ? m_.scene->contact.max_step_halvings : 0;
  const long ticks = 1L << max_cuts;
  int cut = 0, settled_run = 0;
  report.min_substep = dt;
  ProgressMeter meter(log_, "newmark", n);
  // Makes the system for the step in use. The contact dashpot keeps β_c = Δt in
  // sub-steps: a model property of the stage, so a cut step damps the fragments as its
  // uncut neighbours do (β_c = h let a tension bar's fragments ring 4 % above σt).
  auto use_step = [&](double step) {
    if (step == h) return;
    h = step;
    setup_dynamic(stage, h, &report);
  };
  // After fracture or a new set of particle pairs the system is set up again.
  auto reprepare = [&] {
    ensure_matrices();
    setup_dynamic(stage, h, &report);
  };
  for (long s = 1; s <= n; ++s) {
    int open_close = 0;  // open-close iterations of the step's last sub-step
    for (long pos = 0; pos < ticks;) {
      while (cut > 0 && settled_run >= 2 && pos % (ticks >> (cut - 1)) == 0) --cut, settled_run = 0;
      const long len = ticks >> cut;
      const double t1 = t0 + (static_cast<double>(s - 1) + static_cast<double>(pos + len) / static_cast<double>(ticks)) * dt;
      auto tc = Clock::now();
      use_step(dt / static_cast<double>(1L << cut));
      const double c0 = 1 / (b * h * h), a1 = 1 / (b * h), a4 = h * (1 - g / (2 * b));
      contact_time_ = t1;
      if (has_pnmm()) {
        if (find_contacts(t1)) setup_system();
        if (held_ != Held::Effective) reprepare();
      }
      open_close = 0;
      bool final_pass = false;  // the re-solve of an accepted unsettled step
      bool settled = true;      // the states settled (else the step was accepted or is redone)
      bool redo = false;        // the sub-step is redone as two halves
      for (;;) {
        residual(t1, R_);  // state n, loads at t_{n+1}
        if (contact_damping_ > 0) add_wall_dashpot_loads(R_);
        w_.noalias() = a1 * d_v + a2 * d_a;
        mass_times_add(lumped, w_, R_, 1);
        if (damped) {
          u_.noalias() = a3 * d_v + a4 * d_a;
          damping_times_add(lumped, alpha, beta_r, u_, R_, -1);
        }
        report.rhs_s += seconds_since(tc);
        tc = Clock::now();
        solver_.solve_in_place(R_);  // R_ = Δd
        report.solve_s += seconds_since(tc);
        tc = Clock::now();
        if (!has_interfaces() || final_pass) break;
        ++open_close;
        // Modes changed: new K_eff. Only sliding τ changed (implicit friction, see
        // nmm/interface.hpp, 5.): the same K_eff, solved again with the new loads.
        const StateChanges changed = update_interface_states(R_);
        if (changed.none()) break;
        if (open_close > 1 && same_solution(R_)) {  // flips on rounding only: settled
          if (changed.modes > 0) {
            refresh_interface_stiffness();  // K_eff for the latest states
            setup_dynamic(stage, h, &report);
          }
          break;
        }
        if (open_close >= oc_limit) {
          settled = false;
          // Redone as two half steps while the lag could grow: ω h > 1 for the stiffest
          // point still changing (an explicit coupling is stable below ω h ≈ 2).
          if (cut < max_cuts && changed.omega * h > 1) {
            if (log_)
              log_(LogLevel::Debug, "newmark step " + std::to_string(s) + ", t = " + fmt_g(t1) + " s: " +
                                        std::to_string(changed.modes + changed.tractions) +
                                        " contact points still changing after " + std::to_string(oc_limit) +
                                        " open-close iterations, the stiffest at omega h = " +
                                        fmt_g(changed.omega * h) + ": the step " + fmt_g(h) + " s is halved");
            redo = true;
            break;
          }
          if (!has_pnmm())
            throw std::runtime_error(
                "newmark stage (line " + std::to_string(stage.line) + "): step " + std::to_string(s) +
                " at t = " + fmt_g(t1) + " s: the joint states did not settle in " + std::to_string(oc_limit) +
                " open-close iterations (" + std::to_string(changed.modes + changed.tractions) +
                " interface points still changing)" +
                (max_cuts > 0 ? ", even with the step cut to " + fmt_g(h) + " s" : "") +
                "; use a smaller dt or raise contact.params{ max_open_close = ..., max_step_halvings = ... }");
          // Fragments rattling in contact: accept the step with the last states (as
          // discrete-element codes do) and report it, rather than stop a fracture run.
          if (unsettled_steps_++ == 0 && log_)
            log_(LogLevel::Warn, "newmark stage (line " + std::to_string(stage.line) + "): step " +
                                     std::to_string(s) + " at t = " + fmt_g(t1) +
                                     " s: contact states did not settle in " + std::to_string(oc_limit) +
                                     " open-close iterations (" + std::to_string(changed.modes + changed.tractions) +
                                     " points still changing, the stiffest at omega h = " +
                                     fmt_g(changed.omega * h) + " with h = " + fmt_g(h) +
                                     " s); the step is accepted with the last states. Further such steps are "
                                     "counted in summary.json (unsettled_contact_steps)");
          // One more solve with the accepted states, so that the step's displacement is
          // the one those states give (not the solve before their last update).
          if (changed.modes > 0) {
            refresh_interface_stiffness();
            setup_dynamic(stage, h, &report);
          }
          final_pass = true;
          continue;
        }
        prev_dd_ = R_;
        if (changed.modes > 0) {
          refresh_interface_stiffness();  // a mode changed: new K_eff values, same pattern
          setup_dynamic(stage, h, &report);
        }
        report.update_s += seconds_since(tc);
        tc = Clock::now();
      }
      report.max_open_close = std::max(report.max_open_close, open_close);
      report.total_open_close += open_close;
      if (redo) {
        // Back to the states at the start of the sub-step (nothing else moved yet).
        trial_ = committed_;
        contact_trial_ = contact_committed_;
        refresh_interface_stiffness();
        ++cut;
        settled_run = 0;
        ++report.step_cuts;
        report.update_s += seconds_since(tc);
        continue;
      }
      if (has_interfaces()) committed_ = trial_, contact_committed_ = contact_trial_;
      // a_{n+1} = c0 Δd − a1 v_n − a2 a_n;  v_{n+1} = v_n + h ((1−γ) a_n + γ a_{n+1}).
      w_ = c0 * R_ - w_;
      d_v += h * ((1 - g) * d_a + g * w_);
      d_a.swap(w_);
      apply_increment(R_);
      m_.time = t1;
      if (has_pnmm()) {
        record_wall_forces();
        if (fracture_after_step(h)) reprepare();
      }
      ++report.substeps;
      report.min_substep = std::min(report.min_substep, h);
      pos += len;
      settled_run = settled ? settled_run + 1 : 0;
      report.update_s += seconds_since(tc);
      check_bounded(stage, s, t1);
    }
    const auto tc = Clock::now();
    if (observe) observe({s, n, m_.time, dt, open_close, s == n});
    if (meter.due()) meter.report(s, m_.time, h, open_close, total_energy());
    report.observe_s += seconds_since(tc);
  }
  report.solves = solver_.stats().solves - solves0;
  report.energy_end = total_energy();
  report.time = m_.time;
  report.assemble_s = assemble_s_;
  report.wall_s = seconds_since(t_stage);
  return report;
}

StageReport Stepper::explicit_central(const Stage& stage, const StepObserver& observe) {
  const auto t_stage = Clock::now();
  StageReport report;
  report.kind = Stage::Kind::Dynamic;
  report.scheme = "explicit";
  report.mass = "lumped";
  const long n = step_count(stage);
  const double dt = stage.time / static_cast<double>(n);
  report.steps = n;
  report.dt = dt;
  const double alpha = stage.damping_alpha, beta_r = stage.damping_beta;
  const CriticalStep crit = critical_time_step(beta_r);
  report.critical_dt = crit.dt;
  if (log_) {
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "explicit stage (line %d): dt = %.3g s, critical %.3g s (Gershgorin bound, limited at (%.4g, "
                  "%.4g)); h_min/c_p = %.3g s",
                  stage.line, dt, crit.dt, crit.centroid.x(), crit.centroid.y(), crit.h_over_cp);
    log_(LogLevel::Info, buf);
  }
  setup_dynamic(stage, dt, &report);
  last_mass_lumped_ = true;
  const bool damped = alpha != 0 || beta_r != 0 || has_cdash_;
  const int solves0 = boundary_solver_.stats().solves;
  const double t0 = m_.time;
  Eigen::VectorXd& d_v = m_.velocity;
  Eigen::VectorXd& d_a = m_.acceleration;
  update_internal_force();

  // Initial acceleration from the scheme's own equation: A* a0 = R(t0) − C v0.
  residual(t0, R_);
  if (damped) damping_times_add(true, alpha, beta_r, d_v, R_, -1);
  explicit_solve(R_, d_a);
  report.initial_acceleration = "solved";
  report.energy_start = total_energy();

  ProgressMeter meter(log_, "explicit", n);
  for (long s = 1; s <= n; ++s) {
    const double t1 = t0 + static_cast<double>(s) * dt;
    auto tc = Clock::now();
    u_.noalias() = d_v + (dt / 2) * d_a;  // v_{n+½}
    dd_.noalias() = dt * u_;
    apply_increment(dd_);
    m_.time = t1;
    report.update_s += seconds_since(tc);
    tc = Clock::now();
    residual(t1, R_);
    if (damped) damping_times_add(true, alpha, beta_r, u_, R_, -1);
    report.rhs_s += seconds_since(tc);
    tc = Clock::now();
    explicit_solve(R_, d_a);
    d_v.noalias() = u_ + (dt / 2) * d_a;
    report.solve_s += seconds_since(tc);
    tc = Clock::now();
    check_bounded(stage, s, t1);
    if (observe) observe({s, n, t1, dt, 0, s == n});
    if (meter.due()) meter.report(s, t1, dt, 0, total_energy());
    report.observe_s += seconds_since(tc);
  }
  report.solves = boundary_solver_.stats().solves - solves0;
  report.energy_end = total_energy();
  report.time = m_.time;
  report.assemble_s = assemble_s_;
  report.wall_s = seconds_since(t_stage);
  return report;
}

// ---------------------------------------------------------------------------------------
// Quantities

double Stepper::strain_energy() const {
  double energy = 0;
  for (Id e = 0; e < m_.n_elements(); ++e) {
    const Eigen::Vector3d eps = m_.space->strain(e, m_.displacement);
    energy += 0.5 * eps.dot(m_.element_D[e] * eps) * m_.space->area(e) * m_.scene->thickness;
  }
  return energy;
}

double Stepper::kinetic_energy() const {
  const Eigen::VectorXd& v = m_.velocity;
  if (v.size() == 0 || v.isZero(0)) return 0;
  if (last_mass_lumped_ || !has_mcons_) {
    if (!has_mlump_) return 0;
    return 0.5 * (mlump_.array() * v.array().square()).sum();
  }
  const int* outer = Mcover_.outerIndexPtr();
  const int* inner = Mcover_.innerIndexPtr();
  const double* m = Mcover_.valuePtr();
  double e = 0;
  for (Eigen::Index j = 0; j < Mcover_.outerSize(); ++j) {
    double sx = 0, sy = 0;
    for (int p = outer[j]; p < outer[j + 1]; ++p) sx += m[p] * v[2 * inner[p]], sy += m[p] * v[2 * inner[p] + 1];
    e += v[2 * j] * sx + v[2 * j + 1] * sy;
  }
  return 0.5 * e;
}

double Stepper::spring_energy() const {
  if (!assembled_) return 0;
  const Eigen::VectorXd& d = m_.displacement;
  double e = 0;
  for (Eigen::Index j = 0; j < Kpen_.outerSize(); ++j)
    for (int p = Kpen_.outerIndexPtr()[j]; p < Kpen_.outerIndexPtr()[j + 1]; ++p)
      e += d[Kpen_.innerIndexPtr()[p]] * Kpen_.valuePtr()[p] * d[j];
  return 0.5 * e;
}

double Stepper::probe(const HistoryProbe& p) const {
  const std::string& q = p.quantity;
  if (p.element >= 0) {
    auto component = [&](const Eigen::VectorXd& field) {
      const Vec2 u = m_.space->displacement(p.element, p.point, field);
      return q.back() == 'x' ? u.x() : u.y();
    };
    if (q == "displacement_x" || q == "displacement_y") return component(m_.displacement);
    if (q == "velocity_x" || q == "velocity_y") return component(m_.velocity);
    if (q == "acceleration_x" || q == "acceleration_y") return component(m_.acceleration);
    if (q.rfind("stress_", 0) == 0) {
      // A PNMM element: the stress of the particle holding the point (the nearest).
      const Id particle = m_.element_method[p.element] == 1 ? nearest_particle(m_, p.element, p.point) : -1;
      const Eigen::Vector3d& sigma = particle >= 0 ? m_.pnmm.stress[particle] : m_.stress[p.element];
      if (q == "stress_xx") return sigma[0];
      if (q == "stress_yy") return sigma[1];
      if (q == "stress_xy") return sigma[2];
    }
  }
  if (p.wall >= 0 && p.wall < static_cast<Id>(m_.pnmm.wall_force.size())) {
    if (q == "wall_force_x") return m_.pnmm.wall_force[p.wall].x();
    if (q == "wall_force_y") return m_.pnmm.wall_force[p.wall].y();
  }
  if (q == "strain_energy") return strain_energy();
  if (q == "kinetic_energy") return kinetic_energy();
  if (q == "broken_links_tension") return m_.pnmm.empty() ? 0.0 : static_cast<double>(m_.pnmm.links.count(pnmm::LinkState::Tension));
  if (q == "broken_links_shear") return m_.pnmm.empty() ? 0.0 : static_cast<double>(m_.pnmm.links.count(pnmm::LinkState::Shear));
  if (q == "broken_links")
    return m_.pnmm.empty() ? 0.0 : static_cast<double>(m_.pnmm.links.size() - m_.pnmm.links.count(pnmm::LinkState::Intact));
  throw std::invalid_argument("history quantity '" + q + "' is not available in this version");
}

}  // namespace nmmkit::coupling
