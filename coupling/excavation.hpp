#pragma once
// Excavation between stages (model.excavate, Itasca's "zone null"): the rock inside an
// outline goes from a solved, pre-stressed model.
//
// The excavated model is the same model with the outline as one more hole: the
// mathematical cover ignores holes (geometry/mesh.hpp), so it is the same mesh, cut
// once more, and every element and cover that stays is a part of one before. The state
// carries over part by part: each new cover takes its old cover's displacement, velocity
// and acceleration, each element its old element's stress, each particle the stress,
// strain, modulus and strength of the old particle holding its centroid. What the
// removed rock did on what stays is then out of balance: a static stage or a dynamic one
// without relaxation releases it at once; with relax = T it is held by a force that
// goes linearly to zero over T (Model::excavation_hold). So an instant static excavation
// of a model in its in-situ state equals the model built with the hole under the same
// initial stress (ctest Excavation.*).
#include <memory>
#include <vector>

#include "coupling/model.hpp"
#include "coupling/stepper.hpp"

namespace nmmkit::coupling {

/// A run's model with what it points into: the scene (the deck's, or a copy with the
/// excavations so far as holes) and the stepper on the model.
struct Simulation {
  const Scene* deck = nullptr;                   // the deck's scene (stages, windows)
  std::vector<std::unique_ptr<Scene>> scenes;    // the excavated scenes, owned
  std::unique_ptr<Model> model;
  std::unique_ptr<Stepper> stepper;
};

/// The index of the first excavation stage after stage `index` (-1: from the start), or
/// INT_MAX: where the model built for the stages after `index` stops serving.
int next_excavation(const Scene& deck, int index);

/// The first model of `deck` (serving its stages up to the first excavation) and its
/// stepper.
Simulation start_simulation(const Scene& deck, const Logger& log);

/// Stage `index` of the deck, an excavation: replaces sim's model by the excavated one
/// with the state carried over, and its stepper by a new one (the explicit stage's energy
/// budget and the contact lists start again). Throws InputError (naming the
/// model.excavate line) when the outline leaves no rock, or after links have broken
/// (fracture changes the covers, which the part-by-part carry-over does not follow).
/// The log says what went and which blocks it cut off.
void excavate(Simulation& sim, int index, const Logger& log);

}  // namespace nmmkit::coupling
