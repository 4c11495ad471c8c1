#pragma once
// A history's stress over a disc (history.add(..., "stress_yy", {x, y}, { radius = ρ })):
// the area-weighted mean of the stresses whose points lie within ρ of the centre, each
// particle of a PNMM element at its centroid and each NMM element at its own,
//   σ̄ = Σ_i A_i σ_i / Σ_i A_i   over |x_i − x| ≤ ρ.
// A point probe reads one particle's (or element's) constant stress, so near a stress
// concentration it moves with where the mesh puts that particle: at the tunnel wall
// (r = 1.05 a) σθ changes by about 10 % across one 0.05 m particle, and runs with 0.1,
// 0.05 and 0.025 m particles read the in-situ crown stress 5.6 % apart. Their disc means
// (ρ = 0.1 m) agree to 0.5 %: the disc's mean follows the field, not the mesh.
#include <Eigen/Core>
#include <optional>

#include "coupling/model.hpp"

namespace nmmkit::coupling {

/// Adds element e to the probe's disc elements if its bounding box meets the disc's.
void add_disc_element(const Model& m, HistoryProbe& probe, Id e);

/// The mean stress over the probe's disc (Pa); nullopt when no particle or element
/// centroid lies in it (the caller reads the point's own then).
std::optional<Eigen::Vector3d> disc_mean_stress(const Model& m, const HistoryProbe& probe);

}  // namespace nmmkit::coupling
