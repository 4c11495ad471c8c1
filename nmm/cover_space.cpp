#include "nmm/cover_space.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace nmmkit::nmm {

namespace {

/// Moments about o from moments about o_local = 0 shifted by o (parallel-axis theorem):
/// ∫x = ∫x' + o_x A, ∫x² = ∫x'² + 2 o_x ∫x' + o_x² A, ∫xy = ∫x'y' + o_x ∫y' + o_y ∫x' + o_x o_y A.
geometry::Moments shift(const geometry::Moments& m, const Vec2& o) {
  geometry::Moments g;
  g.area = m.area;
  g.x = m.x + o.x() * m.area;
  g.y = m.y + o.y() * m.area;
  g.xx = m.xx + 2 * o.x() * m.x + o.x() * o.x() * m.area;
  g.xy = m.xy + o.x() * m.y + o.y() * m.x + o.x() * o.y() * m.area;
  g.yy = m.yy + 2 * o.y() * m.y + o.y() * o.y() * m.area;
  return g;
}

}  // namespace

CoverSpace::CoverSpace(const geometry::CutResult& cut)
    : n_covers_(static_cast<Id>(cut.covers.size())) {
  const auto& mesh = cut.mesh;
  // Room for fracture (PNMM elements split): a first split then does not copy the
  // whole array (measured 100-150 ms at 1M particles in bench/pnmm_step).
  elements_.reserve(cut.elements.size() + cut.elements.size() / 4 + 16);
  elements_.resize(cut.elements.size());
  Polygon shifted;  // scratch ring in local coordinates, reused for every atom
  for (std::size_t e = 0; e < cut.elements.size(); ++e) {
    const geometry::ManifoldElement& me = cut.elements[e];
    Element& el = elements_[e];
    const std::string where = "CoverSpace: element " + std::to_string(e);
    if (me.triangle < 0 || me.triangle >= static_cast<Id>(mesh.triangles.size()))
      throw std::invalid_argument(where + " refers to a missing triangle");
    el.triangle = me.triangle;
    el.covers = me.covers;
    for (Id c : el.covers)
      if (c < 0 || c >= n_covers_)
        throw std::invalid_argument(where + " refers to cover " + std::to_string(c) +
                                    " of " + std::to_string(n_covers_));

    const auto& tri = mesh.triangles[me.triangle];
    const Vec2 p[3] = {mesh.nodes[tri[0]], mesh.nodes[tri[1]], mesh.nodes[tri[2]]};
    // Node 0, not the centroid: a rounded centroid would make w(origin) = 1/3 only to
    // about |x| · 1e-16 / h, which far from the global origin is visible in the mass.
    el.origin = p[0];
    // Twice the signed area; coordinates relative to p0 to limit cancellation.
    const Vec2 e1 = p[1] - p[0], e2 = p[2] - p[0];
    const double two_area = e1.x() * e2.y() - e1.y() * e2.x();
    if (!(two_area > 0))
      throw std::invalid_argument(where + ": triangle " + std::to_string(me.triangle) +
                                  " is degenerate or clockwise");
    // P1 weight k is the area of the sub-triangle opposite node k over the area, so
    // ∇w_k = (y_{k+1} - y_{k+2}, x_{k+2} - x_{k+1}) / 2A.
    for (int k = 0; k < 3; ++k) {
      const Vec2& a = p[(k + 1) % 3];
      const Vec2& b = p[(k + 2) % 3];
      el.grad(k, 0) = (a.y() - b.y()) / two_area;
      el.grad(k, 1) = (b.x() - a.x()) / two_area;
    }
    // εxx = Σ ∂w_k/∂x u_k, εyy = Σ ∂w_k/∂y v_k, γxy = Σ (∂w_k/∂y u_k + ∂w_k/∂x v_k).
    el.B.setZero();
    for (int k = 0; k < 3; ++k) {
      el.B(0, 2 * k) = el.grad(k, 0);
      el.B(1, 2 * k + 1) = el.grad(k, 1);
      el.B(2, 2 * k) = el.grad(k, 1);
      el.B(2, 2 * k + 1) = el.grad(k, 0);
    }
    el.size = std::sqrt(two_area);  // sqrt(2 · area)

    for (Id a : me.atoms) {
      if (a < 0 || a >= static_cast<Id>(cut.atoms.size()) ||
          cut.atoms[a].triangle != me.triangle)
        throw std::invalid_argument(where + ": atom " + std::to_string(a) +
                                    " is missing or lies in another triangle");
      const Polygon& ring = cut.atoms[a].ring;
      shifted.resize(ring.size());
      for (std::size_t i = 0; i < ring.size(); ++i) shifted[i] = ring[i] - el.origin;
      el.local += geometry::moments(shifted);
    }
    el.global = shift(el.local, el.origin);
  }
}

Id CoverSpace::add_element(Id parent, const std::array<Id, 3>& covers, const geometry::Moments& local) {
  Element el = elements_.at(static_cast<std::size_t>(parent));
  el.covers = covers;
  el.local = local;
  el.global = shift(local, el.origin);
  elements_.push_back(el);
  return static_cast<Id>(elements_.size()) - 1;
}

void CoverSpace::set_covers(Id e, const std::array<Id, 3>& covers) {
  for (Id c : covers)
    if (c < 0 || c >= n_covers_) throw std::invalid_argument("CoverSpace::set_covers: cover out of range");
  elements_.at(static_cast<std::size_t>(e)).covers = covers;
}

void CoverSpace::set_local_moments(Id e, const geometry::Moments& local) {
  Element& el = elements_.at(static_cast<std::size_t>(e));
  el.local = local;
  el.global = shift(local, el.origin);
}

std::array<double, 3> CoverSpace::weights(Id e, const Vec2& x) const {
  const Element& el = elements_[e];
  const Vec2 r = x - el.origin;
  const Eigen::Vector3d w = Eigen::Vector3d::UnitX() + el.grad * r;  // δ_k0 + ∇w_k · r
  return {w[0], w[1], w[2]};
}

Vec2 CoverSpace::displacement(Id e, const Vec2& x, const Eigen::VectorXd& d) const {
  const auto w = weights(e, x);
  const auto& c = elements_[e].covers;
  Vec2 u = Vec2::Zero();
  for (int k = 0; k < 3; ++k) u += w[k] * d.segment<2>(2 * c[k]);
  return u;
}

Eigen::Matrix<double, 6, 1> CoverSpace::gather(Id e, const Eigen::VectorXd& d) const {
  const auto& c = elements_[e].covers;
  Eigen::Matrix<double, 6, 1> de;
  for (int k = 0; k < 3; ++k) de.segment<2>(2 * k) = d.segment<2>(2 * c[k]);
  return de;
}

Eigen::Vector3d CoverSpace::strain(Id e, const Eigen::VectorXd& d) const {
  return elements_[e].B * gather(e, d);
}

}  // namespace nmmkit::nmm
