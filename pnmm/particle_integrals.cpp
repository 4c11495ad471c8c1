#include "pnmm/particle_integrals.hpp"

namespace nmmkit::pnmm {
namespace {

// w_k(x) = δ_k0 + ∇w_k · (x - origin(e)): about the triangle's node 0, as CoverSpace
// does, so that far from the global origin nothing cancels.
Eigen::Vector3d weights_at(const nmm::CoverSpace& space, Id e, const Vec2& x) {
  return Eigen::Vector3d::UnitX() + space.weight_gradients(e) * (x - space.origin(e));
}

}  // namespace

nmm::Matrix6d particle_stiffness(const nmm::CoverSpace& space, Id e, const Particles& particles,
                                 const std::vector<Eigen::Matrix3d>& D, double thickness) {
  // B is constant over the element: Σ_p Bᵀ D_p B A_p = Bᵀ (Σ_p D_p A_p) B.
  Eigen::Matrix3d DA = Eigen::Matrix3d::Zero();
  for (Id p = particles.begin(e); p < particles.end(e); ++p) DA += D[p] * particles.area[p];
  const nmm::Matrix36d& B = space.B(e);
  const nmm::Matrix6d K = B.transpose() * (DA * B) * thickness;
  return (K + K.transpose()) / 2;
}

nmm::Vector6d particle_body_force(const nmm::CoverSpace& space, Id e, const Particles& particles,
                                  const std::vector<Vec2>& b, double thickness) {
  nmm::Vector6d f = nmm::Vector6d::Zero();
  for (Id p = particles.begin(e); p < particles.end(e); ++p) {
    const Eigen::Vector3d w = weights_at(space, e, particles.centroid[p]);
    for (int k = 0; k < 3; ++k) f.segment<2>(2 * k) += (w[k] * particles.area[p]) * b[p];
  }
  return thickness * f;
}

nmm::Vector6d particle_body_force(const nmm::CoverSpace& space, Id e, const Particles& particles,
                                  const Vec2& b, double thickness) {
  Eigen::Vector3d W = Eigen::Vector3d::Zero();
  for (Id p = particles.begin(e); p < particles.end(e); ++p)
    W += weights_at(space, e, particles.centroid[p]) * particles.area[p];
  nmm::Vector6d f;
  for (int k = 0; k < 3; ++k) f.segment<2>(2 * k) = thickness * W[k] * b;
  return f;
}

nmm::Vector6d particle_initial_stress_force(const nmm::CoverSpace& space, Id e,
                                            const Particles& particles,
                                            const std::vector<Eigen::Vector3d>& sigma0,
                                            double thickness) {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (Id p = particles.begin(e); p < particles.end(e); ++p) s += sigma0[p] * particles.area[p];
  return -thickness * (space.B(e).transpose() * s);
}

nmm::Vector6d particle_lumped_mass(const nmm::CoverSpace& space, Id e, const Particles& particles,
                                   const std::vector<double>& rho, double thickness) {
  Eigen::Vector3d W = Eigen::Vector3d::Zero();
  for (Id p = particles.begin(e); p < particles.end(e); ++p)
    W += weights_at(space, e, particles.centroid[p]) * (rho[p] * particles.area[p]);
  nmm::Vector6d m;
  for (int k = 0; k < 3; ++k) m[2 * k] = m[2 * k + 1] = thickness * W[k];
  return m;
}

}  // namespace nmmkit::pnmm
