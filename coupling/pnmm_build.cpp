#include "coupling/pnmm_build.hpp"

#include "coupling/initial_stress.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "coupling/model.hpp"
#include "common/input_error.hpp"
#include "geometry/particle_mesh.hpp"
#include "nmm/elasticity.hpp"
#include "pnmm/weibull.hpp"

namespace nmmkit::coupling {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// The mean of two strengths (a link's, from its particles').
pnmm::Strength mean(const pnmm::Strength& a, const pnmm::Strength& b) {
  pnmm::Strength s;
  s.tensile = (a.tensile + b.tensile) / 2;
  s.cohesion = (a.cohesion + b.cohesion) / 2;
  s.tan_friction = (a.tan_friction + b.tan_friction) / 2;
  s.jhb_C = (a.jhb_C + b.jhb_C) / 2;
  s.ref_rate = std::sqrt(a.ref_rate * b.ref_rate);
  s.fracture_energy = (a.fracture_energy + b.fracture_energy) / 2;
  // A link between materials with different criteria uses the principal one.
  s.criterion = a.criterion == b.criterion ? a.criterion : pnmm::Criterion::Principal;
  return s;
}

/// What sets the size of the cracked zone (docs/deck.md "Fracture energy"), once per
/// material with links: brittle links give it no length scale, so it follows the
/// particles; with G_f the crack's length scale is l_ch = E G_f / T² (Hillerborg's
/// characteristic length), and the damage converges with the particle size only where
/// the particles are finer than about l_ch.
void log_crack_length_scale(const PnmmState& z, double particle_size, const Logger& log) {
  for (const Material* mat : particle_materials(z)) {
    char buf[400];
    if (!(mat->fracture_energy > 0)) {
      std::snprintf(buf, sizeof buf,
                    "material '%s': brittle links (no fracture_energy), so the cracked zone has no length scale "
                    "and grows as the particles shrink (docs/deck.md \"Fracture energy\")",
                    mat->name.c_str());
    } else {
      const double T = mat->tensile.value_or(0), lch = mat->E * mat->fracture_energy / (T * T);
      std::snprintf(buf, sizeof buf,
                    "material '%s': fracture_energy %.4g J/m^2 gives cracks the length scale l_ch = E G_f / T^2 = "
                    "%.3g m, %.2g times the particle size %.3g m%s",
                    mat->name.c_str(), mat->fracture_energy, lch, lch / particle_size, particle_size,
                    lch < particle_size ? ": the damage converges only with particles finer than about l_ch" : "");
    }
    log(LogLevel::Info, buf);
  }
}

void require_strength(const Material& mat) {
  auto need = [&](const std::optional<double>& v, const char* key, const char* example) {
    if (!v)
      throw InputError("material '" + mat.name + "' is used in a PNMM zone, where links need a strength: add " +
                           key + " = " + example + " to material.define",
                       mat.line);
  };
  need(mat.tensile, "tensile", "10e6 (Pa)");
  need(mat.cohesion, "cohesion", "30e6 (Pa)");
  need(mat.friction, "friction", "35 (degrees)");
  if (!(*mat.tensile >= 0) || !(*mat.cohesion >= 0))
    throw InputError("material '" + mat.name + "': tensile and cohesion must be >= 0", mat.line);
  if (!(mat.ref_rate > 0))
    throw InputError("material '" + mat.name + "': ref_rate must be > 0 (1/s)", mat.line);
  if (mat.weibull_m && !(*mat.weibull_m > 0))
    throw InputError("material '" + mat.name + "': weibull_m must be > 0 (typical 2 to 20)", mat.line);
}

}  // namespace

double particle_contact_kn(const Model& m) {
  if (m.scene->contact.kn) return *m.scene->contact.kn;
  double E = 0;
  for (double e : m.pnmm.E) E = std::max(E, e);
  for (double e : m.pnmm.adaptive.E) E = std::max(E, e);
  return m.pnmm.particle_size > 0 ? 10 * E / m.pnmm.particle_size : 1.0;
}

void build_pnmm(Model& m, const GroupResolver& groups, const Logger& log) {
  const Scene& scene = *m.scene;
  const Id ne = m.n_elements();
  std::vector<Id> selected, waiting, meshed;  // PNMM now, PNMM later (zone.adaptive), both
  std::vector<int> waiting_zone;
  double size = 0;
  for (const auto& z : scene.zone_methods)
    if (z.range.kind() != Range::Kind::Area)
      throw InputError(std::string(z.method == "adaptive" ? "zone.adaptive" : "zone.method") +
                           " needs an area range (range.box, range.group, ...)",
                       z.line);
  std::vector<int> used(scene.zone_methods.size(), 0);
  m.pnmm.element_zone_line.assign(ne, 0);
  for (Id e = 0; e < ne; ++e) {
    const Vec2 c = m.element_centroid(e);
    const auto in_group = groups.at(c);
    int zone = -1;
    for (size_t i = 0; i < scene.zone_methods.size(); ++i)
      if (scene.zone_methods[i].range.contains(c, in_group)) zone = static_cast<int>(i), used[i] = 1;
    const ZoneMethod* z = zone >= 0 ? &scene.zone_methods[zone] : nullptr;
    m.element_method[e] = z && z->method == "pnmm" ? 1 : 0;
    if (z) m.pnmm.element_zone_line[e] = z->line;
    if (!z || !z->has_particles()) continue;
    // Walls push on particles only: an adaptive element within a particle size of a wall
    // is PNMM from the start (later ones convert as a wall comes near: adaptive.hpp).
    bool at_wall = false;
    if (z->method == "adaptive")
      for (Id a : m.cut.elements[e].atoms)
        for (const Vec2& x : m.cut.atoms[a].ring)
          for (const auto& w : scene.walls) at_wall = at_wall || (x - w.point).dot(w.normal) < z->particle_size;
    if (at_wall) m.element_method[e] = 1;
    (z->method == "pnmm" || at_wall ? selected : waiting).push_back(e);
    if (z->method == "adaptive" && !at_wall) waiting_zone.push_back(zone);
    meshed.push_back(e);
    size = size > 0 ? std::min(size, z->particle_size) : z->particle_size;
  }
  // The smallest particle size (refinements included): the scale of contact defaults.
  for (const auto& zm : scene.zone_methods)
    for (const auto& r : zm.refine)
      if (!meshed.empty() && zm.has_particles()) size = std::min(size, r.size);
  for (size_t i = 0; i < used.size(); ++i)
    if (!used[i] && log)
      log(LogLevel::Warn, std::string(scene.zone_methods[i].method == "adaptive" ? "zone.adaptive" : "zone.method") +
                              " at line " + std::to_string(scene.zone_methods[i].line) + " selects no element");
  if (meshed.empty()) return;

  PnmmState& z = m.pnmm;
  z.particle_size = size;
  // Materials by index for the particles: the last material.assign holding the centroid.
  std::vector<const Material*> table;
  std::map<const Material*, Id> index;
  for (const auto& [name, mat] : scene.materials) {
    index[&mat] = static_cast<Id>(table.size());
    table.push_back(&mat);
  }
  auto material_at = [&](const Vec2& x) -> Id {
    const Material* found = nullptr;
    const auto in_group = groups.at(x);
    for (const auto& a : scene.material_assigns)
      if (a.range.contains(x, in_group)) found = &scene.materials.at(a.material);
    if (!found)
      throw InputError("a particle at (" + std::to_string(x.x()) + ", " + std::to_string(x.y()) +
                           ") has no material: cover the PNMM zone with material.assign",
                       scene.material_assigns.empty() ? 0 : scene.material_assigns.back().line);
    return index.at(found);
  };
  // One particle size for all zones: CGAL's own size criteria. Zones of different sizes,
  // or refined ones: a size field, the particle size of the last particle zone holding
  // the point (the smallest where none does: a face of an element whose centroid is in a
  // zone but not this point), each refine rule's size + 0.3 · distance below it. One
  // mesh for all elements, the adaptive zones' included, so it conforms where the size
  // changes and where an adaptive element converts next to a PNMM one.
  bool uniform = true;
  for (const auto& zm : scene.zone_methods)
    if (zm.has_particles()) uniform = uniform && zm.particle_size == size && zm.refine.empty();
  geometry::ParticleMesh mesh;
  if (uniform) {
    mesh = geometry::mesh_elements(m.cut, meshed, size);
  } else {
    constexpr double grading = 0.3;  // m of size per m of distance, as cover.mesh
    const geometry::SizeField field = [&scene, &groups, size](const Vec2& x) {
      double h = 0;
      const ZoneMethod* zone = nullptr;
      const auto in_group = groups.at(x);
      for (const auto& zm : scene.zone_methods)
        if (zm.range.contains(x, in_group)) zone = &zm;
      if (zone && zone->has_particles()) h = zone->particle_size;
      if (!(h > 0)) h = size;
      if (zone)
        for (const auto& r : zone->refine) h = std::min(h, r.size + grading * r.range.distance(x));
      return h;
    };
    mesh = geometry::mesh_elements(m.cut, meshed, field);
  }
  z.particles = pnmm::make_particles(mesh, m.cut, material_at);
  const Id np = z.particles.size();
  if (log) {
    char buf[320];
    std::snprintf(buf, sizeof buf, "PNMM zone: %zu elements, %d particles (size %.3g m)", meshed.size(),
                  static_cast<int>(np), size);
    if (!waiting.empty())
      std::snprintf(buf, sizeof buf,
                    "PNMM zone: %zu elements and %zu waiting in zone.adaptive ranges, %d particles (size %.3g m)",
                    selected.size(), waiting.size(), static_cast<int>(np), size);
    log(LogLevel::Info, buf);
    // Slivers: the mesh must follow element edges, and where they meet a boundary at a
    // sharp angle it makes particles far below the regular √3/4 h². Their tiny masses
    // are where fractured models first misbehave in contact (examples/brazilian_disc).
    const double regular = std::sqrt(3.0) / 4 * size * size;
    Id slivers = 0, smallest = -1;
    for (Id p = 0; p < np; ++p) {
      if (z.particles.area[p] < 0.05 * regular) ++slivers;
      if (smallest < 0 || z.particles.area[p] < z.particles.area[smallest]) smallest = p;
    }
    if (slivers > 0) {
      const Vec2 x = z.particles.centroid[smallest];
      std::snprintf(buf, sizeof buf,
                    "PNMM zone: %d particles under 1/20 of a regular particle's area (smallest %.2g of it, at "
                    "(%.4g, %.4g) m): elements smaller than particle_size, or element edges meeting at sharp "
                    "angles",
                    static_cast<int>(slivers), z.particles.area[smallest] / regular, x.x(), x.y());
      log(LogLevel::Info, buf);
    }
  }

  // Per-particle material, Weibull-scaled modulus and strength (a particle's draw is its
  // index in the one mesh of all particle zones, so it does not depend on when an
  // adaptive element converts).
  z.material.resize(np);
  z.D.resize(np);
  z.E.resize(np);
  z.rho.resize(np);
  z.strength.resize(np);
  z.stress.assign(np, Eigen::Vector3d::Zero());
  z.strain.assign(np, Eigen::Vector3d::Zero());
  z.strain_rate.assign(np, Eigen::Vector3d::Zero());
  for (Id p = 0; p < np; ++p) {
    const Material& mat = *table[z.particles.material[p]];
    require_strength(mat);
    z.material[p] = &mat;
    double fE = 1, fs = 1;
    if (mat.weibull_m) {
      const auto seed = static_cast<std::uint64_t>(mat.seed);
      fE = pnmm::weibull_factor(*mat.weibull_m, seed, 2 * static_cast<std::uint64_t>(p));
      fs = pnmm::weibull_factor(*mat.weibull_m, seed, 2 * static_cast<std::uint64_t>(p) + 1);
    }
    z.E[p] = mat.E * fE;
    z.rho[p] = mat.rho;
    z.D[p] = nmm::elasticity_matrix(z.E[p], mat.nu, scene.plane);
    pnmm::Strength& s = z.strength[p];
    s.tensile = *mat.tensile * fs;
    s.cohesion = *mat.cohesion * fs;
    s.tan_friction = std::tan(*mat.friction * kPi / 180);
    s.jhb_C = mat.jhb_C;
    s.ref_rate = mat.ref_rate;
    s.criterion = mat.facet_criterion ? pnmm::Criterion::Facet : pnmm::Criterion::Principal;
    s.fracture_energy = mat.fracture_energy;  // not drawn: the Weibull draw moves T, so δc = 2 G_f / T
    // Initial stress at the particle centroid (the last stress.initial holding it).
    const Vec2 x = z.particles.centroid[p];
    for (const auto& si : scene.initial_stresses)
      if (si.range.contains(x, groups.at(x))) z.stress[p] = initial_stress_at(si, x, z.rho[p], scene.gravity);
  }
  z.element_strength.assign(static_cast<size_t>(ne), pnmm::Strength{});
  for (Id e : meshed)
    if (z.particles.end(e) > z.particles.begin(e))
      z.element_strength[e] = pnmm::weakest_strength(z.strength, z.particles.begin(e), z.particles.end(e));
  z.damped.assign(static_cast<size_t>(ne), 0);
  if (!waiting.empty()) set_aside_waiting(m, waiting, waiting_zone);

  z.links = pnmm::make_links(z.particles, m.cut);
  refresh_link_strengths(m);
  z.topology = pnmm::make_topology(m.cut, z.particles);
  z.n_blocks = pnmm::relabel_blocks(z.particles, z.links);

  // Room for element splits, so that the first ones do not copy every element array.
  const size_t room = static_cast<size_t>(ne) + selected.size() / 2 + 16;
  m.cut.elements.reserve(room);
  m.cut.element_block.reserve(room);
  m.element_material.reserve(room);
  m.element_D.reserve(room);
  m.element_method.reserve(room);
  m.element_body_force.reserve(room);
  m.stress.reserve(room);

  // The PNMM elements' D̄ and σ̄ (header of pnmm_state.hpp), and ρ̄ for gravity.
  for (Id e : selected) refresh_pnmm_element(m, e);
  if (log && !waiting.empty())
    log(LogLevel::Info, "zone.adaptive: " + std::to_string(waiting.size()) + " NMM elements wait with " +
                            std::to_string(z.adaptive.reserve.size()) + " particles; " +
                            std::to_string(z.particles.size()) + " particles are PNMM from the start");

  for (const auto& w : scene.walls) {
    // Particles start on the side the normal points to: one behind the wall would be
    // pushed through it from the first step, by a contact as deep as it is behind, and
    // the step halvings of that contact make the run crawl (found by fuzz/).
    Id behind = -1;
    double depth = 0;
    for (Id p = 0; p < z.particles.size(); ++p) {
      const double d = (z.particles.centroid[p] - w.point).dot(w.normal);
      if (d < depth) depth = d, behind = p;
    }
    if (behind >= 0) {
      char buf[320];
      std::snprintf(buf, sizeof buf,
                    "wall '%s' cuts into the model: the particle at (%.4g, %.4g) m lies %.3g m behind it; the "
                    "model must start on the side its normal points to (move point, or turn normal round)",
                    w.name.c_str(), z.particles.centroid[behind].x(), z.particles.centroid[behind].y(), -depth);
      throw InputError(buf, w.line);
    }
    pnmm::WallLine line;
    line.point = w.point;
    line.normal = w.normal;
    line.velocity = w.velocity;
    line.friction_deg = w.friction;
    z.walls.push_back(line);
  }
  z.wall_force.assign(z.walls.size(), Vec2(0, 0));
  if (log) {
    log(LogLevel::Info, "PNMM links: " + std::to_string(z.links.size()) + ", blocks: " + std::to_string(z.n_blocks));
    log_crack_length_scale(z, size, log);
  }
}

std::vector<const Material*> particle_materials(const PnmmState& z) {
  std::vector<const Material*> out;
  for (const auto* list : {&z.material, &z.adaptive.material})
    for (const Material* mat : *list)
      if (mat && std::find(out.begin(), out.end(), mat) == out.end()) out.push_back(mat);
  return out;
}

void refresh_link_strengths(Model& m) {
  PnmmState& z = m.pnmm;
  z.link_strength.resize(z.links.size());
  for (Id l = 0; l < z.links.size(); ++l)
    z.link_strength[l] = mean(z.strength[z.links.a[l]], z.strength[z.links.b[l]]);
}

void refresh_pnmm_element(Model& m, Id e) {
  const PnmmState& z = m.pnmm;
  const auto& ids = z.topology.element_particles[e];
  if (ids.empty()) return;
  Eigen::Matrix3d DA = Eigen::Matrix3d::Zero();
  Eigen::Vector3d SA = Eigen::Vector3d::Zero();
  double A = 0, rhoA = 0;
  for (Id p : ids) {
    const double a = z.particles.area[p];
    DA += z.D[p] * a;
    SA += z.stress[p] * a;
    rhoA += z.rho[p] * a;
    A += a;
  }
  m.element_D[e] = DA / A;
  m.stress[e] = SA / A;
  const Vec2 g = (rhoA / A) * m.scene->gravity;
  m.element_body_force[e] = Eigen::Vector3d(g.x(), g.y(), 0);
}

}  // namespace nmmkit::coupling
