#pragma once
// Runs a deck in-process (read, build, all stages) and keeps the model for inspection.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "coupling/excavation.hpp"
#include "coupling/model.hpp"
#include "coupling/stepper.hpp"
#include "io/deck.hpp"

namespace nmmkit::testing {

struct Solved {
  std::unique_ptr<coupling::Scene> scene;  // the model points into it: keep it put
  coupling::Simulation sim;                // the model, its stepper, the excavated scenes
  coupling::Model* model = nullptr;        // sim's, after the last excavation
  coupling::Stepper* stepper = nullptr;
  std::vector<coupling::StageReport> reports;  // of the static and dynamic stages run, in order

  double probe(const std::string& name) const {
    for (const auto& p : model->probes)
      if (p.name == name) return stepper->probe(p);
    throw std::invalid_argument("no history named " + name);
  }
  Vec2 displacement_at(const Vec2& x) const {
    const Id e = model->locator->locate(x);
    if (e < 0) throw std::invalid_argument("point outside the model");
    return model->space->displacement(e, x, model->displacement);
  }
  /// Centroid of the element holding x: where its constant stress is best compared.
  Vec2 element_centroid_at(const Vec2& x) const {
    const Id e = model->locator->locate(x);
    if (e < 0) throw std::invalid_argument("point outside the model");
    return model->element_centroid(e);
  }
  Eigen::Vector3d stress_at(const Vec2& x) const {
    const Id e = model->locator->locate(x);
    if (e < 0) throw std::invalid_argument("point outside the model");
    return model->stress[e];
  }
};

/// Reads and builds the deck and runs its stages: static ones, resets and excavations
/// always, dynamic ones when `dynamic` is true, calling `on_step` after every step (and
/// after every static stage). `log` gets the deck's and the library's log lines.
inline Solved run_deck_stages(const std::string& path, const std::map<std::string, std::string>& params, bool dynamic,
                              const std::function<void(const Solved&)>& on_step = {}, const Logger& log = {}) {
  Solved s;
  s.scene = std::make_unique<coupling::Scene>(io::load_deck(path, params, log));
  s.sim = coupling::start_simulation(*s.scene, log);
  s.model = s.sim.model.get();
  s.stepper = s.sim.stepper.get();
  for (size_t i = 0; i < s.scene->stages.size(); ++i) {
    const auto& stage = s.scene->stages[i];
    s.stepper->enter_stage(static_cast<int>(i));
    switch (stage.kind) {
      case coupling::Stage::Kind::Static:
        s.reports.push_back(s.stepper->static_stage());
        if (on_step) on_step(s);
        break;
      case coupling::Stage::Kind::ResetDisplacement:
        s.stepper->reset_displacement();
        break;
      case coupling::Stage::Kind::Excavate:
        coupling::excavate(s.sim, static_cast<int>(i), {});
        s.model = s.sim.model.get();
        s.stepper = s.sim.stepper.get();
        break;
      case coupling::Stage::Kind::Dynamic:
        if (dynamic)
          s.reports.push_back(
              s.stepper->dynamic_stage(stage, [&](const coupling::StepInfo&) { if (on_step) on_step(s); }));
        break;
    }
  }
  return s;
}

/// The static stages (and resets, excavations) of a deck.
inline Solved solve_deck(const std::string& path, const std::map<std::string, std::string>& params = {}) {
  return run_deck_stages(path, params, false);
}

inline std::string source_path(const std::string& relative) {
  return std::string(NMMKIT_SOURCE_DIR) + "/" + relative;
}

}  // namespace nmmkit::testing
