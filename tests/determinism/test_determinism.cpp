// Determinism: a deck run twice, and run with 1 and with 2 threads, gives the same bits:
// every history value at every step and the final displacement. The step loops sum in a
// fixed order whatever the thread count (common/parallel.hpp), and CHOLMOD's BLAS runs on
// one thread (nmm/linear_solver.cpp). Three models: static (Kirsch), dynamic (the cavern
// wave, explicit and Newmark) and fragmenting (the PNMM bar pulled apart, explicit, with
// hundreds of broken links and contacts; tests/pnmm_fracture compares its threads too).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "../verification/pipeline.hpp"
#include "common/parallel.hpp"

namespace nmmkit::testing {
namespace {

struct Record {
  std::vector<double> values;  // every probe after every step (and static stage), in order
  Eigen::VectorXd displacement;
  long broken = 0;
};

Record record(const std::string& deck, const std::map<std::string, std::string>& params, int threads) {
  // Every loop parallel, however small the model: the thread count must not matter there.
  const long parallel_min_before = parallel_min();
  set_parallel_min(1);
  set_threads(threads);
  Record r;
  const Solved s = run_deck_stages(source_path(deck), params, true, [&](const Solved& run) {
    for (const auto& p : run.model->probes) r.values.push_back(run.stepper->probe(p));
  });
  set_threads(max_threads());
  set_parallel_min(parallel_min_before);
  r.displacement = s.model->displacement;
  if (!s.model->pnmm.empty())
    r.broken = s.model->pnmm.links.size() - s.model->pnmm.links.count(pnmm::LinkState::Intact);
  return r;
}

/// Bitwise equality (NaN-safe, and -0 differs from +0): what "the same bits" means.
bool same_bits(const double* a, const double* b, std::size_t n) { return std::memcmp(a, b, n * sizeof(double)) == 0; }

void expect_identical(const Record& a, const Record& b, const std::string& what) {
  ASSERT_EQ(a.values.size(), b.values.size()) << what;
  ASSERT_GT(a.values.size(), 0u) << what;
  EXPECT_TRUE(same_bits(a.values.data(), b.values.data(), a.values.size())) << what << ": histories differ";
  ASSERT_EQ(a.displacement.size(), b.displacement.size()) << what;
  EXPECT_TRUE(same_bits(a.displacement.data(), b.displacement.data(), static_cast<std::size_t>(a.displacement.size())))
      << what << ": final displacements differ";
  EXPECT_EQ(a.broken, b.broken) << what;
}

Record check(const std::string& deck, const std::map<std::string, std::string>& params, const std::string& what) {
  const Record one = record(deck, params, 1), two = record(deck, params, 2), again = record(deck, params, 2);
  std::printf("%s: %zu history values, %ld dofs, %ld broken links\n", what.c_str(), one.values.size(),
              static_cast<long>(one.displacement.size()), one.broken);
  expect_identical(one, two, what + ", 1 against 2 threads");
  expect_identical(two, again, what + ", run twice");
  return one;
}

TEST(Determinism, StaticKirsch) { check("examples/kirsch/deck.lua", {{"h", "0.1"}}, "static Kirsch"); }

TEST(Determinism, DynamicCavernExplicitAndNewmark) {
  check("examples/cavern_wave/deck.lua", {{"h", "1.5"}, {"time", "0.002"}, {"scheme", "explicit"}}, "cavern, explicit");
  check("examples/cavern_wave/deck.lua", {{"h", "1.5"}, {"time", "0.002"}}, "cavern, newmark");
}

TEST(Determinism, FragmentingPnmmBar) {
  const Record r = check("tests/pnmm_fracture/decks/bar.lua", {{"scheme", "explicit"}, {"rate", "2"}, {"T", "1e-4"}}, "fragmenting bar");
  EXPECT_GT(r.broken, 100);  // it does fragment
}

}  // namespace
}  // namespace nmmkit::testing
