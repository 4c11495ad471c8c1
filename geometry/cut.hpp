#pragma once
// Cover cutting (docs/design.md): the mathematical cover, cut by holes and joints, gives
// atoms, physical covers and manifold elements.
//
// Only triangles whose interior a hole or joint segment meets go through a local CGAL
// arrangement; every other triangle inside the domain is one atom and one element.
#include <array>
#include <vector>

#include "geometry/domain.hpp"
#include "geometry/mesh.hpp"

namespace nmmkit::geometry {

/// A piece of the domain boundary or of a joint face, oriented with the material to its
/// left (so the outward normal is (dy, -dx)/length).
struct Segment {
  Vec2 a, b;
  Id curve;  // index into CutResult::curves
};

/// A face of the arrangement inside the domain; it lies in exactly one mesh triangle.
struct Atom {
  Id triangle;
  Polygon ring;
};

/// Atoms of one triangle that share a physical cover at each of the triangle's nodes.
struct ManifoldElement {
  Id triangle;
  std::array<Id, 3> covers;  // physical cover for triangle node 0, 1, 2
  std::vector<Id> atoms;
  std::vector<Segment> boundary;  // outer-edge and hole pieces of the element
  std::vector<Segment> joint_faces;  // joint pieces touching the element (one per face)
  double area = 0;
};

struct PhysicalCover {
  Id node;  // the mathematical-cover node (patch) it belongs to
};

struct CutResult {
  TriangleMesh mesh;
  std::vector<Curve> curves;
  std::vector<Atom> atoms;
  std::vector<PhysicalCover> covers;
  std::vector<ManifoldElement> elements;
  std::vector<Id> element_block;  // connected set of elements (sharing covers)
  Id n_blocks = 0;
  Id n_cut_triangles = 0;  // triangles that went through an arrangement
  Id n_dropped_slivers = 0;  // atoms below 1e-10 of their triangle's area, left out
};

/// Cuts `mesh` (a mesh of domain.outer) by the holes and joints of a validated domain.
CutResult cut(const DomainSpec& domain, TriangleMesh mesh);

/// P1 weights of mesh triangle t at x (the partition of unity; may be outside [0,1]
/// for x outside t).
std::array<double, 3> triangle_weights(const TriangleMesh& mesh, Id t, const Vec2& x);

}  // namespace nmmkit::geometry
