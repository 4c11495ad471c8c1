#pragma once
// Particle contact (docs/design.md "PNMM"): point contacts of PNMM particles with rigid walls
// (wall.add) and with particles of other blocks, normal penalty with open-close states and
// Coulomb friction. The law is the interface law of nmm/interface.hpp at one point
// (nmm::update_point with a crack law: no tension, no cohesion), so joints, broken facets
// and particle contacts share one constitutive code.
//
// Kinematics (small displacement, fixed normal). A contact joins a material point x_a of
// element A to a material point x_b of element B (or to a wall W). With u_E(x) =
// Σ_k w^E_k(x) d_{c^E_k} and the unit normal n from A towards B, s = (−n_y, n_x):
//     δ = u_B(x_b) − u_A(x_a)          (wall: u_B = the wall's displacement v_W t)
//     δn = gap0 + n·δ    (> 0: apart),   δs = s·δ
// gap0 is the gap at zero displacement. The force is that of a spring of area
// `area` (tributary length × thickness, m²) and stiffness kn, ks in Pa/m:
//     σn = kn δn, τ from the mode (Stick: ks (δs − s_p); Slide: sign · max(0, −σn tan φ)),
//     f = area · Nᵀ (σn n + τ s)   on the 12 dofs (A's 6, then B's 6; zero for a wall),
//     K = area · Nᵀ (kn n nᵀ + ks s sᵀ) N  (Stick),  area · Nᵀ kn n nᵀ N (Slide),  0 (Open),
//     g = f − K d_e  (to the right-hand side as −g; it holds gap0, the slip and the wall motion).
// N = [−w^A_0 I, −w^A_1 I, −w^A_2 I, w^B_0 I, w^B_1 I, w^B_2 I] (2 × 12) at x_a, x_b.
//
// Wall contacts: every particle-mesh vertex on a free edge of a particle (an edge not
// bonded by an intact link: no other particle shares it, its link is broken, or there is
// no link because a joint or block boundary runs along it) is a candidate. Its area is
// thickness × the tributary length: half of each such edge of that particle at that
// vertex, projected on the wall line, counting only edges that face the wall (outward
// normal o with o·m < 0). An edge along the wall gives half its length; a side at right
// angles to the wall gives nothing, so a block resting on a wall has exactly its bottom
// length in total. The contact is a point of the particle's element: x_a = the vertex.
// gap0 = m·(x_a − p_W) with m the wall normal (pointing to the side particles stay on)
// and n = −m, so δn = m·(x_a + u_A(x_a) − p_W − v_W t), the current signed distance.
// The friction angle of a wall contact is WallLine::friction_deg (it replaces
// law.friction_deg; kn, ks and the rest come from the law).
//
// Particle-particle contacts: particles of different blocks whose discs (centroid,
// radius √(A/π)) are within a search margin, found with a CellGrid at the current
// positions x + u(x). x_a, x_b are the centroids, n the unit vector between the current
// centroids (the reference direction if they coincide), and gap0 is chosen so that δn
// equals |x_b' − x_a'| − (r_a + r_b) at the displacement the contact is made at; area =
// thickness × min(r_a, r_b) (the smaller disc's radius as the tributary length).
//
// Slide uses the strength update_point slides with: τmax = max(0, c − σn tanφ) with
// c = 0 if law.bonded_until_failure, else law.cohesion (a crack law has c = 0). Contacts
// keep no failure flag: update_contact calls update_point with committed_failed = false.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "nmm/cover_space.hpp"
#include "nmm/interface.hpp"
#include "pnmm/links.hpp"
#include "pnmm/particles.hpp"

namespace nmmkit::pnmm {

/// A rigid line: at time t it passes through point + velocity t; particles stay on the
/// side `normal` (unit) points to.
struct WallLine {
  Vec2 point{0, 0}, normal{0, 1}, velocity{0, 0};
  double friction_deg = 0;
};

struct ContactPoint {
  Id element_a = -1, element_b = -1;  // element_b = -1: a wall
  Id particle_a = -1, particle_b = -1;
  Id wall = -1;                       // index into the walls, or -1
  Vec2 xa{0, 0}, xb{0, 0};            // material points (reference coordinates, m)
  Vec2 n{1, 0};                       // unit normal from A towards B (or the wall)
  double gap0 = 0;                    // m
  double area = 0;                    // m²
};

struct ContactState {
  nmm::InterfaceState::Mode mode = nmm::InterfaceState::Open;
  double shear_slip = 0;  // s_p (m)
  // Slide: the sign of τ that update_contact found at the trial displacement (+1 / −1;
  // 0: not known, then contact_terms takes sign(δs − s_p) at the d it is given). The
  // stepper evaluates the terms at the displacement of the step's start d_n with the
  // trial states; after an open-close re-iteration s_p is the trial one, and there
  // δs(d_n) − s_p = (δs_n − δs_trial) + τ/ks has the opposite sign of τ whenever the step
  // slides farther than τ/ks (the usual case): the friction then pushed the slide along
  // (tests/pnmm_contact: 2.3 times the closed-form slide, or unstable).
  int slide_sign = 0;
  // Slide: τ (Pa, sign included) found by update_contact at the trial displacement;
  // contact_terms uses it when slide_sign is set, which makes the friction implicit (see
  // nmm/interface.hpp, 5.).
  double slide_tau = 0;
  // Explicit scheme: the factor on kn and ks the point took when it last came near while
  // open (coupling::ContactSet's cap on light fragments), kept while it is closed.
  double kn_scale = 1;
};

/// Contact terms at the total displacement d (size n_dofs) and time t (for the wall's
/// motion). walls may be empty when no point is a wall contact. Allocates nothing.
/// Throws std::invalid_argument for kn ≤ 0, ks < 0 or a wall contact whose wall index is
/// out of range (update_contact likewise). sigma_n = tau = 0 when Open.
struct ContactTerms {
  nmm::Matrix12d stiffness;  // N/m
  nmm::Vector12d force;      // N, internal force (as in nmm::InterfaceTangent)
  nmm::Vector12d load;       // g = f − K d_e (N)
  double dn = 0, ds = 0;     // m
  double sigma_n = 0, tau = 0;  // Pa
};
ContactTerms contact_terms(const nmm::CoverSpace& space, const ContactPoint& c, const nmm::InterfaceLaw& law,
                           const ContactState& state, const Eigen::VectorXd& d, const std::vector<WallLine>& walls,
                           double t);

/// The 12 dofs: dofs(element_a), then dofs(element_b); for a wall the last 6 repeat A's
/// (their terms are zero), so the set stays inside A's element dof set.
std::array<Id, 12> contact_dofs(const nmm::CoverSpace& space, const ContactPoint& c);

/// What a point's force needs of the cover space: its dofs and the weights of its
/// material points (wb = wa for a wall). Fixed while the point and its elements are, so
/// an explicit run keeps it between steps.
struct ContactGeometry {
  std::array<Id, 12> dofs;
  std::array<double, 3> wa, wb;
};
ContactGeometry contact_geometry(const nmm::CoverSpace& space, const ContactPoint& c);

/// δn = gap0 + n·δ of contact c at total displacement d and time t (m), from its geometry
/// alone: the explicit scheme's cheap test of whether an open point is near enough to
/// close (ContactSet::explicit_forces). It sums the weights directly rather than through
/// the jump matrix, so it may differ from the force's δn in the last bits: it decides
/// only which points get the full evaluation, never a force.
double contact_gap(const ContactGeometry& g, const ContactPoint& c, const Eigen::VectorXd& d,
                   const std::vector<WallLine>& walls, double t);

/// The trial state from the committed one at total displacement d and time t (the law of
/// nmm::update_point); returns 1 if the mode (or the slide direction) differs from
/// trial's previous one, else 0; if not, and the contact slides with a τ that changed
/// (nmm::traction_changed), increments *tractions if given.
int update_contact(const nmm::CoverSpace& space, const ContactPoint& c, const nmm::InterfaceLaw& law,
                   const ContactState& committed, const Eigen::VectorXd& d, const std::vector<WallLine>& walls,
                   double t, ContactState& trial, int* tractions = nullptr);

/// The state of a contact made at d, t: Open with s_p = δs there. δs is the total
/// relative motion along s since d = 0, not zero when the contact is found, so a new
/// contact's committed state must hold it: then its shear spring starts unloaded when it
/// closes (as update_point restarts an Open point). The ContactState default (s_p = 0)
/// is right only for a contact made at d = 0, t = 0.
ContactState new_contact_state(const nmm::CoverSpace& space, const ContactPoint& c, const Eigen::VectorXd& d,
                               const std::vector<WallLine>& walls, double t);

/// The force the contact applies to element A (N): area (σn n + τ s), since A's weights
/// sum to one. For a wall contact it is the wall's force on the model (wall_force
/// histories sum it per wall).
Vec2 force_on_model(const ContactTerms& terms, const ContactPoint& c);

/// Wall contact candidates: free-edge vertices of the particles with a signed distance
/// m·(x + u(x) − p_W − v_W t) below `margin` (m) from each wall at the displaced
/// positions (d, time t), penetrating ones included, for every wall. Particles::element
/// gives each particle's current element. Order: by wall, particle, then local vertex.
/// links may be empty (no link_start): then every shared edge counts as free. Throws
/// std::invalid_argument for a wall normal that is not a unit vector (1e-9) or a
/// link_start of the wrong size.
std::vector<ContactPoint> wall_contacts(const nmm::CoverSpace& space, const Particles& particles,
                                        const Links& links, const std::vector<WallLine>& walls,
                                        const Eigen::VectorXd& d, double t, double margin, double thickness);

/// free[i][k]: edge k (vertices k → k+1) of particle i is a free surface (no intact link
/// bonds it to a neighbour); surface: the particles with a free edge, ascending. It
/// changes only when links break, so a stepper keeps it between fracture events.
struct FreeEdges {
  std::vector<std::array<bool, 3>> free;
  std::vector<Id> surface;
};
FreeEdges free_edges(const Particles& particles, const Links& links);
/// partner[i][k]: the particle that shares edge k of particle i (−1: none), from the
/// particles' geometry alone (a sort of their edges), which fracture never changes.
struct EdgePartners {
  std::vector<std::array<Id, 3>> partner;
  /// Every particle's edges (vertex ids lo < hi), sorted by (lo, hi, particle).
  struct Edge {
    Id lo, hi, particle;
    int k;
  };
  std::vector<Edge> edges;
};
EdgePartners edge_partners(const Particles& particles);
/// The same for particles appended since `partners` was made (zone.adaptive adds them at
/// a conversion): their edges are sorted and merged in, the same list as a sort of all,
/// and the partners read off it again. (The sort of every edge at each conversion was 3 %
/// of examples/brazilian_disc's adaptive run.)
void extend_edge_partners(const Particles& particles, EdgePartners& partners);
/// free_edges with the partners given: O(particles), no sort (a stepper keeps the
/// partners and remakes this after each fracture event).
FreeEdges free_edges(const Particles& particles, const Links& links, const EdgePartners& partners);
/// wall_contacts with the free edges given.
std::vector<ContactPoint> wall_contacts(const nmm::CoverSpace& space, const Particles& particles,
                                        const FreeEdges& free, const std::vector<WallLine>& walls,
                                        const Eigen::VectorXd& d, double t, double margin, double thickness);

/// Pairs (a, b), a < b, of particles never joined by a link whose displaced discs are
/// within `margin`, whatever their blocks: a Verlet list. Links never form, so a pair left
/// out stays out; a pair inside one block becomes a contact when a crack separates the
/// blocks (Particles::block), without a new search. Uses a CellGrid; ordered by a, then b.
std::vector<std::pair<Id, Id>> contact_candidates(const nmm::CoverSpace& space, const Particles& particles,
                                                  const Links& links, const Eigen::VectorXd& d, double margin);
/// The contact point of particles a < b at the total displacement d: the normal along
/// their current centres, gap0 such that δn = |x_b' − x_a'| − (r_a + r_b) at this d.
ContactPoint pair_contact(const nmm::CoverSpace& space, const Particles& particles, Id a, Id b,
                          const Eigen::VectorXd& d, double thickness);

/// Particle-particle candidates: pairs of particles of different blocks (Particles::block)
/// whose displaced discs are within `margin`, excluding pairs joined by a link (a broken
/// facet is an interface of its own). Uses a CellGrid; order by particle_a, then
/// particle_b (particle_a < particle_b).
std::vector<ContactPoint> particle_contacts(const nmm::CoverSpace& space, const Particles& particles,
                                            const Links& links, const Eigen::VectorXd& d, double margin,
                                            double thickness);

/// The explicit force of contact c (nmm::explicit_point: the law applied to the state of
/// the last step at the total displacement d and time t, committed at once, with a normal
/// dashpot of `dashpot` Pa·s/m on the jump rate from the velocity v and the wall's
/// velocity). Writes the 12 force entries (A's 6, then B's; zero for a wall's) unless the
/// point is open (state.mode == Open after the call: it carries no force, and `force` is
/// left as it was) and returns the point's tractions; the wall's reaction on the model is
/// area (σ n + τ s) with σ = sigma_n + sigma_d. No allocation.
nmm::ExplicitPoint explicit_contact_force(const nmm::CoverSpace& space, const ContactPoint& c,
                                          const nmm::InterfaceLaw& law, ContactState& state,
                                          const Eigen::VectorXd& d, const Eigen::VectorXd& v,
                                          const std::vector<WallLine>& walls, double t, double dashpot,
                                          nmm::Vector12d& force);

/// explicit_contact_force with the point's geometry given.
nmm::ExplicitPoint explicit_contact_force(const ContactGeometry& g, const ContactPoint& c,
                                          const nmm::InterfaceLaw& law, ContactState& state,
                                          const Eigen::VectorXd& d, const Eigen::VectorXd& v,
                                          const std::vector<WallLine>& walls, double t, double dashpot,
                                          nmm::Vector12d& force);

/// The tangent s = (−n_y, n_x) of a contact normal.
inline Vec2 contact_tangent(const Vec2& n) { return {-n.y(), n.x()}; }

}  // namespace nmmkit::pnmm
