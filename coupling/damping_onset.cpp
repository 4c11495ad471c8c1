#include "coupling/damping_onset.hpp"

#include "common/parallel.hpp"
#include "pnmm/strength.hpp"

namespace nmmkit::coupling {

bool dampable(const Model& m, Id e) {
  const auto& waiting = m.pnmm.adaptive.zone;
  return m.element_method[e] == 1 || (e < static_cast<Id>(waiting.size()) && waiting[e] >= 0);
}

std::vector<Id> DampingOnsets::check(Model& m, double trigger) {
  PnmmState& z = m.pnmm;
  std::vector<Id> now;
  const auto& strength = z.element_strength;
  if (!listed_) {
    candidates_.clear();
    for (Id e = 0; e < static_cast<Id>(z.damped.size()); ++e)
      if (!z.damped[e] && dampable(m, e) && (trigger <= 0 || e < static_cast<Id>(strength.size())))
        candidates_.push_back(e);
    listed_ = true;
  }
  // Checked in parallel into one flag per candidate, collected in element order after.
  const auto n = static_cast<Id>(candidates_.size());
  fires_.assign(static_cast<size_t>(n), 0);
  parallel_for(n, [&](Id i) {
    const Id e = candidates_[i];
    if (z.damped[e] || !dampable(m, e)) return;  // switched on since (a split, a fine region)
    // Elements of the build only: the split ones are on from their split.
    fires_[static_cast<size_t>(i)] = trigger <= 0 || pnmm::may_fail(m.stress[e], Vec2(1, 0), strength[e], trigger);
  });
  size_t kept = 0;
  for (Id i = 0; i < n; ++i) {
    const Id e = candidates_[i];
    if (fires_[static_cast<size_t>(i)]) z.damped[e] = 1, now.push_back(e);
    if (!z.damped[e]) candidates_[kept++] = e;  // a candidate stays dampable (it only converts)
  }
  candidates_.resize(kept);
  return now;
}

std::vector<Id> switch_on(Model& m, const std::vector<Id>& elements) {
  std::vector<Id> now;
  auto& damped = m.pnmm.damped;
  for (Id e : elements)
    if (e < static_cast<Id>(damped.size()) && !damped[e] && dampable(m, e)) damped[e] = 1, now.push_back(e);
  return now;
}

Id n_damped(const Model& m) {
  Id count = 0;
  for (Id e = 0; e < static_cast<Id>(m.pnmm.damped.size()); ++e) count += m.pnmm.damped[e] && dampable(m, e);
  return count;
}

}  // namespace nmmkit::coupling
