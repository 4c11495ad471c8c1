#pragma once
// The PNMM part of a model (docs/design.md "PNMM", "Coupling"): the particles of the elements a
// zone.method("pnmm", ...) selects, their material, stress and strength, the links between
// them and the element / cover topology that fracture changes. Empty when no zone is PNMM:
// the NMM-only model is the same model with no particles, not a separate code path.
//
// A PNMM element enters the global system like an NMM one, with its particle sums:
// the strain is constant over an order-0 element, so
//   K_e = Σ_p Bᵀ D_p B A_p t = Bᵀ D̄_e B A_e t,   f_int,e = Bᵀ σ̄_e A_e t,
//   D̄_e = Σ_p D_p A_p / A_e,  σ̄_e = Σ_p σ_p A_p / A_e
// are exact (Model::element_D and Model::stress hold D̄_e and σ̄_e). The mass uses the
// particle sums (pnmm/particle_integrals.hpp); gravity the element's area-mean density
// ρ̄_e = Σ_p ρ_p A_p / A_e on its exact weight integrals, which is the particle sum when
// the element has one density (one material).
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "coupling/adaptive.hpp"
#include "coupling/scene.hpp"
#include "pnmm/contact.hpp"
#include "pnmm/links.hpp"
#include "pnmm/particles.hpp"
#include "pnmm/strength.hpp"
#include "pnmm/topology.hpp"

namespace nmmkit::coupling {

/// A change of the PNMM topology during a run, logged in the order they happen so that a
/// restart can make the same elements, covers, particles and links again from the model
/// the deck builds (coupling/model_state.hpp): no mesh or cover structure is stored.
struct TopologyEvent {
  enum class Kind : std::uint8_t { Convert, Fracture };
  Kind kind = Kind::Fracture;
  std::vector<Id> ids;  // Convert: the seed elements (convert_elements); Fracture: the broken links
  std::vector<pnmm::LinkState> modes;  // Fracture: how each link broke
};

struct PnmmState {
  pnmm::Particles particles;
  pnmm::Links links;
  pnmm::Topology topology;
  double particle_size = 0;  // m (the smallest of the zones)

  // Per particle.
  std::vector<const Material*> material;
  std::vector<Eigen::Matrix3d> D;          // Pa, after Weibull scaling of E
  std::vector<double> E, rho;              // Pa, kg/m³
  std::vector<pnmm::Strength> strength;    // after Weibull scaling
  std::vector<Eigen::Vector3d> stress;     // total, Pa (xx, yy, xy)
  std::vector<Eigen::Vector3d> strain;     // element strain at the last update (total displacement)
  std::vector<Eigen::Vector3d> strain_rate;  // 1/s over the last step (0 in static stages)

  // Per link: the strength of the link (mean of its particles'), and the index in
  // Model::interfaces of its crack piece (-1 while it has none; empty until a crack).
  std::vector<Id> link_interface;
  std::vector<pnmm::Strength> link_strength;
  std::vector<std::uint8_t> link_check_scratch;  // fail_links' flags, kept to spare the allocation

  // Per element of the build (particle zones, adaptive ones included): the weakest
  // strength of its particles (pnmm::weakest_strength), against which the adaptive
  // trigger and the fracture damping's onset take the element's stress.
  std::vector<pnmm::Strength> element_strength;
  // Per element: 1 once its fracture damping is on (coupling/damping_onset.hpp); split
  // elements and those whose covers a crack changed have it on from the split.
  std::vector<std::uint8_t> damped;

  // Counts and events.
  Id n_blocks = 0;
  bool blocks_dirty = false;  // fracture changed connectivity: refresh_blocks relabels (O(n))
  long splits_elements = 0, splits_covers = 0;
  bool crack_reached_zone_boundary = false;
  std::vector<TopologyEvent> events;  // since the build

  // zone.adaptive: the particles that wait for their element to convert, and what
  // converted (coupling/adaptive.hpp). Per element of the build, the deck line of the
  // zone.method or zone.adaptive that set its method (0: none), for messages.
  AdaptiveZones adaptive;
  std::vector<int> element_zone_line;

  // Walls and their reaction forces (N, the force each wall applies to the model).
  std::vector<pnmm::WallLine> walls;
  std::vector<Vec2> wall_force;

  /// No PNMM part: no particles, and none waiting in an adaptive zone.
  bool empty() const { return particles.size() == 0 && !adaptive.any_waiting(); }
  Id n_broken(pnmm::LinkState s) const { return links.count(s); }
};

}  // namespace nmmkit::coupling
