#pragma once
// The scene: everything a deck describes, as plain data. io/ fills it from Lua;
// coupling::build turns it into a Model. Each item keeps the deck line that made it so
// later checks can name it (InputError::line).
#include <array>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "coupling/range.hpp"
#include "coupling/value.hpp"
#include "geometry/domain.hpp"
#include "nmm/elasticity.hpp"

namespace nmmkit::coupling {

using Plane = nmm::Plane;

struct Material {
  std::string name;
  double E = 0, nu = 0, rho = 0;  // Pa, -, kg/m³
  // Strength (needed only where links exist): Pa, Pa, degrees.
  std::optional<double> tensile, cohesion, friction;
  double jhb_C = 0, ref_rate = 1.0;  // rate effect σ = σ₀(1 + C ln(ε̇/ε̇₀)), ε̇₀ in 1/s
  std::optional<double> weibull_m;
  int seed = 1;
  bool facet_criterion = false;  // criterion = "facet": links checked on their own facet
  double fracture_energy = 0;    // J/m²: G_f of a broken link's separation (nmm/cohesive_law.hpp); 0: brittle
  int line = 0;
};

struct JointMaterial {
  std::string name;
  double kn = 0, ks = 0;  // Pa/m
  double friction = 0, cohesion = 0, tensile = 0;  // degrees, Pa, Pa
  int line = 0;
};

struct MaterialAssign { Range range; std::string material; int line = 0; };
struct Group { std::string name; Range range; int line = 0; };
struct Refine { Range range; double size = 0; int line = 0; };
// zone.method: "pnmm" zones carry their particle size (m) and may refine it (graded by
// 0.3 m per m away from each refine range, as cover.mesh). zone.adaptive gives method
// "adaptive": NMM elements that become PNMM during a run (coupling/adaptive.hpp) when
// their failure indicator reaches `trigger` (a fraction of the strength) or a crack
// reaches their covers, with `buffer` rings of neighbours converting with them.
struct ZoneMethod {
  std::string method;
  Range range;
  double particle_size = 0;
  int line = 0;
  std::vector<Refine> refine;
  double trigger = 0.8;
  int buffer = 1;
  /// Whether the zone's elements carry particles (now, or once converted).
  bool has_particles() const { return method == "pnmm" || method == "adaptive"; }
};
struct CoverSpec {
  double size = 0;  // m; 0 = not given
  std::vector<Refine> refine;
  int line = 0;
};

// Particle contact (PNMM): unset values take defaults from E and the particle size.
struct ContactParams {
  std::optional<double> kn, ks;  // Pa/m
  double friction = 0;           // degrees
  int max_open_close = 8;        // open-close iterations per step
  // Newmark steps whose contact states do not settle are redone as two half steps, down
  // to dt / 2^max_step_halvings (DDA's time-step control); 0: never.
  int max_step_halvings = 8;
  // Explicit scheme: normal dashpots on closed contacts and crack faces, as a fraction of
  // the critical damping 2 sqrt(k m) of the contact spring k = kn·area on the lighter
  // particle's (or element's) mass m.
  double damping = 0.1;
  int line = 0;                  // 0: contact.params was never called
};

// A rigid line wall; particles stay on the side its normal points to.
struct Wall {
  std::string name;
  Vec2 point{0, 0}, normal{0, 1};  // normal is unit length
  Vec2 velocity{0, 0};             // m/s
  double friction = 0;             // degrees
  int line = 0;
};

// The stages a boundary condition acts in, by index into Scene::stages: from the first
// stage declared after its bc.* call, up to (not including) the first stage declared
// after its handle's :remove() (docs/deck.md, "Staged conditions").
struct StageWindow {
  int from = 0, until = std::numeric_limits<int>::max();
  bool keep_reaction = true;  // a removed bc.fix / bc.displacement: its spring force stays as a load
  int removed_line = 0;       // the :remove() call (0: never removed)
  bool contains(int stage) const { return from <= stage && stage < until; }
};

struct Fix { Range range; bool x = false, y = false; int line = 0; StageWindow window; };
struct PrescribedDisplacement {
  Range range;
  std::optional<Value> x, y;  // m, may depend on (t, x, y)
  int line = 0;
  StageWindow window;
};
struct Traction { Range range; Value tx, ty; int line = 0; StageWindow window; };          // Pa
struct BoundaryStress { Range range; Value sxx, syy, sxy; int line = 0; StageWindow window; };  // Pa, t = σ·n
struct Pressure { Range range; Value p; int line = 0; StageWindow window; };  // Pa, > 0 pushes on the surface
// Lysmer dashpots; with an incident wave (Pa, functions of time: its normal stress σ,
// tension positive, and shear stress τ along s = (−n_y, n_x) for the outward normal n)
// the boundary also takes the traction 2 (σ n + τ s), which enters that wave with its
// full amplitude while the dashpots absorb what comes back.
struct Viscous {
  Range range;
  int line = 0;
  StageWindow window;
  std::optional<Value> incident_normal, incident_shear;
};
struct BodyForce { Range range; Value bx, by; int line = 0; };  // N/m³
// The lithostatic part of an initial stress (coupling/initial_stress.hpp): the weight of
// the rock above the point, σyy = ρ g_y (surface − y), σxx = k0 σyy.
struct Lithostatic { double surface = 0, k0 = 1; };  // m (the ground level y), –
// Pa, tension positive: each component a number or a function of position (a Value of
// (t, x, y) read at t = 0), plus the lithostatic part if given.
struct InitialStress {
  Range range;
  Value sxx, syy, sxy;
  std::optional<Lithostatic> lithostatic;
  int line = 0;
};

struct History {
  std::string name, quantity;
  std::optional<Vec2> point;  // for point quantities
  std::string target;         // for wall quantities
  int line = 0;
  double radius = 0;          // m, stress_*: the mean over the disc of this radius (0: at the point)
};

struct VtkOutput {
  bool enabled = false;
  int every = 0;          // steps; 0 = not given
  double interval = 0;    // s; 0 = not given
  int line = 0;
};

// output.checkpoint: when a run writes the checkpoint it can be continued from
// (nmmkit run deck.lua --restart FILE, io/checkpoint.hpp). A stop on request (Ctrl-C)
// writes one in any case.
struct CheckpointOutput {
  double every = 0;   // s of model time between checkpoints (0: not by model time)
  double wall = 0;    // s of wall-clock time between checkpoints (0: not by wall time)
  bool stages = false;  // also after every stage (the in-situ state, before a pulse)
  bool keep = false;  // keep each as checkpoint_<k>.nmmck (else only the latest, checkpoint.nmmck)
  int line = 0;
};

// output.fragments: what counts as ejected (coupling/fragments.hpp).
struct FragmentOutput {
  double ejection_speed = 1.0;  // m/s: fragments faster than this are ejected
  std::string surface;          // a boundary name: the failure depth is measured from it
  int sectors = 8;              // angular sectors of the failure depth about the surface's centre
  int line = 0;
};

// model.excavate between stages: the rock inside the outline goes (coupling/excavation.hpp).
struct Excavation {
  geometry::Hole outline;  // cut into the covers like a geom.hole; its name names the new surface
  double relax = 0;        // s: the excavated surface's tractions go linearly over this time (0: at once)
};

struct Stage {
  enum class Kind { Static, ResetDisplacement, Dynamic, Excavate };
  Kind kind = Kind::Static;
  Excavation excavation;  // Kind::Excavate only
  double time = 0, dt = 0;  // s
  std::string scheme = "newmark";
  bool scheme_given = true;   // false (a deck without scheme): the stepper picks, explicit for PNMM, joints, walls
  bool dt_auto = false;       // dt omitted or "auto": explicit, from the critical step
  double beta = 0.25, gamma = 0.5;
  bool newmark_params_given = false;  // beta or gamma in the deck
  // Explicit: the most mass (a fraction of the model's) that mass scaling may add to
  // small cut or split covers so that they do not set the step; 0: none.
  double max_added_mass = 1e-3;
  // Explicit: the damping ratio, at the mesh's highest frequency, of a Kelvin–Voigt
  // damping β D ε̇ on the PNMM elements (β = 2 ξ / ω_max): undamped, the ringing behind a
  // sudden load breaks links where no strength is reached; 0: none.
  double fracture_damping = 0.15;
  // Explicit: 0 (the default): every PNMM element is damped from the stage start; in
  // (0, 1]: an element's fracture damping comes on once its stress reaches this fraction
  // of its strength, and stays on (coupling/damping_onset.hpp).
  double fracture_damping_trigger = 0;
  // Explicit: contacts and cracks on light fragments take their fine sub-steps alone
  // while the rest of the model keeps the coarse step (coupling/fine_region.hpp); false:
  // one step for every dof.
  bool subcycle = true;
  std::string mass = "consistent";
  // Rayleigh damping C = alpha M + beta K (alpha in 1/s, beta in s); 0 = none.
  double damping_alpha = 0, damping_beta = 0;
  int line = 0;
};

struct Scene {
  std::string deck_path, deck_name, deck_text;
  std::string title;
  Plane plane = Plane::Strain;
  double thickness = 1.0;  // m
  Vec2 gravity{0, 0};      // m/s²
  double penalty_factor = 1e4;  // fixity penalty = factor · E / h (Pa/m per m of boundary)
  int model_line = 0;      // 0: model.new was never called

  geometry::DomainSpec domain;
  CoverSpec cover;
  std::map<std::string, Material> materials;
  std::vector<MaterialAssign> material_assigns;
  std::map<std::string, JointMaterial> joint_materials;
  std::vector<Group> groups;
  std::vector<ZoneMethod> zone_methods;
  ContactParams contact;
  std::vector<Wall> walls;

  std::vector<Fix> fixes;
  std::vector<PrescribedDisplacement> displacements;
  std::vector<Traction> tractions;
  std::vector<BoundaryStress> boundary_stresses;
  std::vector<Pressure> pressures;
  std::vector<Viscous> viscous;
  std::vector<BodyForce> body_forces;
  std::vector<InitialStress> initial_stresses;

  std::vector<History> histories;
  VtkOutput vtk;
  CheckpointOutput checkpoint;
  FragmentOutput fragments;
  std::vector<Stage> stages;
};

}  // namespace nmmkit::coupling
