// Static scaling: the graded Kirsch model (examples/kirsch) at three sizes, each phase
// timed in the same run: mesh, cut, cover space, assemble, analyse, factorise, solve.
// Target (issue 2): cut + assemble at most half of the CHOLMOD factorisation at the
// largest size; the last column prints that ratio.
//
//   build/release/bench/static_scaling            # three sizes up to ~500k dofs
//   build/release/bench/static_scaling --small    # a quick run (CI smoke test)
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "common/clock.hpp"
#include "coupling/model.hpp"
#include "coupling/stepper.hpp"
#include "io/deck.hpp"

namespace {

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

}  // namespace

int main(int argc, char** argv) {
  using namespace nmmkit;
  const bool small = argc > 1 && std::strcmp(argv[1], "--small") == 0;
  // Cover size away from the wall; the wall gets half of it.
  const std::vector<double> sizes = small ? std::vector<double>{0.6, 0.4} : std::vector<double>{0.14, 0.075, 0.042};
  const std::string deck = std::string(NMMKIT_SOURCE_DIR) + "/examples/kirsch/deck.lua";

  std::printf("%9s %9s %8s %8s %8s %9s %8s %9s %8s %9s %10s\n", "dofs", "cut_tri", "mesh_s", "cut_s", "cover_s",
              "assemb_s", "analy_s", "factor_s", "solve_s", "peak_MiB", "(cut+asm)/f");
  for (double size : sizes) {
    const coupling::Scene scene =
        io::load_deck(deck, {{"size", std::to_string(size)}, {"h", std::to_string(size / 2)}}, {});
    auto model = coupling::build_model(scene, {});
    coupling::Stepper stepper(*model, {});
    const auto t0 = std::chrono::steady_clock::now();
    stepper.static_stage();
    (void)seconds_since(t0);
    const auto& s = stepper.solver_stats();
    const auto& t = model->times;
    std::printf("%9d %9d %8.3f %8.3f %8.3f %9.3f %8.3f %9.3f %8.3f %9.0f %10.2f\n", model->n_dofs(),
                model->cut.n_cut_triangles, t.mesh, t.cut, t.cover_space, stepper.assemble_seconds(), s.analyse_s,
                s.factorize_s, s.solve_s, peak_rss_mib(), (t.cut + stepper.assemble_seconds()) / s.factorize_s);
    std::fflush(stdout);
  }
  return 0;
}
