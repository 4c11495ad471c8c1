#include "coupling/explicit_system.hpp"

#include <algorithm>

#include "nmm/boundary_integrals.hpp"

namespace nmmkit::coupling {

namespace {

void add_stats(nmm::SolverStats& sum, const nmm::SolverStats& s) {
  sum.analyses += s.analyses;
  sum.factorizations += s.factorizations;
  sum.solves += s.solves;
  sum.analyse_s += s.analyse_s;
  sum.factorize_s += s.factorize_s;
  sum.solve_s += s.solve_s;
}

}  // namespace

nmm::SolverStats ExplicitSystem::stats() const {
  nmm::SolverStats sum = retired_;
  for (const auto& e : cache_) add_stats(sum, e.solver.stats());
  return sum;
}

bool ExplicitSystem::setup(const Model& m, const SystemMatrices& sys, const Eigen::VectorXd& mass,
                           const StepSettings& key) {
  const Id n = m.n_dofs();
  if (mass_changed_) inv_mass_ = mass.cwiseInverse(), mass_changed_ = false;
  long found = -1;
  for (size_t i = 0; i < cache_.size(); ++i)
    if (cache_[i].key == key) found = static_cast<long>(i);
  if (found >= 0 && !cache_[found].stale) {
    current_ = found;
    cache_[found].used = ++clock_;
    return false;
  }
  // The boundary system: springs at the predicted d_{n+2}, β K at v_{n+1}, dashpots at
  // v_{n+1}, and the mass of its dofs.
  const double dt = key.dt, alpha = key.alpha, beta_r = key.beta_r;
  std::vector<Eigen::Triplet<double>> trip;
  const double ck = dt * dt + dt / 2 * beta_r;
  for (const Id j : sys.kpen_columns)
    for (Eigen::SparseMatrix<double>::InnerIterator it(sys.Kpen, j); it; ++it)
      trip.emplace_back(static_cast<int>(it.row()), static_cast<int>(it.col()), ck * it.value());
  // The dashpots at v_{n+1}: C_dashpot as assembled (integrating the pieces again at
  // each check after a fracture event took 2.5 % of the default tunnel's run).
  if (sys.has_cdash) {
    for (const Id j : sys.cdash_columns)
      for (Eigen::SparseMatrix<double>::InnerIterator it(sys.Cdash, j); it; ++it)
        trip.emplace_back(static_cast<int>(it.row()), static_cast<int>(it.col()), dt / 2 * it.value());
  } else {
    add_dashpot_triplets(m, dt / 2, trip);
  }
  // local_[d]: d's place among the boundary system's dofs (−1 off it); kept at −1 between
  // calls, so a check costs the boundary, not the model (it is made again after every
  // fracture event).
  if (static_cast<Id>(local_.size()) < n) local_.resize(static_cast<size_t>(n), -1);
  std::vector<Id> coupled;
  for (const auto& t : trip)
    for (Id d : {static_cast<Id>(t.row()), static_cast<Id>(t.col())})
      if (local_[d] < 0) {
        local_[d] = static_cast<Id>(coupled.size());
        coupled.push_back(d);
      }
  for (auto& t : trip) t = Eigen::Triplet<double>(local_[t.row()], local_[t.col()], t.value());
  for (Id d : coupled) local_[d] = -1;
  for (size_t l = 0; l < coupled.size(); ++l) {
    const Id d = coupled[l];
    trip.emplace_back(static_cast<int>(l), static_cast<int>(l), (1 + alpha * dt / 2) * mass[d]);
  }
  const auto nb = static_cast<Eigen::Index>(coupled.size());
  auto same_triplets = [&](const Entry& e) {
    return e.coupled == coupled && e.triplets.size() == trip.size() &&
           std::equal(trip.begin(), trip.end(), e.triplets.begin(), [](const auto& a, const auto& b) {
             return a.row() == b.row() && a.col() == b.col() && a.value() == b.value();
           });
  };
  if (found >= 0 && same_triplets(cache_[found])) {
    // The same triplets sum to the same B: kept, with its factor (setFromTriplets at each
    // fracture event was 3 % of the default tunnel's dynamic stage).
    Entry& e = cache_[found];
    current_ = found;
    e.used = ++clock_;
    e.stale = false;
    if (alpha != 0) e.inv_diag = ((1 + alpha * dt / 2) * mass).cwiseInverse();
    return false;
  }
  Eigen::SparseMatrix<double> B(nb, nb);
  B.setFromTriplets(trip.begin(), trip.end());
  B.makeCompressed();
  // 1 / ((1 + α dt/2) m): without α one vector for every step size (an n-vector per
  // cached step would cost 16 n doubles).
  Entry* e = nullptr;
  bool same = false;
  if (found >= 0) {
    // A fracture event changed the mass or the pattern: the same boundary system (the
    // usual case: fracture is far from the boundaries) keeps its factor.
    e = &cache_[found];
    same = e->coupled == coupled && e->B.nonZeros() == B.nonZeros() &&
           std::equal(e->B.outerIndexPtr(), e->B.outerIndexPtr() + nb + 1, B.outerIndexPtr()) &&
           std::equal(e->B.innerIndexPtr(), e->B.innerIndexPtr() + B.nonZeros(), B.innerIndexPtr()) &&
           std::equal(e->B.valuePtr(), e->B.valuePtr() + B.nonZeros(), B.valuePtr());
    current_ = found;
  } else {
    if (cache_.size() >= kCached) {  // the least recently used goes
      auto lru = std::min_element(cache_.begin(), cache_.end(),
                                  [](const Entry& a, const Entry& b) { return a.used < b.used; });
      add_stats(retired_, lru->solver.stats());
      cache_.erase(lru);
    }
    e = &cache_.emplace_back();
    e->key = key;
    e->solver = nmm::LinearSolver(params_);
    current_ = static_cast<long>(cache_.size()) - 1;
  }
  e->used = ++clock_;
  e->stale = false;
  // 1 / ((1 + α dt/2) m): without α one vector for every step size (an n-vector per
  // cached step would cost 16 n doubles).
  if (alpha != 0) e->inv_diag = ((1 + alpha * dt / 2) * mass).cwiseInverse();
  e->triplets = trip;
  if (same) return false;
  e->coupled = std::move(coupled);
  e->B = std::move(B);
  if (nb > 0) e->solver.factorize(e->B);
  return true;
}

void ExplicitSystem::solve(const Eigen::VectorXd& r, Eigen::VectorXd& a) {
  Entry& en = cache_[current_];
  a.array() = r.array() * (en.key.alpha == 0 ? inv_mass_ : en.inv_diag).array();
  if (en.coupled.empty()) return;
  xb_.resize(static_cast<Eigen::Index>(en.coupled.size()));
  for (size_t l = 0; l < en.coupled.size(); ++l) xb_[static_cast<Eigen::Index>(l)] = r[en.coupled[l]];
  en.solver.solve_in_place(xb_);
  for (size_t l = 0; l < en.coupled.size(); ++l) a[en.coupled[l]] = xb_[static_cast<Eigen::Index>(l)];
}

}  // namespace nmmkit::coupling
