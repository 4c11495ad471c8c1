#pragma once
// Where the fracture damping acts (model.solve{ fracture_damping, fracture_damping_trigger }).
//
// The explicit scheme damps PNMM elements with a Kelvin–Voigt stress β_f D ε̇
// (coupling/explicit_central.cpp): the ringing behind a sudden load, and that of the
// fragments a fracture frees, would otherwise break links where no strength is reached.
// But intact rock far from failure needs none of it, and there it only attenuates the
// waves the model carries: ξ = β_f ω / 2 is 0.05 at 10 elements per wavelength, so a full
// PNMM tunnel model damped on every element took 126 kJ/m from a pulse that the same
// rock as NMM covers carried undamped (16 kJ/m in the coupled model's ring), and broke
// 24 % fewer links. So with a trigger an element's damping comes on, and stays on, once
// its stress reaches `trigger` × its strength: the rate-free screen of pnmm/strength.hpp
// (pnmm::may_fail, principal criterion) of the element's stress σ̄_e against the weakest
// strength of its particles (PnmmState::element_strength), an upper bound of its links'
// static ratios, so the damping is on before any of them can break. An element a crack
// splits, or whose covers it changes, is on from the split (coupling/fracture.cpp).
// Elements waiting in an adaptive zone take the same rule on the same stress and
// strength, so a conversion changes nothing here either (coupling/adaptive.hpp). And a
// subcycled step's fine region must be damped (the halo's drift is weakly unstable
// without: coupling/fine_region.hpp), so a step that finds undamped PNMM elements there
// is taken as one step for all and switches them on (switch_on).
//
// Why every element is on from the start by default (trigger 0): a sudden load needs its
// ringing damped where no strength is near. The spalling bar's jump front, undamped
// along the bar until the reflection loads it, broke it 0.017 m from its free end
// instead of the closed form's 0.1 m with trigger 0.5 (docs/deck.md, "Where the fracture
// damping acts").
//
// Which elements are on depends on the model's state alone (the flags are checkpointed),
// so restarts and thread counts give the same bits.
#include <cstdint>
#include <vector>

#include "coupling/model.hpp"

namespace nmmkit::coupling {

/// A PNMM element, or one waiting in an adaptive zone: those the fracture damping may damp.
bool dampable(const Model& m, Id e);

/// The PNMM and adaptive-waiting elements whose fracture damping comes on now, ascending,
/// marked in PnmmState::damped: those not yet on whose stress reaches `trigger` (in
/// [0, 1]; 0: every one) times their weakest strength. Checked at every step, so it keeps
/// the elements that may still come on: within a model's life an element's damping only
/// comes on and an NMM element outside every adaptive range never becomes dampable, so
/// the list only shrinks (a pass over every element at each step was 4 % of the default
/// tunnel's dynamic stage).
class DampingOnsets {
 public:
  /// The elements whose damping comes on now; the first call after reset() reads every
  /// element.
  std::vector<Id> check(Model& m, double trigger);
  /// Forget the list (a new stage: the model may be another one).
  void reset() { listed_ = false; }

 private:
  bool listed_ = false;
  std::vector<Id> candidates_;  // ascending: dampable, of the build, not yet on
  std::vector<std::uint8_t> fires_;
};

/// Of `elements`, the PNMM and waiting ones not yet on, switched on now (ascending if
/// `elements` is): a subcycled step needs its fine region damped (coupling/fine_region.hpp).
std::vector<Id> switch_on(Model& m, const std::vector<Id>& elements);

/// The elements whose fracture damping is on (PNMM or waiting ones).
Id n_damped(const Model& m);

}  // namespace nmmkit::coupling
