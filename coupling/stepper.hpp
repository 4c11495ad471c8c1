#pragma once
// Runs the stages of a model. Incremental form (DESIGN.md "Time integration"): each
// solve finds the displacement increment from the out-of-balance force
//   R = F_ext(t) − ∫ Bᵀ σ dA·t + F_penalty(t) − K_penalty d + F_locked,
// so an initial stress, a previous stage's stress and reset displacements all chain.
#include <Eigen/Core>
#include <vector>

#include "coupling/model.hpp"
#include "nmm/linear_solver.hpp"
#include "nmm/sparse_assembler.hpp"

namespace nmmkit::coupling {

struct StageReport {
  Stage::Kind kind;
  double time = 0;                // model time at the end of the stage, s
  double residual_ratio = 0;      // ‖R‖ / ‖F_ext + F_penalty‖ after the stage
  double assemble_s = 0, stress_s = 0;
};

class Stepper {
 public:
  Stepper(Model& model, const Logger& log, nmm::SolverParams solver = {});

  /// Assembles and factorises the stiffness; throws std::runtime_error for a model with
  /// a rigid-body mode. Called by the first stage if not before.
  void prepare();
  StageReport static_stage();
  /// Keeps stresses; zeroes displacements, and keeps the fixity spring forces that
  /// held the old displacement so the state stays in equilibrium.
  void reset_displacement();

  const nmm::SolverStats& solver_stats() const { return solver_.stats(); }
  double assemble_seconds() const { return assemble_s_; }

  /// Whole-model and point quantities for history.add.
  double probe(const HistoryProbe& p) const;
  double strain_energy() const;  // ½ Σ εᵀ D ε A t over the displacement since the last reset, J

 private:
  Model& m_;
  Logger log_;
  nmm::SparseAssembler K_;
  nmm::LinearSolver solver_;
  bool factorized_ = false;
  double assemble_s_ = 0;

  void assemble_stiffness();
  Eigen::VectorXd out_of_balance(double t) const;
};

}  // namespace nmmkit::coupling
