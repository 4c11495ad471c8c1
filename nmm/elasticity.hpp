#pragma once
// Linear isotropic elasticity in 2D.
#include <Eigen/Core>

namespace nmmkit::nmm {

enum class Plane { Strain, Stress };

/// D in σ = D ε, Voigt order (xx, yy, xy) with engineering shear strain γxy = 2εxy.
/// E in Pa; requires E > 0 and -1 < ν < 0.5 (checked by the caller).
Eigen::Matrix3d elasticity_matrix(double E, double nu, Plane plane);

/// σzz from the in-plane stress: ν(σxx + σyy) in plane strain, 0 in plane stress.
double out_of_plane_stress(double sxx, double syy, double nu, Plane plane);

}  // namespace nmmkit::nmm
