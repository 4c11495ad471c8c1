#include "coupling/system_matrices.hpp"

#include <algorithm>

#include "common/clock.hpp"
#include "nmm/boundary_integrals.hpp"
#include "nmm/element_integrals.hpp"
#include "nmm/interface.hpp"
#include "pnmm/particle_integrals.hpp"

namespace nmmkit::coupling {
namespace {

/// The nonzero entries of a value array over the pattern of P, as a compact matrix.
Eigen::SparseMatrix<double> pruned(const Eigen::SparseMatrix<double>& P, const Eigen::VectorXd& values) {
  std::vector<Eigen::Triplet<double>> t;
  for (Eigen::Index j = 0; j < P.outerSize(); ++j)
    for (int p = P.outerIndexPtr()[j]; p < P.outerIndexPtr()[j + 1]; ++p)
      if (values[p] != 0) t.emplace_back(P.innerIndexPtr()[p], static_cast<int>(j), values[p]);
  Eigen::SparseMatrix<double> A(P.rows(), P.cols());
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  return A;
}

Eigen::Map<const Eigen::VectorXd> values_of(const nmm::SparseAssembler& K) {
  return {K.matrix().valuePtr(), static_cast<Eigen::Index>(K.matrix().nonZeros())};
}

}  // namespace

void add_dashpot_triplets(const Model& m, double scale, std::vector<Eigen::Triplet<double>>& out) {
  const double thick = m.scene->thickness;
  for (const auto& v : m.viscous)
    for (size_t i = 0; v.active && i < v.pieces.size(); ++i) {
      const auto& p = v.pieces[i];
      const nmm::Matrix6d C =
          nmm::segment_dashpot(*m.space, p.element, p.a, p.b, v.normal_impedance[i], v.shear_impedance[i], thick);
      const auto dofs = m.space->dofs(p.element);
      for (int c = 0; c < 6; ++c)
        for (int r = 0; r < 6; ++r)
          if (C(r, c) != 0) out.emplace_back(dofs[r], dofs[c], scale * C(r, c));
    }
}

void sparse_add(const Eigen::SparseMatrix<double>& A, const std::vector<Id>& columns, const Eigen::VectorXd& x,
                Eigen::VectorXd& y, double s) {
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  const double* v = A.valuePtr();
  for (const Id j : columns) {
    const double xj = s * x[j];
    for (int p = outer[j]; p < outer[j + 1]; ++p) y[inner[p]] += v[p] * xj;
  }
}

std::vector<Id> nonzero_columns(const Eigen::SparseMatrix<double>& A) {
  std::vector<Id> out;
  const int* outer = A.outerIndexPtr();
  for (Eigen::Index j = 0; j < A.outerSize(); ++j)
    if (outer[j] != outer[j + 1]) out.push_back(static_cast<Id>(j));
  return out;
}

void SystemMatrices::set_pattern(const Model& m, const std::vector<pnmm::ContactPoint>& contacts, bool interfaces) {
  const Id n = m.n_dofs();
  nmm::DofSets sets;
  sets.reserve(m.n_elements(), 6 * static_cast<size_t>(m.n_elements()));
  for (Id e = 0; e < m.n_elements(); ++e) sets.add(m.space->dofs(e));
  interface_slot = interfaces ? nmm::add_interface_dof_sets(*m.space, m.interfaces, sets) : -1;
  pair_slot = sets.count();
  for (const auto& c : contacts)
    if (c.element_b >= 0) sets.add(pnmm::contact_dofs(*m.space, c));
  K = nmm::SparseAssembler(n, sets);
  A = K.matrix();
  diagonal.resize(n);
  for (Id j = 0; j < n; ++j) {
    const int* first = A.innerIndexPtr() + A.outerIndexPtr()[j];
    const int* last = A.innerIndexPtr() + A.outerIndexPtr()[j + 1];
    diagonal[j] = static_cast<int>(std::lower_bound(first, last, j) - A.innerIndexPtr());
  }
  assembled = has_mcons = has_mlump = has_cdash = false;
  cdash_columns.clear();
  has_pattern = true;
}

void SystemMatrices::drop_pattern(const Model* keep_dashpots_of) {
  const bool keep = keep_dashpots_of && has_cdash && !has_pattern;
  if (keep) {
    const Id n = keep_dashpots_of->n_dofs();  // new covers: empty rows and columns
    Cdash.conservativeResize(n, n);
    Cdash.makeCompressed();
  }
  K = nmm::SparseAssembler();
  A = Eigen::SparseMatrix<double>();
  diagonal.clear();
  interface_slot = pair_slot = -1;
  for (Eigen::VectorXd* v : {&kel0, &kel, &kfull0, &kfull, &mcons, &cdash}) v->resize(0);
  assembled = has_mcons = has_mlump = false;
  has_cdash = keep;
  if (!keep) cdash_columns.clear();  // kept: new dofs add empty columns only
  has_pattern = false;
}

void SystemMatrices::assemble_stiffness(const Model& m, const InterfaceAssembly& add_interfaces) {
  const auto t0 = Clock::now();
  const double thick = m.scene->thickness;
  if (has_pattern) {
    K.zero();
    for (Id e = 0; e < m.n_elements(); ++e) K.add(e, nmm::stiffness(*m.space, e, m.element_D[e], thick));
    kel0 = values_of(K);
    add_interfaces(K);
    kel = values_of(K);
  }
  std::vector<Eigen::Triplet<double>> pen;
  for (const auto& p : m.penalties)
    for (size_t i = 0; p.active && i < p.pieces.size(); ++i) {
      const auto& piece = p.pieces[i];
      const nmm::Matrix6d Kp =
          nmm::segment_penalty(*m.space, piece.element, piece.a, piece.b, p.stiffness[i], p.x, p.y, thick);
      if (has_pattern) K.add(piece.element, Kp);
      const auto dofs = m.space->dofs(piece.element);
      for (int c = 0; c < 6; ++c)
        for (int r = 0; r < 6; ++r)
          if (Kp(r, c) != 0) pen.emplace_back(dofs[r], dofs[c], Kp(r, c));
    }
  if (has_pattern) {
    kfull = values_of(K);
    kfull0 = kfull - (kel - kel0);
  }
  Kpen.resize(m.n_dofs(), m.n_dofs());
  Kpen.setFromTriplets(pen.begin(), pen.end());
  Kpen.makeCompressed();
  kpen_columns = nonzero_columns(Kpen);
  assembled = true;
  assemble_s += seconds_since(t0);
}

void SystemMatrices::update_element_stiffness(const Model& m, Id e, const Eigen::Matrix3d& D_before) {
  if (!assembled || !has_pattern) return;
  const double thick = m.scene->thickness;
  const nmm::Matrix6d dK =
      nmm::stiffness(*m.space, e, m.element_D[e], thick) - nmm::stiffness(*m.space, e, D_before, thick);
  for (Eigen::VectorXd* v : {&kel0, &kel, &kfull, &kfull0}) K.add_to(v->data(), e, dK);
}

void SystemMatrices::refresh_interfaces(const InterfaceAssembly& add_interfaces) {
  const auto t0 = Clock::now();
  K.zero();
  add_interfaces(K);
  const auto kif = values_of(K);
  kel = kel0 + kif;
  kfull = kfull0 + kif;
  assemble_s += seconds_since(t0);
}

void SystemMatrices::ensure_consistent_mass(const Model& m) {
  if (has_mcons) return;
  if (!has_pattern) throw std::logic_error("SystemMatrices: the consistent mass needs the pattern");
  const auto t0 = Clock::now();
  const double thick = m.scene->thickness;
  K.zero();
  const auto& z = m.pnmm;
  for (Id e = 0; e < m.n_elements(); ++e) {
    if (m.element_method[e] == 1)  // particle sum (not exact: see particle_integrals.hpp)
      K.add(e, pnmm::particle_consistent_mass(*m.space, e, z.topology.element_particles[e], z.particles, z.rho, thick));
    else
      K.add(e, nmm::consistent_mass(*m.space, e, m.element_material[e]->rho, thick));
  }
  mcons = values_of(K);
  std::vector<Eigen::Triplet<double>> t;
  const auto& P = K.matrix();
  for (Eigen::Index j = 0; j < P.outerSize(); j += 2)
    for (int p = P.outerIndexPtr()[j]; p < P.outerIndexPtr()[j + 1]; ++p) {
      const int i = P.innerIndexPtr()[p];
      if (i % 2 == 0 && mcons[p] != 0) t.emplace_back(i / 2, static_cast<int>(j / 2), mcons[p]);
    }
  Mcover.resize(m.n_dofs() / 2, m.n_dofs() / 2);
  Mcover.setFromTriplets(t.begin(), t.end());
  Mcover.makeCompressed();
  has_mcons = true;
  assemble_s += seconds_since(t0);
}

void SystemMatrices::ensure_lumped_mass(const Model& m) {
  if (has_mlump) return;
  const double thick = m.scene->thickness;
  mlump = Eigen::VectorXd::Zero(m.n_dofs());
  const auto& z = m.pnmm;
  for (Id e = 0; e < m.n_elements(); ++e)
    nmm::scatter_add(mlump, m.space->dofs(e),
                     m.element_method[e] == 1 ? pnmm::particle_lumped_mass(*m.space, e, z.topology.element_particles[e],
                                                                           z.particles, z.rho, thick)
                                              : nmm::lumped_mass(*m.space, e, m.element_material[e]->rho, thick));
  has_mlump = true;
}

void SystemMatrices::ensure_dashpots(const Model& m) {
  if (has_cdash || std::none_of(m.viscous.begin(), m.viscous.end(), [](const auto& v) { return v.active; })) return;
  const auto t0 = Clock::now();
  const double thick = m.scene->thickness;
  if (!has_pattern) {
    // The same sums as through the pattern: each entry over the pieces in order (Eigen
    // sums duplicate triplets in their order); an entry that cancels to zero stays, and
    // adds nothing.
    std::vector<Eigen::Triplet<double>> t;
    add_dashpot_triplets(m, 1.0, t);
    Cdash.resize(m.n_dofs(), m.n_dofs());
    Cdash.setFromTriplets(t.begin(), t.end());
    Cdash.makeCompressed();
    cdash_columns = nonzero_columns(Cdash);
    has_cdash = true;
    assemble_s += seconds_since(t0);
    return;
  }
  K.zero();
  for (const auto& v : m.viscous)
    for (size_t i = 0; v.active && i < v.pieces.size(); ++i) {
      const auto& p = v.pieces[i];
      K.add(p.element,
            nmm::segment_dashpot(*m.space, p.element, p.a, p.b, v.normal_impedance[i], v.shear_impedance[i], thick));
    }
  cdash = values_of(K);
  Cdash = pruned(K.matrix(), cdash);
  cdash_columns = nonzero_columns(Cdash);
  has_cdash = true;
  assemble_s += seconds_since(t0);
}

void SystemMatrices::multiply_add(const Eigen::VectorXd& values, const Eigen::VectorXd& x, Eigen::VectorXd& y,
                                  double s) const {
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  const double* v = values.data();
  const Eigen::Index n = A.cols();
  for (Eigen::Index j = 0; j < n; ++j) {
    const double xj = s * x[j];
    if (xj == 0) continue;
    for (int p = outer[j]; p < outer[j + 1]; ++p) y[inner[p]] += v[p] * xj;
  }
}

void SystemMatrices::mass_times_add(bool lumped, const Eigen::VectorXd& x, Eigen::VectorXd& y, double s) const {
  if (lumped) {
    y.array() += s * mlump.array() * x.array();
    return;
  }
  const int* outer = Mcover.outerIndexPtr();
  const int* inner = Mcover.innerIndexPtr();
  const double* v = Mcover.valuePtr();
  for (Eigen::Index j = 0; j < Mcover.outerSize(); ++j) {
    const double xj = s * x[2 * j], yj = s * x[2 * j + 1];
    for (int p = outer[j]; p < outer[j + 1]; ++p) {
      y[2 * inner[p]] += v[p] * xj;
      y[2 * inner[p] + 1] += v[p] * yj;
    }
  }
}

double SystemMatrices::kinetic_energy(bool lumped, const Eigen::VectorXd& v) const {
  if (v.size() == 0 || v.isZero(0)) return 0;
  if (lumped || !has_mcons) {
    if (!has_mlump) return 0;
    return 0.5 * (mlump.array() * v.array().square()).sum();
  }
  const int* outer = Mcover.outerIndexPtr();
  const int* inner = Mcover.innerIndexPtr();
  const double* mv = Mcover.valuePtr();
  double e = 0;
  for (Eigen::Index j = 0; j < Mcover.outerSize(); ++j) {
    double sx = 0, sy = 0;
    for (int p = outer[j]; p < outer[j + 1]; ++p) sx += mv[p] * v[2 * inner[p]], sy += mv[p] * v[2 * inner[p] + 1];
    e += v[2 * j] * sx + v[2 * j + 1] * sy;
  }
  return 0.5 * e;
}

double SystemMatrices::spring_energy(const Eigen::VectorXd& d) const {
  if (!assembled) return 0;
  double e = 0;
  for (const Id j : kpen_columns)
    for (int p = Kpen.outerIndexPtr()[j]; p < Kpen.outerIndexPtr()[j + 1]; ++p)
      e += d[Kpen.innerIndexPtr()[p]] * Kpen.valuePtr()[p] * d[j];
  return 0.5 * e;
}

}  // namespace nmmkit::coupling
