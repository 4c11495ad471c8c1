#include "pnmm/particles.hpp"

#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace nmmkit::pnmm {

Particles make_particles(const geometry::ParticleMesh& mesh, const geometry::CutResult& cut,
                         const MaterialAt& material_at) {
  const Id n_elements = static_cast<Id>(cut.elements.size());
  const Id n = static_cast<Id>(mesh.triangles.size());
  if (mesh.element.size() != mesh.triangles.size()) {
    throw std::invalid_argument("make_particles: one element id per triangle expected");
  }
  // Counting sort by element.
  Particles p;
  p.element_start.assign(static_cast<std::size_t>(n_elements) + 1, 0);
  for (Id t = 0; t < n; ++t) {
    const Id e = mesh.element[t];
    if (e < 0 || e >= n_elements) {
      throw std::invalid_argument("make_particles: triangle " + std::to_string(t) +
                                  " has element " + std::to_string(e) + ", out of range");
    }
    ++p.element_start[e + 1];
  }
  std::partial_sum(p.element_start.begin(), p.element_start.end(), p.element_start.begin());
  std::vector<Id> order(n);
  {
    std::vector<Id> next(p.element_start.begin(), p.element_start.end() - 1);
    for (Id t = 0; t < n; ++t) order[next[mesh.element[t]]++] = t;
  }

  p.centroid.resize(n);
  p.area.resize(n);
  p.radius.resize(n);
  p.element.resize(n);
  p.material.resize(n);
  p.block.resize(n);
  p.nodes.resize(n);
  p.vertices = mesh.nodes;
  for (Id i = 0; i < n; ++i) {
    const Id t = order[i];
    const auto& tri = mesh.triangles[t];
    const Vec2 &a = mesh.nodes[tri[0]], &b = mesh.nodes[tri[1]], &c = mesh.nodes[tri[2]];
    const Vec2 ab = b - a, ac = c - a;
    const double area = (ab.x() * ac.y() - ab.y() * ac.x()) / 2;
    if (!(area > 0)) {
      throw std::invalid_argument("make_particles: triangle " + std::to_string(t) +
                                  " is degenerate or clockwise");
    }
    p.centroid[i] = (a + b + c) / 3;
    p.area[i] = area;
    p.radius[i] = std::sqrt(area / M_PI);
    p.element[i] = mesh.element[t];
    p.material[i] = material_at ? material_at(p.centroid[i]) : 0;
    p.block[i] = cut.element_block.empty() ? 0 : cut.element_block[mesh.element[t]];
    p.nodes[i] = tri;
  }
  return p;
}

}  // namespace nmmkit::pnmm
