// Dynamic step cost (issue 3), everything measured in the same run:
//
// 1. A linear elastic block at about 200k dofs (bench/decks/plate.lua, -D h=0.02): the
//    time of one Newmark step (right-hand side, solve with the stage's factor, update of
//    displacement, velocity, acceleration and the element stresses) against one bare
//    CHOLMOD solve with the same factor, interleaved in rounds (least of each over the
//    rounds). Target: step <= 1.5 x bare solve.
// 2. Explicit central difference against implicit Newmark on a small cavern model
//    (bench/decks/cavern.lua): wall time per simulated millisecond, the explicit scheme at
//    0.95 of its critical step, Newmark at 2e-5 s (100 steps over the 2 ms pulse), and
//    the peak vertical displacements of both at the monitoring points.
//
//   build/release/bench/dynamic_step            # the full sizes
//   build/release/bench/dynamic_step --small    # a quick run (smoke test)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "common/clock.hpp"
#include "coupling/model.hpp"
#include "coupling/stepper.hpp"
#include "io/deck.hpp"

namespace {

using namespace nmmkit;

std::string deck(const char* name) { return std::string(NMMKIT_SOURCE_DIR) + "/bench/decks/" + name; }

void newmark_step_vs_solve(double h, int rounds, int steps, const std::string& mass) {
  const coupling::Scene scene = io::load_deck(
      deck("plate.lua"), {{"h", std::to_string(h)}, {"time", std::to_string(steps * 1e-5)}, {"mass", mass}}, {});
  auto model = coupling::build_model(scene, {});
  coupling::Stepper stepper(*model, {});
  nmm::LinearSolver& solver = stepper.solver();
  // A fresh right-hand side for every bare solve (solving in place again and again would
  // shrink it to zeros, which reference BLAS skips), like the step's own.
  const Eigen::VectorXd rhs = Eigen::VectorXd::Random(model->n_dofs());
  Eigen::VectorXd b = rhs;
  // Rounds of `steps` Newmark steps (the same stage again: its factor is reused), each
  // followed by `steps` bare solves with that factor; the least time per step and per
  // solve over the rounds, so that a busy machine disturbs both alike.
  double step_ms = 1e300, bare_ms = 1e300, rhs_ms = 0, solve_ms = 0, upd_ms = 0;
  for (int round = 0; round < rounds; ++round) {
    const coupling::StageReport r = stepper.dynamic_stage(scene.stages.back());
    const double n = static_cast<double>(r.steps);
    const double loop = 1e3 * (r.rhs_s + r.solve_s + r.update_s + r.observe_s) / n;  // one whole step
    if (loop < step_ms) step_ms = loop, rhs_ms = 1e3 * r.rhs_s / n, solve_ms = 1e3 * r.solve_s / n,
                        upd_ms = 1e3 * r.update_s / n;
    double bare = 0;
    for (int i = 0; i < steps; ++i) {
      b = rhs;
      const auto t0 = std::chrono::steady_clock::now();
      solver.solve_in_place(b);
      bare += seconds_since(t0);
    }
    bare_ms = std::min(bare_ms, 1e3 * bare / steps);
  }
  std::printf("%9d %-10s %4dx%-3d %9.3f %10.3f %9.3f %8.3f %8.3f %8.3f %11.2f\n", model->n_dofs(), mass.c_str(),
              rounds, steps, stepper.solver_stats().factorize_s, bare_ms, step_ms, rhs_ms, solve_ms, upd_ms,
              step_ms / bare_ms);
  std::fflush(stdout);
}

struct CavernRun {
  std::string scheme;
  int dofs = 0;
  double dt = 0, dt_crit = 0, wall = 0, simulated = 0;
  long steps = 0;
  std::map<std::string, double> peak;
};

CavernRun cavern(const std::string& scheme, double h, double time, double dt) {
  coupling::Scene scene = io::load_deck(deck("cavern.lua"), {{"h", std::to_string(h)}, {"scheme", scheme}}, {});
  auto model = coupling::build_model(scene, {});
  coupling::Stepper stepper(*model, {});
  coupling::Stage stage = scene.stages.back();
  const double crit = stepper.critical_time_step().dt;
  stage.time = time;
  stage.dt = scheme == "explicit" ? 0.95 * crit : dt;
  CavernRun run;
  run.scheme = scheme == "explicit" ? "explicit" : "newmark " + stage.mass;
  run.dofs = model->n_dofs();
  run.dt_crit = crit;
  const auto t0 = std::chrono::steady_clock::now();
  const coupling::StageReport r = stepper.dynamic_stage(stage, [&](const coupling::StepInfo&) {
    for (const auto& p : model->probes) {
      double& v = run.peak[p.name];
      v = std::max(v, std::abs(stepper.probe(p)));
    }
  });
  run.wall = seconds_since(t0);
  run.dt = r.dt;
  run.steps = r.steps;
  run.simulated = time;
  return run;
}

}  // namespace

int main(int argc, char** argv) {
  const bool small = argc > 1 && std::strcmp(argv[1], "--small") == 0;

  std::printf("Newmark step vs bare CHOLMOD solve with the same factor (bench/decks/plate.lua)\n");
  std::printf("%9s %-10s %8s %9s %10s %9s %8s %8s %8s %11s\n", "dofs", "mass", "steps", "factor_s", "bare_ms",
              "step_ms", "rhs_ms", "solve_ms", "upd_ms", "step/solve");
  for (const std::string mass : {"consistent", "lumped"})
    newmark_step_vs_solve(small ? 0.08 : 0.02, small ? 2 : 5, small ? 10 : 20, mass);

  const double h = small ? 2.0 : 0.5, time = small ? 2e-3 : 10e-3;
  std::printf("\nExplicit vs implicit on the cavern (bench/decks/cavern.lua, %.3g ms simulated)\n", 1e3 * time);
  std::printf("%-20s %7s %10s %10s %7s %9s %13s %10s %10s %10s\n", "scheme", "dofs", "dt_s", "dt_crit_s", "steps",
              "wall_s", "wall_s_per_ms", "|uy_10|_m", "|uy_20|_m", "|uy_top|_m");
  std::vector<CavernRun> runs = {cavern("newmark", h, time, 2e-5), cavern("explicit", h, time, 0)};
  for (const auto& r : runs)
    std::printf("%-20s %7d %10.3g %10.3g %7ld %9.3f %13.4f %10.4g %10.4g %10.4g\n", r.scheme.c_str(), r.dofs, r.dt,
                r.dt_crit, r.steps, r.wall, r.wall / (1e3 * r.simulated), r.peak.at("uy_10"), r.peak.at("uy_20"),
                r.peak.at("uy_top"));
  std::printf("explicit / newmark wall time per simulated ms: %.3f\n",
              (runs[1].wall / runs[1].simulated) / (runs[0].wall / runs[0].simulated));
  return 0;
}
