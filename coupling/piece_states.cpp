#include "coupling/piece_states.hpp"

#include <cmath>
#include <limits>

#include "coupling/contact_set.hpp"
#include "coupling/critical_step.hpp"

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
    if (m.element_method[e] != 1) return element_mass(m, e);
    double sum = 0;
    for (Id p : m.pnmm.topology.element_particles[e]) sum += particle_mass(m, p);
    return sum;
  };
  const nmm::InterfaceLaw& law = m.interface_laws.at(piece.curve);
  const double k = std::max(law.kn, law.ks) * (piece.q - piece.p).norm() * thick;  // N/m
  return std::sqrt(k / std::min(mass(piece.element_a), mass(piece.element_b)));
}

nmm::InterfaceLaw PieceStates::law_of(const Model& m, size_t i) const {
  nmm::InterfaceLaw law = m.interface_laws[m.interfaces[i].curve];
  if (i < scale_.size()) law.kn *= scale_[i], law.ks *= scale_[i];
  // A broken link's crack softens from the link's (static) tensile strength.
  if (const Id l = i < m.interface_link.size() ? m.interface_link[i] : -1; l >= 0) {
    const pnmm::Strength& s = m.pnmm.link_strength[l];
    if (s.fracture_energy > 0 && s.tensile > 0) law.fracture_energy = s.fracture_energy, law.cohesive_tensile = s.tensile;
  }
  return law;
}

long PieceStates::cap_pnmm_cracks(const Model& m, const Eigen::VectorXd& mass, double omega2_cap) {
  scale_.clear();
  if (!(omega2_cap > 0)) return 0;
  Eigen::VectorXd rows = Eigen::VectorXd::Zero(mass.size());
  add_rows(m, rows);
  scale_.assign(m.interfaces.size(), 1.0);
  long capped = 0;
  for (size_t i = 0; i < m.interfaces.size(); ++i) {
    const auto& p = m.interfaces[i];
    if (m.element_method[p.element_a] != 1 || m.element_method[p.element_b] != 1) continue;
    scale_[i] = cap_factor(rows, mass, omega2_cap, nmm::interface_dofs(*m.space, p), 12);
    if (scale_[i] < 1) ++capped;
  }
  return capped;
}

void PieceStates::explicit_forces(const Model& m, const Eigen::VectorXd& d, const Eigen::VectorXd& v,
                                  double damping, Eigen::VectorXd& R, nmm::ExplicitTotals& totals) {
  const double thick = m.scene->thickness;
  for (size_t i = 0; i < m.interfaces.size(); ++i) {
    const auto& p = m.interfaces[i];
    const nmm::InterfaceLaw law = law_of(m, i);
    double dashpot = 0;  // Pa·s/m: 2 ζ sqrt(k m) / (t L) with k = kn t L
    if (damping > 0) {
      const double mass = std::min(element_mass(m, p.element_a), element_mass(m, p.element_b));
      dashpot = 2 * damping * std::sqrt(law.kn * mass / (thick * (p.q - p.p).norm()));
    }
    const nmm::Vector12d f = nmm::explicit_interface_force(*m.space, p, law, committed_[i], d, v, thick, dashpot, totals);
    const auto dofs = nmm::interface_dofs(*m.space, p);
    for (int k = 0; k < 12; ++k) R[dofs[k]] -= f[k];
  }
  trial_ = committed_;
}

void PieceStates::add_rows(const Model& m, Eigen::VectorXd& rows) const {
  const double thick = m.scene->thickness;
  for (size_t i = 0; i < m.interfaces.size(); ++i) {
    const auto& p = m.interfaces[i];
    const nmm::InterfaceLaw law = law_of(m, i);
    const nmm::InterfaceFrame fr = nmm::interface_frame(p);
    const auto dofs = nmm::interface_dofs(*m.space, p);
    // A crack with fracture energy has kn in the slip too (its cohesion's rise).
    const double ks = law.fracture_energy > 0 ? std::max(law.ks, law.kn) : law.ks;
    for (const Vec2& x : nmm::interface_gauss_points(p))
      add_point_rows(rows, dofs, m.space->weights(p.element_a, x), m.space->weights(p.element_b, x), true,
                     thick * fr.length / 2, law.kn, ks, fr.n);
  }
}

void PieceStates::save(ArchiveWriter& out) const {
  out.section("piece states");
  out.put(committed_);
  out.put(trial_);
  out.put(scale_);
}

void PieceStates::load(ArchiveReader& in) {
  in.section("piece states");
  in.get(committed_);
  in.get(trial_);
  in.get(scale_);
}

}  // namespace nmmkit::coupling
