// GCC 12 with sanitizers reports a false "maybe-uninitialized" inside CGAL's
// Epic_converter (a std::pair it fills before use). The warning is located in a standard
// header included first, so it can only be silenced for the whole file.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include "geometry/domain.hpp"

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/Polygon_set_2.h>

#include <algorithm>
#include <cstddef>
#include <list>
#include <sstream>

#include "common/input_error.hpp"
#include "geometry/polygon.hpp"

namespace nmmkit::geometry {
namespace {

// Simplicity and orientation need exact predicates only (Epick); boolean set operations
// and segment intersections construct new points, so they use exact constructions.
using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using Epeck = CGAL::Exact_predicates_exact_constructions_kernel;
using ExactPoint = Epeck::Point_2;
using ExactPolygon = CGAL::Polygon_2<Epeck>;
using ExactPolygonSet = CGAL::Polygon_set_2<Epeck>;

std::string format_point(const Vec2& p) {
  std::ostringstream s;
  s << '(' << p.x() << ", " << p.y() << ')';
  return s.str();
}

std::string hole_label(const Hole& hole, std::size_t i) {
  return hole.name.empty() ? "hole" + std::to_string(i) : hole.name;
}

std::string joint_label(const Joint& joint, std::size_t i) {
  return joint.name.empty() ? "joint" + std::to_string(i) : joint.name;
}

std::vector<Epick::Point_2> to_epick(const Polygon& ring) {
  std::vector<Epick::Point_2> pts;
  pts.reserve(ring.size());
  for (const Vec2& p : ring) pts.emplace_back(p.x(), p.y());
  return pts;
}

ExactPolygon to_exact_ccw(const Polygon& ring) {
  ExactPolygon poly;
  for (const Vec2& p : ring) poly.push_back(ExactPoint(p.x(), p.y()));
  if (poly.orientation() == CGAL::CLOCKWISE) poly.reverse_orientation();
  return poly;
}

// For the error message only: a pair of edges of a non-simple ring that meet where they
// should not. Brute force, so it is skipped for very large rings (the message then names
// no edges).
bool find_crossing_edges(const Polygon& ring, std::size_t& first, std::size_t& second) {
  const std::size_t n = ring.size();
  if (n > 4000) return false;
  const auto pts = to_epick(ring);
  auto edge = [&](std::size_t i) { return Epick::Segment_2(pts[i], pts[(i + 1) % n]); };
  for (std::size_t i = 0; i < n; ++i) {
    // Consecutive edges share a vertex; they are bad only when the second folds back
    // along the first (a spike).
    const std::size_t j = (i + 1) % n;
    const auto &a = pts[i], &b = pts[j], &c = pts[(j + 1) % n];
    if (CGAL::collinear(a, b, c) && (b - a) * (c - b) < 0) {
      first = i, second = j;
      return true;
    }
    for (std::size_t k = i + 2; k < n; ++k) {
      if (i == 0 && k == n - 1) continue;  // also consecutive (closing edge)
      if (CGAL::do_intersect(edge(i), edge(k))) {
        first = i, second = k;
        return true;
      }
    }
  }
  return false;
}

// The checks shared by the outer boundary and holes. Makes the ring counter-clockwise
// and returns true when it had to reverse it.
bool check_and_make_ccw(Polygon& ring, const std::string& what, int line) {
  const std::size_t n = ring.size();
  if (n < 3) {
    throw InputError(what + " has " + std::to_string(n) +
                         " vertices; a polygon needs at least 3 (list its corners in order)",
                     line);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = ring[i];
    const Vec2& b = ring[(i + 1) % n];
    if (a == b) {
      const std::string hint =
          (i + 1 == n) ? "do not repeat the first vertex at the end" : "remove the repeated vertex";
      throw InputError(what + " edge " + std::to_string(i) + " has zero length (vertex " +
                           format_point(a) + " appears twice in a row); " + hint,
                       line);
    }
  }
  const auto pts = to_epick(ring);
  if (!CGAL::is_simple_2(pts.begin(), pts.end(), Epick())) {
    std::string where;
    std::size_t e1 = 0, e2 = 0;
    if (find_crossing_edges(ring, e1, e2)) {
      where = ": edge " + std::to_string(e1) + " " + format_point(ring[e1]) + " -> " +
              format_point(ring[(e1 + 1) % n]) + " meets edge " + std::to_string(e2) + " " +
              format_point(ring[e2]) + " -> " + format_point(ring[(e2 + 1) % n]);
    }
    throw InputError(what + " crosses or touches itself" + where +
                         "; reorder the vertices so that the boundary is a simple polygon",
                     line);
  }
  if (CGAL::orientation_2(pts.begin(), pts.end(), Epick()) != CGAL::CLOCKWISE) return false;
  std::reverse(ring.begin(), ring.end());
  return true;
}

ExactPolygonSet holes_union(const std::vector<Hole>& holes) {
  std::vector<ExactPolygon> polys;
  polys.reserve(holes.size());
  for (const Hole& h : holes) polys.push_back(to_exact_ccw(h.ring));
  ExactPolygonSet set;
  if (!polys.empty()) set.join(polys.begin(), polys.end());  // aggregated union
  return set;
}

// outer \ (∪ holes), regularised, in exact arithmetic.
ExactPolygonSet material_region(const DomainSpec& domain) {
  ExactPolygonSet region(to_exact_ccw(domain.outer));
  if (!domain.holes.empty()) region.difference(holes_union(domain.holes));
  return region;
}

// True when p lies in the open set int(outer) ∩ ⋂ ext(hole): strictly inside the
// material, away from every boundary (exact predicates on exact points).
bool strictly_inside_material(const std::vector<ExactPolygon>& outer_and_holes,
                              const ExactPoint& p) {
  const ExactPolygon& outer = outer_and_holes.front();
  if (outer.bounded_side(p) != CGAL::ON_BOUNDED_SIDE) return false;
  for (std::size_t i = 1; i < outer_and_holes.size(); ++i) {
    if (outer_and_holes[i].bounded_side(p) != CGAL::ON_UNBOUNDED_SIDE) return false;
  }
  return true;
}

// Does the open segment (a, b) meet the interior of the material? Split it where it meets
// any boundary edge; between two consecutive split points it stays on one side of every
// boundary, so testing each piece's midpoint is exact.
bool segment_meets_material(const std::vector<ExactPolygon>& outer_and_holes, const ExactPoint& a,
                            const ExactPoint& b) {
  if (strictly_inside_material(outer_and_holes, CGAL::midpoint(a, b))) return true;
  const Epeck::Segment_2 seg(a, b);
  std::vector<ExactPoint> cuts{a, b};
  for (const ExactPolygon& ring : outer_and_holes) {
    for (auto e = ring.edges_begin(); e != ring.edges_end(); ++e) {
      const auto hit = CGAL::intersection(seg, *e);
      if (!hit) continue;
      if (const ExactPoint* p = boost::get<ExactPoint>(&*hit)) {
        cuts.push_back(*p);
      } else if (const auto* s = boost::get<Epeck::Segment_2>(&*hit)) {
        cuts.push_back(s->source());
        cuts.push_back(s->target());
      }
    }
  }
  std::sort(cuts.begin(), cuts.end(), [&](const ExactPoint& p, const ExactPoint& q) {
    return CGAL::has_smaller_distance_to_point(a, p, q);
  });
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    if (cuts[i] == cuts[i + 1]) continue;
    if (strictly_inside_material(outer_and_holes, CGAL::midpoint(cuts[i], cuts[i + 1]))) {
      return true;
    }
  }
  return false;
}

bool joint_meets_material(const std::vector<ExactPolygon>& outer_and_holes, const Joint& joint) {
  std::vector<ExactPoint> pts;
  for (const Vec2& p : joint.polyline) pts.emplace_back(p.x(), p.y());
  // Fast path: any vertex strictly inside (the common case).
  for (const ExactPoint& p : pts) {
    if (strictly_inside_material(outer_and_holes, p)) return true;
  }
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    if (segment_meets_material(outer_and_holes, pts[i], pts[i + 1])) return true;
  }
  return false;
}

}  // namespace

std::vector<Curve> curves_of(const DomainSpec& domain) {
  std::vector<Curve> curves;
  curves.reserve(domain.outer.size() + domain.holes.size() + domain.joints.size());
  for (std::size_t i = 0; i < domain.outer.size(); ++i) {
    const bool named = i < domain.edge_names.size() && !domain.edge_names[i].empty();
    curves.push_back({CurveKind::OuterEdge,
                      named ? domain.edge_names[i] : "edge" + std::to_string(i),
                      static_cast<int>(i)});
  }
  for (std::size_t i = 0; i < domain.holes.size(); ++i) {
    curves.push_back({CurveKind::Hole, hole_label(domain.holes[i], i), static_cast<int>(i)});
  }
  for (std::size_t i = 0; i < domain.joints.size(); ++i) {
    curves.push_back({CurveKind::Joint, joint_label(domain.joints[i], i), static_cast<int>(i)});
  }
  return curves;
}

DomainSpec validate_domain(DomainSpec domain) {
  // Reversing the outer ring would move every edge; keep each name on its edge:
  // after reversal edge i runs old vertex n-1-i -> n-2-i, i.e. old edge n-2-i (mod n).
  const std::size_t n = domain.outer.size();
  const bool reversed = check_and_make_ccw(domain.outer, "outer boundary", domain.line);
  if (reversed && !domain.edge_names.empty()) {
    std::vector<std::string> names(n);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t old = (2 * n - 2 - i) % n;
      if (old < domain.edge_names.size()) names[i] = domain.edge_names[old];
    }
    domain.edge_names = std::move(names);
  }

  const ExactPolygonSet outer_set(to_exact_ccw(domain.outer));
  for (std::size_t i = 0; i < domain.holes.size(); ++i) {
    Hole& hole = domain.holes[i];
    const std::string label = "hole '" + hole_label(hole, i) + "'";
    check_and_make_ccw(hole.ring, label, hole.line);
    // Regularised intersection: touching the boundary only gives an empty set.
    ExactPolygonSet overlap = outer_set;
    overlap.intersection(to_exact_ccw(hole.ring));
    if (overlap.is_empty()) {
      throw InputError(label +
                           " lies outside the domain; move it so that it overlaps "
                           "the outer boundary's interior, or remove it",
                       hole.line);
    }
  }
  if (!domain.holes.empty() && material_region(domain).is_empty()) {
    for (std::size_t i = 0; i < domain.holes.size(); ++i) {
      ExactPolygonSet rest = outer_set;
      rest.difference(to_exact_ccw(domain.holes[i].ring));
      if (rest.is_empty()) {
        throw InputError("hole '" + hole_label(domain.holes[i], i) +
                             "' covers the whole domain; make it smaller than the outer "
                             "boundary",
                         domain.holes[i].line);
      }
    }
    throw InputError("the holes together cover the whole domain; make them smaller",
                     domain.holes.back().line);
  }

  std::vector<ExactPolygon> outer_and_holes{to_exact_ccw(domain.outer)};
  for (const Hole& hole : domain.holes) outer_and_holes.push_back(to_exact_ccw(hole.ring));
  for (std::size_t i = 0; i < domain.joints.size(); ++i) {
    const Joint& joint = domain.joints[i];
    const std::string label = "joint '" + joint_label(joint, i) + "'";
    const auto& pts = joint.polyline;
    if (pts.size() < 2) {
      throw InputError(label + " has " + std::to_string(pts.size()) +
                           " points; a joint needs at least 2 (its two ends)",
                       joint.line);
    }
    for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
      if (pts[k] == pts[k + 1]) {
        throw InputError(label + " segment " + std::to_string(k) + " has zero length (point " +
                             format_point(pts[k]) +
                             " appears twice in a row); remove the repeated point",
                         joint.line);
      }
    }
    if (!joint_meets_material(outer_and_holes, joint)) {
      throw InputError(label +
                           " lies outside the domain (or only inside holes or along "
                           "the boundary); move it so that it crosses the material",
                       joint.line);
    }
  }
  return domain;
}

double domain_area(const DomainSpec& domain) {
  std::list<ExactPolygonSet::Polygon_with_holes_2> pieces;
  material_region(domain).polygons_with_holes(std::back_inserter(pieces));
  Epeck::FT area = 0;
  for (const auto& piece : pieces) {
    area += CGAL::abs(piece.outer_boundary().area());
    for (auto h = piece.holes_begin(); h != piece.holes_end(); ++h) area -= CGAL::abs(h->area());
  }
  return CGAL::to_double(area);
}

bool domain_contains(const DomainSpec& domain, const Vec2& p) {
  if (!contains(domain.outer, p)) return false;
  return std::none_of(domain.holes.begin(), domain.holes.end(),
                      [&](const Hole& h) { return contains(h.ring, p); });
}

}  // namespace nmmkit::geometry
