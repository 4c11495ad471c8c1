#include "nmm/elasticity.hpp"

namespace nmmkit::nmm {

Eigen::Matrix3d elasticity_matrix(double E, double nu, Plane plane) {
  Eigen::Matrix3d D = Eigen::Matrix3d::Zero();
  if (plane == Plane::Strain) {
    // εzz = 0: D = E/((1+ν)(1-2ν)) [[1-ν, ν, 0], [ν, 1-ν, 0], [0, 0, (1-2ν)/2]].
    const double c = E / ((1 + nu) * (1 - 2 * nu));
    D(0, 0) = D(1, 1) = c * (1 - nu);
    D(0, 1) = D(1, 0) = c * nu;
    D(2, 2) = c * (1 - 2 * nu) / 2;
  } else {
    // σzz = 0: D = E/(1-ν²) [[1, ν, 0], [ν, 1, 0], [0, 0, (1-ν)/2]].
    const double c = E / (1 - nu * nu);
    D(0, 0) = D(1, 1) = c;
    D(0, 1) = D(1, 0) = c * nu;
    D(2, 2) = c * (1 - nu) / 2;
  }
  return D;  // (1-2ν)/2 · c = G in both cases: the shear modulus E/(2(1+ν))
}

double out_of_plane_stress(double sxx, double syy, double nu, Plane plane) {
  // Plane strain: εzz = (σzz - ν(σxx + σyy))/E = 0.
  return plane == Plane::Strain ? nu * (sxx + syy) : 0.0;
}

}  // namespace nmmkit::nmm
