// The checks a stage needs before it runs, and the stop for a run that diverges.
#include <stdexcept>
#include <string>

#include "common/format.hpp"
#include "common/input_error.hpp"
#include "coupling/pnmm_build.hpp"
#include "coupling/stepper.hpp"

namespace nmmkit::coupling {

void Stepper::check_stage(const Stage& deck_stage) {
  if (deck_stage.kind != Stage::Kind::Dynamic) return;
  const Stage stage = resolved(deck_stage);
  for (Id e = 0; e < m_.n_elements(); ++e) {
    const Material& mat = *m_.element_material[e];
    if (!(mat.rho > 0))
      throw InputError("material '" + mat.name + "' has rho = 0, but the dynamic stage at line " +
                           std::to_string(stage.line) + " needs a density: give it rho (kg/m^3)",
                       mat.line);
  }
  if (stage.scheme != "explicit") {
    // The cracks' softening (nmm/cohesive_law.hpp) is an explicit law: the open-close
    // iteration of the implicit scheme has no state for a softening branch.
    // The particles' materials, drawn or waiting in an adaptive zone.
    for (const Material* mat : particle_materials(m_.pnmm))
      if (mat->fracture_energy > 0)
        throw InputError("scheme = \"" + stage.scheme + "\" cannot carry the fracture_energy of material '" +
                             mat->name + "' (line " + std::to_string(mat->line) +
                             "): its cracks soften by an explicit law; use scheme = \"explicit\" or remove "
                             "fracture_energy",
                         stage.line);
    return;
  }
  if (stage.dt_auto || !stage.scheme_given) return;
  // A deck that names the explicit scheme and a dt gets that dt or a refusal (a dt it
  // left to the stepper is the output grid, cut into stable sub-steps as needed).
  const CriticalStep c = critical_time_step(stage.damping_beta, stage.max_added_mass);
  if (stage.dt > c.dt)
    throw InputError("dt = " + fmt_g(stage.dt) + " s is above the critical time step " + fmt_g(c.dt) +
                         " s of the explicit scheme (element at " + fmt_point(c.centroid) +
                         "); use dt <= " + fmt_g(c.dt * (1 - 5e-4)) +
                         ", dt = \"auto\" (or no dt) for the scheme's own step, or scheme = \"newmark\"",
                     stage.line);
}

void Stepper::check_bounded(const Stage& stage, long step, double t) {
  const auto runaway = guard_.check(m_);
  if (!runaway) return;
  std::string hint = "reduce dt";
  if (has_pnmm())
    hint = "in PNMM models this is contact on very small fragments (" + std::to_string(unsettled_steps_) +
           " steps so far did not settle, summary.json unsettled_contact_steps; the build log counts the small "
           "particles): use a particle_size no larger than the cover size, a softer contact.params{ kn = ... }, "
           "more contact.params{ max_step_halvings = ... }, or end the stage before the blow-up";
  throw std::runtime_error(std::string(stage.scheme == "explicit" ? "explicit" : "newmark") + " stage (line " +
                           std::to_string(stage.line) + "): the solution diverged at step " + std::to_string(step) +
                           ", t = " + fmt_g(t) + " s: a velocity of " + fmt_g(runaway->speed) + " m/s at " +
                           fmt_point(runaway->where) + " m exceeds " + fmt_g(DivergenceGuard::kRunaway) +
                           " times the largest P-wave speed (" + fmt_g(runaway->limit / DivergenceGuard::kRunaway) +
                           " m/s); nothing in the solid moves that fast, so the integration is unstable: " + hint);
}

}  // namespace nmmkit::coupling
