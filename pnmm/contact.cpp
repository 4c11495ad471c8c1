// Particle-wall and particle-particle point contacts (pnmm/contact.hpp): the one-point
// analogue of nmm::interface_terms, with the same law (nmm::update_point) and signs.
#include "pnmm/contact.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "pnmm/cell_grid.hpp"

namespace nmmkit::pnmm {

namespace {

constexpr double kPi = 3.14159265358979323846;

void check_law(const nmm::InterfaceLaw& law) {
  if (!(law.kn > 0)) throw std::invalid_argument("contact law: kn must be > 0, got " + std::to_string(law.kn));
  if (!(law.ks >= 0)) throw std::invalid_argument("contact law: ks must be >= 0, got " + std::to_string(law.ks));
}

bool is_wall(const ContactPoint& c) { return c.element_b < 0; }

const WallLine& wall_of(const ContactPoint& c, const std::vector<WallLine>& walls) {
  if (c.wall < 0 || c.wall >= static_cast<Id>(walls.size()))
    throw std::invalid_argument("contact: wall contact refers to wall " + std::to_string(c.wall) + " of " +
                                std::to_string(walls.size()));
  return walls[c.wall];
}

/// The law at this contact: a wall contact takes the wall's friction angle (the wall is
/// the other surface), a pair the law's.
nmm::InterfaceLaw law_at(const ContactPoint& c, const nmm::InterfaceLaw& law, const std::vector<WallLine>& walls) {
  nmm::InterfaceLaw l = law;
  if (is_wall(c)) l.friction_deg = wall_of(c, walls).friction_deg;
  return l;
}

Vec2 tangent(const Vec2& n) { return {-n.y(), n.x()}; }

}  // namespace

std::array<Id, 12> contact_dofs(const nmm::CoverSpace& space, const ContactPoint& c) {
  const auto a = space.dofs(c.element_a);
  const auto b = is_wall(c) ? a : space.dofs(c.element_b);
  std::array<Id, 12> out;
  for (int i = 0; i < 6; ++i) {
    out[i] = a[i];
    out[6 + i] = b[i];
  }
  return out;
}

ContactGeometry contact_geometry(const nmm::CoverSpace& space, const ContactPoint& c) {
  ContactGeometry g;
  g.dofs = contact_dofs(space, c);
  g.wa = space.weights(c.element_a, c.xa);
  g.wb = is_wall(c) ? g.wa : space.weights(c.element_b, c.xb);
  return g;
}

double contact_gap(const ContactGeometry& g, const ContactPoint& c, const Eigen::VectorXd& d,
                   const std::vector<WallLine>& walls, double t) {
  // δ = Σ wb_i u_b,i − Σ wa_i u_a,i (+ v_W t for a wall).
  Vec2 delta{0, 0};
  for (int i = 0; i < 3; ++i) delta -= g.wa[i] * Vec2(d[g.dofs[2 * i]], d[g.dofs[2 * i + 1]]);
  if (is_wall(c)) {
    delta += wall_of(c, walls).velocity * t;
  } else {
    for (int i = 0; i < 3; ++i) delta += g.wb[i] * Vec2(d[g.dofs[6 + 2 * i]], d[g.dofs[7 + 2 * i]]);
  }
  return c.gap0 + c.n.dot(delta);
}

namespace {

/// δ = N d_e + δ0 at the contact: N (2 × 12), the gathered dofs d_e, the prescribed part
/// δ0 (the wall's displacement v_W t; zero for a pair), and δn, δs.
struct Kinematics {
  nmm::Matrix2x12d N;
  nmm::Vector12d de;
  Vec2 delta0{0, 0};
  double dn = 0, ds = 0;
};

/// kinematics with the point's geometry given (dofs and weights of its material points).
Kinematics kinematics(const ContactGeometry& g, const ContactPoint& c, const Eigen::VectorXd& d,
                      const std::vector<WallLine>& walls, double t) {
  Kinematics k;
  // N column by column, every entry written once: a setZero first became a `rep stos`
  // whose start-up was the largest cost of the shattered Brazilian disc's contacts.
  const bool wall = is_wall(c);
  for (int i = 0; i < 3; ++i) {
    k.N(0, 2 * i) = -g.wa[i], k.N(1, 2 * i) = 0;
    k.N(0, 2 * i + 1) = 0, k.N(1, 2 * i + 1) = -g.wa[i];
    const double wb = wall ? 0.0 : g.wb[i];
    k.N(0, 6 + 2 * i) = wb, k.N(1, 6 + 2 * i) = 0;
    k.N(0, 7 + 2 * i) = 0, k.N(1, 7 + 2 * i) = wb;
  }
  if (wall) k.delta0 = wall_of(c, walls).velocity * t;
  for (int i = 0; i < 12; ++i) k.de[i] = d[g.dofs[i]];
  const Vec2 delta = k.N * k.de + k.delta0;
  k.dn = c.gap0 + c.n.dot(delta);
  k.ds = tangent(c.n).dot(delta);
  return k;
}

Kinematics kinematics(const nmm::CoverSpace& space, const ContactPoint& c, const Eigen::VectorXd& d,
                      const std::vector<WallLine>& walls, double t) {
  return kinematics(contact_geometry(space, c), c, d, walls, t);
}

}  // namespace

ContactTerms contact_terms(const nmm::CoverSpace& space, const ContactPoint& c, const nmm::InterfaceLaw& law,
                           const ContactState& state, const Eigen::VectorXd& d, const std::vector<WallLine>& walls,
                           double t) {
  check_law(law);
  const nmm::InterfaceLaw l = law_at(c, law, walls);
  const Kinematics k = kinematics(space, c, d, walls, t);
  const Vec2 s = tangent(c.n);
  // Rows that give the jumps from the dofs: δn = gap0 + n·δ0 + Rn d_e, δs = s·δ0 + Rs d_e.
  const Eigen::Matrix<double, 1, 12> Rn = c.n.transpose() * k.N;
  const Eigen::Matrix<double, 1, 12> Rs = s.transpose() * k.N;
  const double dn0 = c.gap0 + c.n.dot(k.delta0), ds0 = s.dot(k.delta0);  // the parts d_e does not carry (m)

  ContactTerms out;
  out.stiffness.setZero();
  out.force.setZero();
  out.load.setZero();
  out.dn = k.dn;
  out.ds = k.ds;
  double sigma = 0, tau = 0;
  switch (state.mode) {
    case nmm::InterfaceState::Open:
      break;  // no traction, no stiffness
    case nmm::InterfaceState::Stick:
      // σn = kn δn, τ = ks (δs − s_p): K = A (kn Rnᵀ Rn + ks Rsᵀ Rs),
      // g = A (kn dn0 Rnᵀ + ks (ds0 − s_p) Rsᵀ).
      sigma = l.kn * k.dn;
      tau = l.ks * (k.ds - state.shear_slip);
      out.stiffness.noalias() += (c.area * l.kn) * Rn.transpose() * Rn;
      out.stiffness.noalias() += (c.area * l.ks) * Rs.transpose() * Rs;
      out.load.noalias() += (c.area * l.kn * dn0) * Rn.transpose();
      out.load.noalias() += (c.area * l.ks * (ds0 - state.shear_slip)) * Rs.transpose();
      break;
    case nmm::InterfaceState::Slide: {
      // σn = kn δn, τ = sign(δs − s_p) τmax with the strength update_point slides with
      // (the cohesion is lost on sliding if the law is bonded until failure; a crack law
      // has none anyway): K = A kn Rnᵀ Rn, g = A (kn dn0 Rnᵀ + τ Rsᵀ).
      sigma = l.kn * k.dn;
      if (state.slide_sign != 0) {
        // τ as update_contact found it at the trial displacement (see ContactState: at
        // the step's start δs − s_p may have the opposite sign, and σn lags a step).
        tau = state.slide_tau;
      } else {
        const double c0 = l.bonded_until_failure ? 0.0 : l.cohesion;
        const double tmax = std::max(0.0, c0 - sigma * std::tan(l.friction_deg * kPi / 180));
        const double trial = k.ds - state.shear_slip;
        tau = trial > 0 ? tmax : trial < 0 ? -tmax : 0.0;
      }
      out.stiffness.noalias() += (c.area * l.kn) * Rn.transpose() * Rn;
      out.load.noalias() += (c.area * l.kn * dn0) * Rn.transpose();
      out.load.noalias() += (c.area * tau) * Rs.transpose();
      break;
    }
  }
  out.sigma_n = sigma;
  out.tau = tau;
  // f = A Nᵀ (σn n + τ s) = A (σn Rnᵀ + τ Rsᵀ).
  out.force.noalias() += (c.area * sigma) * Rn.transpose() + (c.area * tau) * Rs.transpose();
  const nmm::Matrix12d K = out.stiffness;
  out.stiffness = 0.5 * (K + K.transpose());  // exactly symmetric
  return out;
}

int update_contact(const nmm::CoverSpace& space, const ContactPoint& c, const nmm::InterfaceLaw& law,
                   const ContactState& committed, const Eigen::VectorXd& d, const std::vector<WallLine>& walls,
                   double t, ContactState& trial, int* tractions) {
  check_law(law);
  const nmm::InterfaceLaw l = law_at(c, law, walls);
  const Kinematics k = kinematics(space, c, d, walls, t);
  // A contact has no bond to lose: committed_failed = false (a crack law has no tensile
  // strength or cohesion, so it makes no difference there).
  const nmm::PointUpdate u = nmm::update_point(l, committed.shear_slip, false, k.dn, k.ds);
  // Slide: τ = ks (δs − s_p) at the trial displacement, so its sign is that of δs − s_p
  // there. A slide that reverses within one step (same mode, other sign) is a change too.
  const double r = k.ds - u.shear_slip;
  const int sign = u.mode == nmm::InterfaceState::Slide ? (r > 0 ? 1 : r < 0 ? -1 : 0) : 0;
  const double tau = u.mode == nmm::InterfaceState::Slide ? u.shear_stress : 0.0;
  const int changed = u.mode != trial.mode || sign != trial.slide_sign ? 1 : 0;
  if (!changed && tractions && u.mode == nmm::InterfaceState::Slide && nmm::traction_changed(tau, trial.slide_tau))
    ++*tractions;
  trial.mode = u.mode;
  trial.shear_slip = u.shear_slip;
  trial.slide_sign = sign;
  trial.slide_tau = tau;
  return changed;
}

ContactState new_contact_state(const nmm::CoverSpace& space, const ContactPoint& c, const Eigen::VectorXd& d,
                               const std::vector<WallLine>& walls, double t) {
  ContactState s;
  s.shear_slip = kinematics(space, c, d, walls, t).ds;
  return s;
}

Vec2 force_on_model(const ContactTerms& terms, const ContactPoint& c) {
  // A's weights sum to one, so the internal forces on A's covers sum to −A (σn n + τ s);
  // the force applied to A is the opposite.
  return c.area * (terms.sigma_n * c.n + terms.tau * tangent(c.n));
}

nmm::ExplicitPoint explicit_contact_force(const nmm::CoverSpace& space, const ContactPoint& c,
                                          const nmm::InterfaceLaw& law, ContactState& state,
                                          const Eigen::VectorXd& d, const Eigen::VectorXd& v,
                                          const std::vector<WallLine>& walls, double t, double dashpot,
                                          nmm::Vector12d& force) {
  return explicit_contact_force(contact_geometry(space, c), c, law, state, d, v, walls, t, dashpot, force);
}

nmm::ExplicitPoint explicit_contact_force(const ContactGeometry& g, const ContactPoint& c,
                                          const nmm::InterfaceLaw& law, ContactState& state,
                                          const Eigen::VectorXd& d, const Eigen::VectorXd& v,
                                          const std::vector<WallLine>& walls, double t, double dashpot,
                                          nmm::Vector12d& force) {
  check_law(law);
  const nmm::InterfaceLaw l = law_at(c, law, walls);
  const Kinematics k = kinematics(g, c, d, walls, t);
  // The jump rate: N v_e, plus the wall's velocity (δ0 = v_W t).
  nmm::Vector12d ve;
  for (int i = 0; i < 12; ++i) ve[i] = v[g.dofs[i]];
  Vec2 rate = k.N * ve;
  if (is_wall(c)) rate += wall_of(c, walls).velocity;
  bool failed = false;  // a contact has no bond to lose (as update_contact)
  std::int8_t sign = 0;
  const nmm::ExplicitPoint p = nmm::explicit_point(l, dashpot, k.dn, k.ds, c.n.dot(rate), tangent(c.n).dot(rate), state.mode,
                                                   state.shear_slip, failed, sign, state.slide_tau);
  state.slide_sign = sign;
  // An open point's force is not written (contact.hpp): most points are open, and zeroing
  // it (a `rep stos`) was a fifth of this function's time in the shattered Brazilian disc.
  if (state.mode == nmm::InterfaceState::Open) return p;
  const Vec2 traction = (p.sigma_n + p.sigma_d) * c.n + (p.tau + p.tau_d) * tangent(c.n);
  force.noalias() = c.area * k.N.transpose() * traction;
  return p;
}

namespace {

void check_links(const Links& links, Id n_particles) {
  if (links.size() == 0 && links.link_start.empty()) return;  // no links at all
  if (links.link_start.size() != static_cast<std::size_t>(n_particles) + 1)
    throw std::invalid_argument("contact: links.link_start has " + std::to_string(links.link_start.size()) +
                                " entries for " + std::to_string(n_particles) + " particles");
}

/// The link joining particles i and j, or -1 (visits i's links only).
Id link_between(const Links& links, Id i, Id j) {
  if (links.link_start.empty()) return -1;
  for (Id m = links.link_start[i]; m < links.link_start[i + 1]; ++m) {
    const Id l = links.link_ids[m];
    if (links.other(l, i) == j) return l;
  }
  return -1;
}

/// free[i][k]: edge k (vertices k → k+1) of particle i is a free surface, i.e. not
/// bonded to a neighbour by an intact link: no other particle has it, or the two
/// particles that share it are not joined by an intact link (the link broke, or there is
/// none because a joint or a block boundary runs along it).

}  // namespace

EdgePartners edge_partners(const Particles& particles) {
  EdgePartners out;
  extend_edge_partners(particles, out);
  return out;
}

void extend_edge_partners(const Particles& particles, EdgePartners& out) {
  using Edge = EdgePartners::Edge;
  const Id n = particles.size();
  auto first = static_cast<Id>(out.partner.size());
  if (first > n || out.edges.size() != 3 * static_cast<std::size_t>(first))
    out.edges.clear(), first = 0;  // not an extension: made anew
  const auto old = static_cast<std::ptrdiff_t>(out.edges.size());
  out.edges.reserve(3 * static_cast<std::size_t>(n));
  for (Id i = first; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      const Id a = particles.nodes[i][k], b = particles.nodes[i][(k + 1) % 3];
      out.edges.push_back({std::min(a, b), std::max(a, b), i, k});
    }
  // (lo, hi, particle) is unique (a particle's three edges differ), so the merged list is
  // the one sort of all edges gives.
  auto before = [](const Edge& x, const Edge& y) {
    return x.lo != y.lo ? x.lo < y.lo : x.hi != y.hi ? x.hi < y.hi : x.particle < y.particle;
  };
  std::sort(out.edges.begin() + old, out.edges.end(), before);
  std::inplace_merge(out.edges.begin(), out.edges.begin() + old, out.edges.end(), before);
  const auto& edges = out.edges;
  out.partner.assign(static_cast<std::size_t>(n), {-1, -1, -1});
  for (std::size_t e = 0; e + 1 < edges.size(); ++e) {
    const Edge &x = edges[e], &y = edges[e + 1];
    if (x.lo != y.lo || x.hi != y.hi) continue;
    out.partner[x.particle][x.k] = y.particle;
    out.partner[y.particle][y.k] = x.particle;
  }
}

FreeEdges free_edges(const Particles& particles, const Links& links, const EdgePartners& partners) {
  check_links(links, particles.size());
  const Id n = particles.size();
  if (static_cast<Id>(partners.partner.size()) != n)
    throw std::invalid_argument("free_edges: edge partners of " + std::to_string(partners.partner.size()) +
                                " particles for " + std::to_string(n));
  FreeEdges out;
  out.free.assign(static_cast<std::size_t>(n), {true, true, true});
  for (Id i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      const Id j = partners.partner[i][k];
      if (j < 0) continue;
      const Id l = link_between(links, i, j);
      out.free[i][k] = !(l >= 0 && links.intact(l));
    }
    if (out.free[i][0] || out.free[i][1] || out.free[i][2]) out.surface.push_back(i);
  }
  return out;
}

FreeEdges free_edges(const Particles& particles, const Links& links) {
  return free_edges(particles, links, edge_partners(particles));
}

std::vector<ContactPoint> wall_contacts(const nmm::CoverSpace& space, const Particles& particles,
                                        const Links& links, const std::vector<WallLine>& walls,
                                        const Eigen::VectorXd& d, double t, double margin, double thickness) {
  if (walls.empty() || particles.size() == 0) return {};
  check_links(links, particles.size());
  return wall_contacts(space, particles, free_edges(particles, links), walls, d, t, margin, thickness);
}

std::vector<ContactPoint> wall_contacts(const nmm::CoverSpace& space, const Particles& particles,
                                        const FreeEdges& free, const std::vector<WallLine>& walls,
                                        const Eigen::VectorXd& d, double t, double margin, double thickness) {
  for (std::size_t w = 0; w < walls.size(); ++w)
    if (!(std::abs(walls[w].normal.norm() - 1) <= 1e-9))
      throw std::invalid_argument("wall_contacts: wall " + std::to_string(w) + " normal is not a unit vector");
  std::vector<ContactPoint> out;
  if (walls.empty() || particles.size() == 0) return out;
  for (Id w = 0; w < static_cast<Id>(walls.size()); ++w) {
    const WallLine& wall = walls[w];
    const Vec2& m = wall.normal;
    const Vec2 p_now = wall.point + wall.velocity * t;
    for (const Id i : free.surface) {
      const auto& nodes = particles.nodes[i];
      // Tributary length of each vertex: half of each free edge at it, projected on the
      // wall line, for edges that face the wall (outward normal o with o·m < 0). For an
      // edge along the wall that is exactly half its length; an edge at right angles to
      // the wall (a block's side at a corner) bears nothing, so a block on a wall gets
      // exactly its bottom length in total.
      std::array<double, 3> tributary{0, 0, 0};
      for (int k = 0; k < 3; ++k) {
        if (!free.free[i][k]) continue;
        const Vec2 e = particles.vertices[nodes[(k + 1) % 3]] - particles.vertices[nodes[k]];
        const Vec2 o_len(e.y(), -e.x());  // outward normal × length (counter-clockwise)
        const double half = std::max(0.0, -o_len.dot(m)) / 2;
        tributary[k] += half;
        tributary[(k + 1) % 3] += half;
      }
      const Id e = particles.element[i];
      for (int k = 0; k < 3; ++k) {
        if (!(tributary[k] > 0)) continue;
        const Vec2& x = particles.vertices[nodes[k]];
        const Vec2 x_now = x + space.displacement(e, x, d);
        if (!(m.dot(x_now - p_now) < margin)) continue;  // penetrating ones are kept too
        ContactPoint c;
        c.element_a = e;
        c.particle_a = i;
        c.wall = w;
        c.xa = c.xb = x;
        c.n = -m;
        c.gap0 = m.dot(x - wall.point);
        c.area = thickness * tributary[k];
        out.push_back(c);
      }
    }
  }
  return out;
}

std::vector<std::pair<Id, Id>> contact_candidates(const nmm::CoverSpace& space, const Particles& particles,
                                                  const Links& links, const Eigen::VectorXd& d, double margin) {
  std::vector<std::pair<Id, Id>> out;
  const Id n = particles.size();
  if (n == 0) return out;
  check_links(links, n);
  std::vector<Vec2> x_now(n);
  for (Id i = 0; i < n; ++i)
    x_now[i] = particles.centroid[i] + space.displacement(particles.element[i], particles.centroid[i], d);
  const CellGrid grid(x_now, particles.radius, margin);
  grid.for_each_pair([&](Id i, Id j) { return link_between(links, i, j) < 0; },
                     [&](Id i, Id j) { out.emplace_back(i, j); });
  return out;
}

ContactPoint pair_contact(const nmm::CoverSpace& space, const Particles& particles, Id a, Id b,
                          const Eigen::VectorXd& d, double thickness) {
  ContactPoint c;
  c.element_a = particles.element[a];
  c.element_b = particles.element[b];
  c.particle_a = a;
  c.particle_b = b;
  c.xa = particles.centroid[a];
  c.xb = particles.centroid[b];
  const Vec2 ua = space.displacement(c.element_a, c.xa, d), ub = space.displacement(c.element_b, c.xb, d);
  const Vec2 gap = (c.xb + ub) - (c.xa + ua);
  const double dist = gap.norm();
  if (dist > 0) {
    c.n = gap / dist;
  } else {  // coincident current centres: fall back on the reference direction
    const Vec2 ref = c.xb - c.xa;
    c.n = ref.norm() > 0 ? Vec2(ref / ref.norm()) : Vec2(1, 0);
  }
  // δn = gap0 + n·(u_b − u_a) = |x_b' − x_a'| − (r_a + r_b) at this d.
  c.gap0 = dist - (particles.radius[a] + particles.radius[b]) - c.n.dot(ub - ua);
  c.area = thickness * std::min(particles.radius[a], particles.radius[b]);
  return c;
}

std::vector<ContactPoint> particle_contacts(const nmm::CoverSpace& space, const Particles& particles,
                                            const Links& links, const Eigen::VectorXd& d, double margin,
                                            double thickness) {
  std::vector<ContactPoint> out;
  for (const auto& [a, b] : contact_candidates(space, particles, links, d, margin))
    if (particles.block[a] != particles.block[b]) out.push_back(pair_contact(space, particles, a, b, d, thickness));
  return out;
}

}  // namespace nmmkit::pnmm
