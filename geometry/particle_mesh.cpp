#include "geometry/particle_mesh.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Constrained_Delaunay_triangulation_face_base_2.h>
#include <CGAL/Constrained_triangulation_face_base_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <utility>

#include "common/input_error.hpp"
#include "geometry/polygon.hpp"
#include "geometry/internal/size_field_criteria.hpp"

namespace nmmkit::geometry {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<Id, K, CGAL::Delaunay_mesh_vertex_base_2<K>>;
// Face info: a visited flag for the region walks.
using Fbi = CGAL::Triangulation_face_base_with_info_2<int, K>;
using Fb = CGAL::Delaunay_mesh_face_base_2<
    K, CGAL::Constrained_Delaunay_triangulation_face_base_2<K, CGAL::Constrained_triangulation_face_base_2<K, Fbi>>>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
// Atom rings come from exact points rounded to double, so constraints of neighbouring
// atoms might touch or cross by rounding; Exact_predicates_tag lets the CDT insert the
// intersection point instead of refusing.
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;
// Longest edge at most the particle size, smallest angle about 20.7° (B = 0.125), the
// same shape bound as mesh_polygon.
using Criteria = CGAL::Delaunay_mesh_size_criteria_2<CDT>;

/// A directed edge of a selected atom ring with the atom on its left.
struct RingEdge {
  CDT::Vertex_handle from, to;
  Id atom;
};

/// The finite face left of the constrained CDT edge that leaves `e.from` along the ring
/// edge towards `e.to`, or null. The ring edge may have been split (by refinement, by a
/// constraint crossing or by a vertex on it); the split points lie on the segment up to
/// rounding, so the first piece is the constrained edge at `from` closest in direction
/// to `to`. Any other constraint at `from` differs in direction by a real angle.
CDT::Face_handle left_face(const CDT& cdt, const RingEdge& e) {
  const K::Point_2& p = e.from->point();
  const K::Vector_2 d = e.to->point() - p;
  const double dn = std::sqrt(d.squared_length());
  CDT::Face_handle best;
  double best_cos = 1 - 1e-9;  // an angle of about 4e-5 rad at most
  auto f = cdt.incident_faces(e.from), done = f;
  do {
    const int i = f->index(e.from);
    const CDT::Vertex_handle w = f->vertex(CDT::ccw(i));  // f is left of from -> w
    if (cdt.is_infinite(f) || !f->is_constrained(CDT::cw(i))) continue;
    if (w == e.to) return f;
    const K::Vector_2 u = w->point() - p;
    const double c = (u * d) / (std::sqrt(u.squared_length()) * dn);
    if (c > best_cos) {
      best_cos = c;
      best = f;
    }
  } while (++f != done);
  return best;
}

/// Labels the regions of finite faces (connected across unconstrained edges) with their
/// atoms: a region starts at the face left of a ring edge of its atom. The sides of the
/// constraints decide, not point location: a region may consist of slivers only (the
/// pocket between a nearly straight chain of ring edges and the convex hull, say) whose
/// centroids no parity test can place. Returns the faces inside selected atoms, region by
/// region; every other face is outside.
std::vector<std::pair<CDT::Face_handle, Id>> atoms_of_faces(CDT& cdt, const std::vector<RingEdge>& edges) {
  std::vector<std::pair<CDT::Face_handle, Id>> result;
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info() = 0;
  std::vector<CDT::Face_handle> stack;
  for (const RingEdge& e : edges) {
    const CDT::Face_handle start = left_face(cdt, e);
    if (start == CDT::Face_handle() || start->info() != 0) continue;
    stack.assign(1, start);
    start->info() = 1;
    while (!stack.empty()) {
      const CDT::Face_handle f = stack.back();
      stack.pop_back();
      result.emplace_back(f, e.atom);
      for (int i = 0; i < 3; ++i) {
        const CDT::Face_handle n = f->neighbor(i);
        if (f->is_constrained(i) || cdt.is_infinite(n) || n->info() != 0) continue;
        n->info() = 1;
        stack.push_back(n);
      }
    }
  }
  return result;
}

}  // namespace

namespace {

/// The particle mesh of the selected elements, refined by the mesher criteria `criteria`.
template <class MeshCriteria>
ParticleMesh mesh_with(const CutResult& cut, const std::vector<Id>& elements, const MeshCriteria& criteria) {
  const Id n_elements = static_cast<Id>(cut.elements.size());
  std::vector<Id> atom_element(cut.atoms.size(), -1);
  std::vector<Id> atoms;
  for (Id e : elements) {
    if (e < 0 || e >= n_elements) {
      std::ostringstream s;
      s << "mesh_elements: element " << e << " is out of range (" << n_elements << " elements)";
      throw InputError(s.str());
    }
    for (Id a : cut.elements[e].atoms) {
      if (atom_element[a] >= 0) {
        std::ostringstream s;
        s << "mesh_elements: element " << e << " is selected twice";
        throw InputError(s.str());
      }
      atom_element[a] = e;
      atoms.push_back(a);
    }
  }
  ParticleMesh out;
  if (atoms.empty()) return out;

  // Constraints: every edge of every selected atom ring (shared edges are met twice;
  // the CDT keeps one constraint). Ring vertices of neighbouring atoms that differ by
  // rounding only (a hole vertex a few ulps from a mesh node, say) are merged first:
  // Delaunay refinement cannot resolve a feature of 1e-16 m with inexact
  // constructions. The tolerance, 1e-14 of the zone's extent, moves a vertex by far
  // less than the 1e-12 relative area budget.
  BBox zone;
  for (Id a : atoms)
    for (const Vec2& p : cut.atoms[a].ring) zone.add(p);
  const double snap = 1e-14 * std::max({zone.width(), zone.height(), 1e-300});
  CDT cdt;
  std::map<std::pair<long long, long long>, std::vector<CDT::Vertex_handle>> near;
  auto vertex_at = [&](const Vec2& p, CDT::Face_handle hint) {
    const long long cx = static_cast<long long>(std::floor((p.x() - zone.min.x()) / snap));
    const long long cy = static_cast<long long>(std::floor((p.y() - zone.min.y()) / snap));
    for (long long dx = -1; dx <= 1; ++dx)
      for (long long dy = -1; dy <= 1; ++dy) {
        const auto it = near.find({cx + dx, cy + dy});
        if (it == near.end()) continue;
        for (const auto& v : it->second)
          if (std::abs(v->point().x() - p.x()) <= snap && std::abs(v->point().y() - p.y()) <= snap) return v;
      }
    const CDT::Vertex_handle v = cdt.insert(K::Point_2(p.x(), p.y()), hint);
    near[{cx, cy}].push_back(v);
    return v;
  };
  std::vector<RingEdge> ring_edges;
  for (Id a : atoms) {
    const Polygon& ring = cut.atoms[a].ring;
    std::vector<CDT::Vertex_handle> v(ring.size());
    CDT::Face_handle hint;
    for (std::size_t i = 0; i < ring.size(); ++i) {
      v[i] = vertex_at(ring[i], hint);
      hint = v[i]->face();
    }
    const bool ccw = signed_area(ring) > 0;
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const CDT::Vertex_handle p = v[i], q = v[(i + 1) % ring.size()];
      if (p == q) continue;
      cdt.insert_constraint(p, q);
      ring_edges.push_back(ccw ? RingEdge{p, q, a} : RingEdge{q, p, a});
    }
  }
  // Joint pieces too: a joint tip that ends inside an element is no edge of an atom
  // ring, but no particle edge (no future link) may cross it.
  for (Id e : elements) {
    for (const Segment& s : cut.elements[e].joint_faces) {
      const CDT::Vertex_handle p = vertex_at(s.a, CDT::Face_handle()), q = vertex_at(s.b, p->face());
      if (p != q) cdt.insert_constraint(p, q);
    }
  }

  // The domain to refine: regions inside a selected atom. Holes, the outside and
  // unselected elements stay unrefined (their constrained edges may still be split).
  // A face wrongly in the domain would be fatal: a sliver's circumcenter is far away or
  // not finite (CGAL then fails on a NaN point).
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->set_in_domain(false);
  for (const auto& fa : atoms_of_faces(cdt, ring_edges)) fa.first->set_in_domain(true);
  CGAL::Delaunay_mesher_2<CDT, MeshCriteria> mesher(cdt, criteria);
  mesher.init(true);  // keep our marks
  mesher.refine_mesh();

  // Assign the final triangles (refinement split the ring edges, never a region across
  // one); number the vertices they use in storage order.
  const auto face_atoms = atoms_of_faces(cdt, ring_edges);
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) v->info() = -1;
  for (const auto& fa : face_atoms)
    for (int k = 0; k < 3; ++k) fa.first->vertex(k)->info() = 0;
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) {
    if (v->info() < 0) continue;
    v->info() = static_cast<Id>(out.nodes.size());
    out.nodes.emplace_back(v->point().x(), v->point().y());
  }
  // Triangles region by region (a deterministic walk in ring-edge order).
  for (const auto& [f, atom] : face_atoms) {
    out.triangles.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
    out.element.push_back(atom_element[atom]);
  }
  return out;
}

}  // namespace

ParticleMesh mesh_elements(const CutResult& cut, const std::vector<Id>& elements, double particle_size) {
  if (!(particle_size > 0) || !std::isfinite(particle_size)) {
    std::ostringstream s;
    s << "particle size must be positive and finite, but it is " << particle_size;
    throw InputError(s.str());
  }
  return mesh_with(cut, elements, Criteria(0.125, particle_size));
}

ParticleMesh mesh_elements(const CutResult& cut, const std::vector<Id>& elements, const SizeField& particle_size) {
  return mesh_with(cut, elements, SizeFieldCriteria<CDT>(particle_size));
}

}  // namespace nmmkit::geometry
