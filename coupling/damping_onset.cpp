#include "coupling/damping_onset.hpp"

#include "common/parallel.hpp"
#include "pnmm/strength.hpp"

namespace nmmkit::coupling {

bool dampable(const Model& m, Id e) {
  const auto& waiting = m.pnmm.adaptive.zone;
  return m.element_method[e] == 1 || (e < static_cast<Id>(waiting.size()) && waiting[e] >= 0);
}

std::vector<Id> damping_onsets(Model& m, double trigger, std::vector<std::uint8_t>& scratch) {
  PnmmState& z = m.pnmm;
  std::vector<Id> now;
  const auto n = static_cast<Id>(z.damped.size());
  if (n == 0) return now;
  // Checked in parallel into one flag per element, collected in element order after.
  scratch.assign(static_cast<size_t>(n), 0);
  const auto& strength = z.element_strength;
#pragma omp parallel for schedule(static) if (n >= parallel_min())
  for (Id e = 0; e < n; ++e) {
    if (z.damped[e] || !dampable(m, e)) continue;
    // Elements of the build only: the split ones are on from their split.
    scratch[static_cast<size_t>(e)] =
        trigger <= 0 || (e < static_cast<Id>(strength.size()) &&
                         pnmm::may_fail(m.stress[e], Vec2(1, 0), strength[e], trigger));
  }
  for (Id e = 0; e < n; ++e)
    if (scratch[static_cast<size_t>(e)]) z.damped[e] = 1, now.push_back(e);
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
