#pragma once
// Selections from the deck. An *area* range selects elements (by centroid); a
// *boundary* range selects boundary segments (by curve name, then by midpoint for any
// area factor it is intersected with). Ranges are immutable trees shared by pointer.
#include <functional>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "geometry/types.hpp"

namespace nmmkit::coupling {

class Range {
 public:
  enum class Kind { Area, Boundary };

  static Range all();
  static Range box(Vec2 min, Vec2 max);
  static Range circle(Vec2 center, double radius);
  static Range annulus(Vec2 center, double r_in, double r_out);
  static Range polygon(Polygon ring);
  static Range halfplane(Vec2 point, Vec2 normal);  // the side the normal points to
  static Range fn(std::function<bool(double x, double y)> f);
  static Range group(std::string name);
  static Range boundary(std::vector<std::string> names);

  /// Union (same kinds only), intersection (boundary if either is), difference (kind
  /// of the left operand). Throws std::invalid_argument for a mixed union.
  friend Range operator+(const Range& a, const Range& b);
  friend Range operator*(const Range& a, const Range& b);
  friend Range operator-(const Range& a, const Range& b);

  Kind kind() const;

  /// Group membership is resolved by the caller: `in_group(name)` answers whether the
  /// site belongs to the named group.
  using GroupTest = std::function<bool(const std::string& name)>;
  /// Area site: a point (element centroid, particle centroid).
  bool contains(const Vec2& p, const GroupTest& in_group = {}) const;
  /// Boundary site: a segment on the named curve with midpoint p.
  bool selects_segment(const std::string& curve, const Vec2& p,
                       const GroupTest& in_group = {}) const;

  /// A lower bound of the distance from p to the selected area (0 inside); used to
  /// grade cover sizes. Throws std::invalid_argument for ranges without one (fn, group).
  double distance(const Vec2& p) const;

  /// Names of all groups and boundaries this range mentions (for checking them).
  void collect_names(std::set<std::string>& groups, std::set<std::string>& boundaries) const;

  struct Node;

 private:
  std::shared_ptr<const Node> node_;
  explicit Range(std::shared_ptr<const Node> n) : node_(std::move(n)) {}
};

}  // namespace nmmkit::coupling
