// Contact search (pnmm/contact.hpp): wall_contacts on free-edge vertices and
// particle_contacts between blocks and the Verlet list (contact_candidates), on meshed
// square blocks.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <stdexcept>
#include <utility>

#include "contact_fixtures.hpp"
#include "nmm/cover_space.hpp"
#include "pnmm/contact.hpp"

namespace nmmkit::pnmm {
namespace {

constexpr double kThickness = 0.7;  // m

Eigen::VectorXd random_d(const nmm::CoverSpace& space, double scale, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-scale, scale);
  Eigen::VectorXd d(space.n_dofs());
  for (Id i = 0; i < d.size(); ++i) d[i] = u(rng);
  return d;
}

/// One block [0, 1]² resting on the wall y = 0.
class BlockOnWall : public ::testing::Test {
 protected:
  geometry::CutResult cut = test::square_blocks({{0, 0}}, 1.0);
  nmm::CoverSpace space{cut};
  Particles particles = test::particles_of(cut, 0.15);
  Links links = test::hand_links(particles);
  std::vector<WallLine> walls{WallLine{{0, 0}, {0, 1}, {0, 0}, 20}};
};

TEST_F(BlockOnWall, PointsOnlyOnTheBottomEdgeWithItsLength) {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(space.n_dofs());
  ASSERT_GT(particles.size(), 50);
  ASSERT_GT(links.size(), 50);
  // A small margin, and one that reaches the side vertices above the bottom: their
  // edges are at right angles to the wall and bear nothing.
  for (double margin : {1e-3, 0.3}) {
    const auto contacts = wall_contacts(space, particles, links, walls, zero, 0, margin, kThickness);
    ASSERT_GT(contacts.size(), 6u);
    double area = 0;
    for (const auto& c : contacts) {
      EXPECT_LE(std::abs(c.xa.y()), 1e-12) << c.xa.transpose();
      EXPECT_EQ(c.element_b, -1);
      EXPECT_EQ(c.wall, 0);
      EXPECT_EQ(c.particle_b, -1);
      EXPECT_EQ(c.element_a, particles.element[c.particle_a]);
      EXPECT_EQ(c.n, Vec2(0, -1));
      EXPECT_GT(c.area, 0.0);
      area += c.area;
    }
    EXPECT_NEAR(area, kThickness * 1.0, 1e-12);
  }
}

TEST_F(BlockOnWall, DeltaNIsTheSignedDistanceAtAnyDisplacementAndTime) {
  // A wall that moves and is tilted, the block pushed into it: every contact's δn is
  // m·(x + u(x) − p − v t) at every later d and t.
  std::vector<WallLine> w{WallLine{{0.1, -0.05}, Vec2(0.2, 1).normalized(), {0.03, 0.02}, 20}};
  Eigen::VectorXd d = random_d(space, 1e-3, 5);
  for (Id c = 0; c < space.n_covers(); ++c) d[2 * c + 1] -= 0.05;
  const auto contacts = wall_contacts(space, particles, links, w, d, 0.5, 0.02, kThickness);
  ASSERT_FALSE(contacts.empty());
  const nmm::InterfaceLaw law = nmm::crack_law(1e10, 1e9);
  for (unsigned trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd dd = random_d(space, 0.1, 100 + trial);
    const double t = 0.3 * trial;
    for (const auto& c : contacts) {
      const Vec2 x_now = c.xa + space.displacement(c.element_a, c.xa, dd);
      const double distance = w[0].normal.dot(x_now - w[0].point - w[0].velocity * t);
      const ContactTerms k = contact_terms(space, c, law, ContactState{}, dd, w, t);
      EXPECT_NEAR(k.dn, distance, 1e-12);
      // The explicit scheme's cheap test: the same sums in another order (1e-14 m is a
      // hundred times their rounding at these 0.1 m displacements).
      EXPECT_NEAR(contact_gap(contact_geometry(space, c), c, dd, w, t), k.dn, 1e-14);
    }
  }
}

TEST_F(BlockOnWall, KeepsPenetratingPointsAndDropsDistantOnes) {
  Eigen::VectorXd d = Eigen::VectorXd::Zero(space.n_dofs());
  for (Id c = 0; c < space.n_covers(); ++c) d[2 * c + 1] = -5e-3;  // 5 mm into the wall
  const auto in = wall_contacts(space, particles, links, walls, d, 0, 1e-3, kThickness);
  ASSERT_FALSE(in.empty());
  double area = 0;
  for (const auto& c : in) area += c.area;
  EXPECT_NEAR(area, kThickness, 1e-12);
  // The wall moved 1 cm down by t = 1 s: the undisplaced block is 1 cm away.
  std::vector<WallLine> lowered = walls;
  lowered[0].velocity = {0, -1e-2};
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(space.n_dofs());
  EXPECT_TRUE(wall_contacts(space, particles, links, lowered, zero, 1.0, 5e-3, kThickness).empty());
  EXPECT_FALSE(wall_contacts(space, particles, links, lowered, zero, 1.0, 2e-2, kThickness).empty());
}

TEST_F(BlockOnWall, BrokenLinksMakeFreeEdges) {
  // With every link broken each particle's edges are free: particles above the bottom
  // row that face the wall within the margin become candidates too.
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(space.n_dofs());
  const double margin = 0.3;
  const auto intact = wall_contacts(space, particles, links, walls, zero, 0, margin, kThickness);
  Links broken = links;
  for (auto& s : broken.state) s = LinkState::Tension;
  const auto all = wall_contacts(space, particles, broken, walls, zero, 0, margin, kThickness);
  EXPECT_GT(all.size(), intact.size());
  bool interior = false;
  for (const auto& c : all) interior = interior || c.xa.y() > 1e-9;
  EXPECT_TRUE(interior);
  // No links given at all: the same (every shared edge is unbonded).
  EXPECT_EQ(wall_contacts(space, particles, Links{}, walls, zero, 0, margin, kThickness).size(), all.size());
}

TEST_F(BlockOnWall, FreeEdgesFromTheKeptPartnersMatchABruteForceSearch) {
  // Every particle edge's partner found by comparing it with every other particle's edges
  // (O(n²)), with every third link broken: free = no partner, or the link to it broken.
  const EdgePartners partners = edge_partners(particles);
  Links some = links;
  for (Id l = 0; l < some.size(); l += 3) some.state[l] = LinkState::Shear;
  const FreeEdges free = free_edges(particles, some, partners);
  const Id n = particles.size();
  long shared = 0, freed = 0;
  for (Id i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      const Id a = particles.nodes[i][k], b = particles.nodes[i][(k + 1) % 3];
      Id partner = -1;
      for (Id j = 0; j < n; ++j)
        for (int q = 0; q < 3 && j != i; ++q) {
          const Id c = particles.nodes[j][q], e = particles.nodes[j][(q + 1) % 3];
          if ((c == a && e == b) || (c == b && e == a)) partner = j;
        }
      ASSERT_EQ(partners.partner[i][k], partner) << "particle " << i << " edge " << k;
      bool bonded = false;
      for (Id l = 0; l < some.size(); ++l)
        bonded = bonded || (some.intact(l) && ((some.a[l] == i && some.b[l] == partner) || (some.b[l] == i && some.a[l] == partner)));
      EXPECT_EQ(free.free[i][k], partner < 0 || !bonded) << "particle " << i << " edge " << k;
      shared += partner >= 0;
      freed += partner >= 0 && !bonded;
    }
  EXPECT_GT(shared, 0);
  EXPECT_GT(freed, 0);  // the broken links made interior edges free
  // The two-argument form (partners found afresh) gives the same.
  const FreeEdges again = free_edges(particles, some);
  EXPECT_EQ(again.free, free.free);
  EXPECT_EQ(again.surface, free.surface);
  // Partners extended as particles are appended (a zone.adaptive conversion): the first
  // third, then two thirds, then all give the partners of all, and the same sorted edges.
  auto first = [&](Id count) {
    Particles p = particles;
    p.centroid.resize(count), p.area.resize(count), p.radius.resize(count), p.element.resize(count);
    p.material.resize(count), p.block.resize(count), p.nodes.resize(count);
    return p;
  };
  EdgePartners grown = edge_partners(first(n / 3));
  extend_edge_partners(first(2 * n / 3), grown);
  extend_edge_partners(particles, grown);
  EXPECT_EQ(grown.partner, partners.partner);
  ASSERT_EQ(grown.edges.size(), partners.edges.size());
  for (std::size_t e = 0; e < grown.edges.size(); ++e) {
    EXPECT_EQ(grown.edges[e].particle, partners.edges[e].particle);
    EXPECT_EQ(grown.edges[e].k, partners.edges[e].k);
  }
  // Fewer particles than the partners know: made anew, not extended.
  extend_edge_partners(first(n / 2), grown);
  EXPECT_EQ(grown.partner, edge_partners(first(n / 2)).partner);
}

TEST_F(BlockOnWall, MakeLinksGivesTheSameCandidatesAsHandLinks) {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(space.n_dofs());
  const auto hand = wall_contacts(space, particles, links, walls, zero, 0, 0.3, kThickness);
  const auto made = wall_contacts(space, particles, make_links(particles, cut), walls, zero, 0, 0.3, kThickness);
  ASSERT_EQ(made.size(), hand.size());
  for (std::size_t k = 0; k < hand.size(); ++k) {
    EXPECT_EQ(made[k].particle_a, hand[k].particle_a);
    EXPECT_EQ(made[k].xa, hand[k].xa);
    EXPECT_EQ(made[k].area, hand[k].area);
  }
}

TEST_F(BlockOnWall, RejectsBadInput) {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(space.n_dofs());
  std::vector<WallLine> w = walls;
  w[0].normal = {0, 2};
  EXPECT_THROW(wall_contacts(space, particles, links, w, zero, 0, 0.1, 1), std::invalid_argument);
  Links bad = links;
  bad.link_start.pop_back();
  EXPECT_THROW(wall_contacts(space, particles, bad, walls, zero, 0, 0.1, 1), std::invalid_argument);
}

/// Two blocks [0, 1]² and [1.03, 2.03] × [0, 1], 3 cm apart.
class TwoBlocksMeshed : public ::testing::Test {
 protected:
  geometry::CutResult cut = test::square_blocks({{0, 0}, {1.03, 0}}, 1.0);
  nmm::CoverSpace space{cut};
  Particles particles = test::particles_of(cut, 0.15);
  Links links = test::hand_links(particles);

  Vec2 current(Id i, const Eigen::VectorXd& d) const {
    return particles.centroid[i] + space.displacement(particles.element[i], particles.centroid[i], d);
  }
};

TEST_F(TwoBlocksMeshed, PairsAreTheBruteForceOnesWithTheirGap) {
  const double margin = 0.05;
  const Eigen::VectorXd d = random_d(space, 5e-3, 11);
  const auto contacts = particle_contacts(space, particles, links, d, margin, kThickness);
  std::vector<std::pair<Id, Id>> expected;
  for (Id i = 0; i < particles.size(); ++i)
    for (Id j = i + 1; j < particles.size(); ++j)
      if (particles.block[i] != particles.block[j] &&
          (current(j, d) - current(i, d)).norm() < particles.radius[i] + particles.radius[j] + margin)
        expected.emplace_back(i, j);
  ASSERT_GT(expected.size(), 10u);
  ASSERT_EQ(contacts.size(), expected.size());
  const nmm::InterfaceLaw law = nmm::crack_law(1e10);
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    const ContactPoint& c = contacts[k];
    const Id i = c.particle_a, j = c.particle_b;
    EXPECT_EQ(std::make_pair(i, j), expected[k]);
    EXPECT_EQ(c.element_a, particles.element[i]);
    EXPECT_EQ(c.element_b, particles.element[j]);
    EXPECT_EQ(c.wall, -1);
    EXPECT_NEAR(c.area, kThickness * std::min(particles.radius[i], particles.radius[j]), 1e-15);
    const Vec2 gap = current(j, d) - current(i, d);
    EXPECT_LE((c.n - gap.normalized()).norm(), 1e-14);
    const ContactTerms t = contact_terms(space, c, law, ContactState{}, d, {}, 0);
    EXPECT_NEAR(t.dn, gap.norm() - particles.radius[i] - particles.radius[j], 1e-13);
    EXPECT_NEAR(contact_gap(contact_geometry(space, c), c, d, {}, 0), t.dn, 1e-15);  // the explicit scheme's test
    EXPECT_LT(t.dn, margin);
    // δs is the total relative motion along s since d = 0 (not zero at creation); a new
    // contact's state takes it as its slip, so its shear spring starts unloaded.
    const Vec2 s(-c.n.y(), c.n.x());
    EXPECT_NEAR(t.ds, s.dot(gap - (c.xb - c.xa)), 1e-13);
    const ContactState fresh = new_contact_state(space, c, d, {}, 0);
    EXPECT_EQ(fresh.mode, nmm::InterfaceState::Open);
    EXPECT_EQ(fresh.shear_slip, t.ds);
    ContactState closed = fresh;
    closed.mode = nmm::InterfaceState::Stick;
    EXPECT_NEAR(contact_terms(space, c, nmm::crack_law(1e10, 1e9, 30), closed, d, {}, 0).tau, 0.0, 1e-3);
  }
}

TEST_F(TwoBlocksMeshed, LinkedPairsAreLeftOut) {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(space.n_dofs());
  const auto contacts = particle_contacts(space, particles, links, zero, 0.02, kThickness);
  ASSERT_FALSE(contacts.empty());
  // A (broken) link across the gap between the first pair's particles removes that pair.
  Links joined = links;
  const Id a = contacts[0].particle_a, b = contacts[0].particle_b;
  joined.a.push_back(a);
  joined.b.push_back(b);
  joined.p.emplace_back(0, 0);
  joined.q.emplace_back(0, 0);
  joined.normal.emplace_back(1, 0);
  joined.length.push_back(0);
  joined.state.push_back(LinkState::Tension);
  joined.failure_time.push_back(1);
  // Rebuild the CSR with the extra link.
  const Id extra = joined.size() - 1;
  std::vector<Id> ids;
  std::vector<Id> start{0};
  for (Id i = 0; i < particles.size(); ++i) {
    for (Id m = links.link_start[i]; m < links.link_start[i + 1]; ++m) ids.push_back(links.link_ids[m]);
    if (i == a || i == b) ids.push_back(extra);
    start.push_back(static_cast<Id>(ids.size()));
  }
  joined.link_start = start;
  joined.link_ids = ids;
  const auto fewer = particle_contacts(space, particles, joined, zero, 0.02, kThickness);
  ASSERT_EQ(fewer.size(), contacts.size() - 1);
  for (const auto& c : fewer) EXPECT_FALSE(c.particle_a == a && c.particle_b == b);
}

TEST_F(TwoBlocksMeshed, CandidatesAreEveryUnlinkedPairInReachWhateverTheBlocks) {
  // The Verlet list of the explicit scheme: every pair in reach that no link joins, so a
  // crack that separates a block needs no new search. Brute force over all pairs.
  const double margin = 0.05;
  const Eigen::VectorXd d = random_d(space, 5e-3, 17);
  const auto candidates = contact_candidates(space, particles, links, d, margin);
  std::vector<std::pair<Id, Id>> expected;
  std::size_t same_block = 0;
  for (Id i = 0; i < particles.size(); ++i)
    for (Id j = i + 1; j < particles.size(); ++j) {
      bool linked = false;
      for (Id m = links.link_start[i]; m < links.link_start[i + 1]; ++m) linked |= links.other(links.link_ids[m], i) == j;
      if (!linked && (current(j, d) - current(i, d)).norm() < particles.radius[i] + particles.radius[j] + margin) {
        expected.emplace_back(i, j);
        same_block += particles.block[i] == particles.block[j];
      }
    }
  ASSERT_GT(same_block, 10u);  // second neighbours inside each block
  ASSERT_EQ(candidates, expected);
  // A block split in two (a crack along x = 0.5 in block 0, as a relabelling would give):
  // the contacts are the candidates of different blocks, each with pair_contact's
  // geometry, exactly what a fresh search at this d finds.
  for (Id i = 0; i < particles.size(); ++i)
    if (particles.block[i] == 0 && particles.centroid[i].x() > 0.5) particles.block[i] = 2;
  const auto fresh = particle_contacts(space, particles, links, d, margin, kThickness);
  std::size_t k = 0;
  for (const auto& [a, b] : candidates) {
    if (particles.block[a] == particles.block[b]) continue;
    ASSERT_LT(k, fresh.size());
    const ContactPoint c = pair_contact(space, particles, a, b, d, kThickness);
    EXPECT_EQ(std::make_pair(fresh[k].particle_a, fresh[k].particle_b), std::make_pair(a, b));
    EXPECT_EQ(fresh[k].n, c.n);
    EXPECT_EQ(fresh[k].gap0, c.gap0);
    ++k;
  }
  EXPECT_EQ(k, fresh.size());
}

TEST_F(TwoBlocksMeshed, OneBlockHasNoPairContacts) {
  for (auto& b : particles.block) b = 0;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(space.n_dofs());
  EXPECT_TRUE(particle_contacts(space, particles, links, zero, 0.05, kThickness).empty());
}

}  // namespace
}  // namespace nmmkit::pnmm
