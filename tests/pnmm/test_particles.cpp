// PNMM particles and particle integration (issue 4, first step): the particle mesh of a
// cut model tiles every element exactly and conforms across element boundaries, and
// particle-integrated element matrices equal the exact NMM ones for homogeneous material.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "geometry/cut.hpp"
#include "geometry/domain.hpp"
#include "common/input_error.hpp"
#include "geometry/mesh.hpp"
#include "geometry/particle_mesh.hpp"
#include "geometry/polygon.hpp"
#include "nmm/cover_space.hpp"
#include "nmm/elasticity.hpp"
#include "nmm/element_integrals.hpp"
#include "pnmm/particle_integrals.hpp"
#include "pnmm/particles.hpp"

namespace nmmkit::pnmm {
namespace {

using geometry::CutResult;
using geometry::ParticleMesh;

Polygon circle(const Vec2& c, double r, int n) {
  Polygon p;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n;
    p.push_back(c + r * Vec2(std::cos(t), std::sin(t)));
  }
  return p;
}

/// A 10 × 10 plate with a circular hole, a joint across the plate and a joint that ends
/// inside at both tips.
geometry::DomainSpec plate() {
  geometry::DomainSpec d;
  d.outer = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  d.edge_names = {"bottom", "right", "top", "left"};
  d.holes.push_back({circle({4, 6}, 1.5, 32), "tunnel", 1});
  d.joints.push_back({{{0, 2.3}, {10, 3.1}}, "full", "", 2});
  d.joints.push_back({{{6.5, 7.2}, {9.0, 8.4}}, "partial", "", 3});
  return geometry::validate_domain(d);
}

struct Model {
  geometry::DomainSpec domain = plate();
  CutResult cut = geometry::cut(domain, geometry::mesh_polygon(domain.outer, [](const Vec2&) { return 1.5; }));
};

const Model& model() {
  static const Model m;
  return m;
}

std::vector<Id> all_elements(const CutResult& cut) {
  std::vector<Id> e(cut.elements.size());
  for (Id i = 0; i < static_cast<Id>(e.size()); ++i) e[i] = i;
  return e;
}

constexpr double kParticleSize = 0.4;

const ParticleMesh& full_mesh() {
  static const ParticleMesh m = geometry::mesh_elements(model().cut, all_elements(model().cut), kParticleSize);
  return m;
}

double triangle_area(const ParticleMesh& m, Id t) {
  const auto& tri = m.triangles[t];
  const Vec2 ab = m.nodes[tri[1]] - m.nodes[tri[0]], ac = m.nodes[tri[2]] - m.nodes[tri[0]];
  return (ab.x() * ac.y() - ab.y() * ac.x()) / 2;
}

bool on_segment(const Vec2& p, const geometry::Segment& s, double tol) {
  return geometry::distance2_to_segment(p, s.a, s.b) <= tol * tol;
}

bool edge_on_any(const Vec2& a, const Vec2& b, const std::vector<geometry::Segment>& segments) {
  for (const auto& s : segments)
    if (on_segment(a, s, 1e-9) && on_segment(b, s, 1e-9)) return true;
  return false;
}

double total_length(const std::vector<geometry::Segment>& segments) {
  double sum = 0;
  for (const auto& s : segments) sum += (s.b - s.a).norm();
  return sum;
}

/// Every undirected particle edge with the triangles that use it.
std::map<std::pair<Id, Id>, std::vector<Id>> edge_users(const ParticleMesh& m) {
  std::map<std::pair<Id, Id>, std::vector<Id>> users;
  for (Id t = 0; t < static_cast<Id>(m.triangles.size()); ++t)
    for (int k = 0; k < 3; ++k) {
      const Id a = m.triangles[t][k], b = m.triangles[t][(k + 1) % 3];
      users[{std::min(a, b), std::max(a, b)}].push_back(t);
    }
  return users;
}

TEST(ParticleMesh, AreasSumToElementAndDomainAreas) {
  const CutResult& cut = model().cut;
  const ParticleMesh& m = full_mesh();
  ASSERT_GT(cut.n_cut_triangles, 0);
  ASSERT_GT(m.triangles.size(), 4 * cut.elements.size());  // refined below the cover size
  ASSERT_EQ(m.element.size(), m.triangles.size());
  std::vector<double> sum(cut.elements.size(), 0.0);
  double total = 0;
  for (Id t = 0; t < static_cast<Id>(m.triangles.size()); ++t) {
    const double a = triangle_area(m, t);
    ASSERT_GT(a, 0.0) << "triangle " << t;
    sum[m.element[t]] += a;
    total += a;
  }
  for (Id e = 0; e < static_cast<Id>(cut.elements.size()); ++e) {
    EXPECT_NEAR(sum[e], cut.elements[e].area, 1e-12 * cut.elements[e].area) << "element " << e;
  }
  const double area = geometry::domain_area(model().domain);
  EXPECT_NEAR(total, area, 1e-12 * area);
}

TEST(ParticleMesh, TrianglesAreNoLargerThanTheParticleSize) {
  const ParticleMesh& m = full_mesh();
  for (const auto& tri : m.triangles)
    for (int k = 0; k < 3; ++k)
      EXPECT_LE((m.nodes[tri[k]] - m.nodes[tri[(k + 1) % 3]]).norm(), kParticleSize * (1 + 1e-9));
}

TEST(ParticleMesh, ConformsAcrossElementBoundaries) {
  const CutResult& cut = model().cut;
  const ParticleMesh& m = full_mesh();
  double once_length = 0, joint_length = 0, element_joint_length = 0, element_boundary_length = 0;
  Id n_once = 0, n_across_elements = 0;
  for (const auto& [edge, users] : edge_users(m)) {
    ASSERT_LE(users.size(), 2u) << "edge " << edge.first << "-" << edge.second;
    const Vec2 &a = m.nodes[edge.first], &b = m.nodes[edge.second];
    if (users.size() == 1) {
      // A particle edge used once lies on the domain boundary (outer edge or hole).
      ++n_once;
      once_length += (b - a).norm();
      EXPECT_TRUE(edge_on_any(a, b, cut.elements[m.element[users[0]]].boundary))
          << "free edge (" << a.transpose() << ") - (" << b.transpose() << ")";
      continue;
    }
    if (m.element[users[0]] != m.element[users[1]]) ++n_across_elements;
    for (Id t : users) {
      if (edge_on_any(a, b, cut.elements[m.element[t]].joint_faces)) joint_length += (b - a).norm();
    }
  }
  for (const auto& e : cut.elements) {
    element_boundary_length += total_length(e.boundary);
    element_joint_length += total_length(e.joint_faces);
  }
  EXPECT_GT(n_once, 0);
  EXPECT_GT(n_across_elements, 0);
  // The free edges are exactly the domain boundary; each joint face (the dangling tips
  // of the partial joint included) is covered by particle edges of its element.
  EXPECT_NEAR(once_length, element_boundary_length, 1e-12 * element_boundary_length);
  ASSERT_GT(element_joint_length, 0.0);
  EXPECT_NEAR(joint_length, element_joint_length, 1e-12 * element_joint_length);
}

TEST(ParticleMesh, SubsetOfElementsConformsAndTilesItsElements) {
  const CutResult& cut = model().cut;
  std::vector<Id> selected;
  for (Id e = 0; e < static_cast<Id>(cut.elements.size()); ++e) {
    const auto& tri = cut.mesh.triangles[cut.elements[e].triangle];
    const Vec2 c = (cut.mesh.nodes[tri[0]] + cut.mesh.nodes[tri[1]] + cut.mesh.nodes[tri[2]]) / 3;
    if ((c - Vec2(4, 4)).norm() < 3.5) selected.push_back(e);
  }
  ASSERT_GT(selected.size(), 10u);
  const ParticleMesh m = geometry::mesh_elements(cut, selected, 0.3);
  std::vector<double> sum(cut.elements.size(), 0.0);
  for (Id t = 0; t < static_cast<Id>(m.triangles.size()); ++t) sum[m.element[t]] += triangle_area(m, t);
  for (Id e = 0; e < static_cast<Id>(cut.elements.size()); ++e) {
    const bool in = std::find(selected.begin(), selected.end(), e) != selected.end();
    EXPECT_NEAR(sum[e], in ? cut.elements[e].area : 0.0, 1e-12 * cut.elements[e].area) << "element " << e;
  }
  for (const auto& [edge, users] : edge_users(m)) ASSERT_LE(users.size(), 2u);
}

/// The PNMM zone of tests/pnmm_model/decks/plate.lua made an annulus: a 4 × 4 plate with a
/// crack, its cover refined around the centre, and the elements whose centroids lie in
/// 0.5 <= |x - (2, 2)| <= 1.3 selected. The selection encloses unselected elements (or
/// the hole), and nearly collinear cover nodes on its jagged outer boundary leave
/// pockets of slivers between the selection and the convex hull; such a pocket once
/// counted as inside (CGAL then refined a sliver and failed on a NaN circumcenter).
void check_annulus_selection(bool with_hole) {
  geometry::DomainSpec d;
  d.outer = {{0, 0}, {4, 0}, {4, 4}, {0, 4}};
  d.edge_names = {"bottom", "right", "top", "left"};
  if (with_hole) d.holes.push_back({circle({2, 2}, 0.5, 32), "hole", 1});
  d.joints.push_back({{{1.2, 1.0}, {2.6, 2.4}}, "J1", "", 2});
  d = geometry::validate_domain(d);
  const CutResult cut = geometry::cut(d, geometry::mesh_polygon(d.outer, [](const Vec2& x) {
    return std::min(0.5, 0.2 + 0.3 * std::max(0.0, (x - Vec2(2, 2)).norm() - 1));
  }));
  std::vector<Id> selected;
  std::vector<char> in(cut.elements.size(), 0);
  Id n_inside = 0;  // unselected elements enclosed by the selection
  double selected_area = 0;
  for (Id e = 0; e < static_cast<Id>(cut.elements.size()); ++e) {
    geometry::Moments m;
    for (Id a : cut.elements[e].atoms) m += geometry::moments(cut.atoms[a].ring);
    const double r = (m.centroid() - Vec2(2, 2)).norm();
    if (r < 0.5) ++n_inside;
    if (r < 0.5 || r > 1.3) continue;
    selected.push_back(e);
    in[e] = 1;
    selected_area += cut.elements[e].area;
  }
  ASSERT_GT(selected.size(), 50u);
  if (!with_hole) {
    ASSERT_GT(n_inside, 0);
  }
  for (double h : {0.08, 0.05, 0.13}) {
    SCOPED_TRACE("particle size " + std::to_string(h));
    const ParticleMesh m = geometry::mesh_elements(cut, selected, h);
    ASSERT_EQ(m.element.size(), m.triangles.size());
    std::vector<double> sum(cut.elements.size(), 0.0);
    double total = 0;
    for (Id t = 0; t < static_cast<Id>(m.triangles.size()); ++t) {
      const double a = triangle_area(m, t);
      ASSERT_GT(a, 1e-9 * h * h) << "triangle " << t << " is a sliver";  // no pocket of slivers
      const Id e = m.element[t];
      ASSERT_TRUE(e >= 0 && e < static_cast<Id>(cut.elements.size()) && in[e]) << "triangle " << t;
      sum[e] += a;
      total += a;
      // Refined triangles are well shaped: the centroid is far from any atom edge.
      const auto& tri = m.triangles[t];
      const Vec2 c = (m.nodes[tri[0]] + m.nodes[tri[1]] + m.nodes[tri[2]]) / 3;
      bool inside = false;
      for (Id at : cut.elements[e].atoms) inside = inside || geometry::contains(cut.atoms[at].ring, c);
      EXPECT_TRUE(inside) << "triangle " << t << " (centroid " << c.transpose() << ") is outside element " << e;
    }
    for (Id e : selected) {
      EXPECT_NEAR(sum[e], cut.elements[e].area, 1e-12 * cut.elements[e].area) << "element " << e;
    }
    EXPECT_NEAR(total, selected_area, 1e-12 * selected_area);
    for (const auto& [edge, users] : edge_users(m)) ASSERT_LE(users.size(), 2u);
  }
}

TEST(ParticleMesh, AnnulusSelectionTilesItsElements) { check_annulus_selection(false); }

TEST(ParticleMesh, AnnulusSelectionAroundAHoleTilesItsElements) { check_annulus_selection(true); }

TEST(ParticleMesh, RejectsBadInput) {
  const CutResult& cut = model().cut;
  EXPECT_THROW(geometry::mesh_elements(cut, {0}, 0.0), InputError);
  EXPECT_THROW(geometry::mesh_elements(cut, {0}, std::nan("")), InputError);
  EXPECT_THROW(geometry::mesh_elements(cut, {static_cast<Id>(cut.elements.size())}, 0.5), InputError);
  EXPECT_THROW(geometry::mesh_elements(cut, {0, 0}, 0.5), InputError);
  EXPECT_TRUE(geometry::mesh_elements(cut, {}, 0.5).triangles.empty());
}

Particles full_particles() {
  return make_particles(full_mesh(), model().cut, [](const Vec2& x) { return x.x() < 5 ? 0 : 1; });
}

TEST(Particles, FieldsFollowTheMesh) {
  const CutResult& cut = model().cut;
  const Particles p = full_particles();
  ASSERT_EQ(p.size(), static_cast<Id>(full_mesh().triangles.size()));
  ASSERT_EQ(p.element_start.size(), cut.elements.size() + 1);
  EXPECT_EQ(p.element_start.back(), p.size());
  for (Id e = 0; e < static_cast<Id>(cut.elements.size()); ++e) {
    EXPECT_GT(p.end(e), p.begin(e)) << "element " << e << " has no particle";
    for (Id i = p.begin(e); i < p.end(e); ++i) EXPECT_EQ(p.element[i], e);
  }
  for (Id i = 0; i < p.size(); ++i) {
    EXPECT_DOUBLE_EQ(p.radius[i], std::sqrt(p.area[i] / M_PI));
    EXPECT_EQ(p.block[i], cut.element_block[p.element[i]]);
    EXPECT_EQ(p.material[i], p.centroid[i].x() < 5 ? 0 : 1);
    const auto& n = p.nodes[i];
    EXPECT_LT((p.centroid[i] - (p.vertices[n[0]] + p.vertices[n[1]] + p.vertices[n[2]]) / 3).norm(), 1e-14);
  }
}

TEST(Particles, CentroidLiesInsideItsElement) {
  const CutResult& cut = model().cut;
  const Particles p = full_particles();
  for (Id i = 0; i < p.size(); ++i) {
    bool inside = false;
    for (Id a : cut.elements[p.element[i]].atoms) inside = inside || geometry::contains(cut.atoms[a].ring, p.centroid[i]);
    EXPECT_TRUE(inside) << "particle " << i << " at " << p.centroid[i].transpose();
  }
}

double relative(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).norm() / b.norm(); }

TEST(ParticleIntegrals, HomogeneousMaterialGivesTheExactNmmMatrices) {
  const CutResult& cut = model().cut;
  const Particles p = full_particles();
  const nmm::CoverSpace space(cut);
  const Eigen::Matrix3d D = nmm::elasticity_matrix(30e9, 0.25, nmm::Plane::Strain);
  const std::vector<Eigen::Matrix3d> Dp(p.size(), D);
  const Vec2 g(0.3, -9.81 * 2700);
  const std::vector<Vec2> bp(p.size(), g);
  const Eigen::Vector3d s0(-1e6, -2e6, 3e5);
  const std::vector<Eigen::Vector3d> s0p(p.size(), s0);
  const std::vector<double> rho(p.size(), 2700.0);
  const double t = 0.7;
  for (Id e = 0; e < space.n_elements(); ++e) {
    EXPECT_LE(relative(particle_stiffness(space, e, element_particle_range(p, e), p, Dp, t), nmm::stiffness(space, e, D, t)), 1e-12) << e;
    EXPECT_LE(relative(particle_body_force(space, e, element_particle_range(p, e), p, bp, t), nmm::body_force(space, e, g, t)), 1e-12) << e;
    EXPECT_LE(relative(particle_body_force(space, e, element_particle_range(p, e), p, g, t), nmm::body_force(space, e, g, t)), 1e-12) << e;
    EXPECT_LE(relative(particle_initial_stress_force(space, e, element_particle_range(p, e), p, s0p, t),
                       nmm::initial_stress_force(space, e, s0, t)), 1e-12) << e;
    EXPECT_LE(relative(particle_lumped_mass(space, e, element_particle_range(p, e), p, rho, t), nmm::lumped_mass(space, e, 2700.0, t)), 1e-12) << e;
  }
}

// The consistent mass integrates each particle triangle exactly (particle_integrals.hpp),
// so for one density it is the exact NMM element mass; its rows sum to the lumped mass.
TEST(ParticleIntegrals, ConsistentMassIsExactForHomogeneousDensity) {
  const CutResult& cut = model().cut;
  const Particles p = full_particles();
  const nmm::CoverSpace space(cut);
  const std::vector<double> rho(p.size(), 2700.0);
  for (Id e = 0; e < space.n_elements(); ++e) {
    const auto ids = element_particle_range(p, e);
    const nmm::Matrix6d M = particle_consistent_mass(space, e, ids, p, rho, 0.7);
    EXPECT_LE(relative(M, nmm::consistent_mass(space, e, 2700.0, 0.7)), 1e-12) << e;
    const nmm::Vector6d rows = M.rowwise().sum();
    EXPECT_LE(relative(rows, particle_lumped_mass(space, e, ids, p, rho, 0.7)), 1e-12) << e;
  }
}

TEST(ParticleIntegrals, PerParticleMaterialSumsOverParticles) {
  const CutResult& cut = model().cut;
  const Particles p = full_particles();
  const nmm::CoverSpace space(cut);
  std::vector<Eigen::Matrix3d> Dp(p.size());
  for (Id i = 0; i < p.size(); ++i)
    Dp[i] = nmm::elasticity_matrix(p.material[i] == 0 ? 10e9 : 50e9, 0.2, nmm::Plane::Stress);
  for (Id e = 0; e < space.n_elements(); ++e) {
    nmm::Matrix6d naive = nmm::Matrix6d::Zero();
    for (Id i = p.begin(e); i < p.end(e); ++i) naive += space.B(e).transpose() * Dp[i] * space.B(e) * p.area[i];
    EXPECT_LE(relative(particle_stiffness(space, e, element_particle_range(p, e), p, Dp, 1.0), naive), 1e-12) << e;
  }
}

}  // namespace
}  // namespace nmmkit::pnmm
