#include "coupling/stepper.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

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

/// Traction (Pa) of a boundary load at point x of a piece with outward normal n.
Vec2 traction_at(const LoadCondition& load, double t, const Vec2& x, const Vec2& n) {
  const auto& v = load.values;
  switch (load.kind) {
    case LoadCondition::Kind::Traction:
      return {v[0](t, x.x(), x.y()), v[1](t, x.x(), x.y())};
    case LoadCondition::Kind::Stress: {  // t = σ · n
      const double sxx = v[0](t, x.x(), x.y()), syy = v[1](t, x.x(), x.y()), sxy = v[2](t, x.x(), x.y());
      return {sxx * n.x() + sxy * n.y(), sxy * n.x() + syy * n.y()};
    }
    case LoadCondition::Kind::Pressure:  // p > 0 pushes on the surface: t = −p n
      return -v[0](t, x.x(), x.y()) * n;
  }
  return {0, 0};
}

Vec2 outward_normal(const BoundaryPiece& p) {
  const Vec2 d = p.b - p.a;
  return Vec2(d.y(), -d.x()).normalized();
}

}  // namespace

Stepper::Stepper(Model& model, const Logger& log, nmm::SolverParams solver)
    : m_(model), log_(log), solver_(solver) {
  nmm::DofSets sets;
  sets.reserve(m_.n_elements(), 6 * static_cast<size_t>(m_.n_elements()));
  for (Id e = 0; e < m_.n_elements(); ++e) sets.add(m_.space->dofs(e));
  K_ = nmm::SparseAssembler(m_.n_dofs(), sets);
}

void Stepper::assemble_stiffness() {
  const auto t0 = Clock::now();
  const double thick = m_.scene->thickness;
  K_.zero();
  for (Id e = 0; e < m_.n_elements(); ++e) K_.add(e, nmm::stiffness(*m_.space, e, m_.element_D[e], thick));
  for (const auto& p : m_.penalties)
    for (size_t i = 0; i < p.pieces.size(); ++i) {
      const auto& piece = p.pieces[i];
      K_.add(piece.element, nmm::segment_penalty(*m_.space, piece.element, piece.a, piece.b, p.stiffness[i], p.x,
                                                 p.y, thick));
    }
  assemble_s_ += seconds_since(t0);
}

Eigen::VectorXd Stepper::out_of_balance(double t) const {
  const double thick = m_.scene->thickness;
  const auto& space = *m_.space;
  Eigen::VectorXd R = m_.locked_penalty_force;
  // Internal force −∫ Bᵀ σ dA·t and constant body forces (gravity).
  for (Id e = 0; e < m_.n_elements(); ++e) {
    scatter(R, space.dofs(e), nmm::initial_stress_force(space, e, m_.stress[e], thick));
    const Eigen::Vector3d& g = m_.element_body_force[e];
    if (g.x() != 0 || g.y() != 0) scatter(R, space.dofs(e), nmm::body_force(space, e, Vec2(g.x(), g.y()), thick));
  }
  // load.body, evaluated at each element's centroid.
  for (size_t i = 0; i < m_.body_force_elements.size(); ++i) {
    const auto& b = m_.scene->body_forces[i];
    for (Id e : m_.body_force_elements[i]) {
      const Vec2 c = m_.element_centroid(e);
      scatter(R, space.dofs(e), nmm::body_force(space, e, Vec2(b.bx(t, c.x(), c.y()), b.by(t, c.x(), c.y())), thick));
    }
  }
  for (const auto& load : m_.loads)
    for (const auto& piece : load.pieces) {
      const Vec2 n = outward_normal(piece);
      scatter(R, space.dofs(piece.element),
              nmm::segment_load(space, piece.element, piece.a, piece.b,
                                [&](const Vec2& x) { return traction_at(load, t, x, n); }, thick));
    }
  // Penalty springs pull toward the prescribed displacement: k ∫ w (ū − u) ds.
  for (const auto& p : m_.penalties)
    for (size_t i = 0; i < p.pieces.size(); ++i) {
      const auto& piece = p.pieces[i];
      const Id e = piece.element;
      const auto dofs = space.dofs(e);
      if (p.ux || p.uy) {
        auto u_bar = [&](const Vec2& x) {
          return Vec2(p.ux ? (*p.ux)(t, x.x(), x.y()) : 0.0, p.uy ? (*p.uy)(t, x.x(), x.y()) : 0.0);
        };
        scatter(R, dofs, nmm::segment_penalty_rhs(space, e, piece.a, piece.b, p.stiffness[i], p.x, p.y, u_bar, thick));
      }
      const nmm::Matrix6d Kp = nmm::segment_penalty(space, e, piece.a, piece.b, p.stiffness[i], p.x, p.y, thick);
      scatter(R, dofs, -(Kp * space.gather(e, m_.displacement)));
    }
  return R;
}

void Stepper::prepare() {
  if (factorized_) return;
  assemble_stiffness();
  try {
    solver_.factorize(K_.matrix());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string(e.what()) +
                             " (a static stage needs every block held by bc.fix or bc.displacement)");
  }
  factorized_ = true;
}

StageReport Stepper::static_stage() {
  StageReport report;
  report.kind = Stage::Kind::Static;
  prepare();
  Eigen::VectorXd R = out_of_balance(m_.time);
  const double scale = std::max(R.norm(), 1e-300);
  solver_.solve_in_place(R);  // R now holds the increment Δd
  const auto t0 = Clock::now();
  m_.displacement += R;
  for (Id e = 0; e < m_.n_elements(); ++e) {
    const Eigen::Vector3d deps = m_.space->B(e) * m_.space->gather(e, R);
    m_.stress[e] += m_.element_D[e] * deps;
  }
  report.stress_s = seconds_since(t0);
  report.residual_ratio = out_of_balance(m_.time).norm() / scale;
  report.time = m_.time;
  report.assemble_s = assemble_s_;
  return report;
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
  m_.displacement.setZero();
}

double Stepper::strain_energy() const {
  double energy = 0;
  for (Id e = 0; e < m_.n_elements(); ++e) {
    const Eigen::Vector3d eps = m_.space->strain(e, m_.displacement);
    energy += 0.5 * eps.dot(m_.element_D[e] * eps) * m_.space->area(e) * m_.scene->thickness;
  }
  return energy;
}

double Stepper::probe(const HistoryProbe& p) const {
  const std::string& q = p.quantity;
  if (p.element >= 0) {
    if (q == "displacement_x" || q == "displacement_y") {
      const Vec2 u = m_.space->displacement(p.element, p.point, m_.displacement);
      return q.back() == 'x' ? u.x() : u.y();
    }
    if (q == "stress_xx") return m_.stress[p.element][0];
    if (q == "stress_yy") return m_.stress[p.element][1];
    if (q == "stress_xy") return m_.stress[p.element][2];
    if (q.rfind("velocity_", 0) == 0 || q.rfind("acceleration_", 0) == 0) return 0.0;  // static stages
  }
  if (q == "strain_energy") return strain_energy();
  if (q == "kinetic_energy" || q == "broken_links") return 0.0;
  throw std::invalid_argument("history quantity '" + q + "' is not available in this version");
}

}  // namespace nmmkit::coupling
