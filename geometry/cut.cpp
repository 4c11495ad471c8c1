// Cover cutting (docs/design.md "Cover cutting").
//
// 1. Every hole edge and joint segment is binned in a grid; a mesh triangle is *cut*
//    when one of them meets it in a piece of positive length (through its interior or
//    along one of its sides). Uncut triangles are one atom each, inside or outside the
//    domain as a whole.
// 2. A cut triangle gets a local CGAL arrangement (exact kernel) of its three sides and
//    the clipped pieces. Bounded faces are classified inside/outside the domain by
//    parity: crossing an edge that carries an odd number of hole edges flips the state.
//    Faces inside are atoms.
// 3. Atoms of neighbouring triangles connect across a shared mesh edge where their
//    pieces of that edge overlap and no discontinuity lies on it. Split points on a mesh
//    edge are exact intersections, so both sides see the same pieces. Union-find over
//    (atom, triangle node) pairs gives the physical covers of each node: two atoms of a
//    node's star are one cover when connected across an edge incident to that node.
// 4. Atoms of one triangle with the same three covers form a manifold element.
#include "geometry/cut.hpp"

#include <CGAL/Arr_consolidated_curve_data_traits_2.h>
#include <CGAL/Arr_extended_dcel.h>
#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Arrangement_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <numeric>
#include <stdexcept>

#include "geometry/polygon.hpp"
#include "geometry/union_find.hpp"

namespace nmmkit::geometry {
namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using Point = K::Point_2;
using ExactSegment = K::Segment_2;
using SegmentTraits = CGAL::Arr_segment_traits_2<K>;
// Each arrangement edge carries the labels of every input curve lying on it:
// a curve id (>= 0) for holes and joints, side_label(k) for triangle side k.
using Traits = CGAL::Arr_consolidated_curve_data_traits_2<SegmentTraits, int>;
using Dcel = CGAL::Arr_face_extended_dcel<Traits, int>;  // face data: inside state
using Arrangement = CGAL::Arrangement_2<Traits, Dcel>;

constexpr double sliver_ratio = 1e-10;  // atoms smaller than this fraction of their triangle are dropped
constexpr int side_label(int k) { return -1 - k; }
constexpr int side_of_label(int label) { return -1 - label; }

enum FaceState : int { Unknown = 0, Inside = 1, Outside = 2 };

Point exact_point(const Vec2& p) { return Point(p.x(), p.y()); }
// Force the exact value before rounding, so the same exact point always rounds to the
// same double whichever triangle computed it (lazy approximations may differ).
Vec2 to_vec(const Point& p) {
  return {CGAL::to_double(CGAL::exact(p.x())), CGAL::to_double(CGAL::exact(p.y()))};
}

struct CuttingSegment {
  Vec2 a, b;
  Id curve;
  bool is_hole;
};

/// A piece of mesh edge owned by an atom: parameter interval along the edge, measured
/// from its lower node id to its higher one, so both neighbours agree.
struct EdgePiece {
  std::int64_t edge_key;
  Id atom;
  int local_side;  // triangle side k (nodes k, k+1) of the atom's triangle
  double t0, t1;
};

std::int64_t edge_key(Id a, Id b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::int64_t>(a) << 32) | static_cast<std::uint32_t>(b);
}

/// Uniform grid of cutting segments (conservative: a segment is listed in every cell its
/// bounding box overlaps and that the segment's slab reaches).
class SegmentGrid {
 public:
  SegmentGrid(const std::vector<CuttingSegment>& segments, const BBox& box, double cell)
      : box_(box), cell_(cell) {
    nx_ = std::max(1, static_cast<int>(std::ceil(box.width() / cell)) + 1);
    ny_ = std::max(1, static_cast<int>(std::ceil(box.height() / cell)) + 1);
    std::vector<std::vector<Id>> bins(static_cast<size_t>(nx_) * ny_);
    for (size_t s = 0; s < segments.size(); ++s) {
      const auto& seg = segments[s];
      const int i0 = cx(std::min(seg.a.x(), seg.b.x())), i1 = cx(std::max(seg.a.x(), seg.b.x()));
      const int j0 = cy(std::min(seg.a.y(), seg.b.y())), j1 = cy(std::max(seg.a.y(), seg.b.y()));
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i)
          if (segment_near_cell(seg, i, j)) bins[static_cast<size_t>(j) * nx_ + i].push_back(static_cast<Id>(s));
    }
    start_.assign(bins.size() + 1, 0);
    for (size_t c = 0; c < bins.size(); ++c) start_[c + 1] = start_[c] + static_cast<Id>(bins[c].size());
    items_.reserve(start_.back());
    for (auto& b : bins) items_.insert(items_.end(), b.begin(), b.end());
  }

  /// Candidate segments for a bounding box, each once (`stamp` is caller scratch).
  void query(const BBox& b, std::vector<Id>& out, std::vector<int>& stamp, int tag) const {
    out.clear();
    for (int j = cy(b.min.y()); j <= cy(b.max.y()); ++j)
      for (int i = cx(b.min.x()); i <= cx(b.max.x()); ++i) {
        const size_t c = static_cast<size_t>(j) * nx_ + i;
        for (Id k = start_[c]; k < start_[c + 1]; ++k) {
          const Id s = items_[k];
          if (stamp[s] != tag) {
            stamp[s] = tag;
            out.push_back(s);
          }
        }
      }
  }

 private:
  BBox box_;
  double cell_;
  int nx_ = 1, ny_ = 1;
  std::vector<Id> start_, items_;

  int cx(double x) const { return std::clamp(static_cast<int>((x - box_.min.x()) / cell_), 0, nx_ - 1); }
  int cy(double y) const { return std::clamp(static_cast<int>((y - box_.min.y()) / cell_), 0, ny_ - 1); }

  // Distance from the cell centre to the segment's line is compared with the cell's
  // half diagonal (plus a margin): a cheap, conservative filter; the exact test follows.
  bool segment_near_cell(const CuttingSegment& s, int i, int j) const {
    const Vec2 c(box_.min.x() + (i + 0.5) * cell_, box_.min.y() + (j + 0.5) * cell_);
    const double reach = 0.75 * cell_ * std::sqrt(2.0);
    return distance2_to_segment(c, s.a, s.b) <= reach * reach;
  }
};

/// Exact: does the segment meet the closed triangle in a piece of positive length?
/// Returns the piece (a point contact does not cut).
bool clip_to_triangle(const K::Triangle_2& tri, const ExactSegment& s, ExactSegment& piece) {
  if (!CGAL::do_intersect(tri, s)) return false;
  const auto result = CGAL::intersection(tri, s);
  if (!result) return false;
  if (const ExactSegment* p = boost::get<ExactSegment>(&*result)) {
    if (p->is_degenerate()) return false;
    piece = *p;
    return true;
  }
  return false;
}

/// Per-triangle output of the local cut, appended to the global lists.
struct TriangleAtoms {
  std::vector<Polygon> rings;
  std::vector<std::vector<Segment>> boundary, joints;
  std::vector<std::vector<std::pair<int, std::pair<double, double>>>> pieces;  // (side, t0, t1)
};

class TriangleCutter {
 public:
  TriangleCutter(const DomainSpec& domain, const TriangleMesh& mesh, Id n_outer)
      : mesh_(mesh), n_outer_(n_outer) {
    for (const auto& h : domain.holes) {
      ExactRing ring;
      for (const auto& v : h.ring) ring.points.push_back(exact_point(v));
      ring.box = bbox(h.ring);
      holes_.push_back(std::move(ring));
    }
  }

  /// Cuts triangle t by the given clipped pieces (curve ids attached).
  TriangleAtoms cut(Id t, const std::vector<std::pair<ExactSegment, Id>>& pieces,
                    const std::vector<bool>& curve_is_hole) const {
    const auto& tri = mesh_.triangles[t];
    std::vector<Traits::Curve_2> curves;
    for (int k = 0; k < 3; ++k) {
      const Point a = exact_point(mesh_.nodes[tri[k]]), b = exact_point(mesh_.nodes[tri[(k + 1) % 3]]);
      curves.emplace_back(SegmentTraits::Curve_2(a, b), side_label(k));
    }
    for (const auto& [seg, curve] : pieces) curves.emplace_back(SegmentTraits::Curve_2(seg.source(), seg.target()), curve);
    Arrangement arr;
    CGAL::insert(arr, curves.begin(), curves.end());

    auto hole_labels = [&](Arrangement::Halfedge_const_handle h) {
      int n = 0;
      for (int label : h->curve().data())
        if (label >= 0 && curve_is_hole[label]) ++n;
      return n;
    };

    // Seed faces from edges that carry no hole edge: their midpoint is strictly off
    // every hole boundary, so an exact point-in-hole test decides.
    for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f) f->set_data(Unknown);
    std::deque<Arrangement::Face_handle> queue;
    for (auto e = arr.edges_begin(); e != arr.edges_end(); ++e) {
      if (hole_labels(e) != 0) continue;
      const Point mid = CGAL::midpoint(e->source()->point(), e->target()->point());
      const int state = in_some_hole(mid) ? Outside : Inside;
      for (auto h : {Arrangement::Halfedge_handle(e), e->twin()}) {
        auto f = h->face();
        if (!f->is_unbounded() && f->data() == Unknown) {
          f->set_data(state);
          queue.push_back(f);
        }
      }
    }
    // Propagate: the state flips across an odd number of hole edges.
    while (!queue.empty()) {
      auto f = queue.front();
      queue.pop_front();
      auto visit_ccb = [&](Arrangement::Ccb_halfedge_circulator first) {
        auto h = first;
        do {
          auto g = h->twin()->face();
          if (!g->is_unbounded() && g->data() == Unknown) {
            g->set_data((hole_labels(h) % 2 == 1) ? (f->data() == Inside ? Outside : Inside) : f->data());
            queue.push_back(g);
          }
        } while (++h != first);
      };
      if (f->has_outer_ccb()) visit_ccb(f->outer_ccb());
      for (auto ic = f->inner_ccbs_begin(); ic != f->inner_ccbs_end(); ++ic) visit_ccb(*ic);
    }

    TriangleAtoms out;
    for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f) {
      if (f->is_unbounded()) continue;
      if (f->data() == Unknown) throw std::logic_error("cut: a face could not be classified");
      if (f->data() != Inside) continue;
      out.rings.push_back(face_ring(f));
      auto& boundary = out.boundary.emplace_back();
      auto& joints = out.joints.emplace_back();
      auto& pieces_out = out.pieces.emplace_back();
      auto collect = [&](Arrangement::Ccb_halfedge_circulator first) {
        auto h = first;
        do {
          collect_halfedge(t, h, curve_is_hole, boundary, joints, pieces_out);
        } while (++h != first);
      };
      collect(f->outer_ccb());
      for (auto ic = f->inner_ccbs_begin(); ic != f->inner_ccbs_end(); ++ic) collect(*ic);
    }
    return out;
  }

 private:
  const TriangleMesh& mesh_;
  Id n_outer_;
  struct ExactRing {
    std::vector<Point> points;
    BBox box;
  };
  std::vector<ExactRing> holes_;

  // Exact crossing parity for a point off the ring: count the edges crossing the
  // horizontal ray to the right of p (orientation decides which side the crossing is).
  static bool in_ring(const ExactRing& ring, const Point& p) {
    bool inside = false;
    const auto& v = ring.points;
    for (size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
      const bool i_above = v[i].y() > p.y(), j_above = v[j].y() > p.y();
      if (i_above == j_above) continue;
      const auto turn = CGAL::orientation(v[j], v[i], p);
      if (i_above ? turn == CGAL::LEFT_TURN : turn == CGAL::RIGHT_TURN) inside = !inside;
    }
    return inside;
  }

  bool in_some_hole(const Point& p) const {
    const Vec2 approx(CGAL::to_double(p.x()), CGAL::to_double(p.y()));
    for (const auto& h : holes_) {
      const double pad = 1e-9 * (h.box.width() + h.box.height());
      if (approx.x() < h.box.min.x() - pad || approx.x() > h.box.max.x() + pad ||
          approx.y() < h.box.min.y() - pad || approx.y() > h.box.max.y() + pad)
        continue;
      if (in_ring(h, p)) return true;
    }
    return false;
  }

  // The face as one weakly simple ring: the outer boundary, then each inner boundary
  // joined by a doubled bridge edge. Antennas (dangling joint ends, whose twin bounds
  // the same face) are left out: they enclose no area.
  static Polygon face_ring(Arrangement::Face_const_handle f) {
    Polygon ring;
    auto append_ccb = [&](Arrangement::Ccb_halfedge_const_circulator first, Polygon& r) {
      auto h = first;
      do {
        if (h->twin()->face() != h->face()) r.push_back(to_vec(h->target()->point()));
      } while (++h != first);
    };
    append_ccb(f->outer_ccb(), ring);
    for (auto ic = f->inner_ccbs_begin(); ic != f->inner_ccbs_end(); ++ic) {
      Polygon inner;
      append_ccb(*ic, inner);
      if (inner.size() < 3 || ring.empty()) continue;
      const Vec2 anchor = ring.front();
      ring.push_back(anchor);
      ring.insert(ring.end(), inner.begin(), inner.end());
      ring.push_back(inner.front());
    }
    return ring;
  }

  void collect_halfedge(Id t, Arrangement::Halfedge_const_handle h, const std::vector<bool>& curve_is_hole,
                        std::vector<Segment>& boundary, std::vector<Segment>& joints,
                        std::vector<std::pair<int, std::pair<double, double>>>& pieces) const {
    int n_hole = 0, hole_curve = -1, joint_curve = -1, side = -1;
    for (int label : h->curve().data()) {
      if (label < 0) {
        side = side_of_label(label);
      } else if (curve_is_hole[label]) {
        ++n_hole;
        hole_curve = label;
      } else if (joint_curve < 0) {
        joint_curve = label;
      }
    }
    const Vec2 a = to_vec(h->source()->point()), b = to_vec(h->target()->point());
    const Id outer = side >= 0 ? mesh_.outer_edge[t][side] : -1;
    if (n_hole % 2 == 1) {
      boundary.push_back({a, b, hole_curve});
    } else if (outer >= 0) {
      boundary.push_back({a, b, outer});
    } else if (joint_curve >= 0) {
      joints.push_back({a, b, joint_curve});
    } else if (side >= 0 && n_hole == 0) {
      pieces.push_back({side, edge_interval(t, side, a, b)});
    }
  }

  std::pair<double, double> edge_interval(Id t, int side, const Vec2& a, const Vec2& b) const {
    Id n0 = mesh_.triangles[t][side], n1 = mesh_.triangles[t][(side + 1) % 3];
    if (n0 > n1) std::swap(n0, n1);
    const Vec2 p0 = mesh_.nodes[n0], d = mesh_.nodes[n1] - p0;
    const double inv = 1.0 / d.squaredNorm();
    double s0 = (a - p0).dot(d) * inv, s1 = (b - p0).dot(d) * inv;
    if (s0 > s1) std::swap(s0, s1);
    return {s0, s1};
  }
};

double mean_edge_length(const TriangleMesh& mesh) {
  double sum = 0;
  for (const auto& t : mesh.triangles) sum += (mesh.nodes[t[0]] - mesh.nodes[t[1]]).norm();
  return mesh.triangles.empty() ? 1.0 : sum / static_cast<double>(mesh.triangles.size());
}

}  // namespace

std::array<double, 3> triangle_weights(const TriangleMesh& mesh, Id t, const Vec2& x) {
  const auto& tri = mesh.triangles[t];
  const Vec2 &p0 = mesh.nodes[tri[0]], &p1 = mesh.nodes[tri[1]], &p2 = mesh.nodes[tri[2]];
  auto cross = [](const Vec2& u, const Vec2& v) { return u.x() * v.y() - u.y() * v.x(); };
  const double twice_area = cross(p1 - p0, p2 - p0);
  const double w1 = cross(x - p0, p2 - p0) / twice_area;  // area(p0, x, p2) / area
  const double w2 = cross(p1 - p0, x - p0) / twice_area;  // area(p0, p1, x) / area
  return {1.0 - w1 - w2, w1, w2};
}

CutResult cut(const DomainSpec& domain, TriangleMesh mesh) {
  CutResult r;
  r.curves = curves_of(domain);
  const Id n_outer = static_cast<Id>(domain.outer.size());
  std::vector<bool> curve_is_hole(r.curves.size(), false);
  std::vector<CuttingSegment> segments;
  for (size_t c = 0; c < r.curves.size(); ++c) {
    const Curve& curve = r.curves[c];
    if (curve.kind == CurveKind::OuterEdge) continue;
    if (curve.kind == CurveKind::Hole) {
      curve_is_hole[c] = true;
      const Polygon& ring = domain.holes[curve.index].ring;
      for (size_t i = 0; i < ring.size(); ++i)
        segments.push_back({ring[i], ring[(i + 1) % ring.size()], static_cast<Id>(c), true});
    } else {
      const auto& line = domain.joints[curve.index].polyline;
      for (size_t i = 0; i + 1 < line.size(); ++i) segments.push_back({line[i], line[i + 1], static_cast<Id>(c), false});
    }
  }

  BBox box;
  for (const auto& p : mesh.nodes) box.add(p);
  const SegmentGrid grid(segments, box, mean_edge_length(mesh));
  std::vector<BBox> hole_boxes;
  for (const auto& h : domain.holes) hole_boxes.push_back(bbox(h.ring));

  const TriangleCutter cutter(domain, mesh, n_outer);
  std::vector<EdgePiece> edge_pieces;
  edge_pieces.reserve(mesh.triangles.size() * 3);
  std::vector<std::vector<Segment>> atom_boundary, atom_joints;
  std::vector<Id> candidates;
  std::vector<int> stamp(segments.size(), -1);
  std::vector<std::pair<ExactSegment, Id>> pieces;

  for (Id t = 0; t < static_cast<Id>(mesh.triangles.size()); ++t) {
    const auto& tri = mesh.triangles[t];
    BBox tb;
    for (Id n : tri) tb.add(mesh.nodes[n]);
    grid.query(tb, candidates, stamp, t);
    pieces.clear();
    if (!candidates.empty()) {
      const K::Triangle_2 exact_tri(exact_point(mesh.nodes[tri[0]]), exact_point(mesh.nodes[tri[1]]),
                                    exact_point(mesh.nodes[tri[2]]));
      for (Id s : candidates) {
        ExactSegment piece;
        const auto& seg = segments[s];
        if (clip_to_triangle(exact_tri, ExactSegment(exact_point(seg.a), exact_point(seg.b)), piece))
          pieces.emplace_back(piece, seg.curve);
      }
    }

    if (pieces.empty()) {
      // Whole triangle: inside the domain unless its centroid is in a hole (no hole
      // boundary enters it, so the centroid decides for all of it).
      const Vec2 c = (mesh.nodes[tri[0]] + mesh.nodes[tri[1]] + mesh.nodes[tri[2]]) / 3.0;
      bool in_hole = false;
      for (size_t h = 0; h < domain.holes.size() && !in_hole; ++h)
        in_hole = hole_boxes[h].contains(c) && contains(domain.holes[h].ring, c);
      if (in_hole) continue;
      const Id atom = static_cast<Id>(r.atoms.size());
      r.atoms.push_back({t, {mesh.nodes[tri[0]], mesh.nodes[tri[1]], mesh.nodes[tri[2]]}});
      auto& boundary = atom_boundary.emplace_back();
      atom_joints.emplace_back();
      for (int k = 0; k < 3; ++k) {
        const Id a = tri[k], b = tri[(k + 1) % 3];
        if (mesh.outer_edge[t][k] >= 0)
          boundary.push_back({mesh.nodes[a], mesh.nodes[b], mesh.outer_edge[t][k]});
        else
          edge_pieces.push_back({edge_key(a, b), atom, k, 0.0, 1.0});
      }
      continue;
    }

    ++r.n_cut_triangles;
    TriangleAtoms local = cutter.cut(t, pieces, curve_is_hole);
    const double triangle_area = 0.5 * std::abs((mesh.nodes[tri[1]] - mesh.nodes[tri[0]]).x() *
                                                    (mesh.nodes[tri[2]] - mesh.nodes[tri[0]]).y() -
                                                (mesh.nodes[tri[1]] - mesh.nodes[tri[0]]).y() *
                                                    (mesh.nodes[tri[2]] - mesh.nodes[tri[0]]).x());
    for (size_t i = 0; i < local.rings.size(); ++i) {
      // A sliver below 1e-10 of its triangle (a hole vertex a rounding error inside a
      // boundary, say) would give a cover with next to no support and a singular
      // stiffness; it is dropped, and its area, at most 1e-10 of one triangle, with it.
      if (signed_area(local.rings[i]) < sliver_ratio * triangle_area) {
        ++r.n_dropped_slivers;
        continue;
      }
      const Id atom = static_cast<Id>(r.atoms.size());
      r.atoms.push_back({t, std::move(local.rings[i])});
      atom_boundary.push_back(std::move(local.boundary[i]));
      atom_joints.push_back(std::move(local.joints[i]));
      for (const auto& [side, interval] : local.pieces[i])
        edge_pieces.push_back({edge_key(tri[side], tri[(side + 1) % 3]), atom, side, interval.first, interval.second});
    }
  }

  // Connect atoms across mesh edges, per node of the edge.
  const Id n_atoms = static_cast<Id>(r.atoms.size());
  UnionFind star(static_cast<size_t>(n_atoms) * 3);  // entry 3*atom + k: atom in node k's star
  std::sort(edge_pieces.begin(), edge_pieces.end(), [](const EdgePiece& a, const EdgePiece& b) {
    return a.edge_key != b.edge_key ? a.edge_key < b.edge_key : a.atom < b.atom;
  });
  auto local_index = [&](Id atom, Id node) {
    const auto& tri = mesh.triangles[r.atoms[atom].triangle];
    return tri[0] == node ? 0 : tri[1] == node ? 1 : 2;
  };
  for (size_t i = 0; i < edge_pieces.size();) {
    size_t j = i;
    while (j < edge_pieces.size() && edge_pieces[j].edge_key == edge_pieces[i].edge_key) ++j;
    const Id n0 = static_cast<Id>(edge_pieces[i].edge_key >> 32);
    const Id n1 = static_cast<Id>(edge_pieces[i].edge_key & 0xffffffff);
    for (size_t p = i; p < j; ++p)
      for (size_t q = i; q < j; ++q) {
        const EdgePiece &A = edge_pieces[p], &B = edge_pieces[q];
        if (r.atoms[A.atom].triangle >= r.atoms[B.atom].triangle) continue;  // other triangle, once
        const double mid = 0.5 * (A.t0 + A.t1);
        if (!(mid > B.t0 && mid < B.t1)) continue;
        for (Id node : {n0, n1})
          star.unite(3 * A.atom + local_index(A.atom, node), 3 * B.atom + local_index(B.atom, node));
      }
    i = j;
  }

  // Number the physical covers in order of first appearance.
  std::vector<Id> cover_of_root(static_cast<size_t>(n_atoms) * 3, -1);
  std::vector<std::array<Id, 3>> atom_covers(n_atoms);
  for (Id a = 0; a < n_atoms; ++a)
    for (int k = 0; k < 3; ++k) {
      const Id root = star.find(3 * a + k);
      if (cover_of_root[root] < 0) {
        cover_of_root[root] = static_cast<Id>(r.covers.size());
        r.covers.push_back({mesh.triangles[r.atoms[a].triangle][k]});
      }
      atom_covers[a][k] = cover_of_root[root];
    }

  // Elements: atoms of one triangle (consecutive) grouped by their cover triple.
  for (Id a = 0; a < n_atoms;) {
    Id b = a;
    while (b < n_atoms && r.atoms[b].triangle == r.atoms[a].triangle) ++b;
    std::map<std::array<Id, 3>, Id> element_of;
    for (Id i = a; i < b; ++i) {
      auto [it, fresh] = element_of.try_emplace(atom_covers[i], static_cast<Id>(r.elements.size()));
      if (fresh) r.elements.push_back({r.atoms[i].triangle, atom_covers[i], {}, {}, {}, 0.0});
      ManifoldElement& e = r.elements[it->second];
      e.atoms.push_back(i);
      e.area += signed_area(r.atoms[i].ring);
      e.boundary.insert(e.boundary.end(), atom_boundary[i].begin(), atom_boundary[i].end());
      e.joint_faces.insert(e.joint_faces.end(), atom_joints[i].begin(), atom_joints[i].end());
    }
    a = b;
  }

  // Blocks: elements connected through shared covers.
  UnionFind blocks(r.covers.size());
  for (const auto& e : r.elements) {
    blocks.unite(e.covers[0], e.covers[1]);
    blocks.unite(e.covers[0], e.covers[2]);
  }
  std::vector<Id> block_of_root(r.covers.size(), -1);
  for (const auto& e : r.elements) {
    const Id root = blocks.find(e.covers[0]);
    if (block_of_root[root] < 0) block_of_root[root] = r.n_blocks++;
    r.element_block.push_back(block_of_root[root]);
  }
  r.mesh = std::move(mesh);
  return r;
}

}  // namespace nmmkit::geometry
