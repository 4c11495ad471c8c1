#pragma once
// Turns the model's state into an output frame (plain arrays for the VTK writer).
#include "coupling/model.hpp"
#include "io/frame.hpp"

namespace nmmkit::io {

/// One polygon per atom; displacement evaluated at each vertex by its element's covers.
ElementFrame element_frame(const coupling::Model& model);

}  // namespace nmmkit::io
