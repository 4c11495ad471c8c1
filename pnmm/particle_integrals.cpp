#include "pnmm/particle_integrals.hpp"

#include "geometry/polygon.hpp"

namespace nmmkit::pnmm {
namespace {

// w_k(x) = δ_k0 + ∇w_k · (x - origin(e)): about the triangle's node 0, as CoverSpace
// does, so that far from the global origin nothing cancels.
Eigen::Vector3d weights_at(const nmm::CoverSpace& space, Id e, const Vec2& x) {
  return Eigen::Vector3d::UnitX() + space.weight_gradients(e) * (x - space.origin(e));
}

}  // namespace

nmm::Matrix6d particle_stiffness(const nmm::CoverSpace& space, Id e, const std::vector<Id>& ids, const Particles& particles,
                                 const std::vector<Eigen::Matrix3d>& D, double thickness) {
  // B is constant over the element: Σ_p Bᵀ D_p B A_p = Bᵀ (Σ_p D_p A_p) B.
  Eigen::Matrix3d DA = Eigen::Matrix3d::Zero();
  for (Id p : ids) DA += D[p] * particles.area[p];
  const nmm::Matrix36d& B = space.B(e);
  const nmm::Matrix6d K = B.transpose() * (DA * B) * thickness;
  return (K + K.transpose()) / 2;
}

nmm::Vector6d particle_body_force(const nmm::CoverSpace& space, Id e, const std::vector<Id>& ids, const Particles& particles,
                                  const std::vector<Vec2>& b, double thickness) {
  nmm::Vector6d f = nmm::Vector6d::Zero();
  for (Id p : ids) {
    const Eigen::Vector3d w = weights_at(space, e, particles.centroid[p]);
    for (int k = 0; k < 3; ++k) f.segment<2>(2 * k) += (w[k] * particles.area[p]) * b[p];
  }
  return thickness * f;
}

nmm::Vector6d particle_body_force(const nmm::CoverSpace& space, Id e, const std::vector<Id>& ids, const Particles& particles,
                                  const Vec2& b, double thickness) {
  Eigen::Vector3d W = Eigen::Vector3d::Zero();
  for (Id p : ids)
    W += weights_at(space, e, particles.centroid[p]) * particles.area[p];
  nmm::Vector6d f;
  for (int k = 0; k < 3; ++k) f.segment<2>(2 * k) = thickness * W[k] * b;
  return f;
}

nmm::Vector6d particle_initial_stress_force(const nmm::CoverSpace& space, Id e,
                                            const std::vector<Id>& ids, const Particles& particles,
                                            const std::vector<Eigen::Vector3d>& sigma0,
                                            double thickness) {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (Id p : ids) s += sigma0[p] * particles.area[p];
  return -thickness * (space.B(e).transpose() * s);
}

nmm::Vector6d particle_lumped_mass(const nmm::CoverSpace& space, Id e, const std::vector<Id>& ids, const Particles& particles,
                                   const std::vector<double>& rho, double thickness) {
  Eigen::Vector3d W = Eigen::Vector3d::Zero();
  for (Id p : ids)
    W += weights_at(space, e, particles.centroid[p]) * (rho[p] * particles.area[p]);
  nmm::Vector6d m;
  for (int k = 0; k < 3; ++k) m[2 * k] = m[2 * k + 1] = thickness * W[k];
  return m;
}

nmm::Matrix6d particle_consistent_mass(const nmm::CoverSpace& space, Id e, const std::vector<Id>& ids,
                                       const Particles& particles, const std::vector<double>& rho,
                                       double thickness) {
  // M_kl = t Σ_p ρ_p ∫_{T_p} w_k w_l dA, each particle triangle integrated exactly. With
  // r = x − origin(e) and w_k = δ_k0 + g_k·r:
  //   ∫ w_k w_l = δ_k0 δ_l0 A + δ_k0 g_l·∫r + δ_l0 g_k·∫r + g_kᵀ (∫ r rᵀ) g_l.
  const nmm::Matrix32d& g = space.weight_gradients(e);
  const Vec2& o = space.origin(e);
  Eigen::Matrix3d W = Eigen::Matrix3d::Zero();
  Polygon tri(3);
  for (Id p : ids) {
    for (int k = 0; k < 3; ++k) tri[k] = particles.vertices[particles.nodes[p][k]] - o;
    const geometry::Moments m = geometry::moments(tri);
    const Vec2 first(m.x, m.y);
    Eigen::Matrix2d second;
    second << m.xx, m.xy, m.xy, m.yy;
    Eigen::Matrix3d w = g * second * g.transpose();
    const Eigen::Vector3d gr = g * first;
    w.row(0) += gr.transpose();
    w.col(0) += gr;
    w(0, 0) += m.area;
    W += rho[p] * w;
  }
  nmm::Matrix6d M = nmm::Matrix6d::Zero();
  for (int k = 0; k < 3; ++k)
    for (int l = 0; l < 3; ++l) M(2 * k, 2 * l) = M(2 * k + 1, 2 * l + 1) = thickness * W(k, l);
  return M;
}

std::vector<Id> element_particle_range(const Particles& particles, Id e) {
  std::vector<Id> ids;
  for (Id p = particles.begin(e); p < particles.end(e); ++p) ids.push_back(p);
  return ids;
}

}  // namespace nmmkit::pnmm
