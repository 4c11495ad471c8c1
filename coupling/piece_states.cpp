#include "coupling/piece_states.hpp"

#include <cmath>
#include <limits>

#include "coupling/contact_set.hpp"

namespace nmmkit::coupling {

void PieceStates::resize(size_t n) {
  committed_.resize(n);
  trial_ = committed_;
}

void PieceStates::add_stiffness(const Model& m, const Eigen::VectorXd& d_total, Id interface_slot,
                                nmm::SparseAssembler& K) const {
  const double thick = m.scene->thickness;
  for (size_t i = 0; i < m.interfaces.size(); ++i) {
    const auto& p = m.interfaces[i];
    const nmm::InterfaceTangent t =
        nmm::interface_terms(*m.space, p, m.interface_laws[p.curve], trial_[i], d_total, thick);
    K.add(interface_slot + static_cast<Id>(i), t.stiffness);
  }
}

void PieceStates::add_forces(const Model& m, const Eigen::VectorXd& d_total, Eigen::VectorXd& R) const {
  const double thick = m.scene->thickness;
  for (size_t i = 0; i < m.interfaces.size(); ++i) {
    const auto& p = m.interfaces[i];
    const nmm::InterfaceTangent t =
        nmm::interface_terms(*m.space, p, m.interface_laws[p.curve], trial_[i], d_total, thick);
    const auto dofs = nmm::interface_dofs(*m.space, p);
    for (int k = 0; k < 12; ++k) R[dofs[k]] -= t.force[k];
  }
}

int PieceStates::update(const Model& m, size_t i, const Eigen::VectorXd& d_total, int* tractions) {
  const nmm::InterfacePiece& piece = m.interfaces[i];
  return nmm::update_state(*m.space, piece, m.interface_laws.at(piece.curve), committed_[i], d_total, trial_[i],
                           tractions);
}

double PieceStates::omega(const Model& m, size_t i) const {
  // Joints of NMM models are cut to the floor anyway (Newmark's step control).
  if (m.pnmm.empty()) return std::numeric_limits<double>::infinity();
  const nmm::InterfacePiece& piece = m.interfaces[i];
  const double thick = m.scene->thickness;
  auto mass = [&](Id e) {
    if (m.element_method[e] != 1) return m.element_material[e]->rho * m.space->area(e) * thick;
    double sum = 0;
    for (Id p : m.pnmm.topology.element_particles[e]) sum += particle_mass(m, p);
    return sum;
  };
  const nmm::InterfaceLaw& law = m.interface_laws.at(piece.curve);
  const double k = std::max(law.kn, law.ks) * (piece.q - piece.p).norm() * thick;  // N/m
  return std::sqrt(k / std::min(mass(piece.element_a), mass(piece.element_b)));
}

}  // namespace nmmkit::coupling
