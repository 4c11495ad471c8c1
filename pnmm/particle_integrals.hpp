#pragma once
// Particle integration of PNMM elements (DESIGN.md "Integration"): ∫ f dA over element e
// becomes Σ_p f(x_p) A_p over the element's particles p (centroid x_p, area A_p), with
// per-particle material. Same local dof order and units as nmm/element_integrals.hpp;
// thickness t in m. Per-particle arrays are indexed by particle id (Particles order).
//
// The strain is constant over an order-0 element and the weights are affine, so the
// stiffness, body force, initial-stress force and lumped mass equal the exact NMM ones
// for homogeneous data (the one-point rule is exact for affine integrands); the
// consistent mass (quadratic integrand) is not integrated here yet.
#include <Eigen/Core>
#include <vector>

#include "nmm/cover_space.hpp"
#include "nmm/element_integrals.hpp"
#include "pnmm/particles.hpp"

namespace nmmkit::pnmm {

/// K_e = Σ_p Bᵀ D_p B A_p t (N/m), D[p] in Pa for every particle p.
nmm::Matrix6d particle_stiffness(const nmm::CoverSpace& space, Id e, const Particles& particles,
                                 const std::vector<Eigen::Matrix3d>& D, double thickness);

/// f_{k,i} = t Σ_p w_k(x_p) b_{p,i} A_p (N), body force b[p] in N/m³ for every particle.
nmm::Vector6d particle_body_force(const nmm::CoverSpace& space, Id e, const Particles& particles,
                                  const std::vector<Vec2>& b, double thickness);

/// The same for one body force b (N/m³) over the whole element.
nmm::Vector6d particle_body_force(const nmm::CoverSpace& space, Id e, const Particles& particles,
                                  const Vec2& b, double thickness);

/// f = -t Σ_p Bᵀ σ0_p A_p (N), initial stress sigma0[p] = (σxx, σyy, σxy) in Pa.
nmm::Vector6d particle_initial_stress_force(const nmm::CoverSpace& space, Id e,
                                            const Particles& particles,
                                            const std::vector<Eigen::Vector3d>& sigma0,
                                            double thickness);

/// Row-sum lumped mass diagonal t Σ_p w_k(x_p) ρ_p A_p (kg) for both dofs of cover k.
nmm::Vector6d particle_lumped_mass(const nmm::CoverSpace& space, Id e, const Particles& particles,
                                   const std::vector<double>& rho, double thickness);

}  // namespace nmmkit::pnmm
