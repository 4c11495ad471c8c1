#pragma once
// The system of the explicit central-difference scheme (velocity form, lumped M):
//     A* a_{n+1} = R_{n+1} − C v_{n+½},
//     A* = M (1 + α Δt/2) + Δt/2 (C_dashpot + β K_pen) + Δt²/4 K_pen.
// The boundary terms (penalty springs of bc.fix / bc.displacement, Lysmer dashpots, and
// the β K part of Rayleigh damping on the springs) are integrated implicitly, as in an
// implicit-explicit partition (Hughes & Liu 1978): springs by the average acceleration
// rule (unconditionally stable), dashpots at v_{n+1}. A* is diagonal except on the few
// dofs those terms couple, which form one small system factorised once per step size.
// So the penalty (1e4 E/h) does not limit the time step; the elastic stiffness does.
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
