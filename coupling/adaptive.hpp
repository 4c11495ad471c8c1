#pragma once
// Adaptive zones (zone.adaptive): NMM elements that become PNMM during a run, where the
// rock is about to fail, so the near field grows by itself instead of being drawn in
// advance.
//
// * Particles are meshed at the build, together with the PNMM zones' (one constrained
//   Delaunay mesh, so they conform along every element edge), and wait here, with their
//   material, Weibull-scaled modulus and strength, until their element converts. A
//   waiting particle costs memory only: the step loops (particle stresses, link checks,
//   contacts) see the converted ones alone.
// * An element converts when its failure indicator, the JHB ratio of pnmm/strength.hpp
//   (principal criterion, with the rate law) of its stress against the weakest of its
//   particles' strengths, reaches `trigger`, or when a broken link touches one of its
//   covers (the crack would otherwise stop there). `buffer` rings of waiting neighbours
//   (elements sharing a cover) convert with it, so a crack always has particles ahead.
// * A waiting element's stiffness is its particles' mean D̄_e = Σ D_p A_p / A_e from the
//   build on (with Weibull heterogeneity it is not the material's D): the stiffness a PNMM
//   element of a zone drawn in advance has, so the waiting model is that model's elastic
//   twin. (With the material's D the two parted from the first step: a bar's first break
//   came 1.6 % late and the tunnel's adaptive ring ejected 2.5 times the mass.)
// * A converted particle takes its element's strain ε_e (at the total displacement),
//   strain rate (B v) and stress σ_p = σ_e + (D_p − D̄_e) ε_e: the mean is σ_e, so the
//   force does not jump, and the spread about it is the one a zone drawn in advance has
//   (σ_p − σ̄ = (D_p − D̄) ε for an elastic history). The element keeps D̄_e, and the
//   particle-sum mass and gravity are the element's (pnmm/particle_integrals.hpp): a
//   conversion changes the solution by rounding only, heterogeneous or not. The change
//   of the stored energy ½ εᵀ(D̄_e − D_e) ε A_e t over the conversions is summed in
//   `stiffness_energy_change` (zero but for an element whose D something else set).
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "pnmm/particles.hpp"
#include "pnmm/strength.hpp"

namespace nmmkit::coupling {

struct Model;
struct Material;

struct AdaptiveZones {
  // Waiting particles, sorted by element: those of element e are
  // reserve.begin(e) .. reserve.end(e) (element ids of the build; elements made later by
  // splits are PNMM already). reserve.vertices is empty: nodes index the model's
  // PnmmState::particles.vertices, the one mesh of all particles.
  pnmm::Particles reserve;
  std::vector<const Material*> material;
  std::vector<Eigen::Matrix3d> D;  // Pa, after Weibull scaling
  std::vector<double> E, rho;      // Pa, kg/m³
  std::vector<pnmm::Strength> strength;

  // Per element of the build: the zone.adaptive (index into Scene::zone_methods) whose
  // range holds it while it waits (-1: not waiting; PnmmState::element_strength holds the
  // weakest strength of its particles, against which its indicator is taken), and the
  // model time it converted (-1: never; converted_at also holds the elements
  // that splits make, with their parent's time).
  std::vector<int> zone;
  std::vector<double> converted_at;
  std::vector<Id> waiting;  // the waiting elements, ascending (compacted as they convert)
  // Per element: its least distance from the walls at the build (m), for a cheap bound
  // in wall_reached_elements (filled at its first call).
  mutable std::vector<double> wall_distance;
  mutable std::vector<Id> wall_order;  // the waiting elements of the build, nearest the walls first
  mutable std::vector<std::uint8_t> fires;  // triggered_elements' flags, kept to spare the allocation

  // Counts.
  long converted = 0, events = 0;  // elements converted, steps in which some did
  long particles_added = 0, links_added = 0;
  double first_time = -1;                // s: the first conversion (-1: none)
  double stiffness_energy_change = 0;    // J: ½ Σ εᵀ(D̄ − D) ε A t at the conversions
  long crack_stops = 0;  // NMM elements outside every adaptive range that a crack reached
  std::vector<std::uint8_t> crack_stopped;  // per element of the build: reached (counted once)

  bool any_waiting() const { return !waiting.empty(); }
};

/// At the build (coupling/pnmm_build.cpp): moves the particles of the elements `waiting`
/// (ascending; zone[i] the zone.adaptive of waiting[i]) and their per-particle arrays out
/// of Model::pnmm into its AdaptiveZones, which then waits with them; each waiting
/// element takes its particles' mean stiffness (refresh_waiting_stiffness).
void set_aside_waiting(Model& m, const std::vector<Id>& waiting, const std::vector<int>& zone);

/// Each waiting element's D (Model::element_D) = D̄_e, the mean of its waiting particles'
/// moduli, as the element of a zone drawn in advance has it (pnmm_build.cpp).
void refresh_waiting_stiffness(Model& m);

/// The waiting elements whose failure indicator reaches their zone's trigger at the
/// model's current stress, with `velocity` for the strain rate (nullptr: static, rate 0).
std::vector<Id> triggered_elements(const Model& m, const Eigen::VectorXd* velocity);

/// The waiting elements that a wall (wall.add, at time t) comes within a particle size
/// of, at the total displacement d_total: walls push on particles only, so an element
/// converts before a wall reaches it.
std::vector<Id> wall_reached_elements(const Model& m, const Eigen::VectorXd& d_total, double t);

/// The NMM elements that share a cover with an element holding a particle of one of the
/// links `broken`: the waiting ones go into `convert`; for the others (outside every
/// adaptive range) the crack stops at the zone's edge: counted once per element, and the
/// first logged at `log` with the place and the deck line to change.
struct CrackFront {
  struct Stop { Id element, from; };  // the NMM element reached; the PNMM element it came from
  std::vector<Id> convert;
  std::vector<Stop> stopped;  // newly reached NMM elements outside every adaptive range
};
CrackFront crack_front(Model& m, const std::vector<Id>& broken);

/// The log line for a crack that stopped: the place, and the deck line of the zone it
/// came from (the zone.method or zone.adaptive to widen).
std::string crack_stop_message(const Model& m, const CrackFront::Stop& stop);

/// Converts the elements `seeds` and their zone's buffer rings of waiting neighbours
/// (header). d_total is the displacement since the build (m), velocity the current one
/// (nullptr: rates 0). Returns the number of elements converted; the pattern, the masses
/// and the gravity are the same (to rounding: the NMM element's are kept), D̄ and the
/// links changed.
/// `replaced` (if given) gets each converted element with its D before (NMM) for the
/// caller's in-place update of the stiffness.
struct ConvertedElement {
  Id element;
  Eigen::Matrix3d D_before;
};
Id convert_elements(Model& m, const std::vector<Id>& seeds, const Eigen::VectorXd& d_total,
                    const Eigen::VectorXd* velocity, std::vector<ConvertedElement>* replaced = nullptr);

/// Bodies of the particles and the waiting elements: nodes 0..P-1 are the particles,
/// node P + i the element waiting[i]... as indexed by `node_of_element` (-1 for an element
/// that does not wait). Joined: particles by intact links; a waiting element with every
/// particle and waiting element whose element shares a cover with it (covers shared with
/// NMM elements never split, so nothing separates them, and a full-PNMM run would have
/// them linked). label[node] is 0..k-1 in the order of each body's lowest node, so the
/// bodies holding particles come first, in the order of their lowest particle id.
/// Returns the number of bodies that hold a particle.
Id body_labels(const Model& m, std::vector<Id>& label, std::vector<Id>& node_of_element);

/// The area of the elements that carry particles (m²): the near field's extent.
double pnmm_area(const Model& m);

}  // namespace nmmkit::coupling
