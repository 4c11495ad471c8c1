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

#include "geometry/error.hpp"
#include "geometry/polygon.hpp"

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
using Mesher = CGAL::Delaunay_mesher_2<CDT, Criteria>;

/// The atom containing a point, among the atoms of the selected elements: a uniform grid
/// over atom bounding boxes, then the crossing-parity test.
class AtomLocator {
 public:
  AtomLocator(const CutResult& cut, const std::vector<Id>& atoms) : cut_(&cut) {
    std::vector<BBox> boxes;
    boxes.reserve(atoms.size());
    for (Id a : atoms) {
      boxes.push_back(bbox(cut.atoms[a].ring));
      box_.add(boxes.back().min);
      box_.add(boxes.back().max);
    }
    const double extent = std::max({box_.width(), box_.height(), 1e-300});
    const int n = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(atoms.size()))));
    cell_ = extent / n;
    nx_ = std::max(1, static_cast<int>(std::ceil(box_.width() / cell_)));
    ny_ = std::max(1, static_cast<int>(std::ceil(box_.height() / cell_)));
    cells_.assign(static_cast<std::size_t>(nx_) * ny_, {});
    for (std::size_t i = 0; i < atoms.size(); ++i) {
      const int x0 = cell(boxes[i].min.x(), box_.min.x(), nx_), x1 = cell(boxes[i].max.x(), box_.min.x(), nx_);
      const int y0 = cell(boxes[i].min.y(), box_.min.y(), ny_), y1 = cell(boxes[i].max.y(), box_.min.y(), ny_);
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) cells_[static_cast<std::size_t>(y) * nx_ + x].push_back(atoms[i]);
    }
  }

  /// The atom whose ring contains p, or -1.
  Id locate(const Vec2& p) const {
    if (!box_.contains(p)) return -1;
    const int x = cell(p.x(), box_.min.x(), nx_), y = cell(p.y(), box_.min.y(), ny_);
    for (Id a : cells_[static_cast<std::size_t>(y) * nx_ + x]) {
      if (contains(cut_->atoms[a].ring, p)) return a;
    }
    return -1;
  }

 private:
  int cell(double v, double lo, int n) const {
    return std::clamp(static_cast<int>((v - lo) / cell_), 0, n - 1);
  }
  const CutResult* cut_;
  BBox box_;
  double cell_ = 1;
  int nx_ = 1, ny_ = 1;
  std::vector<std::vector<Id>> cells_;
};

/// Labels the connected regions of finite faces (neighbours across unconstrained edges).
/// Each region lies in one atom, so one point of it decides its atom: the centroid of
/// its largest face, the one farthest from rounding trouble. Returns every finite face
/// with its atom (-1: outside the selected atoms).
std::vector<std::pair<CDT::Face_handle, Id>> atoms_of_faces(CDT& cdt, const AtomLocator& locator) {
  std::vector<std::pair<CDT::Face_handle, Id>> result;
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info() = 0;
  std::vector<CDT::Face_handle> region, stack;
  for (auto start = cdt.finite_faces_begin(); start != cdt.finite_faces_end(); ++start) {
    if (start->info() != 0) continue;
    region.clear();
    stack.assign(1, start);
    start->info() = 1;
    CDT::Face_handle best;
    double best_area = -1;
    while (!stack.empty()) {
      const CDT::Face_handle f = stack.back();
      stack.pop_back();
      region.push_back(f);
      const double a = CGAL::area(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point());
      if (a > best_area) {
        best_area = a;
        best = f;
      }
      for (int i = 0; i < 3; ++i) {
        const CDT::Face_handle n = f->neighbor(i);
        if (f->is_constrained(i) || cdt.is_infinite(n) || n->info() != 0) continue;
        n->info() = 1;
        stack.push_back(n);
      }
    }
    const auto& a = best->vertex(0)->point();
    const auto& b = best->vertex(1)->point();
    const auto& c = best->vertex(2)->point();
    const Id atom = locator.locate(Vec2((a.x() + b.x() + c.x()) / 3, (a.y() + b.y() + c.y()) / 3));
    for (const auto& f : region) result.emplace_back(f, atom);
  }
  return result;
}

}  // namespace

ParticleMesh mesh_elements(const CutResult& cut, const std::vector<Id>& elements,
                           double particle_size) {
  if (!(particle_size > 0) || !std::isfinite(particle_size)) {
    std::ostringstream s;
    s << "particle size must be positive and finite, but it is " << particle_size;
    throw InputError(s.str());
  }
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
  for (Id a : atoms) {
    const Polygon& ring = cut.atoms[a].ring;
    std::vector<CDT::Vertex_handle> v(ring.size());
    CDT::Face_handle hint;
    for (std::size_t i = 0; i < ring.size(); ++i) {
      v[i] = vertex_at(ring[i], hint);
      hint = v[i]->face();
    }
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const CDT::Vertex_handle p = v[i], q = v[(i + 1) % ring.size()];
      if (p != q) cdt.insert_constraint(p, q);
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
  const AtomLocator locator(cut, atoms);
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->set_in_domain(false);
  for (const auto& [f, atom] : atoms_of_faces(cdt, locator)) f->set_in_domain(atom >= 0);
  Mesher mesher(cdt, Criteria(0.125, particle_size));
  mesher.init(true);  // keep our marks
  mesher.refine_mesh();

  // Assign the final triangles; number the vertices they use in storage order.
  const auto face_atoms = atoms_of_faces(cdt, locator);
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) v->info() = -1;
  for (const auto& [f, atom] : face_atoms) {
    if (atom < 0) continue;
    for (int k = 0; k < 3; ++k) f->vertex(k)->info() = 0;
  }
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) {
    if (v->info() < 0) continue;
    v->info() = static_cast<Id>(out.nodes.size());
    out.nodes.emplace_back(v->point().x(), v->point().y());
  }
  // Triangles region by region (a deterministic walk from the storage order).
  for (const auto& [f, atom] : face_atoms) {
    if (atom < 0) continue;
    out.triangles.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
    out.element.push_back(atom_element[atom]);
  }
  return out;
}

}  // namespace nmmkit::geometry
