#pragma once
// The links a subcycled step (coupling/fine_region.hpp) watches at the fine rate.
//
// With one step for all, links are checked after every sub-step. A subcycled step
// checks the whole model at its end, which for the coarse part is the rate of a run at
// that step; but the fine region is where cracks run and fragments ring, and there a
// link checked only every H = m h breaks late, overloaded: the default tunnel broke
// 10 % more links with its checks at the grid steps alone, with or without subcycling.
// So the links with a particle in an active element are checked after each fine
// sub-step, on trial particle states (not committed: a coarse step that ends there
// updates every particle at once); when one would fail, the coarse step ends at that
// sub-step and the fracture is done there, as in a run with one step for all.
#include <Eigen/Core>
#include <vector>

#include "coupling/model.hpp"

namespace nmmkit::coupling {

class FineLinks {
 public:
  /// The intact links with a particle in one of `elements` (ascending element ids).
  void select(const Model& m, const std::vector<Id>& elements);
  /// Whether one of them fails at the total displacement d_total, the particles of the
  /// elements at their trial states after a sub-step dt (σ_p + D_p Δε, rate Δε / dt;
  /// the model's are not changed).
  bool any_fails(const Model& m, const Eigen::VectorXd& d_total, double dt);
  /// The trial states of the last any_fails become the particles' own.
  void commit(Model& m) const;
  size_t size() const { return links_.size(); }

 private:
  std::vector<Id> elements_, particles_, links_;
  std::vector<char> in_;                               // by particle: in one of elements_
  std::vector<Eigen::Vector3d> stress_, strain_, rate_;  // by particle: the trial states
};

}  // namespace nmmkit::coupling
