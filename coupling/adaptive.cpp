#include "coupling/adaptive.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/parallel.hpp"
#include "coupling/model.hpp"
#include "coupling/pnmm_build.hpp"
#include "geometry/union_find.hpp"

namespace nmmkit::coupling {
namespace {

/// Appends particle p of `from` (its geometry, element, material id, block, nodes) to `to`.
void append_particle(const pnmm::Particles& from, Id p, pnmm::Particles& to) {
  to.centroid.push_back(from.centroid[p]);
  to.area.push_back(from.area[p]);
  to.radius.push_back(from.radius[p]);
  to.element.push_back(from.element[p]);
  to.material.push_back(from.material[p]);
  to.block.push_back(from.block[p]);
  to.nodes.push_back(from.nodes[p]);
}

/// Appends particle p's material, Weibull-scaled modulus and strength of `from` to `to`:
/// PnmmState and AdaptiveZones hold them under the same names.
template <class From, class To>
void append_material(const From& from, Id p, To& to) {
  to.material.push_back(from.material[p]);
  to.D.push_back(from.D[p]);
  to.E.push_back(from.E[p]);
  to.rho.push_back(from.rho[p]);
  to.strength.push_back(from.strength[p]);
}

/// D̄ = Σ D_r A_r / Σ A_r over element e's waiting particles (Pa): summed in the order
/// refresh_pnmm_element sums them once they convert, so the same bits.
Eigen::Matrix3d reserve_mean_stiffness(const AdaptiveZones& A, Id e) {
  const pnmm::Particles& R = A.reserve;
  Eigen::Matrix3d DA = Eigen::Matrix3d::Zero();
  double area = 0;
  for (Id r = R.begin(e); r < R.end(e); ++r) DA += A.D[r] * R.area[r], area += R.area[r];
  return DA / area;
}

}  // namespace

void set_aside_waiting(Model& m, const std::vector<Id>& waiting, const std::vector<int>& zone) {
  PnmmState& z = m.pnmm;
  AdaptiveZones& A = z.adaptive;
  const Id ne = m.n_elements();
  A.zone.assign(ne, -1);
  for (size_t i = 0; i < waiting.size(); ++i) A.zone[waiting[i]] = zone[i];
  A.waiting = waiting;
  A.converted_at.assign(ne, -1.0);

  // Split the particles (sorted by element) into those of PNMM elements, which stay, and
  // the waiting ones; both keep the element order and their element_start.
  pnmm::Particles& P = z.particles;
  pnmm::Particles keep;
  PnmmState kept;  // the per-particle arrays of the particles that stay
  pnmm::Particles& R = A.reserve;
  R = pnmm::Particles{};
  keep.element_start.assign(static_cast<size_t>(ne) + 1, 0);
  R.element_start.assign(static_cast<size_t>(ne) + 1, 0);
  for (Id p = 0; p < P.size(); ++p) {
    const bool waits = A.zone[P.element[p]] >= 0;
    pnmm::Particles& to = waits ? R : keep;
    ++to.element_start[P.element[p] + 1];
    append_particle(P, p, to);
    if (waits) {
      append_material(z, p, A);
    } else {
      append_material(z, p, kept);
      kept.stress.push_back(z.stress[p]);
    }
  }
  for (Id e = 0; e < ne; ++e) {
    keep.element_start[e + 1] += keep.element_start[e];
    R.element_start[e + 1] += R.element_start[e];
  }
  keep.vertices = std::move(P.vertices);
  P = std::move(keep);
  z.material = std::move(kept.material);
  z.D = std::move(kept.D);
  z.E = std::move(kept.E);
  z.rho = std::move(kept.rho);
  z.strength = std::move(kept.strength);
  z.stress = std::move(kept.stress);
  z.strain.assign(static_cast<size_t>(P.size()), Eigen::Vector3d::Zero());
  z.strain_rate.assign(static_cast<size_t>(P.size()), Eigen::Vector3d::Zero());
  refresh_waiting_stiffness(m);
}

void refresh_waiting_stiffness(Model& m) {
  const AdaptiveZones& A = m.pnmm.adaptive;
  for (Id e : A.waiting)
    if (A.reserve.end(e) > A.reserve.begin(e)) m.element_D[e] = reserve_mean_stiffness(A, e);
}

std::vector<Id> triggered_elements(const Model& m, const Eigen::VectorXd* velocity) {
  const AdaptiveZones& A = m.pnmm.adaptive;
  const auto n = static_cast<Id>(A.waiting.size());
  // Checked in parallel into one flag per waiting element, collected in order after.
  auto& fires = A.fires;
  fires.assign(static_cast<size_t>(n), 0);
  parallel_for(n, [&](Id i) {
    const Id e = A.waiting[i];
    const double trigger = m.scene->zone_methods[A.zone[e]].trigger;
    // Most waiting elements are far from their trigger: no strain rate needed there.
    if (!pnmm::may_fail(m.stress[e], Vec2(1, 0), m.pnmm.element_strength[e], trigger)) return;
    const Eigen::Vector3d rate = velocity ? m.space->strain(e, *velocity) : Eigen::Vector3d::Zero();
    const double ratio = pnmm::check_link(m.stress[e], rate, Vec2(1, 0), m.pnmm.element_strength[e]).ratio;
    fires[static_cast<size_t>(i)] = ratio >= trigger;
  });
  std::vector<Id> out;
  for (Id i = 0; i < n; ++i)
    if (fires[static_cast<size_t>(i)]) out.push_back(A.waiting[i]);
  return out;
}

namespace {

/// max over covers of |d|² (m²). Not inlined: in the caller the maximum lives across
/// calls, so GCC keeps it in a stack slot, and each cover's store and reload chained the
/// loop (3 % of examples/brazilian_disc's adaptive run).
[[gnu::noinline]] double largest_move2(const Eigen::VectorXd& d) {
  double d2_max = 0;
  for (Eigen::Index i = 0; i + 1 < d.size(); i += 2)
    d2_max = std::max(d2_max, d[i] * d[i] + d[i + 1] * d[i + 1]);
  return d2_max;
}

}  // namespace

std::vector<Id> wall_reached_elements(const Model& m, const Eigen::VectorXd& d_total, double t) {
  const auto& z = m.pnmm;
  std::vector<Id> out;
  if (z.walls.empty() || z.adaptive.waiting.empty()) return out;
  const double margin = z.particle_size;
  // A cheap bound first: a vertex moves at most max|d| (the weights are a partition of
  // unity) and a wall at most |v| t, so an element that started farther than the margin
  // plus both cannot be near yet.
  const double d2_max = largest_move2(d_total);
  double wall_max = 0;
  for (const auto& w : z.walls) wall_max = std::max(wall_max, w.velocity.norm() * std::abs(t));
  const AdaptiveZones& A = z.adaptive;
  auto& start = A.wall_distance;
  auto& order = A.wall_order;
  if (start.size() < A.zone.size()) {
    start.assign(A.zone.size(), 0.0);
    for (Id e : A.waiting) {
      double d = 1e300;
      for (Id a : m.cut.elements[e].atoms)
        for (const Vec2& x : m.cut.atoms[a].ring)
          for (const auto& w : z.walls) d = std::min(d, (x - w.point).dot(w.normal));
      start[e] = d;
    }
    // The waiting elements by their distance at the build: each step reads only those
    // within reach, not every waiting element (that pass was 7 % of examples/brazilian_disc's
    // adaptive run before the split).
    order = A.waiting;
    std::stable_sort(order.begin(), order.end(), [&](Id a, Id b) { return start[a] < start[b]; });
  }
  // 1.000001: the bound's own rounding (sqrt of the squares, the sums) never skips an
  // element the exact check below would take.
  const double reach = 1.000001 * (margin + std::sqrt(d2_max) + wall_max);
  for (Id e : order) {
    if (start[e] >= reach) break;
    if (A.zone[e] < 0) continue;  // converted since
    bool near = false;
    for (Id a : m.cut.elements[e].atoms) {
      for (const Vec2& x : m.cut.atoms[a].ring) {
        const Vec2 now = x + m.space->displacement(e, x, d_total);
        for (const auto& w : z.walls)
          if ((now - (w.point + w.velocity * t)).dot(w.normal) < margin) near = true;
        if (near) break;
      }
      if (near) break;
    }
    if (near) out.push_back(e);
  }
  std::sort(out.begin(), out.end());  // ascending, as the waiting list
  return out;
}

CrackFront crack_front(Model& m, const std::vector<Id>& broken) {
  PnmmState& z = m.pnmm;
  AdaptiveZones& A = z.adaptive;
  const auto& topo = z.topology;
  CrackFront out;
  if (A.crack_stopped.size() < static_cast<size_t>(m.n_elements())) A.crack_stopped.resize(m.n_elements(), 0);
  for (Id l : broken)
    for (Id p : {z.links.a[l], z.links.b[l]}) {
      const Id from = z.particles.element[p];
      for (Id c : topo.element_covers[from])
        for (Id e : topo.cover_elements[c]) {
          if (!topo.element_particles[e].empty()) continue;
          if (e < static_cast<Id>(A.zone.size()) && A.zone[e] >= 0) {
            out.convert.push_back(e);
          } else if (e < static_cast<Id>(A.crack_stopped.size()) && !A.crack_stopped[e]) {
            A.crack_stopped[e] = 1;
            out.stopped.push_back({e, from});
          }
        }
    }
  std::sort(out.convert.begin(), out.convert.end());
  out.convert.erase(std::unique(out.convert.begin(), out.convert.end()), out.convert.end());
  if (!out.stopped.empty()) z.crack_reached_zone_boundary = true;
  A.crack_stops += static_cast<long>(out.stopped.size());
  return out;
}

std::string crack_stop_message(const Model& m, const CrackFront::Stop& stop) {
  const Vec2 c = m.element_centroid(stop.element);
  // The zone the crack came from (an element split off after the build: the first zone
  // with particles).
  const auto& lines = m.pnmm.element_zone_line;
  int line = stop.from < static_cast<Id>(lines.size()) ? lines[stop.from] : 0;
  const char* what = "zone";
  for (const auto& zm : m.scene->zone_methods) {
    if (line == 0 && zm.has_particles()) line = zm.line;
    if (zm.line == line) what = zm.method == "adaptive" ? "zone.adaptive" : "zone.method";
  }
  char buf[520];
  std::snprintf(buf, sizeof buf,
                "t = %.6g s: a crack reached NMM element %d at (%.4g, %.4g) m, outside every zone.adaptive range, "
                "and stops there (a cover it shares with the PNMM zone cannot split). To let it run on, widen the "
                "%s at line %d or add a zone.adaptive that holds this point",
                m.time, static_cast<int>(stop.element), c.x(), c.y(), what, line);
  return buf;
}

Id convert_elements(Model& m, const std::vector<Id>& seeds, const Eigen::VectorXd& d_total,
                    const Eigen::VectorXd* velocity, std::vector<ConvertedElement>* replaced) {
  PnmmState& z = m.pnmm;
  AdaptiveZones& A = z.adaptive;
  auto& topo = z.topology;
  const Scene& scene = *m.scene;
  auto waits = [&](Id e) { return e >= 0 && e < static_cast<Id>(A.zone.size()) && A.zone[e] >= 0; };
  // The seeds and their buffer rings: neighbours share a cover; each seed reaches as many
  // rings as its zone's buffer (a breadth-first search with the rings left).
  std::vector<int> rings_left(A.zone.size(), -1);
  std::vector<Id> queue;
  for (Id e : seeds)
    if (waits(e) && rings_left[e] < 0) rings_left[e] = scene.zone_methods[A.zone[e]].buffer, queue.push_back(e);
  for (size_t i = 0; i < queue.size(); ++i) {
    const Id e = queue[i];
    if (rings_left[e] == 0) continue;
    for (Id c : topo.element_covers[e])
      for (Id n : topo.cover_elements[c])
        if (waits(n) && rings_left[n] < rings_left[e] - 1) {
          if (rings_left[n] < 0) queue.push_back(n);
          rings_left[n] = rings_left[e] - 1;
        }
  }
  std::sort(queue.begin(), queue.end());
  if (queue.empty()) return 0;

  // Old particles that may share an edge with the new ones: those of the elements that
  // share a cover with a converted element.
  std::vector<Id> neighbours;
  for (Id e : queue)
    for (Id c : topo.element_covers[e])
      for (Id n : topo.cover_elements[c])
        for (Id p : topo.element_particles[n]) neighbours.push_back(p);
  std::sort(neighbours.begin(), neighbours.end());
  neighbours.erase(std::unique(neighbours.begin(), neighbours.end()), neighbours.end());

  pnmm::Particles& P = z.particles;
  const pnmm::Particles& R = A.reserve;
  const Id first_new = P.size();
  const double thick = scene.thickness;
  for (Id e : queue) {
    const Eigen::Vector3d eps = m.space->strain(e, d_total);
    const Eigen::Vector3d rate = velocity ? m.space->strain(e, *velocity) : Eigen::Vector3d::Zero();
    // The particles' mean stiffness D̄ = Σ D_p A_p / A (the waiting element's own D
    // already): each particle takes σ_p = σ_e + (D_p − D̄) ε_e, the spread about the mean
    // that a particle zone drawn in advance has (σ_p − σ̄ = (D_p − D̄) ε for an elastic
    // history), while the mean Σ σ_p A_p / A stays σ_e, so the force does not jump.
    const Eigen::Matrix3d D_mean = reserve_mean_stiffness(A, e);
    auto& ids = topo.element_particles[e];
    for (Id r = R.begin(e); r < R.end(e); ++r) {
      ids.push_back(P.size());
      append_particle(R, r, P);  // R.element[r] is e
      append_material(A, r, z);
      z.stress.push_back(m.stress[e] + (A.D[r] - D_mean) * eps);
      z.strain.push_back(eps);
      z.strain_rate.push_back(rate);
    }
    const Eigen::Matrix3d D_before = m.element_D[e];
    if (replaced) replaced->push_back({e, D_before});
    m.element_method[e] = 1;
    refresh_pnmm_element(m, e);
    A.stiffness_energy_change += 0.5 * eps.dot((m.element_D[e] - D_before) * eps) * m.space->area(e) * thick;
    A.zone[e] = -1;
    A.converted_at[e] = m.time;
  }
  const Id added = pnmm::append_links(z.links, P, m.cut, first_new, neighbours);
  refresh_link_strengths(m);
  if (!z.link_interface.empty()) z.link_interface.resize(static_cast<size_t>(z.links.size()), -1);
  z.blocks_dirty = true;
  A.waiting.erase(std::remove_if(A.waiting.begin(), A.waiting.end(), [&](Id e) { return A.zone[e] < 0; }),
                  A.waiting.end());
  A.converted += static_cast<long>(queue.size());
  A.particles_added += P.size() - first_new;
  A.links_added += added;
  ++A.events;
  if (A.first_time < 0) A.first_time = m.time;
  return static_cast<Id>(queue.size());
}

Id body_labels(const Model& m, std::vector<Id>& label, std::vector<Id>& node_of_element) {
  const auto& z = m.pnmm;
  const auto& topo = z.topology;
  const auto& L = z.links;
  const auto& zone = z.adaptive.zone;
  const Id np = z.particles.size();
  node_of_element.assign(static_cast<size_t>(m.n_elements()), -1);
  Id n = np;
  for (Id e = 0; e < static_cast<Id>(zone.size()); ++e)
    if (zone[e] >= 0) node_of_element[e] = n++;
  const Id n_body_nodes = n;
  // A node for each cover of a waiting element, joined to it and to every particle of the
  // elements on that cover: the same bodies as joining each waiting element to the
  // particles and waiting elements of its covers' elements directly, in a third of the
  // visits (that pass, at each fracture event, was 5 % of the default tunnel's adaptive
  // run). The cover nodes come last, so they never give a body its label.
  std::vector<Id> node_of_cover(topo.cover_elements.size(), -1);
  for (Id e = 0; e < static_cast<Id>(zone.size()); ++e)
    if (node_of_element[e] >= 0)
      for (Id c : topo.element_covers[e])
        if (node_of_cover[c] < 0) node_of_cover[c] = n++;
  geometry::UnionFind uf(static_cast<size_t>(n));
  for (Id l = 0; l < L.size(); ++l)
    if (L.intact(l)) uf.unite(L.a[l], L.b[l]);
  for (Id e = 0; e < static_cast<Id>(zone.size()); ++e)
    if (node_of_element[e] >= 0)
      for (Id c : topo.element_covers[e]) uf.unite(node_of_element[e], node_of_cover[c]);
  for (Id c = 0; c < static_cast<Id>(node_of_cover.size()); ++c) {
    if (node_of_cover[c] < 0) continue;
    for (Id k : topo.cover_elements[c])
      for (Id p : topo.element_particles[k]) uf.unite(node_of_cover[c], p);
  }
  uf.label(label);
  label.resize(static_cast<size_t>(n_body_nodes));
  Id bodies = 0;
  for (Id p = 0; p < np; ++p) bodies = std::max(bodies, label[p] + 1);
  return bodies;
}

double pnmm_area(const Model& m) {
  double area = 0;
  for (Id e = 0; e < m.n_elements(); ++e)
    if (m.element_method[e] == 1) area += m.space->area(e);
  return area;
}

}  // namespace nmmkit::coupling
