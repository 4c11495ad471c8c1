#pragma once
// The physical domain as the user describes it: one outer polygon, holes, joints.
// Every item carries the deck line it came from, so errors can name it.
#include <string>
#include <vector>

#include "geometry/types.hpp"

namespace nmmkit::geometry {

struct Hole {
  Polygon ring;  // any orientation on input; validate_domain makes it counter-clockwise
  std::string name;
  int line = 0;
};

struct Joint {
  std::vector<Vec2> polyline;  // open polyline, at least two points
  std::string name;
  std::string material;  // empty: a traction-free crack
  int line = 0;
};

struct DomainSpec {
  Polygon outer;                        // validate_domain makes it counter-clockwise
  std::vector<std::string> edge_names;  // edge i runs outer[i] -> outer[i+1]; "" = unnamed
  int line = 0;
  std::vector<Hole> holes;
  std::vector<Joint> joints;
};

/// A curve every boundary or joint segment refers to: outer edges 0..n-1 (named as
/// edge_names, or "edge<i>"), then holes, then joints.
enum class CurveKind { OuterEdge, Hole, Joint };
struct Curve {
  CurveKind kind;
  std::string name;
  int index;  // edge, hole or joint index in DomainSpec
};
std::vector<Curve> curves_of(const DomainSpec& domain);

/// Checks the domain and puts rings counter-clockwise. Throws InputError naming the
/// item's line: self-intersections, zero-length edges, fewer than 3 vertices, holes
/// that do not meet the domain, joints with zero-length segments or outside the domain.
DomainSpec validate_domain(DomainSpec domain);

/// Area of the outer polygon minus the union of holes (exact boolean set operations).
double domain_area(const DomainSpec& domain);

/// True when p lies inside the outer polygon and outside every hole.
bool domain_contains(const DomainSpec& domain, const Vec2& p);

}  // namespace nmmkit::geometry
