#pragma once
// Particle integration of PNMM elements (docs/design.md "Integration"): ∫ f dA over element e
// becomes Σ_p f(x_p) A_p over the element's particles p (centroid x_p, area A_p), with
// per-particle material. Same local dof order and units as nmm/element_integrals.hpp;
// thickness t in m. `ids` are the element's particles (after fracture an element holds
// a subset of its triangle's particles); per-particle arrays are indexed by particle id.
//
// The strain is constant over an order-0 element and the weights are affine, so the
// stiffness, body force, initial-stress force and lumped mass equal the exact NMM ones
// for homogeneous data (the one-point rule is exact for affine integrands).
//
// The consistent mass has a quadratic integrand w_k w_l, which the one-point rule does
// not integrate: it would give each particle a rank-one mass, and an element holding one
// or two particles (a small fragment after splitting) a singular one, so a free fragment
// would make K_eff singular (seen in a tension bar). Each particle triangle is therefore
// integrated exactly with its own density, Σ_p ρ_p ∫_{T_p} w_k w_l dA: the exact NMM
// mass for homogeneous density, positive definite for any split.
#include <Eigen/Core>
#include <vector>

#include "nmm/cover_space.hpp"
#include "nmm/element_integrals.hpp"
#include "pnmm/particles.hpp"

namespace nmmkit::pnmm {

/// K_e = Σ_p Bᵀ D_p B A_p t (N/m), D[p] in Pa for every particle p.
nmm::Matrix6d particle_stiffness(const nmm::CoverSpace& space, Id e, const std::vector<Id>& ids, const Particles& particles,
                                 const std::vector<Eigen::Matrix3d>& D, double thickness);

/// f_{k,i} = t Σ_p w_k(x_p) b_{p,i} A_p (N), body force b[p] in N/m³ for every particle.
nmm::Vector6d particle_body_force(const nmm::CoverSpace& space, Id e, const std::vector<Id>& ids, const Particles& particles,
                                  const std::vector<Vec2>& b, double thickness);

/// The same for one body force b (N/m³) over the whole element.
nmm::Vector6d particle_body_force(const nmm::CoverSpace& space, Id e, const std::vector<Id>& ids, const Particles& particles,
                                  const Vec2& b, double thickness);

/// f = -t Σ_p Bᵀ σ0_p A_p (N), initial stress sigma0[p] = (σxx, σyy, σxy) in Pa.
nmm::Vector6d particle_initial_stress_force(const nmm::CoverSpace& space, Id e,
                                            const std::vector<Id>& ids, const Particles& particles,
                                            const std::vector<Eigen::Vector3d>& sigma0,
                                            double thickness);

/// Row-sum lumped mass diagonal t Σ_p w_k(x_p) ρ_p A_p (kg) for both dofs of cover k.
nmm::Vector6d particle_lumped_mass(const nmm::CoverSpace& space, Id e, const std::vector<Id>& ids, const Particles& particles,
                                   const std::vector<double>& rho, double thickness);

/// M_kl = t Σ_p ρ_p ∫_{T_p} w_k w_l dA (kg) in both directions (local dof order).
nmm::Matrix6d particle_consistent_mass(const nmm::CoverSpace& space, Id e, const std::vector<Id>& ids,
                                       const Particles& particles, const std::vector<double>& rho,
                                       double thickness);

/// The particle ids [begin(e), end(e)) of a freshly made Particles set, as a list.
std::vector<Id> element_particle_range(const Particles& particles, Id e);

}  // namespace nmmkit::pnmm
