// PNMM fracture building blocks: links (shared particle edges), link strength (JHB rate
// form), Weibull heterogeneity and the fracture topology (element and cover splitting).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <stdexcept>
#include <utility>

#include "geometry/cut.hpp"
#include "geometry/domain.hpp"
#include "geometry/mesh.hpp"
#include "geometry/particle_mesh.hpp"
#include "geometry/polygon.hpp"
#include "pnmm/link_measures.hpp"
#include "pnmm/links.hpp"
#include "pnmm/particles.hpp"
#include "pnmm/strength.hpp"
#include "pnmm/topology.hpp"
#include "pnmm/weibull.hpp"

namespace nmmkit::pnmm {
namespace {

using geometry::CutResult;
using geometry::ParticleMesh;

// ---------------------------------------------------------------- models

geometry::DomainSpec square() {
  geometry::DomainSpec d;
  d.outer = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  d.edge_names = {"bottom", "right", "top", "left"};
  return geometry::validate_domain(d);
}

/// A 10 × 10 plate with a joint across it (two blocks) and one that ends inside.
geometry::DomainSpec jointed() {
  geometry::DomainSpec d = square();
  d.joints.push_back({{{0, 2.3}, {10, 3.1}}, "full", "", 2});
  d.joints.push_back({{{6.5, 7.2}, {9.0, 8.4}}, "partial", "", 3});
  return geometry::validate_domain(d);
}

constexpr double kCoverSize = 1.5, kParticleSize = 0.4;

struct Model {
  geometry::DomainSpec domain;
  CutResult cut;
  ParticleMesh mesh;
  explicit Model(geometry::DomainSpec d, bool zone_band = false)
      : domain(std::move(d)),
        cut(geometry::cut(domain, geometry::mesh_polygon(domain.outer, [](const Vec2&) { return kCoverSize; }))) {
    std::vector<Id> selected;
    for (Id e = 0; e < static_cast<Id>(cut.elements.size()); ++e) {
      const auto& tri = cut.mesh.triangles[cut.elements[e].triangle];
      const double cx = (cut.mesh.nodes[tri[0]].x() + cut.mesh.nodes[tri[1]].x() + cut.mesh.nodes[tri[2]].x()) / 3;
      // The band model is a PNMM zone 3 < x < 7 inside an NMM model.
      if (!zone_band || (cx > 3 && cx < 7)) selected.push_back(e);
    }
    mesh = geometry::mesh_elements(cut, selected, kParticleSize);
  }
};

const Model& square_model() {
  static const Model m(square());
  return m;
}
const Model& jointed_model() {
  static const Model m(jointed());
  return m;
}
const Model& band_model() {
  static const Model m(square(), true);
  return m;
}

Particles particles_of(const Model& m) { return make_particles(m.mesh, m.cut); }

/// Every undirected particle edge (vertex pair) with the particles that use it.
std::map<std::pair<Id, Id>, std::vector<Id>> edge_users(const Particles& p) {
  std::map<std::pair<Id, Id>, std::vector<Id>> users;
  for (Id i = 0; i < p.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      const Id a = p.nodes[i][k], b = p.nodes[i][(k + 1) % 3];
      users[{std::min(a, b), std::max(a, b)}].push_back(i);
    }
  return users;
}

bool edge_on_any(const Vec2& a, const Vec2& b, const std::vector<geometry::Segment>& segments) {
  const double tol = 1e-9 * (b - a).norm();
  for (const auto& s : segments)
    if (geometry::distance2_to_segment(a, s.a, s.b) <= tol * tol &&
        geometry::distance2_to_segment(b, s.a, s.b) <= tol * tol)
      return true;
  return false;
}

// ---------------------------------------------------------------- links

void expect_well_formed(const Links& links, const Particles& p) {
  ASSERT_EQ(links.link_start.size(), static_cast<std::size_t>(p.size()) + 1);
  ASSERT_EQ(links.link_ids.size(), 2 * static_cast<std::size_t>(links.size()));
  for (Id l = 0; l < links.size(); ++l) {
    EXPECT_LT(links.a[l], links.b[l]);
    if (l > 0) {
      EXPECT_LT(std::make_pair(links.a[l - 1], links.b[l - 1]), std::make_pair(links.a[l], links.b[l]));
    }
    const Vec2 d = links.q[l] - links.p[l];
    EXPECT_NEAR(links.length[l], d.norm(), 1e-14);
    EXPECT_NEAR(links.normal[l].norm(), 1.0, 1e-14);
    EXPECT_NEAR(links.normal[l].dot(d), 0.0, 1e-14 * d.norm());
    EXPECT_GT(links.normal[l].dot(p.centroid[links.b[l]] - p.centroid[links.a[l]]), 0.0) << "link " << l;
    EXPECT_EQ(links.state[l], LinkState::Intact);
    EXPECT_EQ(links.failure_time[l], 0.0);
    EXPECT_EQ(links.other(l, links.a[l]), links.b[l]);
    EXPECT_EQ(links.other(l, links.b[l]), links.a[l]);
  }
  for (Id i = 0; i < p.size(); i += 37) {  // the quadratic reference on a sample of particles
    std::vector<Id> expected;
    for (Id l = 0; l < links.size(); ++l)
      if (links.a[l] == i || links.b[l] == i) expected.push_back(l);
    const std::vector<Id> got(links.link_ids.begin() + links.link_start[i], links.link_ids.begin() + links.link_start[i + 1]);
    EXPECT_EQ(got, expected) << "particle " << i;
  }
}

TEST(Links, EveryInteriorEdgeOfAJointFreeMeshIsOneLink) {
  const Particles p = particles_of(square_model());
  const Links links = make_links(p, square_model().cut);
  Id n_boundary = 0;
  double shared_length = 0;
  std::set<std::pair<Id, Id>> shared;
  for (const auto& [edge, users] : edge_users(p)) {
    ASSERT_LE(users.size(), 2u);
    if (users.size() == 1) {
      ++n_boundary;
    } else {
      shared.insert({users[0], users[1]});
      shared_length += (p.vertices[edge.first] - p.vertices[edge.second]).norm();
    }
  }
  ASSERT_EQ((3 * p.size() - n_boundary) % 2, 0);
  EXPECT_EQ(links.size(), (3 * p.size() - n_boundary) / 2);
  std::set<std::pair<Id, Id>> linked;
  for (Id l = 0; l < links.size(); ++l) linked.insert({links.a[l], links.b[l]});
  EXPECT_EQ(linked, shared);
  const double length = std::accumulate(links.length.begin(), links.length.end(), 0.0);
  EXPECT_NEAR(length, shared_length, 1e-12 * shared_length);
  expect_well_formed(links, p);
  EXPECT_EQ(links.count(LinkState::Intact), links.size());
  for (Id i = 0; i < p.size(); ++i) EXPECT_EQ(damage(links, i), 0.0);
}

TEST(Links, NoLinkLiesOnAJointOrJoinsTwoBlocks) {
  const Model& m = jointed_model();
  const Particles p = particles_of(m);
  ASSERT_EQ(m.cut.n_blocks, 2);
  const Links links = make_links(p, m.cut);
  expect_well_formed(links, p);
  Id expected = 0, n_on_joint = 0;
  for (const auto& [edge, users] : edge_users(p)) {
    if (users.size() != 2) continue;
    const Vec2 &a = p.vertices[edge.first], &b = p.vertices[edge.second];
    const bool on_joint = edge_on_any(a, b, m.cut.elements[p.element[users[0]]].joint_faces) ||
                          edge_on_any(a, b, m.cut.elements[p.element[users[1]]].joint_faces);
    n_on_joint += on_joint ? 1 : 0;
    if (!on_joint && p.block[users[0]] == p.block[users[1]]) ++expected;
  }
  EXPECT_GT(n_on_joint, 0);  // the partial joint's faces are shared particle edges
  EXPECT_EQ(links.size(), expected);
  for (Id l = 0; l < links.size(); ++l) {
    EXPECT_EQ(p.block[links.a[l]], p.block[links.b[l]]);
    EXPECT_FALSE(edge_on_any(links.p[l], links.q[l], m.cut.elements[p.element[links.a[l]]].joint_faces));
    EXPECT_FALSE(edge_on_any(links.p[l], links.q[l], m.cut.elements[p.element[links.b[l]]].joint_faces));
  }
}

TEST(Links, ParticlesOfDifferentBlocksAreNeverLinked) {
  Particles p = particles_of(square_model());
  const Links all = make_links(p, square_model().cut);
  Id crossing = 0;
  for (Id l = 0; l < all.size(); ++l) crossing += (p.centroid[all.a[l]].x() < 5) != (p.centroid[all.b[l]].x() < 5);
  ASSERT_GT(crossing, 0);
  for (Id i = 0; i < p.size(); ++i) p.block[i] = p.centroid[i].x() < 5 ? 0 : 1;
  const Links links = make_links(p, square_model().cut);
  EXPECT_EQ(links.size(), all.size() - crossing);
  for (Id l = 0; l < links.size(); ++l) EXPECT_EQ(p.block[links.a[l]], p.block[links.b[l]]);
}

TEST(Links, DamageIsTheBrokenFraction) {
  const Particles p = particles_of(square_model());
  Links links = make_links(p, square_model().cut);
  // An interior particle with three links.
  Id i = 0;
  while (links.link_start[i + 1] - links.link_start[i] != 3) ++i;
  links.state[links.link_ids[links.link_start[i]]] = LinkState::Tension;
  EXPECT_DOUBLE_EQ(damage(links, i), 1.0 / 3);
  links.state[links.link_ids[links.link_start[i] + 1]] = LinkState::Shear;
  EXPECT_DOUBLE_EQ(damage(links, i), 2.0 / 3);
  EXPECT_EQ(links.count(LinkState::Tension), 1);
  EXPECT_EQ(links.count(LinkState::Shear), 1);
  EXPECT_EQ(links.count(LinkState::Intact), links.size() - 2);
  // With all three of its links broken, the crack is the particle's perimeter (its
  // three edges are interior, so each is one link's facet): exact up to rounding.
  links.state[links.link_ids[links.link_start[i] + 2]] = LinkState::Tension;
  double perimeter = 0;
  for (int k = 0; k < 3; ++k) perimeter += (p.vertices[p.nodes[i][(k + 1) % 3]] - p.vertices[p.nodes[i][k]]).norm();
  EXPECT_NEAR(links.broken_length(), perimeter, 1e-14 * perimeter);
  // The damaged area: that particle and its three neighbours (one broken link each).
  double area = p.area[i];
  for (Id k = links.link_start[i]; k < links.link_start[i + 1]; ++k) area += p.area[links.other(links.link_ids[k], i)];
  const LinkMeasures all = measure_links(links, p);
  EXPECT_NEAR(all.damaged_area, area, 1e-14 * area);
  EXPECT_EQ(all.broken, 3);
  EXPECT_EQ(all.tension, 2);
  EXPECT_EQ(all.shear, 1);
  EXPECT_EQ(all.crack_length, links.broken_length());  // the same sum in the same order
  Links none;
  none.link_start = {0, 0};
  EXPECT_EQ(damage(none, 0), 0.0);
}

TEST(Links, TheMeasuresCacheFollowsEveryChangeOfState) {
  // The history's per-step measures come from a cache keyed on the states themselves:
  // a state written anywhere (fracture, a restart) shows, and nothing else recomputes.
  const Particles p = particles_of(square_model());
  Links links = make_links(p, square_model().cut);
  LinkMeasureCache cache;
  EXPECT_EQ(cache.of(links, p).broken, 0);
  EXPECT_EQ(cache.of(links, p).damaged_area, 0.0);
  links.state[7] = LinkState::Shear;
  EXPECT_EQ(cache.of(links, p).shear, 1);
  EXPECT_EQ(cache.of(links, p).crack_length, links.length[7]);
  EXPECT_EQ(cache.of(links, p).damaged_area, p.area[links.a[7]] + p.area[links.b[7]]);
  links.state[7] = LinkState::Tension;  // the same count of broken links, another mode
  EXPECT_EQ(cache.of(links, p).shear, 0);
  EXPECT_EQ(cache.of(links, p).tension, 1);
  links.state[7] = LinkState::Intact;
  EXPECT_EQ(cache.of(links, p).broken, 0);
}

// ---------------------------------------------------------------- strength

TEST(Strength, RateFactorIncreasesOnlyAboveTheReferenceRate) {
  EXPECT_EQ(rate_factor(0.0, 0.1, 1.0), 1.0);
  EXPECT_EQ(rate_factor(-5.0, 0.1, 1.0), 1.0);
  EXPECT_EQ(rate_factor(1.0, 0.1, 1.0), 1.0);
  EXPECT_EQ(rate_factor(0.5, 0.1, 1.0), 1.0);  // no decrease below ε̇₀
  EXPECT_NEAR(rate_factor(100.0, 0.1, 1.0), 1 + 0.1 * std::log(100.0), 1e-15);
  EXPECT_NEAR(rate_factor(2e-3, 0.05, 1e-3), 1 + 0.05 * std::log(2.0), 1e-15);
  EXPECT_EQ(rate_factor(1e6, 0.0, 1.0), 1.0);
  EXPECT_THROW(rate_factor(1.0, 0.1, 0.0), std::invalid_argument);
}

TEST(Strength, FacetStressesMatchTheClosedForms) {
  const Eigen::Vector3d sigma(-3e6, 5e6, 2e6);
  const Strength s{1e12, 1e12, 0.5, 0.0, 1.0, Criterion::Facet};  // nothing fails
  for (double theta = -3.0; theta < 3.2; theta += 0.37) {
    const double c = std::cos(theta), sn = std::sin(theta);
    const LinkCheck r = check_link(sigma, Eigen::Vector3d::Zero(), Vec2(c, sn), s);
    const double sigma_n = sigma[0] * c * c + sigma[1] * sn * sn + 2 * sigma[2] * c * sn;
    const double tau = std::abs((sigma[1] - sigma[0]) * c * sn + sigma[2] * (c * c - sn * sn));
    EXPECT_NEAR(r.sigma_n, sigma_n, 1e-9 * 5e6) << theta;
    EXPECT_NEAR(r.tau, tau, 1e-9 * 5e6) << theta;
    EXPECT_EQ(r.mode, LinkState::Intact);
  }
  // Uniaxial tension σ on a facet at 30°: σn = σ cos², τ = σ sin cos.
  const double t = M_PI / 6;
  const LinkCheck u = check_link({4e6, 0, 0}, Eigen::Vector3d::Zero(), Vec2(std::cos(t), std::sin(t)), s);
  EXPECT_NEAR(u.sigma_n, 3e6, 1e-6);
  EXPECT_NEAR(u.tau, 4e6 * std::sin(t) * std::cos(t), 1e-6);
}

TEST(Strength, FacetModeSelection) {
  const Strength s{2e6, 5e6, 0.6, 0.0, 1.0, Criterion::Facet};
  const Vec2 nx(1, 0);
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  // Tension at and above σt; ratio σn/σt.
  LinkCheck r = check_link({2e6, 0, 0}, zero, nx, s);
  EXPECT_EQ(r.mode, LinkState::Tension);
  EXPECT_NEAR(r.ratio, 1.0, 1e-15);
  r = check_link({1.9e6, 0, 0}, zero, nx, s);
  EXPECT_EQ(r.mode, LinkState::Intact);
  EXPECT_NEAR(r.ratio, 0.95, 1e-15);
  // Pure shear: limit c.
  r = check_link({0, 0, 5e6}, zero, nx, s);
  EXPECT_EQ(r.mode, LinkState::Shear);
  EXPECT_NEAR(r.ratio, 1.0, 1e-15);
  // Compression raises the shear limit by −σn tan φ: 5 + 0.6·10 = 11 MPa.
  r = check_link({-10e6, 0, 10.9e6}, zero, nx, s);
  EXPECT_EQ(r.mode, LinkState::Intact);
  EXPECT_NEAR(r.ratio, 10.9 / 11, 1e-14);
  EXPECT_EQ(check_link({-10e6, 0, 11.01e6}, zero, nx, s).mode, LinkState::Shear);
  // Tension lowers it: σn = 1 MPa gives 5 − 0.6 = 4.4 MPa; tension is checked first.
  EXPECT_EQ(check_link({1e6, 0, 4.3e6}, zero, nx, s).mode, LinkState::Intact);
  EXPECT_EQ(check_link({1e6, 0, 4.41e6}, zero, nx, s).mode, LinkState::Shear);
  EXPECT_EQ(check_link({2e6, 0, 9e6}, zero, nx, s).mode, LinkState::Tension);
  // The shear limit never goes below 0: σn = 10 MPa would give 5 − 6 < 0.
  const Strength weak{20e6, 5e6, 0.6, 0.0, 1.0, Criterion::Facet};
  r = check_link({10e6, 0, 0}, zero, nx, weak);
  EXPECT_EQ(r.mode, LinkState::Intact);  // τ = 0 does not reach a zero limit
  EXPECT_EQ(check_link({10e6, 0, 1.0}, zero, nx, weak).mode, LinkState::Shear);
}

TEST(Strength, ZeroStrengthFailsOnlyUnderLoad) {
  const Strength none{0, 0, 0, 0, 1, Criterion::Facet};
  const Vec2 n(0, 1);
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  LinkCheck r = check_link(zero, zero, n, none);
  EXPECT_EQ(r.mode, LinkState::Intact);
  EXPECT_EQ(r.ratio, 0.0);
  r = check_link({0, 1.0, 0}, zero, n, none);
  EXPECT_EQ(r.mode, LinkState::Tension);
  EXPECT_TRUE(std::isinf(r.ratio));
  EXPECT_EQ(check_link({0, -1.0, 0}, zero, n, none).mode, LinkState::Intact);  // no friction, no shear
  EXPECT_EQ(check_link({0, -1.0, 1.0}, zero, n, none).mode, LinkState::Shear);
}

TEST(Strength, RateRaisesStrengthFromTheFacetStrainRates) {
  const Strength s{2e6, 5e6, 0.0, 0.2, 1.0, Criterion::Facet};
  const double c = std::cos(0.4), sn = std::sin(0.4);
  const Vec2 n(c, sn);
  // A strain rate that is pure normal stretch of the facet: ε̇ = r n nᵀ (Voigt γ̇ = 2 r c s).
  const double rate = 100;
  const Eigen::Vector3d stretch(rate * c * c, rate * sn * sn, 2 * rate * c * sn);
  const Eigen::Vector3d sigma_t = 2.5e6 * Eigen::Vector3d(c * c, sn * sn, c * sn);  // σn = 2.5 MPa, τ = 0
  EXPECT_EQ(check_link(sigma_t, Eigen::Vector3d::Zero(), n, s).mode, LinkState::Tension);
  const LinkCheck fast = check_link(sigma_t, stretch, n, s);
  const double f = 1 + 0.2 * std::log(rate);
  EXPECT_EQ(fast.mode, LinkState::Intact);
  EXPECT_NEAR(fast.sigma_n, 2.5e6, 1e-6);
  EXPECT_NEAR(fast.ratio, 2.5e6 / (2e6 * f), 1e-12);
  // Below the reference rate: exactly the static answer.
  const LinkCheck slow = check_link(sigma_t, stretch * 0.5 / rate, n, s);
  EXPECT_EQ(slow.mode, LinkState::Tension);
  EXPECT_NEAR(slow.ratio, 2.5 / 2, 1e-12);
  // Shear strain rate along the facet raises the cohesion: ε̇ = g (n sᵀ + s nᵀ)/2, |s·ε̇·n| = g/2.
  const Vec2 t(-sn, c);
  const double g = 400;
  const Eigen::Matrix2d e = g / 2 * (n * t.transpose() + t * n.transpose());
  const Eigen::Vector3d shear_rate(e(0, 0), e(1, 1), 2 * e(0, 1));
  const Eigen::Matrix2d tau_m = 6e6 * (n * t.transpose() + t * n.transpose());  // τ = 6 MPa, σn = 0
  const Eigen::Vector3d sigma_s(tau_m(0, 0), tau_m(1, 1), tau_m(0, 1));
  const LinkCheck st = check_link(sigma_s, Eigen::Vector3d::Zero(), n, s);
  EXPECT_EQ(st.mode, LinkState::Shear);
  EXPECT_NEAR(st.tau, 6e6, 1e-6);
  EXPECT_NEAR(st.sigma_n, 0.0, 1e-6);
  const LinkCheck dyn = check_link(sigma_s, shear_rate, n, s);
  EXPECT_EQ(dyn.mode, LinkState::Intact);
  EXPECT_NEAR(dyn.ratio, 6e6 / (5e6 * (1 + 0.2 * std::log(g / 2))), 1e-12);
}

// The principal criterion is the facet criterion on the worst plane: for tension σ1 is
// the largest normal stress over all planes, and the Mohr-Coulomb circle test
// R ≥ c cos φ − s sin φ is the facet shear test on the critical plane. Checked against a
// brute-force scan of 20,000 planes: σ1 to 1e-9 (the scan's angular step 1.6e-4 rad gives
// a relative error ≤ (Δθ)² ~ 3e-8 near the peak; 1e-7 covers it), failure states to the
// same precision.
TEST(Strength, PrincipalIsTheFacetCheckOnTheWorstPlane) {
  const double c = 5e6, tan_phi = std::tan(35 * M_PI / 180);
  const Strength facet{1e30, c, tan_phi, 0.0, 1.0, Criterion::Facet};
  const Strength principal{1e30, c, tan_phi, 0.0, 1.0, Criterion::Principal};
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  const Eigen::Vector3d states[] = {{-3e6, 5e6, 2e6}, {1e6, -12e6, -4e6}, {-20e6, -2e6, 7e6}, {2e6, 2e6, 0.5e6}};
  for (const Eigen::Vector3d& sigma : states) {
    double max_sn = -1e300;
    for (int k = 0; k < 20000; ++k) {
      const double th = M_PI * k / 20000;
      const LinkCheck f = check_link(sigma, zero, Vec2(std::cos(th), std::sin(th)), facet);
      max_sn = std::max(max_sn, f.sigma_n);
    }
    const LinkCheck p = check_link(sigma, zero, Vec2(1, 0), principal);
    EXPECT_NEAR(p.sigma_n, max_sn, 1e-7 * sigma.norm()) << sigma.transpose();
    // Scale the stress deviator to the principal failure state (ratio 1) and check that
    // the worst plane reaches the facet shear limit there and no plane goes beyond it.
    const double s_mid = (sigma[0] + sigma[1]) / 2;
    const Eigen::Vector3d dev(sigma[0] - s_mid, sigma[1] - s_mid, sigma[2]);
    const double radius = std::hypot(dev[0], dev[2]);
    const double cos_phi = std::cos(35 * M_PI / 180), sin_phi = std::sin(35 * M_PI / 180);
    const double target = c * cos_phi - s_mid * sin_phi;
    if (target <= 0) continue;
    const Eigen::Vector3d at_limit = Eigen::Vector3d(s_mid, s_mid, 0) + dev * (target / radius);
    const LinkCheck pl = check_link(at_limit, zero, Vec2(1, 0), principal);
    EXPECT_NEAR(pl.ratio, 1.0, 1e-12);
    double worst = 0;
    for (int k = 0; k < 20000; ++k) {
      const double th = M_PI * k / 20000;
      const LinkCheck f = check_link(at_limit, zero, Vec2(std::cos(th), std::sin(th)), facet);
      worst = std::max(worst, f.tau / (c - f.sigma_n * tan_phi));
    }
    EXPECT_NEAR(worst, 1.0, 1e-7) << sigma.transpose();
  }
}

TEST(Strength, PrincipalTensionDoesNotDependOnTheFacet) {
  const Strength s{2e6, 50e6, 0.6, 0.0, 1.0};  // Criterion::Principal is the default
  EXPECT_EQ(s.criterion, Criterion::Principal);
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  for (double load_angle : {0.0, 0.3, 1.1, 2.0}) {
    // Uniaxial σ along direction (cos a, sin a).
    const double ca = std::cos(load_angle), sa = std::sin(load_angle);
    const Eigen::Vector3d at(ca * ca, sa * sa, ca * sa);
    for (double facet_angle : {0.0, 0.5, 1.3}) {
      const Vec2 n(std::cos(facet_angle), std::sin(facet_angle));
      EXPECT_EQ(check_link(2e6 * at, zero, n, s).mode, LinkState::Tension);
      const LinkCheck below = check_link(1.99e6 * at, zero, n, s);
      EXPECT_EQ(below.mode, LinkState::Intact);
      EXPECT_NEAR(below.ratio, 0.995, 1e-12);
    }
  }
}

TEST(Strength, PrincipalRatesAreThoseOfThePrincipalPlane) {
  const Strength s{2e6, 5e6, 0.0, 0.2, 1.0};
  const double a = 0.7, ca = std::cos(a), sa = std::sin(a);
  // σ1 = 3 MPa along a; a strain rate stretching along a at r and across it at -r/4.
  const Eigen::Matrix2d n1n1 = (Eigen::Matrix2d() << ca * ca, ca * sa, ca * sa, sa * sa).finished();
  const Eigen::Matrix2d n2n2 = Eigen::Matrix2d::Identity() - n1n1;
  const double r = 50;
  const Eigen::Matrix2d e = r * n1n1 - r / 4 * n2n2;
  const Eigen::Vector3d rate(e(0, 0), e(1, 1), 2 * e(0, 1));
  const Eigen::Matrix2d sig = 3e6 * n1n1 - 1e6 * n2n2;
  const Eigen::Vector3d sigma(sig(0, 0), sig(1, 1), sig(0, 1));
  const LinkCheck t = check_link(sigma, rate, Vec2(0, 1), s);
  EXPECT_NEAR(t.sigma_n, 3e6, 1e-6);
  EXPECT_NEAR(t.ratio, std::max(3e6 / (2e6 * (1 + 0.2 * std::log(r))),
                                2e6 / (5e6 * (1 + 0.2 * std::log(r * 1.25 / 2)))), 1e-12);
  // Pure shear τ = 6 MPa at rate γ̇: the largest tensor shear rate is γ̇/2.
  const double g = 400;
  const LinkCheck sh = check_link({0, 0, 6e6}, {0, 0, g}, Vec2(1, 0), Strength{20e6, 5e6, 0.0, 0.2, 1.0});
  EXPECT_NEAR(sh.tau, 6e6, 1e-6);
  EXPECT_NEAR(sh.ratio, 6e6 / (5e6 * (1 + 0.2 * std::log(g / 2))), 1e-12);
}

// The step loop's screen (may_fail) against the full check: over random stresses, rates,
// facets, strengths (zero strengths and C = 0 among them) and levels (1: failure; below:
// the adaptive zones' trigger), a link the screen passes has a ratio below the level at
// every rate (intact at level 1), and the screen is tight: a link whose static ratio
// (zero rate) is below 0.999 of the level is passed. Exact property, no tolerance but the
// screen's own 1e-9 margin.
TEST(Strength, TheRateFreeScreenNeverPassesALinkThatFails) {
  std::mt19937_64 rng(20261223);
  std::uniform_real_distribution<double> u(-1, 1), pos(0, 1);
  long screened = 0, checked = 0;
  for (int i = 0; i < 200000; ++i) {
    Strength s{(i % 17 == 0 ? 0.0 : 1e6 + 9e6 * pos(rng)), (i % 13 == 0 ? 0.0 : 1e6 + 19e6 * pos(rng)),
               (i % 11 == 0 ? 0.0 : 1.2 * pos(rng)), (i % 7 == 0 ? 0.0 : 0.5 * pos(rng)), 1.0,
               i % 2 ? Criterion::Principal : Criterion::Facet};
    const double scale = 30e6 * pos(rng);
    const Eigen::Vector3d sigma(scale * u(rng), scale * u(rng), scale * u(rng));
    const Eigen::Vector3d rate(300 * u(rng), 300 * u(rng), 300 * u(rng));
    const double th = 3.2 * u(rng);
    const Vec2 n(std::cos(th), std::sin(th));
    const double level = i % 3 == 0 ? 1.0 : 0.3 + 0.7 * pos(rng);
    const bool may = may_fail(sigma, n, s, level);
    if (!may) {
      ++screened;
      const LinkCheck at_rate = check_link(sigma, rate, n, s);
      ASSERT_LT(at_rate.ratio, level) << "link " << i;
      if (level == 1.0) {
        ASSERT_EQ(at_rate.mode, LinkState::Intact) << "link " << i;
      }
      ASSERT_LT(check_link(sigma, Eigen::Vector3d::Zero(), n, s).ratio, level) << "link " << i;
    } else {
      ++checked;
      ASSERT_GE(check_link(sigma, Eigen::Vector3d::Zero(), n, s).ratio, 0.999 * level) << "link " << i;
    }
  }
  EXPECT_GT(screened, 20000);  // both branches are exercised
  EXPECT_GT(checked, 20000);
}

// ---------------------------------------------------------------- weibull

TEST(Weibull, UniformIsInTheUnitIntervalAndReproducible) {
  double sum = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double u = uniform01(42, static_cast<std::uint64_t>(i));
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_NEAR(sum / n, 0.5, 0.005);
  EXPECT_EQ(uniform01(7, 123), uniform01(7, 123));
  EXPECT_EQ(weibull_factor(4, 7, 123), weibull_factor(4, 7, 123));
  EXPECT_NE(weibull_factor(4, 7, 123), weibull_factor(4, 8, 123));
  EXPECT_NE(weibull_factor(4, 7, 123), weibull_factor(4, 7, 124));
  int same = 0;
  for (std::uint64_t i = 0; i < 1000; ++i) same += uniform01(1, i) == uniform01(2, i);
  EXPECT_EQ(same, 0);
}

TEST(Weibull, MeanIsOneAndSpreadMatchesTheShape) {
  for (double m : {3.0, 6.0, 12.0}) {
    const int n = 200000;
    double sum = 0, sum2 = 0;
    for (int i = 0; i < n; ++i) {
      const double x = weibull_factor(m, 2024, static_cast<std::uint64_t>(i));
      ASSERT_GT(x, 0.0);
      sum += x;
      sum2 += x * x;
    }
    const double mean = sum / n, var = sum2 / n - mean * mean;
    const double g1 = std::tgamma(1 + 1 / m), g2 = std::tgamma(1 + 2 / m);
    const double cv = std::sqrt(g2 / (g1 * g1) - 1);
    EXPECT_NEAR(mean, 1.0, 0.01) << "m = " << m;
    EXPECT_NEAR(std::sqrt(var) / mean, cv, 0.02 * cv) << "m = " << m;
  }
}

TEST(Weibull, RejectsANonPositiveShape) {
  EXPECT_THROW(weibull_factor(0.0, 1, 1), std::invalid_argument);
  EXPECT_THROW(weibull_factor(-2.0, 1, 1), std::invalid_argument);
  EXPECT_THROW(weibull_factor(std::nan(""), 1, 1), std::invalid_argument);
}

// ---------------------------------------------------------------- topology

/// The fracture state of one model, with the original element and cover of every
/// element and cover to check splits against.
struct Fracture {
  const Model& model;
  Particles particles;
  Links links;
  Topology topo;
  std::vector<Id> element_origin, cover_origin;
  double time = 0;

  explicit Fracture(const Model& m)
      : model(m), particles(particles_of(m)), links(make_links(particles, m.cut)), topo(make_topology(m.cut, particles)) {
    element_origin.resize(topo.n_elements());
    std::iota(element_origin.begin(), element_origin.end(), 0);
    cover_origin.resize(topo.n_covers());
    std::iota(cover_origin.begin(), cover_origin.end(), 0);
  }

  /// Breaks the intact links for which pred(l) holds; returns the update's report and
  /// checks that it names exactly the elements that changed.
  template <class Pred>
  TopologyChange break_links(Pred pred) {
    std::vector<Id> broken;
    time += 1e-3;
    for (Id l = 0; l < links.size(); ++l)
      if (links.intact(l) && pred(l)) {
        links.state[l] = LinkState::Tension;
        links.failure_time[l] = time;
        broken.push_back(l);
      }
    const Topology before = topo;
    const TopologyChange change = update_topology(topo, particles, links, broken);
    for (const auto& ne : change.new_elements) {
      EXPECT_EQ(ne.element, static_cast<Id>(element_origin.size()));
      EXPECT_LT(ne.parent, before.n_elements());
      element_origin.push_back(element_origin[ne.parent]);
    }
    for (const auto& nc : change.new_covers) {
      EXPECT_EQ(nc.cover, static_cast<Id>(cover_origin.size()));
      EXPECT_LT(nc.parent, before.n_covers());
      cover_origin.push_back(cover_origin[nc.parent]);
    }
    EXPECT_EQ(topo.n_elements(), static_cast<Id>(element_origin.size()));
    EXPECT_EQ(topo.n_covers(), static_cast<Id>(cover_origin.size()));
    EXPECT_TRUE(std::is_sorted(change.changed_elements.begin(), change.changed_elements.end()));
    EXPECT_EQ(std::adjacent_find(change.changed_elements.begin(), change.changed_elements.end()),
              change.changed_elements.end());
    std::vector<Id> changed;
    for (Id e = 0; e < topo.n_elements(); ++e) {
      if (e >= before.n_elements() || topo.element_covers[e] != before.element_covers[e] ||
          topo.element_particles[e] != before.element_particles[e])
        changed.push_back(e);
    }
    EXPECT_EQ(change.changed_elements, changed);
    return change;
  }

  bool x_left(Id i, double x0) const { return particles.centroid[i].x() < x0; }
};

/// Everything a correct topology satisfies, checked by brute force over the model:
/// bookkeeping, and that elements and covers are split exactly into their connected groups.
void expect_consistent(const Fracture& f) {
  const Topology& t = f.topo;
  const Particles& p = f.particles;
  const Links& links = f.links;
  const CutResult& cut = f.model.cut;
  // Bookkeeping: element_covers <-> cover_elements, particle lists <-> particles.element.
  std::vector<int> seen(p.size(), 0);
  std::vector<double> area(cut.elements.size(), 0.0);
  for (Id e = 0; e < t.n_elements(); ++e) {
    const auto& tri = cut.mesh.triangles[t.element_triangle[e]];
    EXPECT_EQ(t.element_triangle[e], cut.elements[f.element_origin[e]].triangle);
    for (int k = 0; k < 3; ++k) {
      const Id c = t.element_covers[e][k];
      EXPECT_EQ(t.cover_node[c], tri[k]) << "element " << e;
      EXPECT_TRUE(std::binary_search(t.cover_elements[c].begin(), t.cover_elements[c].end(), e));
      EXPECT_EQ(f.cover_origin[c], cut.elements[f.element_origin[e]].covers[k]);
    }
    EXPECT_TRUE(std::is_sorted(t.element_particles[e].begin(), t.element_particles[e].end()));
    for (Id i : t.element_particles[e]) {
      ++seen[i];
      EXPECT_EQ(p.element[i], e);
      area[f.element_origin[e]] += p.area[i];
    }
  }
  for (Id i = 0; i < p.size(); ++i) EXPECT_EQ(seen[i], 1) << "particle " << i;
  double total = 0;
  for (Id e = 0; e < static_cast<Id>(cut.elements.size()); ++e) {
    if (p.begin(e) == p.end(e)) continue;  // an NMM element
    EXPECT_NEAR(area[e], cut.elements[e].area, 1e-12 * cut.elements[e].area);
    total += area[e];
  }
  const double expected_total = std::accumulate(p.area.begin(), p.area.end(), 0.0);
  EXPECT_NEAR(total, expected_total, 1e-12 * expected_total);
  for (Id c = 0; c < t.n_covers(); ++c) {
    const auto& es = t.cover_elements[c];
    EXPECT_TRUE(std::is_sorted(es.begin(), es.end()));
    EXPECT_EQ(std::adjacent_find(es.begin(), es.end()), es.end());
    for (Id e : es) EXPECT_NE(std::find(t.element_covers[e].begin(), t.element_covers[e].end(), c), t.element_covers[e].end());
  }

  // Element groups: a global union-find of particles over intact links inside an element.
  std::vector<Id> root(p.size());
  std::iota(root.begin(), root.end(), 0);
  const auto find = [&root](Id x) {
    while (root[x] != x) x = root[x] = root[root[x]];
    return x;
  };
  for (Id l = 0; l < links.size(); ++l) {
    if (!links.intact(l)) continue;
    const Id a = links.a[l], b = links.b[l];
    if (f.element_origin[p.element[a]] == f.element_origin[p.element[b]]) {
      // No intact link joins two children of one element (not split too far).
      EXPECT_EQ(p.element[a], p.element[b]) << "link " << l;
      root[find(a)] = find(b);
    }
  }
  for (Id e = 0; e < t.n_elements(); ++e) {
    // Each element is one connected group (split far enough).
    for (Id i : t.element_particles[e]) EXPECT_EQ(find(i), find(t.element_particles[e].front())) << "element " << e;
  }

  // Cover groups: elements of a cover connected by intact links between their particles.
  for (Id c = 0; c < t.n_covers(); ++c) {
    const auto& es = t.cover_elements[c];
    bool nmm = false;
    for (Id e : es) nmm = nmm || t.element_particles[e].empty();
    if (nmm) {
      EXPECT_EQ(f.cover_origin[c], c) << "a cover with an NMM element split";
      continue;
    }
    std::map<Id, Id> parent;
    for (Id e : es) parent[e] = e;
    const auto efind = [&parent](Id x) {
      while (parent[x] != x) x = parent[x];
      return x;
    };
    for (Id e : es)
      for (Id i : t.element_particles[e])
        for (Id k = links.link_start[i]; k < links.link_start[i + 1]; ++k) {
          const Id l = links.link_ids[k];
          const Id g = p.element[links.other(l, i)];
          if (links.intact(l) && parent.count(g)) parent[efind(e)] = efind(g);
        }
    for (Id e : es) EXPECT_EQ(efind(e), efind(es.front())) << "cover " << c;
  }
  // No intact link joins elements that use two different covers of one origin.
  for (Id l = 0; l < links.size(); ++l) {
    if (!links.intact(l)) continue;
    const Id ea = p.element[links.a[l]], eb = p.element[links.b[l]];
    for (Id ca : t.element_covers[ea])
      for (Id cb : t.element_covers[eb])
        if (ca != cb) {
          EXPECT_NE(f.cover_origin[ca], f.cover_origin[cb]) << "link " << l;
        }
  }
}

TEST(Topology, MakeTopologyFollowsTheCut) {
  const Fracture f(jointed_model());
  const CutResult& cut = f.model.cut;
  ASSERT_EQ(f.topo.n_elements(), static_cast<Id>(cut.elements.size()));
  ASSERT_EQ(f.topo.n_covers(), static_cast<Id>(cut.covers.size()));
  for (Id e = 0; e < f.topo.n_elements(); ++e) {
    EXPECT_EQ(f.topo.element_covers[e], cut.elements[e].covers);
    std::vector<Id> range(f.particles.end(e) - f.particles.begin(e));
    std::iota(range.begin(), range.end(), f.particles.begin(e));
    EXPECT_EQ(f.topo.element_particles[e], range);
  }
  for (Id c = 0; c < f.topo.n_covers(); ++c) EXPECT_EQ(f.topo.cover_node[c], cut.covers[c].node);
  expect_consistent(f);
}

// Mid-way between two columns of cover-mesh nodes (x = 5, 5.625), so the crack cuts
// through elements rather than along their edges.
constexpr double kX0 = 5.3;

TEST(Topology, ACrackAcrossTheDomainSplitsElementsCoversAndBlocks) {
  Fracture f(square_model());
  const Id n_elements0 = f.topo.n_elements(), n_covers0 = f.topo.n_covers();
  // Elements and covers whose particles lie on both sides of the crack.
  std::vector<bool> element_straddles(n_elements0), cover_straddles(n_covers0);
  for (Id e = 0; e < n_elements0; ++e) {
    bool left = false, right = false;
    for (Id i : f.topo.element_particles[e]) (f.x_left(i, kX0) ? left : right) = true;
    element_straddles[e] = left && right;
  }
  for (Id c = 0; c < n_covers0; ++c) {
    bool left = false, right = false;
    for (Id e : f.topo.cover_elements[c])
      for (Id i : f.topo.element_particles[e]) (f.x_left(i, kX0) ? left : right) = true;
    cover_straddles[c] = left && right;
  }
  // Breaking every link whose particles lie on opposite sides separates left from right.
  const TopologyChange change =
      f.break_links([&](Id l) { return f.x_left(f.links.a[l], kX0) != f.x_left(f.links.b[l], kX0); });
  EXPECT_FALSE(change.empty());
  EXPECT_GT(f.topo.n_elements(), n_elements0);
  EXPECT_GT(f.topo.n_covers(), n_covers0);
  expect_consistent(f);
  for (Id e = 0; e < f.topo.n_elements(); ++e) {
    const auto& ps = f.topo.element_particles[e];
    for (Id i : ps) EXPECT_EQ(f.x_left(i, kX0), f.x_left(ps.front(), kX0)) << "element " << e;
  }
  std::vector<Id> children(n_elements0, 0), cover_children(n_covers0, 0);
  for (Id e = 0; e < f.topo.n_elements(); ++e) ++children[f.element_origin[e]];
  for (Id c = 0; c < f.topo.n_covers(); ++c) ++cover_children[f.cover_origin[c]];
  for (Id e = 0; e < n_elements0; ++e) {
    EXPECT_EQ(children[e] >= 2, element_straddles[e]) << "element " << e;
    EXPECT_LE(children[e], element_straddles[e] ? 3 : 1) << "element " << e;
  }
  for (Id c = 0; c < n_covers0; ++c) {
    EXPECT_EQ(cover_children[c] >= 2, cover_straddles[c]) << "cover " << c;
  }
  for (Id c = 0; c < f.topo.n_covers(); ++c) {
    bool left = false, right = false;
    for (Id e : f.topo.cover_elements[c])
      for (Id i : f.topo.element_particles[e]) (f.x_left(i, kX0) ? left : right) = true;
    EXPECT_FALSE(left && right) << "cover " << c;
  }
  EXPECT_EQ(relabel_blocks(f.particles, f.links), 2);
  for (Id i = 0; i < f.particles.size(); ++i) EXPECT_EQ(f.particles.block[i], f.x_left(i, kX0) == f.x_left(0, kX0) ? 0 : 1);
}

TEST(Topology, APartialCrackSplitsOnlyThePatchesItCrosses) {
  Fracture f(square_model());
  const Topology initial = f.topo;
  const Id n_covers0 = f.topo.n_covers();
  // The crack runs from the bottom edge up to y = 5; its tip is inside the plate.
  f.break_links([&](Id l) {
    return f.x_left(f.links.a[l], kX0) != f.x_left(f.links.b[l], kX0) && (f.links.p[l] + f.links.q[l]).y() / 2 < 5;
  });
  expect_consistent(f);
  // Patches wholly above the tip are untouched.
  for (Id c = 0; c < n_covers0; ++c) {
    bool above = true;
    for (Id e : f.topo.cover_elements[c])
      for (Id i : f.topo.element_particles[e]) above = above && f.particles.centroid[i].y() > 5 + kParticleSize;
    if (above) {
      EXPECT_EQ(f.topo.cover_elements[c], initial.cover_elements[c]) << "cover " << c;
    }
  }
  EXPECT_GT(f.topo.n_covers(), n_covers0);  // patches near the bottom edge are cut through
  EXPECT_EQ(relabel_blocks(f.particles, f.links), 1);
  for (Id b : f.particles.block) EXPECT_EQ(b, 0);
}

TEST(Topology, ASingleBrokenLinkChangesNothing) {
  Fracture f(square_model());
  const Id n_elements0 = f.topo.n_elements(), n_covers0 = f.topo.n_covers();
  // A link between two particles whose three links each stay inside their element.
  const auto inner = [&f](Id i) {
    if (f.links.link_start[i + 1] - f.links.link_start[i] != 3) return false;
    for (Id k = f.links.link_start[i]; k < f.links.link_start[i + 1]; ++k)
      if (f.particles.element[f.links.other(f.links.link_ids[k], i)] != f.particles.element[i]) return false;
    return true;
  };
  Id target = -1;
  for (Id l = 0; l < f.links.size() && target < 0; ++l)
    if (inner(f.links.a[l]) && inner(f.links.b[l])) target = l;
  ASSERT_GE(target, 0);
  const TopologyChange change = f.break_links([&](Id l) { return l == target; });
  EXPECT_TRUE(change.empty());
  EXPECT_TRUE(change.changed_elements.empty());
  EXPECT_EQ(f.topo.n_elements(), n_elements0);
  EXPECT_EQ(f.topo.n_covers(), n_covers0);
  EXPECT_DOUBLE_EQ(damage(f.links, f.links.a[target]), 1.0 / 3);
  expect_consistent(f);
}

TEST(Topology, GrowingACrackInStepsEqualsBreakingItAtOnce) {
  Fracture once(square_model()), steps(square_model());
  const auto crossing = [](const Fracture& f, Id l) { return f.x_left(f.links.a[l], kX0) != f.x_left(f.links.b[l], kX0); };
  once.break_links([&](Id l) { return crossing(once, l); });
  for (double y_tip : {2.0, 4.5, 4.6, 7.0, 11.0}) {
    steps.break_links([&](Id l) { return crossing(steps, l) && (steps.links.p[l] + steps.links.q[l]).y() / 2 < y_tip; });
    expect_consistent(steps);
  }
  EXPECT_EQ(steps.topo.n_elements(), once.topo.n_elements());
  EXPECT_EQ(steps.topo.n_covers(), once.topo.n_covers());
  EXPECT_EQ(relabel_blocks(steps.particles, steps.links), 2);
}

TEST(Topology, CoversAtTheZoneBoundaryNeverSplit) {
  Fracture f(band_model());
  Id n_nmm = 0;
  for (const auto& ps : f.topo.element_particles) n_nmm += ps.empty();
  ASSERT_GT(n_nmm, 0);
  const Id n_covers0 = f.topo.n_covers();
  f.break_links([&](Id l) { return f.x_left(f.links.a[l], kX0) != f.x_left(f.links.b[l], kX0); });
  expect_consistent(f);  // checks that no cover with an NMM element split
  EXPECT_GT(f.topo.n_covers(), n_covers0);
  EXPECT_EQ(relabel_blocks(f.particles, f.links), 2);
}

TEST(Topology, TheUpdateIsLocal) {
  Fracture f(square_model());
  // A short crack (about 1 m of a 10 m plate) in the middle.
  const TopologyChange change = f.break_links([&](Id l) {
    return f.x_left(f.links.a[l], kX0) != f.x_left(f.links.b[l], kX0) &&
           std::abs((f.links.p[l] + f.links.q[l]).y() / 2 - 5) < 0.5;
  });
  expect_consistent(f);
  EXPECT_FALSE(change.new_elements.empty());
  EXPECT_LT(change.changed_elements.size(), f.topo.element_covers.size() / 10);
  for (Id e : change.changed_elements) {
    // Every changed element is near the crack: within one cover patch of it.
    const auto& tri = f.model.cut.mesh.triangles[f.topo.element_triangle[e]];
    const Vec2 c = (f.model.cut.mesh.nodes[tri[0]] + f.model.cut.mesh.nodes[tri[1]] + f.model.cut.mesh.nodes[tri[2]]) / 3;
    EXPECT_LT(std::abs(c.x() - kX0), 2 * kCoverSize) << "element " << e;
    EXPECT_LT(std::abs(c.y() - 5), 0.5 + 2 * kCoverSize) << "element " << e;
  }
}

TEST(Topology, RelabelBlocksOrdersByLowestParticle) {
  Particles p = particles_of(square_model());
  Links links = make_links(p, square_model().cut);
  EXPECT_EQ(relabel_blocks(p, links), 1);
  // Isolating the last particle makes it a block of its own, labelled last.
  const Id last = p.size() - 1;
  for (Id k = links.link_start[last]; k < links.link_start[last + 1]; ++k) links.state[links.link_ids[k]] = LinkState::Shear;
  EXPECT_EQ(relabel_blocks(p, links), 2);
  EXPECT_EQ(p.block[last], 1);
  EXPECT_EQ(p.block[0], 0);
  // Isolating particle 0 instead: it keeps label 0 and the rest become block 1.
  std::fill(links.state.begin(), links.state.end(), LinkState::Intact);
  for (Id k = links.link_start[0]; k < links.link_start[1]; ++k) links.state[links.link_ids[k]] = LinkState::Shear;
  EXPECT_EQ(relabel_blocks(p, links), 2);
  EXPECT_EQ(p.block[0], 0);
  EXPECT_EQ(p.block[last], 1);
}

}  // namespace
}  // namespace nmmkit::pnmm
