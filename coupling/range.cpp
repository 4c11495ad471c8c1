#include "coupling/range.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "geometry/polygon.hpp"

namespace nmmkit::coupling {

// One node of an immutable range tree. A flat struct (rather than a class hierarchy)
// keeps every rule of the selection algebra in the three functions below.
struct Range::Node {
  enum class Op {
    All,
    Box,
    Circle,
    Annulus,
    Polygon,
    Halfplane,
    Fn,
    Group,
    Boundary,
    Union,
    Intersection,
    Difference
  };
  Op op = Op::All;
  Kind kind = Kind::Area;
  Vec2 a{0, 0}, b{0, 0};  // box: min, max; circle/annulus: center; halfplane: point, unit normal
  double r_in = 0, r_out = 0;
  Polygon ring;
  std::function<bool(double, double)> fn;
  std::vector<std::string> names;  // group: one name; boundary: curve names
  std::shared_ptr<const Node> left, right;
};

namespace {

using Node = Range::Node;
using Op = Node::Op;

std::shared_ptr<Node> leaf(Op op, Range::Kind kind = Range::Kind::Area) {
  auto n = std::make_shared<Node>();
  n->op = op;
  n->kind = kind;
  return n;
}

bool finite(const Vec2& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }

// A site is an element/particle centroid (curve == nullptr) or a boundary segment on
// `curve` with midpoint p. Area leaves test the point either way, so an area factor in
// an intersection restricts a boundary range by segment midpoint.
bool eval(const Node& n, const Vec2& p, const std::string* curve,
          const Range::GroupTest& in_group) {
  switch (n.op) {
    case Op::All:
      return true;
    case Op::Box:
      return p.x() >= n.a.x() && p.x() <= n.b.x() && p.y() >= n.a.y() && p.y() <= n.b.y();
    case Op::Circle:
      return (p - n.a).norm() <= n.r_out;
    case Op::Annulus: {
      const double r = (p - n.a).norm();
      return r >= n.r_in && r <= n.r_out;
    }
    case Op::Polygon:
      return geometry::contains(n.ring, p);
    case Op::Halfplane:
      return (p - n.a).dot(n.b) >= 0;
    case Op::Fn:
      return n.fn(p.x(), p.y());
    case Op::Group:
      if (!in_group)
        throw std::invalid_argument("range.group('" + n.names.front() +
                                    "') needs group membership to be evaluated");
      return in_group(n.names.front());
    case Op::Boundary:
      return curve && std::find(n.names.begin(), n.names.end(), *curve) != n.names.end();
    case Op::Union:
      return eval(*n.left, p, curve, in_group) || eval(*n.right, p, curve, in_group);
    case Op::Intersection:
      return eval(*n.left, p, curve, in_group) && eval(*n.right, p, curve, in_group);
    case Op::Difference:
      return eval(*n.left, p, curve, in_group) && !eval(*n.right, p, curve, in_group);
  }
  return false;
}

double distance_of(const Node& n, const Vec2& p) {
  switch (n.op) {
    case Op::All:
      return 0;
    case Op::Box: {
      const double dx = std::max({n.a.x() - p.x(), 0.0, p.x() - n.b.x()});
      const double dy = std::max({n.a.y() - p.y(), 0.0, p.y() - n.b.y()});
      return std::hypot(dx, dy);
    }
    case Op::Circle:
      return std::max(0.0, (p - n.a).norm() - n.r_out);
    case Op::Annulus: {
      const double r = (p - n.a).norm();
      return std::max({0.0, n.r_in - r, r - n.r_out});
    }
    case Op::Polygon: {
      if (geometry::contains(n.ring, p)) return 0;
      double d2 = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0, j = n.ring.size() - 1; i < n.ring.size(); j = i++)
        d2 = std::min(d2, geometry::distance2_to_segment(p, n.ring[j], n.ring[i]));
      return std::sqrt(d2);
    }
    case Op::Halfplane:
      return std::max(0.0, -(p - n.a).dot(n.b));
    // The union is as close as its closer part; the intersection lies inside both, so
    // it is at least as far as the farther one (a lower bound, as promised).
    case Op::Union:
      return std::min(distance_of(*n.left, p), distance_of(*n.right, p));
    case Op::Intersection:
      return std::max(distance_of(*n.left, p), distance_of(*n.right, p));
    case Op::Difference:
      return distance_of(*n.left, p);
    case Op::Fn:
      throw std::invalid_argument("a range.fn range has no distance");
    case Op::Group:
      throw std::invalid_argument("a range.group range has no distance");
    case Op::Boundary:
      throw std::invalid_argument("a boundary range has no distance");
  }
  return 0;
}

void collect(const Node& n, std::set<std::string>& groups, std::set<std::string>& boundaries) {
  if (n.op == Op::Group) groups.insert(n.names.begin(), n.names.end());
  if (n.op == Op::Boundary) boundaries.insert(n.names.begin(), n.names.end());
  if (n.left) collect(*n.left, groups, boundaries);
  if (n.right) collect(*n.right, groups, boundaries);
}

}  // namespace

Range Range::all() { return Range(leaf(Op::All)); }

Range Range::box(Vec2 min, Vec2 max) {
  if (!finite(min) || !finite(max) || !(min.x() < max.x()) || !(min.y() < max.y()))
    throw std::invalid_argument("a box needs min < max in both x and y");
  auto n = leaf(Op::Box);
  n->a = min;
  n->b = max;
  return Range(std::move(n));
}

Range Range::circle(Vec2 center, double radius) {
  if (!finite(center) || !(radius > 0) || !std::isfinite(radius))
    throw std::invalid_argument("a circle needs a radius > 0");
  auto n = leaf(Op::Circle);
  n->a = center;
  n->r_out = radius;
  return Range(std::move(n));
}

Range Range::annulus(Vec2 center, double r_in, double r_out) {
  if (!finite(center) || !(r_in >= 0) || !(r_in < r_out) || !std::isfinite(r_out))
    throw std::invalid_argument("an annulus needs radii 0 <= r_in < r_out");
  auto n = leaf(Op::Annulus);
  n->a = center;
  n->r_in = r_in;
  n->r_out = r_out;
  return Range(std::move(n));
}

Range Range::polygon(Polygon ring) {
  if (ring.size() < 3) throw std::invalid_argument("a polygon needs at least 3 points");
  if (!std::all_of(ring.begin(), ring.end(), finite))
    throw std::invalid_argument("a polygon needs finite coordinates");
  auto n = leaf(Op::Polygon);
  n->ring = std::move(ring);
  return Range(std::move(n));
}

Range Range::halfplane(Vec2 point, Vec2 normal) {
  const double len = normal.norm();
  if (!finite(point) || !(len > 0) || !std::isfinite(len))
    throw std::invalid_argument("a halfplane needs a non-zero normal");
  auto n = leaf(Op::Halfplane);
  n->a = point;
  n->b = normal / len;  // unit, so distance() is a true distance
  return Range(std::move(n));
}

Range Range::fn(std::function<bool(double x, double y)> f) {
  if (!f) throw std::invalid_argument("range.fn needs a function");
  auto n = leaf(Op::Fn);
  n->fn = std::move(f);
  return Range(std::move(n));
}

Range Range::group(std::string name) {
  auto n = leaf(Op::Group);
  n->names.push_back(std::move(name));
  return Range(std::move(n));
}

Range Range::boundary(std::vector<std::string> names) {
  if (names.empty()) throw std::invalid_argument("a boundary range needs at least one name");
  auto n = leaf(Op::Boundary, Kind::Boundary);
  n->names = std::move(names);
  return Range(std::move(n));
}

namespace {
std::shared_ptr<Node> combine(Op op, Range::Kind kind, std::shared_ptr<const Node> a,
                              std::shared_ptr<const Node> b) {
  auto n = leaf(op, kind);
  n->left = std::move(a);
  n->right = std::move(b);
  return n;
}
}  // namespace

Range operator+(const Range& a, const Range& b) {
  if (a.kind() != b.kind())
    throw std::invalid_argument(
        "cannot unite an area range with a boundary range (use * to restrict a boundary "
        "range to an area)");
  return Range(combine(Op::Union, a.kind(), a.node_, b.node_));
}

Range operator*(const Range& a, const Range& b) {
  const bool boundary = a.kind() == Range::Kind::Boundary || b.kind() == Range::Kind::Boundary;
  return Range(combine(Op::Intersection, boundary ? Range::Kind::Boundary : Range::Kind::Area,
                       a.node_, b.node_));
}

Range operator-(const Range& a, const Range& b) {
  return Range(combine(Op::Difference, a.kind(), a.node_, b.node_));
}

Range::Kind Range::kind() const { return node_->kind; }

bool Range::contains(const Vec2& p, const GroupTest& in_group) const {
  return kind() == Kind::Area && eval(*node_, p, nullptr, in_group);
}

bool Range::selects_segment(const std::string& curve, const Vec2& p,
                            const GroupTest& in_group) const {
  return kind() == Kind::Boundary && eval(*node_, p, &curve, in_group);
}

double Range::distance(const Vec2& p) const { return distance_of(*node_, p); }

void Range::collect_names(std::set<std::string>& groups, std::set<std::string>& boundaries) const {
  collect(*node_, groups, boundaries);
}

}  // namespace nmmkit::coupling
