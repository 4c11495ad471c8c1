#pragma once
// The system of the explicit central-difference scheme (velocity form, lumped M):
//     A* a_{n+1} = R_{n+1} − C v_{n+½},
//     A* = M (1 + α Δt/2) + Δt/2 (C_dashpot + β K_pen) + Δt² K_pen.
// The boundary terms (penalty springs of bc.fix / bc.displacement, Lysmer dashpots, and
// the β K part of Rayleigh damping on the springs) are integrated implicitly: dashpots at
// v_{n+1}, springs at the displacement the step will reach, d_{n+2} = d_{n+1} + Δt v_{n+½}
// + Δt² a_{n+1} (the forward-increment form of Carpenter, Taylor & Katona 1991 for
// constraints; the stepper adds −Δt K_pen v_{n+½} and the pull toward ū(t + Δt) to R).
// For a stiff spring this drives d_{n+2} onto ū: its error decays by 1/(1 + kΔt²/m) per
// step, so the penalty (1e4 E/h) neither limits the step nor rings. (Evaluating the
// springs at d_{n+1} with Δt²/4 K in A*, the trapezoid's matrix, leaves them at
// ω Δt → 2, undamped: a bar pulled at its end rang there until links broke.)
// A* is diagonal except on the few dofs those terms couple, which form one small system
// factorised once per step size.
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "coupling/model.hpp"
#include "coupling/step_settings.hpp"
#include "coupling/system_matrices.hpp"
#include "nmm/linear_solver.hpp"

namespace nmmkit::coupling {

class ExplicitSystem {
 public:
  explicit ExplicitSystem(nmm::SolverParams solver = {}) : solver_(solver) {}

  /// Makes A* for the lumped mass (kg per dof) and the settings unless it is made for
  /// them already (returns false then). Needs sys's Kpen.
  bool setup(const Model& m, const SystemMatrices& sys, const Eigen::VectorXd& mass, const StepSettings& settings);
  /// a = A*⁻¹ r (diagonal, plus the small boundary system); no allocation.
  void solve(const Eigen::VectorXd& r, Eigen::VectorXd& a);
  /// Forget A* (the pattern or the mass changed).
  void invalidate() { key_.reset(); }

  const nmm::SolverStats& stats() const { return solver_.stats(); }
  /// The dofs of the boundary system.
  size_t n_coupled() const { return coupled_.size(); }

 private:
  nmm::LinearSolver solver_;
  std::optional<StepSettings> key_;
  std::vector<Id> coupled_;
  Eigen::VectorXd inv_diag_, xb_;
};

}  // namespace nmmkit::coupling
