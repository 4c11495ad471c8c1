// coupling::Range: selection rules and distances.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>

#include "coupling/range.hpp"

namespace nmmkit::coupling {
namespace {

TEST(Range, LeavesContainTheirPoints) {
  EXPECT_TRUE(Range::all().contains({1e9, -1e9}));
  const auto box = Range::box({0, 0}, {2, 1});
  EXPECT_TRUE(box.contains({1, 0.5}));
  EXPECT_TRUE(box.contains({2, 1}));  // closed
  EXPECT_FALSE(box.contains({2.1, 0.5}));
  const auto circle = Range::circle({1, 1}, 2);
  EXPECT_TRUE(circle.contains({2.9, 1}));
  EXPECT_FALSE(circle.contains({3.1, 1}));
  const auto ring = Range::annulus({0, 0}, 1, 2);
  EXPECT_FALSE(ring.contains({0.5, 0}));
  EXPECT_TRUE(ring.contains({0, 1.5}));
  EXPECT_FALSE(ring.contains({0, 2.5}));
  const auto tri = Range::polygon({{0, 0}, {4, 0}, {0, 4}});
  EXPECT_TRUE(tri.contains({1, 1}));
  EXPECT_FALSE(tri.contains({3, 3}));
  const auto half = Range::halfplane({0, 1}, {0, 5});
  EXPECT_TRUE(half.contains({7, 1.5}));
  EXPECT_FALSE(half.contains({7, 0.5}));
  const auto fn = Range::fn([](double x, double y) { return x > y; });
  EXPECT_TRUE(fn.contains({2, 1}));
  EXPECT_FALSE(fn.contains({1, 2}));
}

TEST(Range, BadLeavesThrow) {
  EXPECT_THROW(Range::box({0, 0}, {0, 1}), std::invalid_argument);
  EXPECT_THROW(Range::circle({0, 0}, 0), std::invalid_argument);
  EXPECT_THROW(Range::annulus({0, 0}, 2, 1), std::invalid_argument);
  EXPECT_THROW(Range::polygon({{0, 0}, {1, 1}}), std::invalid_argument);
  EXPECT_THROW(Range::halfplane({0, 0}, {0, 0}), std::invalid_argument);
  EXPECT_THROW(Range::boundary({}), std::invalid_argument);
}

TEST(Range, AlgebraOnAreas) {
  const auto a = Range::box({0, 0}, {2, 2});
  const auto b = Range::box({1, 1}, {3, 3});
  EXPECT_TRUE((a + b).contains({2.5, 2.5}));
  EXPECT_TRUE((a + b).contains({0.5, 0.5}));
  EXPECT_FALSE((a * b).contains({0.5, 0.5}));
  EXPECT_TRUE((a * b).contains({1.5, 1.5}));
  EXPECT_TRUE((a - b).contains({0.5, 0.5}));
  EXPECT_FALSE((a - b).contains({1.5, 1.5}));
  EXPECT_EQ((a - b).kind(), Range::Kind::Area);
}

TEST(Range, KindRules) {
  const auto area = Range::all();
  const auto edge = Range::boundary({"top"});
  EXPECT_THROW(area + edge, std::invalid_argument);
  EXPECT_EQ((edge + Range::boundary({"left"})).kind(), Range::Kind::Boundary);
  EXPECT_EQ((area * edge).kind(), Range::Kind::Boundary);
  EXPECT_EQ((edge * area).kind(), Range::Kind::Boundary);
  EXPECT_EQ((edge - area).kind(), Range::Kind::Boundary);
  EXPECT_EQ((area - edge).kind(), Range::Kind::Area);
}

TEST(Range, BoundarySelectsByCurveThenMidpoint) {
  const auto top = Range::boundary({"top", "left"});
  EXPECT_TRUE(top.selects_segment("top", {5, 10}));
  EXPECT_TRUE(top.selects_segment("left", {0, 5}));
  EXPECT_FALSE(top.selects_segment("bottom", {5, 0}));
  EXPECT_FALSE(top.contains({5, 10}));  // a boundary range holds no area
  const auto part = top * Range::box({0, 9}, {4, 11});
  EXPECT_TRUE(part.selects_segment("top", {3, 10}));
  EXPECT_FALSE(part.selects_segment("top", {5, 10}));
  const auto rest = top - Range::box({0, 9}, {4, 11});
  EXPECT_FALSE(rest.selects_segment("top", {3, 10}));
  EXPECT_TRUE(rest.selects_segment("top", {5, 10}));
  EXPECT_FALSE(Range::all().selects_segment("top", {5, 10}));  // an area selects no segments
}

TEST(Range, GroupsAskTheCaller) {
  const auto near = Range::group("near");
  EXPECT_TRUE(near.contains({0, 0}, [](const std::string& g) { return g == "near"; }));
  EXPECT_FALSE(near.contains({0, 0}, [](const std::string&) { return false; }));
  EXPECT_THROW(near.contains({0, 0}), std::invalid_argument);
}

TEST(Range, DistancesAreExact) {
  const Vec2 p(5, 4);
  EXPECT_DOUBLE_EQ(Range::all().distance(p), 0);
  EXPECT_DOUBLE_EQ(Range::box({0, 0}, {2, 1}).distance(p), std::hypot(3, 3));
  EXPECT_DOUBLE_EQ(Range::box({0, 0}, {2, 1}).distance({1, 0.5}), 0);
  EXPECT_DOUBLE_EQ(Range::circle({0, 0}, 1).distance({3, 4}), 4);
  EXPECT_DOUBLE_EQ(Range::annulus({0, 0}, 2, 3).distance({0.5, 0}), 1.5);
  EXPECT_DOUBLE_EQ(Range::annulus({0, 0}, 2, 3).distance({0, 2.5}), 0);
  EXPECT_DOUBLE_EQ(Range::annulus({0, 0}, 2, 3).distance({0, 7}), 4);
  EXPECT_DOUBLE_EQ(Range::polygon({{0, 0}, {4, 0}, {0, 4}}).distance({-3, 2}), 3);
  EXPECT_DOUBLE_EQ(Range::polygon({{0, 0}, {4, 0}, {0, 4}}).distance({3, 3}), std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(Range::halfplane({0, 1}, {0, 2}).distance({9, -2}), 3);
  EXPECT_DOUBLE_EQ(Range::halfplane({0, 1}, {0, 2}).distance({9, 2}), 0);
}

TEST(Range, DistancesOfCombinations) {
  const auto a = Range::circle({0, 0}, 1);
  const auto b = Range::circle({10, 0}, 1);
  EXPECT_DOUBLE_EQ((a + b).distance({8, 0}), 1);
  EXPECT_DOUBLE_EQ((a * b).distance({8, 0}), 7);
  EXPECT_DOUBLE_EQ((a - b).distance({8, 0}), 7);
  EXPECT_THROW(Range::fn([](double, double) { return true; }).distance({0, 0}),
               std::invalid_argument);
  EXPECT_THROW(Range::group("g").distance({0, 0}), std::invalid_argument);
  EXPECT_THROW((a + Range::group("g")).distance({0, 0}), std::invalid_argument);
}

TEST(Range, CollectsNames) {
  const auto r = (Range::group("a") - Range::group("b")) * Range::boundary({"top", "left"});
  std::set<std::string> groups, boundaries;
  r.collect_names(groups, boundaries);
  EXPECT_EQ(groups, (std::set<std::string>{"a", "b"}));
  EXPECT_EQ(boundaries, (std::set<std::string>{"left", "top"}));
}

}  // namespace
}  // namespace nmmkit::coupling
