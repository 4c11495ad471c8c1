#pragma once
// The model built from a scene: geometry cut into covers and elements, materials,
// the boundary pieces each condition acts on, and the state (displacement, stress).
#include <Eigen/Core>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "coupling/log.hpp"
#include "coupling/pnmm_state.hpp"
#include "coupling/scene.hpp"
#include "geometry/cut.hpp"
#include "geometry/point_locator.hpp"
#include "nmm/cover_space.hpp"
#include "nmm/interface.hpp"

namespace nmmkit::coupling {

/// One boundary piece a condition acts on.
struct BoundaryPiece {
  Id element;
  Vec2 a, b;  // material on the left of a -> b
};

// Each condition acts in the stages of its window; `active` says whether it does in the
// current one (Stepper::enter_stage sets it; the model is built for stage 0).
struct PenaltyCondition {  // bc.fix and bc.displacement
  std::vector<BoundaryPiece> pieces;
  std::vector<double> stiffness;  // Pa/m per piece: penalty_factor · E / h
  bool x = false, y = false;
  std::optional<Value> ux, uy;  // prescribed (m); unset = 0
  int line = 0;
  StageWindow window;
  bool active = true;
};

// Incident: the wave input of a bc.viscous, the traction 2 (σ n + τ s) that enters an
// incident wave of stress (σ, τ) through the dashpots with its full amplitude.
struct LoadCondition {  // bc.traction, bc.stress, bc.pressure, bc.viscous{ incident }
  enum class Kind { Traction, Stress, Pressure, Incident } kind;
  std::vector<BoundaryPiece> pieces;
  std::array<Value, 3> values;  // traction: tx, ty; stress: sxx, syy, sxy; pressure: p; incident: σ, τ
  int line = 0;
  StageWindow window;
  bool active = true;
};

/// bc.viscous (Lysmer): dashpots of impedance rho c_p (normal) and rho c_s (shear) per
/// piece, from the material of the piece's element (Pa s/m).
struct ViscousCondition {
  std::vector<BoundaryPiece> pieces;
  std::vector<double> normal_impedance, shear_impedance;
  int line = 0;
  StageWindow window;
  bool active = true;
};

/// P- and S-wave speeds (m/s) of a material in the model's plane: c_p = sqrt(M/rho) with
/// the P-wave modulus M = E(1-nu)/((1+nu)(1-2nu)) (plane strain) or E/(1-nu^2) (plane
/// stress), c_s = sqrt(G/rho). Zero for rho = 0.
double p_wave_speed(const Material& mat, Plane plane);
double s_wave_speed(const Material& mat);

struct HistoryProbe {
  std::string name, quantity;
  Vec2 point{0, 0};
  Id element = -1;  // for point quantities
  Id wall = -1;     // for wall_force_x|y: index into Scene::walls
  // stress_* over a disc (History::radius > 0): the elements that may hold a particle or
  // a centroid inside it (those whose bounding box meets the disc's, and the elements
  // fracture splits off them), with each one's centroid and area (m, m²).
  double radius = 0;
  std::vector<Id> disc_elements;
  std::vector<Vec2> disc_centroid;
  std::vector<double> disc_area;
};

struct PhaseTimes {
  double validate = 0, mesh = 0, cut = 0, cover_space = 0, setup = 0;
};

struct Model {
  Model() = default;
  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;

  const Scene* scene = nullptr;
  geometry::DomainSpec domain;  // validated
  geometry::CutResult cut;
  std::unique_ptr<nmm::CoverSpace> space;
  std::unique_ptr<geometry::PointLocator> locator;

  std::vector<const Material*> element_material;
  std::vector<Eigen::Matrix3d> element_D;  // σ = D ε, Pa
  std::vector<Id> element_method;          // 0 = NMM, 1 = PNMM (particles)
  std::vector<Eigen::Vector3d> element_body_force;  // N/m³ constant part (gravity)

  std::vector<std::vector<Id>> body_force_elements;  // per scene.body_forces entry
  std::vector<PenaltyCondition> penalties;
  std::vector<LoadCondition> loads;
  std::vector<ViscousCondition> viscous;
  std::vector<BoundaryPiece> failure_surface;  // output.fragments{ surface }: the failure depth's origin
  std::vector<HistoryProbe> probes;
  /// Joint interfaces (nmm/interface.hpp): the paired faces of every joint and a law per
  /// cut curve (index = CutResult::curves; curves that are not joints get a placeholder
  /// that no piece uses). A joint with a material gets joint.define's law; one without
  /// (a traction-free crack) gets normal contact only: crack_law(kn), kn from
  /// contact.params{kn} or else penalty_factor · E / h (the fixity penalty, default
  /// 1e4), the largest over the elements on the crack. A closed crack then overlaps by
  /// σ h / (1e4 E), about 1e-4 of the elastic displacement across one cover: contact is
  /// as stiff as a fixity and conditions the system no worse.
  std::vector<nmm::InterfacePiece> interfaces;
  std::vector<nmm::InterfaceLaw> interface_laws;
  /// The first n_joint_interfaces pieces are the joints'; the rest are broken PNMM
  /// facets between elements that fracture separated (coupling/fracture.hpp), piece i
  /// on link interface_link[i] (-1 for a joint piece). Their law is
  /// interface_laws[crack_curve] (crack_law: normal contact, Coulomb friction with
  /// contact.params friction).
  Id n_joint_interfaces = 0;
  std::vector<Id> interface_link;
  Id crack_curve = -1;

  /// Particles, links, fracture topology and walls of the PNMM zone (empty without one).
  PnmmState pnmm;
  PhaseTimes times;

  // State. Stress is total (initial + increments), Pa, Voigt (xx, yy, xy). Velocity
  // (m/s) and acceleration (m/s²) are zero outside dynamic stages' motion.
  Eigen::VectorXd displacement, velocity, acceleration;
  std::vector<Eigen::Vector3d> stress;
  Eigen::VectorXd locked_penalty_force;  // spring forces kept over reset_displacement
  /// model.excavate{ relax = T }: the force the excavated rock exerted on what stays (N
  /// per dof), held in full at `start` and going linearly to zero at start + duration
  /// (coupling/excavation.hpp). A static stage releases what is left at once.
  struct ExcavationHold {
    Eigen::VectorXd force;
    double start = 0, duration = 0;  // s
    int line = 0;                    // the model.excavate
    double factor(double t) const { return t >= start + duration ? 0.0 : t <= start ? 1.0 : 1 - (t - start) / duration; }
  };
  std::optional<ExcavationHold> excavation_hold;
  /// F += the excavation's hold at time t (nothing without one).
  void add_excavation_hold(double t, Eigen::VectorXd& F) const {
    if (!excavation_hold) return;
    const double f = excavation_hold->factor(t);
    if (f > 0) F.noalias() += f * excavation_hold->force;
  }
  double time = 0;

  Id n_dofs() const { return space->n_dofs(); }
  Id n_elements() const { return static_cast<Id>(cut.elements.size()); }
  Vec2 element_centroid(Id e) const;
};


/// The stages a model serves, [first_stage, until_stage) of Scene::stages: a deck with
/// excavations has one model per span between them (coupling/excavation.hpp). Conditions
/// start as that first stage has them; one that acts in none of the span's stages may
/// select nothing (a bc.* on the surface an excavation makes, declared after it).
struct ModelSpan {
  int first_stage = 0;
  int until_stage = std::numeric_limits<int>::max();
};

/// Builds the model. Throws InputError naming the deck line of the offending item.
/// On the heap because parts of it (the point locator) point into other parts.
std::unique_ptr<Model> build_model(const Scene& scene, const Logger& log, const ModelSpan& span = {});

/// The cover size field of the scene: h(x) = min(size, min_r(size_r + g·d_r(x))) with
/// the grading g = 0.3 (a size grows by at most 0.3 m per metre away from a refinement).
geometry::SizeField cover_size_field(const Scene& scene);

}  // namespace nmmkit::coupling
