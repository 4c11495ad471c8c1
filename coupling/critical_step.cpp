#include "coupling/critical_step.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <tuple>
#include <utility>
#include <vector>

#include "nmm/element_integrals.hpp"

namespace nmmkit::coupling {

std::vector<Eigen::Index> refresh_mass_powers(MassPowers& cache, const Eigen::VectorXd& m) {
  constexpr std::array<double, 5> kPowers{0.0, 0.25, 0.5, 0.75, 1.0};
  const Eigen::Index n = m.size(), old = cache.mass.size();
  if (old != n) {  // fracture adds dofs at the end: the others keep what they had
    cache.mass.conservativeResize(n);
    if (n > old) cache.mass.tail(n - old).setConstant(std::numeric_limits<double>::quiet_NaN());  // not yet
    cache.pow.conservativeResize(n, 5);
  }
  std::vector<Eigen::Index> changed;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (cache.mass[i] == m[i]) continue;  // NaN never equals
    cache.mass[i] = m[i];
    for (int p = 0; p < 5; ++p) cache.pow(i, p) = std::pow(m[i], -kPowers[p]);  // m_i^(−p)
    changed.push_back(i);
  }
  return changed;
}

FrequencyBound least_bound(const std::array<double, 5>& worst, const std::array<Id, 5>& worst_dof) {
  FrequencyBound best{-1, -1};
  for (int p = 0; p < 5; ++p)
    if (best.omega < 0 || std::sqrt(worst[p]) < best.omega) best = {std::sqrt(worst[p]), worst_dof[p]};
  return best;
}

FrequencyBound gershgorin_bound(const SystemMatrices& sys, const Eigen::VectorXd& k, const Eigen::VectorXd& m,
                                MassPowers* cache) {
  const int* outer = sys.A.outerIndexPtr();
  const int* inner = sys.A.innerIndexPtr();
  const Eigen::Index n = sys.A.cols();
  MassPowers local;
  MassPowers& mp = cache ? *cache : local;
  // The powers it refreshes are no longer those ElementRows::gershgorin's sums took.
  if (!refresh_mass_powers(mp, m).empty()) mp.drop_ratios();
  // The five scalings in one pass over the pattern; each sums its row in the same order
  // as a pass of its own would.
  std::array<double, 5> worst{};
  std::array<Id, 5> worst_dof{};
  const double* w = mp.pow.data();
  for (Eigen::Index j = 0; j < n; ++j) {  // column j = row j (symmetric)
    std::array<double, 5> s{};
    for (int q = outer[j]; q < outer[j + 1]; ++q) {
      const double a = std::abs(k[q]);
      const double* wi = w + 5 * static_cast<Eigen::Index>(inner[q]);
      for (int p = 0; p < 5; ++p) s[p] += a * wi[p];
    }
    for (int p = 0; p < 5; ++p) {
      const double r = s[p] / (m[j] * w[5 * j + p]);  // m_j^(p−1) = 1 / (m_j · m_j^(−p))
      if (r > worst[p]) worst[p] = r, worst_dof[p] = static_cast<Id>(j);
    }
  }
  return least_bound(worst, worst_dof);
}

Eigen::VectorXd row_sums(const SystemMatrices& sys, const Eigen::VectorXd& k) {
  const int* outer = sys.A.outerIndexPtr();
  const Eigen::Index n = sys.A.cols();
  Eigen::VectorXd r(n);
  for (Eigen::Index j = 0; j < n; ++j) {  // column j = row j (symmetric)
    double s = 0;
    for (int q = outer[j]; q < outer[j + 1]; ++q) s += std::abs(k[q]);
    r[j] = s;
  }
  return r;
}

void add_point_rows(Eigen::VectorXd& rows, const std::array<Id, 12>& dofs, const std::array<double, 3>& wa,
                    const std::array<double, 3>& wb, bool pair, double area, double kn, double ks, const Vec2& n) {
  const double l1n = std::abs(n.x()) + std::abs(n.y());  // ‖n‖₁ = ‖s‖₁
  const double dsum[2] = {kn * std::abs(n.x()) * l1n + ks * std::abs(n.y()) * l1n,
                          kn * std::abs(n.y()) * l1n + ks * std::abs(n.x()) * l1n};
  const double spread = pair ? 2.0 : 1.0;
  for (int k = 0; k < 3; ++k)
    for (int a = 0; a < 2; ++a) {
      rows[dofs[2 * k + a]] += area * wa[k] * dsum[a] * spread;
      if (pair) rows[dofs[6 + 2 * k + a]] += area * wb[k] * dsum[a] * spread;
    }
}

MassScaling scale_small_covers(const Eigen::VectorXd& mass, const Eigen::VectorXd& rows, double dt_target,
                               double max_added) {
  MassScaling out;
  out.mass = mass;
  if (!(max_added > 0) || !(dt_target > 0)) return out;
  const double total = mass.sum() / 2;  // each cover's mass is on its x and y dof
  // Only the dofs scaled at dt_target can be at a smaller step (ω_t² grows as dt falls);
  // the others add exact zeros, so the sums over these alone are the same bits.
  std::vector<Eigen::Index> candidates;
  {
    const double w2 = 4 / (dt_target * dt_target);
    for (Eigen::Index i = 0; i < mass.size(); ++i)
      if (rows[i] / w2 - mass[i] > 0) candidates.push_back(i);
  }
  auto added_for = [&](double dt) {
    const double w2 = 4 / (dt * dt);
    double added = 0;
    for (const Eigen::Index i : candidates) added += std::max(0.0, rows[i] / w2 - mass[i]);
    return added / 2 / total;
  };
  // The largest step ≤ dt_target whose scaling stays within max_added (bisection on the
  // step: the added mass grows with it).
  double dt = dt_target;
  if (added_for(dt) > max_added) {
    double lo = 0, hi = dt_target;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (added_for(mid) > max_added ? hi : lo) = mid;
    }
    dt = lo;
  }
  if (!(dt > 0)) return out;
  const double w2 = 4 / (dt * dt);
  for (Eigen::Index i = 0; i < mass.size(); ++i)
    if (rows[i] / w2 > mass[i]) {
      out.mass[i] = rows[i] / w2;
      ++out.scaled_dofs;
    }
  out.added = (out.mass.sum() - mass.sum()) / 2 / total;
  out.target_dt = dt;
  return out;
}

CriticalStep critical_step(const Model& m, const FrequencyBound& bound, double damping_beta) {
  const auto& space = *m.space;
  CriticalStep c;
  c.omega_max = bound.omega;
  // Rayleigh stiffness damping acts explicitly (at v_{n+½}): Δt = 2/ω (√(1+ξ²) − ξ).
  const double xi = damping_beta * c.omega_max / 2;
  c.dt = c.omega_max > 0 ? 2 / c.omega_max * (std::sqrt(1 + xi * xi) - xi) : 1e300;
  // The limiting element: of the elements on that dof, the one adding most to its row.
  double best = -1;
  const double thick = m.scene->thickness;
  for (Id e = 0; e < m.n_elements(); ++e) {
    const auto dofs = space.dofs(e);
    for (int l = 0; l < 6; ++l)
      if (dofs[l] == bound.dof) {
        const nmm::Matrix6d Ke = nmm::stiffness(space, e, m.element_D[e], thick);
        const double s = Ke.row(l).cwiseAbs().sum();
        if (s > best) best = s, c.element = e;
      }
  }
  if (c.element >= 0) c.centroid = m.element_centroid(c.element);
  std::tie(c.h_over_cp, c.h_over_cp_1) = mesh_step(m);
  return c;
}

namespace {

/// The CST rule h / c_p of element e's triangle (s), h its smallest altitude; nullopt
/// where the material has no wave speed.
std::optional<double> element_mesh_step(const Model& m, Id e) {
  const auto& mesh = m.cut.mesh;
  const auto& tri = mesh.triangles[m.space->triangle(e)];
  const Vec2 &p0 = mesh.nodes[tri[0]], &p1 = mesh.nodes[tri[1]], &p2 = mesh.nodes[tri[2]];
  const Vec2 a = p1 - p0, b = p2 - p0;
  const double area2 = std::abs(a.x() * b.y() - a.y() * b.x());
  const double longest = std::max({(p1 - p0).norm(), (p2 - p1).norm(), (p0 - p2).norm()});
  const double cp = p_wave_speed(*m.element_material[e], m.scene->plane);
  if (!(cp > 0)) return std::nullopt;
  return area2 / longest / cp;
}

}  // namespace

double MeshStepCache::percentile(const Model& m) {
  const Id ne = m.n_elements();
  if (ne < counted_) sorted_.clear(), counted_ = 0;  // another model
  const auto old = static_cast<std::ptrdiff_t>(sorted_.size());
  for (Id e = counted_; e < ne; ++e)
    if (const auto s = element_mesh_step(m, e)) sorted_.push_back(*s);
  counted_ = ne;
  std::sort(sorted_.begin() + old, sorted_.end());
  std::inplace_merge(sorted_.begin(), sorted_.begin() + old, sorted_.end());
  // nth_element's k-th smallest of mesh_step, k = n / 100: the same value.
  return sorted_.empty() ? 1e300 : sorted_[sorted_.size() / 100];
}

std::pair<double, double> mesh_step(const Model& m) {
  // For comparison: the usual CST rule h_min / c_p with h_min the smallest altitude.
  double h_min = 1e300;
  std::vector<double> steps;
  steps.reserve(static_cast<size_t>(m.n_elements()));
  for (Id e = 0; e < m.n_elements(); ++e)
    if (const auto s = element_mesh_step(m, e)) steps.push_back(*s), h_min = std::min(h_min, *s);
  double h_1 = h_min;
  if (!steps.empty()) {
    const auto k = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 100);
    std::nth_element(steps.begin(), k, steps.end());
    h_1 = *k;
  }
  return {h_min, h_1};
}

}  // namespace nmmkit::coupling
