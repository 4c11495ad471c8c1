#include "coupling/fine_region.hpp"

#include <algorithm>

namespace nmmkit::coupling {
namespace {

// A fine sub-step's cost per fine dof against a whole step's per dof: the active
// elements around F (the halo's too), scattered gathers, the link watch. At 2 the
// all-PNMM Brazilian disc subcycled with a fifth of its dofs fine and ran 12 % slower
// than one step for all; the tunnel's fine region is 2 % of its dofs.
constexpr double kFineCost = 4.0;
// Each subcycled step's own passes (this selection, the link watch's), per dof against
// a whole step's: the disc subcycled at 2 fine sub-steps per coarse one gained nothing.
constexpr double kSelectCost = 1.0;

}  // namespace

int FineRegion::select(const Model& m, const ElementForces& elements, const ContactSet& contacts,
                       std::vector<int>& dof_level, int fine, double dt_grid) {
  const Id n = m.n_dofs(), ne = m.n_elements();
  fine_.clear();
  if (fine == 0 || static_cast<Id>(coarse_only_.size()) != n) return fine;
  // The elements of the contact points and pieces, each once (a fragment's element
  // carries many points), found again only when the points or the model changed: a
  // pass over 46 000 points at each of the Brazilian disc's 33 000 steps cost 15 % of
  // its run.
  const RaisedKey key{contacts.version(), m.interfaces.size(), ne, n};
  if (!(key == raised_key_)) {
    raised_key_ = key;
    raised_.clear();
    std::vector<char> is_raised(static_cast<size_t>(ne), 0);
    auto raise = [&](Id e) {
      if (!is_raised[e]) is_raised[e] = 1, raised_.push_back(e);
    };
    for (const auto& c : contacts.points()) {
      raise(c.element_a);
      if (c.element_b >= 0) raise(c.element_b);
    }
    for (const auto& p : m.interfaces) raise(p.element_a), raise(p.element_b);
  }
  for (Id e : raised_)
    for (Id d : elements.dofs(e)) dof_level[d] = fine;
  // The cost of each coarse level k: 2^k (1 + s) n + (2^fine − 2^k) · c |F_k|, |F_k| the
  // dofs above k, c = kFineCost, s = kSelectCost; a coarse-only dof must not be above it.
  std::vector<long> count(static_cast<size_t>(fine) + 1, 0);
  int lowest = 0;
  for (Id i = 0; i < n; ++i) {
    ++count[dof_level[i]];
    if (coarse_only_[i]) lowest = std::max(lowest, dof_level[i]);
  }
  int coarse = fine;
  double best = static_cast<double>(1L << fine) * static_cast<double>(n);
  long above = 0;  // dofs above level k
  for (int k = fine - 1; k >= 0; --k) {
    above += count[k + 1];
    if (k < lowest) break;
    const double cost = static_cast<double>(1L << k) * (1 + kSelectCost) * static_cast<double>(n) +
                        kFineCost * static_cast<double>((1L << fine) - (1L << k)) * static_cast<double>(above);
    if (cost < best) best = cost, coarse = k;
  }
  if (coarse == fine) return fine;
  for (Id i = 0; i < n; ++i)
    if (dof_level[i] > coarse) fine_.push_back(i);

  // The active elements: every element on a fine dof (found through its force slots).
  // The marks of the last selection are cleared through its lists, not over the whole
  // model (those passes, at every step, were most of the selection's time).
  if (static_cast<Id>(is_active_.size()) != ne || static_cast<Id>(in_drift_.size()) != n) {
    is_active_.assign(static_cast<size_t>(ne), 0);
    damped_mark_.assign(static_cast<size_t>(ne), 0);
    in_drift_.assign(static_cast<size_t>(n), 0);
  } else {
    for (Id e : active_) is_active_[e] = 0;
    for (Id e : damped_active_) damped_mark_[e] = 0;
    for (Id d : drift_) in_drift_[d] = 0;
  }
  active_.clear();
  for (Id d : fine_)
    for (const int* q = elements.slots_begin(d); q != elements.slots_end(d); ++q) {
      const Id e = *q / 6;
      if (!is_active_[e]) is_active_[e] = 1, active_.push_back(e);
    }
  std::sort(active_.begin(), active_.end());
  damped_active_.clear();
  for (Id e : active_)
    if (elements.damped(e)) damped_active_.push_back(e), damped_mark_[e] = 1;
  drift_.clear();
  for (Id e : active_)
    for (Id d : elements.dofs(e))
      if (!in_drift_[d]) in_drift_[d] = 1, drift_.push_back(d);
  std::sort(drift_.begin(), drift_.end());
  halo_.clear();
  for (Id d : drift_) {
    if (dof_level[d] > coarse) continue;
    if (coarse_only_[d]) return fine_.clear(), fine;  // the halo's kick correction needs A* diagonal there
    halo_.push_back(d);
  }
  const double H = dt_grid / static_cast<double>(1L << coarse), h = dt_grid / static_cast<double>(1L << fine);
  set_steps(n, H, h);
  return coarse;
}

void FineRegion::set_steps(Id n, double H, double h) {
  // H off F, h on F. Where H is the last one's, only the last F and this F are written.
  if (step_.size() == n && step_off_fine_ == H) {
    for (Id d : stepped_fine_) step_[d] = H;
  } else {
    step_.setConstant(n, H);
    step_off_fine_ = H;
  }
  for (Id d : fine_) step_[d] = h;
  stepped_fine_ = fine_;
}

void FineRegion::set_coarse_step(double Hc) {
  const double h = fine_.empty() ? Hc : step_[fine_.front()];
  set_steps(step_.size(), Hc, h);
}

}  // namespace nmmkit::coupling
