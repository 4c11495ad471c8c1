#pragma once
// Turns the model's state into an output frame (plain arrays for the VTK writer).
#include "coupling/model.hpp"
#include "io/frame.hpp"

namespace nmmkit::io {

/// One polygon per atom; displacement evaluated at each vertex by its element's covers.
/// PNMM elements are drawn as their particle triangles.
ElementFrame element_frame(const coupling::Model& model);

/// Every particle as a triangle: displacement and velocity at its corners from its
/// element's covers; stress, damage, strength, modulus and ids per particle. Empty
/// without a PNMM zone.
ParticleFrame particle_frame(const coupling::Model& model);

/// Every broken link's facet as a line at its displaced position (seen from particle
/// a's element), with the opening u_b − u_a at its ends, the failure mode and time, and
/// its softening from the crack pieces' states (the stepper's interface_states()).
CrackFrame crack_frame(const coupling::Model& model, const std::vector<nmm::InterfaceState>& states);

}  // namespace nmmkit::io
