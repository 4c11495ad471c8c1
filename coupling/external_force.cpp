#include "coupling/external_force.hpp"

#include <algorithm>

#include "nmm/boundary_integrals.hpp"
#include "nmm/element_integrals.hpp"

namespace nmmkit::coupling {
namespace {

Vec2 outward_normal(const BoundaryPiece& p) {
  const Vec2 d = p.b - p.a;
  return Vec2(d.y(), -d.x()).normalized();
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
    case LoadCondition::Kind::Incident:  // t = 2 (σ n + τ s), s = (−n_y, n_x)
      return 2 * (v[0](t, x.x(), x.y()) * n + v[1](t, x.x(), x.y()) * Vec2(-n.y(), n.x()));
  }
  return {0, 0};
}

}  // namespace

ExternalForce::ExternalForce(const Model& model) : m_(model) {
  const auto& space = *m_.space;
  const double thick = m_.scene->thickness;
  constant_ = Eigen::VectorXd::Zero(m_.n_dofs());
  for (Id e = 0; e < m_.n_elements(); ++e) {
    const Eigen::Vector3d& g = m_.element_body_force[e];
    if (g.x() != 0 || g.y() != 0) {
      nmm::scatter_add(constant_, space.dofs(e), nmm::body_force(space, e, Vec2(g.x(), g.y()), thick));
      elements_.push_back(e);
    }
  }
  for (const auto& list : m_.body_force_elements) elements_.insert(elements_.end(), list.begin(), list.end());
  for (const auto& load : m_.loads)
    if (load.active)
      for (const auto& piece : load.pieces) elements_.push_back(piece.element);
  for (const auto& p : m_.penalties)
    if (p.active)
      for (const auto& piece : p.pieces) elements_.push_back(piece.element);
  std::sort(elements_.begin(), elements_.end());
  elements_.erase(std::unique(elements_.begin(), elements_.end()), elements_.end());

  // The unit vectors of one condition, element by element: g[c] is the force of value c = 1.
  auto push = [](TimeCondition& c, const std::array<Id, 6>& dofs, const std::array<nmm::Vector6d, 3>& g) {
    for (int i = 0; i < 6; ++i) c.terms.push_back({dofs[i], {g[0][i], g[1][i], g[2][i]}});
  };
  const nmm::Vector6d zero = nmm::Vector6d::Zero();

  // load.body: time only (the deck refuses position), so two unit vectors per element.
  for (size_t i = 0; i < m_.body_force_elements.size(); ++i) {
    const auto& b = m_.scene->body_forces[i];
    TimeCondition c;
    c.values = {&b.bx, &b.by, nullptr};
    for (Id e : m_.body_force_elements[i])
      push(c, space.dofs(e),
           {nmm::body_force(space, e, Vec2(1, 0), thick), nmm::body_force(space, e, Vec2(0, 1), thick), zero});
    time_conditions_.push_back(std::move(c));
  }

  for (const auto& load : m_.loads) {
    if (!load.active) continue;
    bool by_position = false;
    for (const auto& v : load.values) by_position = by_position || v.depends_on_position();
    if (by_position) {
      position_loads_.push_back(&load);
      continue;
    }
    TimeCondition c;
    const int n_values = load.kind == LoadCondition::Kind::Stress     ? 3
                         : load.kind == LoadCondition::Kind::Pressure ? 1
                                                                      : 2;
    for (int k = 0; k < n_values; ++k) c.values[k] = &load.values[k];
    for (const auto& piece : load.pieces) {
      const Vec2 n = outward_normal(piece);
      auto unit = [&](const Vec2& traction) {
        return nmm::segment_load(space, piece.element, piece.a, piece.b, [&](const Vec2&) { return traction; },
                                 thick);
      };
      std::array<nmm::Vector6d, 3> g{zero, zero, zero};
      switch (load.kind) {
        case LoadCondition::Kind::Traction:
          g = {unit(Vec2(1, 0)), unit(Vec2(0, 1)), zero};
          break;
        case LoadCondition::Kind::Stress:  // σ·n = sxx (nx, 0) + syy (0, ny) + sxy (ny, nx)
          g = {unit(Vec2(n.x(), 0)), unit(Vec2(0, n.y())), unit(Vec2(n.y(), n.x()))};
          break;
        case LoadCondition::Kind::Pressure:
          g = {unit(-n), zero, zero};
          break;
        case LoadCondition::Kind::Incident:
          g = {unit(2 * n), unit(2 * Vec2(-n.y(), n.x())), zero};
          break;
      }
      push(c, space.dofs(piece.element), g);
    }
    time_conditions_.push_back(std::move(c));
  }

  // Penalty pull toward prescribed displacements: k ∫ w ū ds.
  for (const auto& p : m_.penalties) {
    if (!p.active || (!p.ux && !p.uy)) continue;
    if ((p.ux && p.ux->depends_on_position()) || (p.uy && p.uy->depends_on_position())) {
      position_penalties_.push_back(&p);
      continue;
    }
    TimeCondition c;
    c.values = {p.x && p.ux ? &*p.ux : nullptr, p.y && p.uy ? &*p.uy : nullptr, nullptr};
    for (size_t i = 0; i < p.pieces.size(); ++i) {
      const auto& piece = p.pieces[i];
      auto unit = [&](bool x, const Vec2& u) {
        if (!(x ? c.values[0] : c.values[1])) return zero;
        return nmm::segment_penalty_rhs(space, piece.element, piece.a, piece.b, p.stiffness[i], x, !x,
                                        [&](const Vec2&) { return u; }, thick);
      };
      push(c, space.dofs(piece.element), {unit(true, Vec2(1, 0)), unit(false, Vec2(0, 1)), zero});
      const double spring = p.stiffness[i] * (piece.b - piece.a).norm() * thick;
      if (c.values[0]) c.spring_length[0] += spring;
      if (c.values[1]) c.spring_length[1] += spring;
    }
    pulls_.push_back(std::move(c));
  }
}

void ExternalForce::add_terms(const TimeCondition& c, double t, double scale, Eigen::VectorXd& F) {
  double v[3];
  for (int k = 0; k < 3; ++k) v[k] = c.values[k] ? scale * (*c.values[k])(t) : 0.0;  // once per step
  for (const auto& term : c.terms) F[term.dof] += term.coef[0] * v[0] + term.coef[1] * v[1] + term.coef[2] * v[2];
}

void ExternalForce::add_loads(double t, Eigen::VectorXd& F) const {
  F += constant_;
  for (const auto& c : time_conditions_) add_terms(c, t, 1, F);
  const auto& space = *m_.space;
  const double thick = m_.scene->thickness;
  for (const LoadCondition* load : position_loads_)
    for (const auto& piece : load->pieces) {
      const Vec2 n = outward_normal(piece);
      nmm::scatter_add(F, space.dofs(piece.element),
              nmm::segment_load(space, piece.element, piece.a, piece.b,
                                [&](const Vec2& x) { return traction_at(*load, t, x, n); }, thick));
    }
}

namespace {
Vec2 prescribed(const PenaltyCondition& p, double t, const Vec2& x) {
  return Vec2(p.ux ? (*p.ux)(t, x.x(), x.y()) : 0.0, p.uy ? (*p.uy)(t, x.x(), x.y()) : 0.0);
}
}  // namespace

void add_condition_pull(const Model& m, const PenaltyCondition& p, double t, Eigen::VectorXd& F) {
  if (!p.ux && !p.uy) return;
  const auto& space = *m.space;
  for (size_t i = 0; i < p.pieces.size(); ++i) {
    const auto& piece = p.pieces[i];
    auto u_bar = [&](const Vec2& x) { return prescribed(p, t, x); };
    nmm::scatter_add(F, space.dofs(piece.element),
                     nmm::segment_penalty_rhs(space, piece.element, piece.a, piece.b, p.stiffness[i], p.x, p.y, u_bar,
                                              m.scene->thickness));
  }
}

void ExternalForce::add_pull(double t, Eigen::VectorXd& F, double scale) const {
  for (const auto& c : pulls_) add_terms(c, t, scale, F);
  const auto& space = *m_.space;
  const double thick = m_.scene->thickness;
  for (const PenaltyCondition* p : position_penalties_)
    for (size_t i = 0; i < p->pieces.size(); ++i) {
      const auto& piece = p->pieces[i];
      auto u_bar = [&](const Vec2& x) { return Vec2(scale * prescribed(*p, t, x)); };
      nmm::scatter_add(F, space.dofs(piece.element),
              nmm::segment_penalty_rhs(space, piece.element, piece.a, piece.b, p->stiffness[i], p->x, p->y, u_bar,
                                       thick));
    }
}

double ExternalForce::pull_energy(double t) const {
  double e = 0;
  for (const auto& c : pulls_)
    for (int k = 0; k < 2; ++k)
      if (c.values[k]) {
        const double u = (*c.values[k])(t);
        e += 0.5 * c.spring_length[k] * u * u;
      }
  // Position-dependent values: 3-point Gauss along each piece, as the pull itself.
  static constexpr double kGaussX[3] = {-0.7745966692414834, 0, 0.7745966692414834};
  static constexpr double kGaussW[3] = {5.0 / 9, 8.0 / 9, 5.0 / 9};
  const double thick = m_.scene->thickness;
  for (const PenaltyCondition* p : position_penalties_)
    for (size_t i = 0; i < p->pieces.size(); ++i) {
      const auto& piece = p->pieces[i];
      const double half = 0.5 * (piece.b - piece.a).norm();
      for (int g = 0; g < 3; ++g) {
        const Vec2 x = 0.5 * (piece.a + piece.b) + 0.5 * kGaussX[g] * (piece.b - piece.a);
        const Vec2 u = prescribed(*p, t, x);
        const double u2 = (p->x ? u.x() * u.x() : 0.0) + (p->y ? u.y() * u.y() : 0.0);
        e += 0.5 * p->stiffness[i] * u2 * kGaussW[g] * half * thick;
      }
    }
  return e;
}

bool ExternalForce::follow_event(const std::vector<Id>& changed) {
  // Both ascending: a merge.
  auto a = elements_.begin();
  for (Id e : changed) {
    a = std::lower_bound(a, elements_.end(), e);
    if (a == elements_.end()) break;
    if (*a == e) return false;
  }
  const Eigen::Index old = constant_.size(), n = m_.n_dofs();
  if (n < old) return false;
  constant_.conservativeResize(n);
  constant_.tail(n - old).setZero();
  return true;
}

void ExternalForce::mark_time_dependent(std::vector<char>& mask) const {
  for (const auto* list : {&time_conditions_, &pulls_})
    for (const auto& c : *list)
      for (const auto& term : c.terms) mask[term.dof] = 1;
  for (const auto* load : position_loads_)
    for (const auto& piece : load->pieces)
      for (Id d : m_.space->dofs(piece.element)) mask[d] = 1;
  for (const auto* p : position_penalties_)
    for (const auto& piece : p->pieces)
      for (Id d : m_.space->dofs(piece.element)) mask[d] = 1;
}

}  // namespace nmmkit::coupling
