#pragma once
// CGAL Delaunay-mesher criteria with a size field (internal to geometry/: mesh.cpp and
// particle_mesh.cpp), for any constrained Delaunay triangulation type CDT.
#include <CGAL/Mesh_2/Face_badness.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/input_error.hpp"
#include "geometry/mesh.hpp"

namespace nmmkit::geometry {

// Refinement criteria for CGAL's Delaunay mesher (the model of DelaunayMeshCriteria_2,
// written after Delaunay_mesh_size_criteria_2 but with a size field). A face is
//   imperatively bad when its longest edge ℓ exceeds h(centroid): ℓ² / h² > 1;
//   bad when its smallest angle θ is too small: sin²θ < B (B = 0.125: θ ≈ 20.7°),
// with sin²θ = (2A)² / (ℓ₁² ℓ₂²), A the area and ℓ₁ ≥ ℓ₂ the two longest edges (the
// smallest angle lies between them).
template <class CDT>
class SizeFieldCriteria {
  using K = typename CDT::Geom_traits;

 public:
  static constexpr double kShapeBound = 0.125;

  struct Quality {
    double squared_sine = 1;  // sin² of the smallest angle
    double size_ratio = 0;    // ℓ² / h(centroid)²
    // CGAL refines the smallest Quality first: oversized faces, largest first, then
    // the worst-shaped faces.
    bool operator<(const Quality& q) const {
      const bool big = size_ratio > 1, q_big = q.size_ratio > 1;
      if (big != q_big) return big;
      if (big) return size_ratio > q.size_ratio;
      return squared_sine < q.squared_sine;
    }
  };

  class Is_bad {
   public:
    Is_bad(const SizeField* h, double scale) : h_(h), scale_(scale) {}

    CGAL::Mesh_2::Face_badness operator()(const Quality q) const {
      if (q.size_ratio > 1) return CGAL::Mesh_2::IMPERATIVELY_BAD;
      if (q.squared_sine < kShapeBound) return CGAL::Mesh_2::BAD;
      return CGAL::Mesh_2::NOT_BAD;
    }

    CGAL::Mesh_2::Face_badness operator()(const typename CDT::Face_handle& fh, Quality& q) const {
      const typename K::Point_2& a = fh->vertex(0)->point();
      const typename K::Point_2& b = fh->vertex(1)->point();
      const typename K::Point_2& c = fh->vertex(2)->point();
      double l2[3] = {CGAL::squared_distance(b, c), CGAL::squared_distance(c, a),
                      CGAL::squared_distance(a, b)};
      std::sort(l2, l2 + 3);
      const Vec2 centroid((a.x() + b.x() + c.x()) / 3, (a.y() + b.y() + c.y()) / 3);
      const double h = scale_ * (*h_)(centroid);
      if (!(h > 0) || !std::isfinite(h)) {
        std::ostringstream s;
        s << "mesh size must be positive and finite, but h(" << centroid.x() << ", " << centroid.y()
          << ") = " << h << "; fix the size field";
        throw InputError(s.str());
      }
      const double twice_area = CGAL::area(a, b, c) * 2;
      q.size_ratio = l2[2] / (h * h);
      q.squared_sine = twice_area * twice_area / (l2[2] * l2[1]);
      return (*this)(q);
    }

   private:
    const SizeField* h_;
    double scale_;
  };

  /// Targets edges of scale · h(x).
  explicit SizeFieldCriteria(const SizeField& h, double scale = 1) : h_(&h), scale_(scale) {}
  Is_bad is_bad_object() const { return Is_bad(h_, scale_); }

 private:
  const SizeField* h_;
  double scale_;
};

}  // namespace nmmkit::geometry
