#pragma once
// Order-0 NMM cover space (docs/design.md "Integration"): over manifold element e with
// physical covers c_k = covers(e)[k] (k = 0..2, one per node of its mesh triangle),
//   u(x) = Σ_k w_k(x) d_{c_k},
// where w_k are the P1 weights of the triangle (a partition of unity) and d_c is the
// constant displacement of cover c (m). Cover c owns dofs 2c (x) and 2c+1 (y).
//
// Everything per element is precomputed by the constructor; the accessors are cheap and
// never allocate. The space does not keep a reference to the CutResult. PNMM fracture
// adds elements and covers (add_element, add_cover); nothing is ever removed.
#include <Eigen/Core>
#include <array>
#include <vector>

#include "geometry/cut.hpp"
#include "geometry/polygon.hpp"

namespace nmmkit::nmm {

using Matrix36d = Eigen::Matrix<double, 3, 6>;
using Matrix32d = Eigen::Matrix<double, 3, 2>;

class CoverSpace {
 public:
  /// Throws std::invalid_argument for a degenerate or clockwise triangle, a cover id out
  /// of range or an atom that lies in another triangle than its element.
  explicit CoverSpace(const geometry::CutResult& cut);

  Id n_covers() const { return n_covers_; }
  Id n_dofs() const { return 2 * n_covers_; }
  Id n_elements() const { return static_cast<Id>(elements_.size()); }

  const std::array<Id, 3>& covers(Id e) const { return elements_[e].covers; }
  /// Global dofs of the element in local order (x0, y0, x1, y1, x2, y2).
  std::array<Id, 6> dofs(Id e) const {  // inline: the per-element passes call it in their loops
    const auto& c = elements_[e].covers;
    return {2 * c[0], 2 * c[0] + 1, 2 * c[1], 2 * c[1] + 1, 2 * c[2], 2 * c[2] + 1};
  }
  Id triangle(Id e) const { return elements_[e].triangle; }

  /// P1 weights w_k(x) (dimensionless); they sum to one and are affine in x, so points
  /// outside the triangle give values outside [0, 1].
  std::array<double, 3> weights(Id e, const Vec2& x) const;
  /// ∇w_k in row k (1/m); constant over the element. Rows sum to zero.
  const Matrix32d& weight_gradients(Id e) const { return elements_[e].grad; }
  /// Strain (εxx, εyy, γxy) = B · d_e, d_e the element's 6 dofs; B in 1/m.
  const Matrix36d& B(Id e) const { return elements_[e].B; }

  /// Monomial moments about the global origin, summed over the element's atoms.
  const geometry::Moments& moments(Id e) const { return elements_[e].global; }
  /// The same moments about origin(e), the triangle's node 0, where w = (1, 0, 0)
  /// exactly: small numbers, so products of weights integrate without cancellation far
  /// from the global origin. w_k(x) = δ_k0 + ∇w_k · (x - origin(e)).
  const geometry::Moments& local_moments(Id e) const { return elements_[e].local; }
  const Vec2& origin(Id e) const { return elements_[e].origin; }
  /// Element area (m²): the summed area of its atoms.
  double area(Id e) const { return elements_[e].local.area; }

  /// u(x) (m) for the global dof vector d (size n_dofs()).
  Vec2 displacement(Id e, const Vec2& x, const Eigen::VectorXd& d) const;
  /// The element's 6 dofs gathered from d.
  Eigen::Matrix<double, 6, 1> gather(Id e, const Eigen::VectorXd& d) const;
  /// Constant strain (εxx, εyy, γxy) of the element for the dof vector d.
  Eigen::Vector3d strain(Id e, const Eigen::VectorXd& d) const;
  /// Local cover size h = sqrt(2 · triangle area) (m): the leg of an isosceles right
  /// triangle of the same area. The whole triangle, not the cut element.
  double size(Id e) const { return elements_[e].size; }

  // --- Fracture (PNMM): elements and covers split, so the space grows. ---------------
  /// A new cover id (its dofs are 2c, 2c + 1 at the end of the dof vector).
  Id add_cover() { return n_covers_++; }
  /// A new element on the same triangle as `parent` (same weights and B) with its own
  /// covers and the moments `local` of its part of the triangle, about origin(parent).
  /// Returns its id (appended).
  Id add_element(Id parent, const std::array<Id, 3>& covers, const geometry::Moments& local);
  /// Replaces the covers of element e (a cover split), and optionally its moments.
  void set_covers(Id e, const std::array<Id, 3>& covers);
  void set_local_moments(Id e, const geometry::Moments& local);

 private:
  struct Element {
    std::array<Id, 3> covers;
    Id triangle;
    Vec2 origin;  // triangle node 0 (m): a stored point, so w(origin) = (1, 0, 0) exactly
    Matrix32d grad;  // ∇w_k (1/m)
    Matrix36d B;
    geometry::Moments local, global;
    double size;
  };
  std::vector<Element> elements_;
  Id n_covers_ = 0;
};

/// F[dofs[i]] += f[i] for an element's six dofs: the transpose of CoverSpace::gather.
inline void scatter_add(Eigen::VectorXd& F, const std::array<Id, 6>& dofs, const Eigen::Matrix<double, 6, 1>& f) {
  for (int i = 0; i < 6; ++i) F[dofs[i]] += f[i];
}

}  // namespace nmmkit::nmm
