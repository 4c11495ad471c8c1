#pragma once
// The external force vector F_ext(t) of a model, prepared once so that a step only
// evaluates each condition's values and adds precomputed vectors (docs/design.md
// "Performance principles"): gravity, load.body, bc.traction, bc.stress, bc.pressure and
// the penalty pull k ∫ w ū ds toward bc.displacement values.
//
// A condition whose values depend on time only (numbers, function(t), tables) is
// evaluated ONCE per call, not per element or Gauss point: its force is linear in its
// values, F = Σ_c v_c(t) G_c, with the unit vectors G_c integrated once here. A
// condition with a value of (t, x, y) is integrated per call by 3-point Gauss, as before.
#include <Eigen/Core>
#include <array>
#include <vector>

#include "coupling/model.hpp"

namespace nmmkit::coupling {

class ExternalForce {
 public:
  explicit ExternalForce(const Model& model);

  /// F += F_ext(t) (N): the loads and the penalty pull. Allocates nothing for time-only
  /// conditions.
  void add(double t, Eigen::VectorXd& F) const {
    add_loads(t, F);
    add_pull(t, F);
  }
  /// F += the loads at t (gravity, load.body, bc.traction, bc.stress, bc.pressure).
  void add_loads(double t, Eigen::VectorXd& F) const;
  /// F += scale · P(t), P = t ∫ k w ū ds: the penalty pull toward bc.displacement values.
  void add_pull(double t, Eigen::VectorXd& F, double scale = 1) const;
  /// ½ t ∫ k |ū(t)|² ds (J) over the fixed directions: with it the fixity springs store
  /// ½ (d − ū)ᵀ K (d − ū) = ½ dᵀ K d − dᵀ P(t) + pull_energy(t).
  double pull_energy(double t) const;
  /// Whether any bc.displacement pulls (a non-zero ū).
  bool has_pull() const { return !pulls_.empty() || !position_penalties_.empty(); }
  /// mask[d] = 1 for the dofs whose force may change with time: those of load.body, the
  /// boundary loads and the pulls (gravity, constant, is left out).
  void mark_time_dependent(std::vector<char>& mask) const;
  /// After a fracture or conversion event that changed the elements `changed` (ascending)
  /// and appended dofs: true, and the force kept for the model's new dofs (zero on them),
  /// when no condition integrates over a changed element; false when it must be made
  /// again. (Made again at every event, the far field's loads were 1.6 % of the default
  /// tunnel's dynamic stage.)
  bool follow_event(const std::vector<Id>& changed);

 private:
  /// F[dof] += Σ_c coef[c] v_c(t).
  struct Term {
    Id dof;
    std::array<double, 3> coef;
  };
  struct TimeCondition {
    std::array<const Value*, 3> values{nullptr, nullptr, nullptr};  // null: absent (0)
    std::vector<Term> terms;
    std::array<double, 2> spring_length{0, 0};  // pulls: t ∫ k ds (N/m) in x and in y
  };
  static void add_terms(const TimeCondition& c, double t, double scale, Eigen::VectorXd& F);
  const Model& m_;
  Eigen::VectorXd constant_;  // gravity (ρ g), N
  std::vector<TimeCondition> time_conditions_, pulls_;
  std::vector<const LoadCondition*> position_loads_;        // integrated per call
  std::vector<const PenaltyCondition*> position_penalties_;  // integrated per call
  std::vector<Id> elements_;  // every element a condition integrates over, ascending
};

/// F += P_p(t) = t ∫ k w ū ds of one bc.displacement (3-point Gauss along each piece): its
/// springs' pull toward ū (zero for bc.fix).
void add_condition_pull(const Model& m, const PenaltyCondition& p, double t, Eigen::VectorXd& F);

}  // namespace nmmkit::coupling
