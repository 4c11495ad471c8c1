#include "coupling/model.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>
#include <stdexcept>

#include "common/clock.hpp"
#include "common/format.hpp"
#include "coupling/disc_probe.hpp"
#include "coupling/groups.hpp"
#include "coupling/model_size.hpp"
#include "coupling/initial_stress.hpp"
#include "coupling/pnmm_build.hpp"
#include "common/input_error.hpp"
#include "geometry/polygon.hpp"
#include "nmm/elasticity.hpp"

namespace nmmkit::coupling {
namespace {

void require_kind(const Range& r, Range::Kind kind, const std::string& what, int line) {
  if (r.kind() == kind) return;
  if (kind == Range::Kind::Boundary)
    throw InputError(what + " needs a boundary range, e.g. range.boundary(\"left\")", line);
  throw InputError(what + " needs an area range (range.box, range.circle, range.all, ...), not a boundary range",
                   line);
}

/// Boundary pieces (outer edges, holes, joint faces) that a boundary range selects. An
/// empty selection is an error unless `may_be_empty` (a condition outside the model's span).
std::vector<BoundaryPiece> select_pieces(const Model& m, const GroupResolver& groups, const Range& range,
                                         const std::string& what, int line, bool may_be_empty = false) {
  require_kind(range, Range::Kind::Boundary, what, line);
  std::vector<BoundaryPiece> pieces;
  auto take = [&](Id e, const geometry::Segment& s) {
    const Vec2 mid = 0.5 * (s.a + s.b);
    if (range.selects_segment(m.cut.curves[s.curve].name, mid, groups.at(mid))) pieces.push_back({e, s.a, s.b});
  };
  // Outer edges, holes, and the faces of joints (a pressurised crack is loaded on both).
  for (Id e = 0; e < m.n_elements(); ++e) {
    for (const auto& s : m.cut.elements[e].boundary) take(e, s);
    for (const auto& s : m.cut.elements[e].joint_faces) take(e, s);
  }
  if (pieces.empty() && !may_be_empty)
    throw InputError(what + " selects no boundary segment: check the boundary names and any range it is "
                            "intersected with",
                     line);
  return pieces;
}

/// A crack's cohesion rises with the contact stiffness kn, and peaks at sqrt(2 G_f kn)
/// where that is below the strength T (nmm/cohesive_law.hpp): the energy holds, the
/// strength of the crack does not. Said once per material, with the cure.
void warn_soft_cohesion(const PnmmState& z, double kn, const Logger& log) {
  for (const Material* mat : particle_materials(z)) {
    if (!(mat->fracture_energy > 0)) continue;
    const double T = mat->tensile.value_or(0), peak = std::sqrt(2 * mat->fracture_energy * kn);
    if (!(peak < T)) continue;
    log(LogLevel::Warn, "material '" + mat->name + "' (line " + std::to_string(mat->line) + "): the cracks' contact "
                        "stiffness kn = " + fmt_g(kn) + " Pa/m is too soft for fracture_energy " +
                        fmt_g(mat->fracture_energy) + " J/m^2 to reach the tensile strength: the cohesion peaks at "
                        "sqrt(2 G_f kn) = " + fmt_g(peak) + " Pa instead of " + fmt_g(T) + " Pa (the energy holds); "
                        "give contact.params{ kn = " + fmt_g(T * T / (2 * mat->fracture_energy)) +
                        " } or more, or a larger fracture_energy");
  }
}

void check_material(const Material& mat) {
  if (!(mat.E > 0)) throw InputError("material '" + mat.name + "': E must be > 0", mat.line);
  if (!(mat.nu > -1 && mat.nu < 0.5))
    throw InputError("material '" + mat.name + "': nu must satisfy -1 < nu < 0.5", mat.line);
}

}  // namespace

Vec2 Model::element_centroid(Id e) const { return space->moments(e).centroid(); }

double p_wave_speed(const Material& mat, Plane plane) {
  if (!(mat.rho > 0)) return 0;
  const double M = plane == Plane::Strain ? mat.E * (1 - mat.nu) / ((1 + mat.nu) * (1 - 2 * mat.nu))
                                          : mat.E / (1 - mat.nu * mat.nu);
  return std::sqrt(M / mat.rho);
}

double s_wave_speed(const Material& mat) {
  if (!(mat.rho > 0)) return 0;
  return std::sqrt(mat.E / (2 * (1 + mat.nu)) / mat.rho);
}

geometry::SizeField cover_size_field(const Scene& scene) {
  constexpr double grading = 0.3;  // m of size per m of distance
  const double base = scene.cover.size;
  struct Rule {
    Range range;
    double size;
  };
  std::vector<Rule> rules;
  for (const auto& r : scene.cover.refine) {
    try {
      (void)r.range.distance(Vec2(0, 0));
    } catch (const std::invalid_argument&) {
      throw InputError("cover.mesh refine: this range has no distance (range.fn or range.group); use box, "
                       "circle, annulus, polygon or halfplane",
                       r.line);
    }
    rules.push_back({r.range, r.size});
  }
  return [base, rules](const Vec2& x) {
    double h = base;
    for (const auto& r : rules) h = std::min(h, r.size + grading * r.range.distance(x));
    return h;
  };
}

std::unique_ptr<Model> build_model(const Scene& scene, const Logger& log, const ModelSpan& span) {
  auto owner = std::make_unique<Model>();
  Model& m = *owner;
  m.scene = &scene;
  auto t0 = Clock::now();
  if (scene.cover.size <= 0) throw InputError("the deck defines no cover: add cover.mesh{ size = ... }", 0);
  if (scene.thickness <= 0) throw InputError("thickness must be > 0", scene.model_line);
  m.domain = geometry::validate_domain(scene.domain);
  for (const auto& [name, mat] : scene.materials) check_material(mat);
  check_model_fits_memory(scene);
  m.times.validate = seconds_since(t0);

  t0 = Clock::now();
  geometry::TriangleMesh mesh = geometry::mesh_polygon(m.domain.outer, cover_size_field(scene));
  m.times.mesh = seconds_since(t0);
  if (log) log(LogLevel::Info, "cover mesh: " + std::to_string(mesh.nodes.size()) + " nodes, " +
                                   std::to_string(mesh.triangles.size()) + " triangles");

  t0 = Clock::now();
  m.cut = geometry::cut(m.domain, std::move(mesh));
  m.times.cut = seconds_since(t0);
  if (m.cut.elements.empty()) throw InputError("the domain has no element: is the cover size far too large?", 0);

  t0 = Clock::now();
  m.space = std::make_unique<nmm::CoverSpace>(m.cut);
  m.locator = std::make_unique<geometry::PointLocator>(m.cut);
  m.times.cover_space = seconds_since(t0);

  t0 = Clock::now();
  const GroupResolver groups(scene);
  const Id ne = m.n_elements();

  // Materials: the last material.assign whose range holds the element centroid wins.
  for (const auto& a : scene.material_assigns) require_kind(a.range, Range::Kind::Area, "material.assign", a.line);
  m.element_material.assign(ne, nullptr);
  m.element_D.resize(ne);
  m.element_method.assign(ne, 0);
  m.element_body_force.assign(ne, Eigen::Vector3d::Zero());
  m.stress.assign(ne, Eigen::Vector3d::Zero());
  std::vector<bool> used(scene.material_assigns.size(), false);
  for (Id e = 0; e < ne; ++e) {
    const Vec2 c = m.element_centroid(e);
    const auto in_group = groups.at(c);
    for (size_t i = 0; i < scene.material_assigns.size(); ++i) {
      const auto& a = scene.material_assigns[i];
      if (a.range.contains(c, in_group)) {
        m.element_material[e] = &scene.materials.at(a.material);
        used[i] = true;
      }
    }
    if (!m.element_material[e])
      throw InputError("the element at " + fmt_point(c) +
                           " has no material: cover it with material.assign(range.all(), \"name\") or another range",
                       scene.material_assigns.empty() ? 0 : scene.material_assigns.back().line);
    const Material& mat = *m.element_material[e];
    m.element_D[e] = nmm::elasticity_matrix(mat.E, mat.nu, scene.plane);
    const Vec2 g = mat.rho * scene.gravity;
    m.element_body_force[e] = Eigen::Vector3d(g.x(), g.y(), 0);
  }
  for (size_t i = 0; i < used.size(); ++i)
    if (!used[i] && log)
      log(LogLevel::Warn, "material.assign at line " + std::to_string(scene.material_assigns[i].line) +
                              " selects no element");


  // Initial stress at the element centroid: the last stress.initial whose range holds it
  // wins (coupling/initial_stress.hpp: exact equilibrium for linear fields).
  for (const auto& s : scene.initial_stresses) {
    require_kind(s.range, Range::Kind::Area, "stress.initial", s.line);
    check_initial_stress(s, scene.gravity);
    for (Id e = 0; e < ne; ++e) {
      const Vec2 c = m.element_centroid(e);
      if (s.range.contains(c, groups.at(c)))
        m.stress[e] = initial_stress_at(s, c, m.element_material[e]->rho, scene.gravity);
    }
  }

  // PNMM zones: particles, their materials and stresses, links (coupling/pnmm_build.hpp).
  build_pnmm(m, groups, log);

  // A condition acting in none of this model's stages may select nothing yet.
  auto outside_span = [&](const StageWindow& w) {
    return w.until <= span.first_stage || w.from >= span.until_stage;
  };

  // Fixities and prescribed displacements: penalty springs k = factor · E / h (Pa/m).
  auto add_penalty = [&](const Range& range, bool x, bool y, std::optional<Value> ux, std::optional<Value> uy,
                         const std::string& what, int line, const StageWindow& window) {
    PenaltyCondition p;
    p.pieces = select_pieces(m, groups, range, what, line, outside_span(window));
    for (const auto& piece : p.pieces)
      p.stiffness.push_back(scene.penalty_factor * m.element_material[piece.element]->E /
                            m.space->size(piece.element));
    p.x = x;
    p.y = y;
    p.ux = std::move(ux);
    p.uy = std::move(uy);
    p.line = line;
    p.window = window;
    p.active = window.contains(span.first_stage);
    m.penalties.push_back(std::move(p));
  };
  for (const auto& f : scene.fixes)
    add_penalty(f.range, f.x, f.y, std::nullopt, std::nullopt, "bc.fix", f.line, f.window);
  for (const auto& d : scene.displacements)
    add_penalty(d.range, d.x.has_value(), d.y.has_value(), d.x, d.y, "bc.displacement", d.line, d.window);

  auto add_load = [&](LoadCondition::Kind kind, const Range& range, std::array<Value, 3> values, const char* what,
                      int line, const StageWindow& window) {
    m.loads.push_back({kind, select_pieces(m, groups, range, what, line, outside_span(window)), std::move(values),
                       line, window, window.contains(span.first_stage)});
  };
  for (const auto& t : scene.tractions)
    add_load(LoadCondition::Kind::Traction, t.range, {t.tx, t.ty, Value()}, "bc.traction", t.line, t.window);
  for (const auto& s : scene.boundary_stresses)
    add_load(LoadCondition::Kind::Stress, s.range, {s.sxx, s.syy, s.sxy}, "bc.stress", s.line, s.window);
  for (const auto& p : scene.pressures)
    add_load(LoadCondition::Kind::Pressure, p.range, {p.p, Value(), Value()}, "bc.pressure", p.line, p.window);
  for (const auto& b : scene.body_forces) {
    require_kind(b.range, Range::Kind::Area, "load.body", b.line);
    auto& elements = m.body_force_elements.emplace_back();
    for (Id e = 0; e < ne; ++e) {
      const Vec2 c = m.element_centroid(e);
      if (b.range.contains(c, groups.at(c))) elements.push_back(e);
    }
  }
  for (const auto& v : scene.viscous) {
    ViscousCondition c;
    c.pieces = select_pieces(m, groups, v.range, "bc.viscous", v.line, outside_span(v.window));
    for (const auto& piece : c.pieces) {
      const Material& mat = *m.element_material[piece.element];
      c.normal_impedance.push_back(mat.rho * p_wave_speed(mat, scene.plane));
      c.shear_impedance.push_back(mat.rho * s_wave_speed(mat));
    }
    c.line = v.line;
    c.window = v.window;
    c.active = v.window.contains(span.first_stage);
    if (v.incident_normal || v.incident_shear)
      m.loads.push_back({LoadCondition::Kind::Incident, c.pieces,
                         {v.incident_normal.value_or(Value()), v.incident_shear.value_or(Value()), Value()}, v.line,
                         v.window, c.active});
    m.viscous.push_back(std::move(c));
  }
  if (!scene.fragments.surface.empty()) {
    // The surface of a later excavation is not there yet.
    bool later = false;
    for (int st = span.first_stage; st < static_cast<int>(scene.stages.size()); ++st)
      later |= scene.stages[st].kind == Stage::Kind::Excavate &&
               scene.stages[st].excavation.outline.name == scene.fragments.surface;
    m.failure_surface = select_pieces(m, groups, Range::boundary({scene.fragments.surface}),
                                      "output.fragments{ surface = \"" + scene.fragments.surface + "\" }",
                                      scene.fragments.line, later);
  }
  // Joint interfaces: pair the faces of each joint and give its curve a law.
  m.interfaces = nmm::pair_joint_faces(m.cut);
  m.interface_laws.assign(m.cut.curves.size(), nmm::crack_law(1.0));  // placeholder for non-joint curves
  {
    std::vector<double> crack_kn(m.cut.curves.size(), 0.0);  // default penalty: max over pieces
    for (const auto& p : m.interfaces)
      for (Id e : {p.element_a, p.element_b})
        crack_kn[p.curve] = std::max(crack_kn[p.curve], scene.penalty_factor * m.element_material[e]->E /
                                                             m.space->size(e));
    for (size_t c = 0; c < m.cut.curves.size(); ++c) {
      const auto& curve = m.cut.curves[c];
      if (curve.kind != geometry::CurveKind::Joint) continue;
      const geometry::Joint* joint = &m.domain.joints.at(static_cast<size_t>(curve.index));
      if (!joint->material.empty()) {
        const auto it = scene.joint_materials.find(joint->material);
        if (it == scene.joint_materials.end())
          throw InputError("joint '" + joint->name + "': joint material '" + joint->material +
                               "' is not defined: add joint.define(\"" + joint->material + "\", {...})",
                           joint->line);
        const JointMaterial& jm = it->second;
        if (!(jm.kn > 0))
          throw InputError("joint material '" + jm.name + "': kn must be > 0 for an interface", jm.line);
        nmm::InterfaceLaw law;
        law.kn = jm.kn;
        law.ks = jm.ks;
        law.friction_deg = jm.friction;
        law.cohesion = jm.cohesion;
        law.tensile = jm.tensile;
        m.interface_laws[c] = law;
      } else {
        double kn = scene.contact.kn.value_or(crack_kn[c]);
        if (!(kn > 0)) kn = 1.0;  // a crack without paired faces: unused
        m.interface_laws[c] = nmm::crack_law(kn);
      }
    }
  }
  m.n_joint_interfaces = static_cast<Id>(m.interfaces.size());
  m.interface_link.assign(m.interfaces.size(), -1);
  if (!m.pnmm.empty()) {
    // Broken facets: the particle contact stiffness (10 E / particle size unless
    // contact.params gives kn): a closed crack overlaps a tenth of a particle's elastic
    // strain times its size. The fixity-like 1e4 E / h of joint cracks is too stiff
    // here: against the small mass of a fragment of a few particles it drove pivots of
    // K_eff below 1e-10 of their diagonal (a tension bar, dt = 0.01 s).
    const double kn = particle_contact_kn(m);
    const double ks = scene.contact.friction > 0 ? scene.contact.ks.value_or(kn) : 0.0;
    m.crack_curve = static_cast<Id>(m.interface_laws.size());
    m.interface_laws.push_back(nmm::crack_law(kn, ks, scene.contact.friction));
    if (log) warn_soft_cohesion(m.pnmm, kn, log);
  }
  if (log && !m.interfaces.empty())
    log(LogLevel::Info, "joint interfaces: " + std::to_string(m.interfaces.size()) + " pieces");

  for (const auto& h : scene.histories) {
    HistoryProbe probe;
    probe.name = h.name;
    probe.quantity = h.quantity;
    for (size_t w = 0; w < scene.walls.size(); ++w)
      if (!h.target.empty() && scene.walls[w].name == h.target) probe.wall = static_cast<Id>(w);
    if (h.point) {
      for (int st = span.first_stage; st < static_cast<int>(scene.stages.size()); ++st) {
        const Stage& stage = scene.stages[st];
        if (stage.kind == Stage::Kind::Excavate && geometry::contains(stage.excavation.outline.ring, *h.point))
          throw InputError("history '" + h.name + "': the point " + fmt_point(*h.point) +
                               " lies in the excavation of line " + std::to_string(stage.line) +
                               ", which removes its rock; move it into the rock that stays",
                           h.line);
      }
      probe.point = *h.point;
      probe.element = m.locator->locate(*h.point);
      if (probe.element < 0)
        throw InputError("history '" + h.name + "': the point " + fmt_point(*h.point) +
                             " is outside the domain (or in a hole); move it into the rock",
                         h.line);
      if (h.radius > 0) {
        probe.radius = h.radius;
        for (Id e = 0; e < m.n_elements(); ++e) add_disc_element(m, probe, e);
      }
    }
    m.probes.push_back(std::move(probe));
  }

  m.displacement = Eigen::VectorXd::Zero(m.n_dofs());
  m.velocity = Eigen::VectorXd::Zero(m.n_dofs());
  m.acceleration = Eigen::VectorXd::Zero(m.n_dofs());
  m.locked_penalty_force = Eigen::VectorXd::Zero(m.n_dofs());
  m.times.setup = seconds_since(t0);
  return owner;
}

}  // namespace nmmkit::coupling
