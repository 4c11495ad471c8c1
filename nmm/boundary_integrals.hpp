#pragma once
// Boundary terms of order-0 NMM (docs/design.md "Boundaries and loads") on a straight segment
// a → b of element e's boundary (geometry::Segment: material on the left, so the outward
// normal is n = (dy, -dx)/L and the tangent s = (dx, dy)/L). Covers are not interpolatory,
// so fixities are penalty springs integrated along the boundary. All results act on the
// element's 6 local dofs (CoverSpace::dofs); thickness t in m. No function allocates.
#include <functional>

#include "nmm/element_integrals.hpp"

namespace nmmkit::nmm {

/// Position along the boundary → a vector (traction in Pa, or prescribed displacement in m).
using BoundaryField = std::function<Vec2(const Vec2& x)>;

/// f_{k,i} = t ∫ w_k τ_i(x) ds (N) for the traction τ (Pa). 3-point Gauss: exact for τ
/// up to degree 3 (the integrand w_k τ has degree ≤ 5).
Vector6d segment_load(const CoverSpace& space, Id e, const Vec2& a, const Vec2& b,
                      const BoundaryField& traction, double thickness);

/// K_{(j,i),(k,i)} = t ∫ k w_j w_k ds (N/m) for each fixed direction i; k in Pa/m (spring
/// stiffness per unit boundary area). Exact: for linear w along the segment,
/// ∫ w_j w_k ds = L/6 (2 w_j(a) w_k(a) + w_j(a) w_k(b) + w_j(b) w_k(a) + 2 w_j(b) w_k(b)).
Matrix6d segment_penalty(const CoverSpace& space, Id e, const Vec2& a, const Vec2& b,
                         double k, bool fix_x, bool fix_y, double thickness);

/// f_{k,i} = t ∫ k w_k ū_i(x) ds (N) for each fixed direction i: the right-hand side that
/// pulls the boundary to the prescribed displacement ū (m). 3-point Gauss.
Vector6d segment_penalty_rhs(const CoverSpace& space, Id e, const Vec2& a, const Vec2& b,
                             double k, bool fix_x, bool fix_y, const BoundaryField& u_bar,
                             double thickness);

/// Lysmer viscous (non-reflecting) boundary: C = t ∫ w_j w_k (c_n n nᵀ + c_s s sᵀ) ds
/// (N·s/m) with the impedances c_n = ρ c_p and c_s = ρ c_s in Pa·s/m. Exact.
Matrix6d segment_dashpot(const CoverSpace& space, Id e, const Vec2& a, const Vec2& b,
                         double normal_impedance, double shear_impedance, double thickness);

}  // namespace nmmkit::nmm
