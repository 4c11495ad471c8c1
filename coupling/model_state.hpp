#pragma once
// A model's state in a checkpoint (io/checkpoint.hpp): what a run changes in the model
// the deck builds. The mesh, the covers and the particles are not stored: the topology
// events (PnmmState::events: adaptive conversions and fracture, in order) are, and
// load_model_state makes them again on the model built from the same deck, so elements,
// covers, particles and links get the same ids, then overwrites the state (displacement,
// velocity, acceleration, stresses, link states, counts) with the stored bits.
#include "common/archive.hpp"
#include "coupling/model.hpp"

namespace nmmkit::coupling {

void save_model_state(const Model& m, ArchiveWriter& out);

/// Into `m` as build_model made it from the same deck (and span). Throws
/// std::runtime_error when the stored data do not fit it.
void load_model_state(Model& m, ArchiveReader& in);

/// Makes the topology events again on `m` (which has had none): each conversion with
/// its seeds, each fracture with its links broken as they broke. Their state (the
/// particles' stresses, the new covers' motion) is the caller's to restore.
void replay_topology(Model& m, const std::vector<TopologyEvent>& events);

}  // namespace nmmkit::coupling
