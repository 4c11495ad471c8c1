#include "coupling/explicit_system.hpp"

#include "nmm/boundary_integrals.hpp"

namespace nmmkit::coupling {

bool ExplicitSystem::setup(const Model& m, const SystemMatrices& sys, const Eigen::VectorXd& mass,
                           const StepSettings& key) {
  if (key_ && *key_ == key) return false;
  const double dt = key.dt, alpha = key.alpha, beta_r = key.beta_r;
  const Id n = m.n_dofs();
  inv_diag_ = ((1 + alpha * dt / 2) * mass).cwiseInverse();
  std::vector<Eigen::Triplet<double>> trip;
  const double ck = dt * dt + dt / 2 * beta_r;  // springs at the predicted d_{n+2}, β K at v_{n+1}
  for (Eigen::Index j = 0; j < sys.Kpen.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(sys.Kpen, j); it; ++it)
      trip.emplace_back(static_cast<int>(it.row()), static_cast<int>(it.col()), ck * it.value());
  add_dashpot_triplets(m, dt / 2, trip);
  std::vector<Id> local(n, -1);
  coupled_.clear();
  for (const auto& t : trip)
    for (Id d : {static_cast<Id>(t.row()), static_cast<Id>(t.col())})
      if (local[d] < 0) {
        local[d] = static_cast<Id>(coupled_.size());
        coupled_.push_back(d);
      }
  for (auto& t : trip) t = Eigen::Triplet<double>(local[t.row()], local[t.col()], t.value());
  for (size_t l = 0; l < coupled_.size(); ++l) {
    const Id d = coupled_[l];
    trip.emplace_back(static_cast<int>(l), static_cast<int>(l), (1 + alpha * dt / 2) * mass[d]);
  }
  xb_.setZero(static_cast<Eigen::Index>(coupled_.size()));
  if (!coupled_.empty()) {
    const auto nb = static_cast<Eigen::Index>(coupled_.size());
    Eigen::SparseMatrix<double> B(nb, nb);
    B.setFromTriplets(trip.begin(), trip.end());
    B.makeCompressed();
    solver_.factorize(B);
  }
  key_ = key;
  return true;
}

void ExplicitSystem::solve(const Eigen::VectorXd& r, Eigen::VectorXd& a) {
  a.array() = r.array() * inv_diag_.array();
  if (coupled_.empty()) return;
  for (size_t l = 0; l < coupled_.size(); ++l) xb_[static_cast<Eigen::Index>(l)] = r[coupled_[l]];
  solver_.solve_in_place(xb_);
  for (size_t l = 0; l < coupled_.size(); ++l) a[coupled_[l]] = xb_[static_cast<Eigen::Index>(l)];
}

}  // namespace nmmkit::coupling
