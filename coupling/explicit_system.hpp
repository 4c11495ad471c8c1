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
#include <Eigen/Sparse>
#include <optional>
#include <vector>

#include "coupling/model.hpp"
#include "coupling/step_settings.hpp"
#include "coupling/system_matrices.hpp"
#include "nmm/linear_solver.hpp"

namespace nmmkit::coupling {

class ExplicitSystem {
 public:
  explicit ExplicitSystem(nmm::SolverParams solver = {}) : params_(solver) {}

  /// Makes A* for the lumped mass (kg per dof) and the settings unless it is made for
  /// them already (returns false then: the current one, or one of the last kCached
  /// made for this mass and pattern). Needs sys's Kpen.
  bool setup(const Model& m, const SystemMatrices& sys, const Eigen::VectorXd& mass, const StepSettings& settings);
  /// a = A*⁻¹ r (diagonal, plus the small boundary system); no allocation.
  void solve(const Eigen::VectorXd& r, Eigen::VectorXd& a);
  /// The pattern or the mass changed: each A* is checked again at its next setup (and
  /// keeps its factor where its boundary system is the same).
  void invalidate() {
    for (auto& e : cache_) e.stale = true;
    current_ = -1;
    mass_changed_ = true;
  }

  /// Summed over every A* made.
  nmm::SolverStats stats() const;
  /// The dofs of the boundary system.
  size_t n_coupled() const { return current_ < 0 ? 0 : cache_[current_].coupled.size(); }

 private:
  // A step size's A*: a subcycled stage comes back to a few of them (the coarse step, the
  // fine one, and the steps cut short where a link fails: j h_f for j < m), so each one
  // is factorised once, not at every switch (the default tunnel's burst: 986 times).
  static constexpr size_t kCached = 16;
  struct Entry {
    StepSettings key;
    nmm::LinearSolver solver;
    Eigen::SparseMatrix<double> B;  // the boundary system factorised
    bool stale = false;             // made before the last invalidate()
    std::vector<Id> coupled;
    // B's triplets as made, in the order made: an event that leaves them equal (the
    // usual case: fracture is far from the boundaries) keeps B without summing them.
    std::vector<Eigen::Triplet<double>> triplets;
    Eigen::VectorXd inv_diag;  // with Rayleigh α only (else inv_mass_)
    long used = 0;
  };
  nmm::SolverParams params_;
  std::vector<Entry> cache_;
  long current_ = -1, clock_ = 0;
  nmm::SolverStats retired_;  // of the entries dropped
  Eigen::VectorXd inv_mass_;  // 1 / m of the mass the cache is made for
  std::vector<Id> local_;     // setup's scratch, all −1 between calls
  bool mass_changed_ = true;
  Eigen::VectorXd xb_;
};

}  // namespace nmmkit::coupling
