// CellGrid (pnmm/cell_grid.hpp): exactly the pairs of an O(n²) search, in (i, j) order.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include "pnmm/cell_grid.hpp"

namespace nmmkit::pnmm {
namespace {

using Pairs = std::vector<std::pair<Id, Id>>;

Pairs brute_force(const std::vector<Vec2>& c, const std::vector<double>& r, double margin,
                  const std::function<bool(Id, Id)>& accept = {}) {
  Pairs out;
  const Id n = static_cast<Id>(c.size());
  for (Id i = 0; i < n; ++i)
    for (Id j = i + 1; j < n; ++j)
      if ((c[i] - c[j]).norm() < r[i] + r[j] + margin && (!accept || accept(i, j))) out.emplace_back(i, j);
  return out;
}

Pairs grid_pairs(const CellGrid& grid, const std::function<bool(Id, Id)>& accept = {}) {
  Pairs out;
  grid.for_each_pair(accept, [&](Id i, Id j) { out.emplace_back(i, j); });
  return out;
}

struct Discs {
  std::vector<Vec2> c;
  std::vector<double> r;
};

Discs random_discs(int n, double box, double r_max, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> x(0, box), rad(0, r_max);
  Discs d;
  for (int i = 0; i < n; ++i) {
    d.c.emplace_back(x(rng), x(rng));
    d.r.push_back(rad(rng));
  }
  return d;
}

TEST(CellGrid, FindsExactlyTheBruteForcePairsOn2000RandomDiscs) {
  const Discs d = random_discs(2000, 10.0, 0.12, 42);
  const double margin = 0.03;
  const CellGrid grid(d.c, d.r, margin);
  const Pairs expected = brute_force(d.c, d.r, margin);
  ASSERT_GT(expected.size(), 500u);  // a dense enough set to mean something
  EXPECT_EQ(grid_pairs(grid), expected);  // same pairs, same (i, j) order
  const double r_max = *std::max_element(d.r.begin(), d.r.end());
  EXPECT_GE(grid.cell_size(), 2 * r_max + margin);
  EXPECT_LE(grid.n_cells(), 4 * 2000 + 16);

  // accept filters after the distance test, and the order stays by i then j.
  auto odd_sum = [](Id i, Id j) { return (i + j) % 2 == 1; };
  EXPECT_EQ(grid_pairs(grid, odd_sum), brute_force(d.c, d.r, margin, odd_sum));
}

TEST(CellGrid, ClusteredAndLargeDiscs) {
  // Discs of very different sizes in a cluster plus a few far away.
  Discs d = random_discs(300, 1.0, 0.02, 7);
  for (int i = 0; i < 5; ++i) {
    d.c.emplace_back(0.2 * i, 0.5);
    d.r.push_back(0.4);
  }
  d.c.emplace_back(50, -30);
  d.r.push_back(0.01);
  const CellGrid grid(d.c, d.r, 0.0);
  EXPECT_EQ(grid_pairs(grid), brute_force(d.c, d.r, 0.0));
}

TEST(CellGrid, TinyDiscsFarApartKeepTheGridSmall) {
  // Reach 2e-9 over a 1e6 box would be 1e30 cells; the grid coarsens to O(n) cells.
  Discs d = random_discs(200, 1e6, 1e-9, 3);
  d.c.push_back(d.c[10] + Vec2(1e-9, 0));  // one close pair
  d.r.push_back(1e-9);
  const CellGrid grid(d.c, d.r, 0.0);
  EXPECT_LE(grid.n_cells(), 4 * 201 + 16);
  const Pairs pairs = grid_pairs(grid);
  EXPECT_EQ(pairs, brute_force(d.c, d.r, 0.0));
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0], std::make_pair(Id{10}, Id{200}));
}

TEST(CellGrid, EmptyCoincidentAndZeroReach) {
  const std::vector<Vec2> none;
  const std::vector<double> no_r;
  const CellGrid empty(none, no_r, 0.1);
  EXPECT_TRUE(grid_pairs(empty).empty());

  const std::vector<Vec2> same(4, Vec2(1, 2));
  const std::vector<double> zero(4, 0.0);
  // |c_i − c_j| = 0 is not < 0: no pair at zero reach; every pair with a margin.
  EXPECT_TRUE(grid_pairs(CellGrid(same, zero, 0.0)).empty());
  const CellGrid touching(same, zero, 1e-3);
  EXPECT_EQ(grid_pairs(touching), Pairs({{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}}));
  EXPECT_EQ(touching.n_cells(), 1);
}

TEST(CellGrid, RejectsBadInput) {
  const std::vector<Vec2> c{{0, 0}, {1, 0}};
  const std::vector<double> r{0.1, 0.1}, neg{0.1, -0.1}, nan{0.1, std::nan("")}, one{0.1};
  EXPECT_THROW(CellGrid(c, one, 0.0), std::invalid_argument);
  EXPECT_THROW(CellGrid(c, neg, 0.0), std::invalid_argument);
  EXPECT_THROW(CellGrid(c, nan, 0.0), std::invalid_argument);
  EXPECT_THROW(CellGrid(c, r, -1e-3), std::invalid_argument);
  const std::vector<Vec2> inf{{0, 0}, {INFINITY, 0}};
  EXPECT_THROW(CellGrid(inf, r, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace nmmkit::pnmm
