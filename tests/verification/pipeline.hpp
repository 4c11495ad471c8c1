#pragma once
// Runs a deck in-process (read, build, all stages) and keeps the model for inspection.
#include <map>
#include <memory>
#include <string>

#include "coupling/model.hpp"
#include "coupling/stepper.hpp"
#include "io/deck.hpp"

namespace nmmkit::testing {

struct Solved {
  std::unique_ptr<coupling::Scene> scene;  // the model points into it: keep it put
  std::unique_ptr<coupling::Model> model;  // the stepper holds a reference to it
  std::unique_ptr<coupling::Stepper> stepper;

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

inline Solved solve_deck(const std::string& path, const std::map<std::string, std::string>& params = {}) {
  Solved s;
  s.scene = std::make_unique<coupling::Scene>(io::load_deck(path, params, {}));
  s.model = coupling::build_model(*s.scene, {});
  s.stepper = std::make_unique<coupling::Stepper>(*s.model, Logger{});
  for (size_t i = 0; i < s.scene->stages.size(); ++i) {
    const auto& stage = s.scene->stages[i];
    s.stepper->enter_stage(static_cast<int>(i));
    if (stage.kind == coupling::Stage::Kind::Static) s.stepper->static_stage();
    if (stage.kind == coupling::Stage::Kind::ResetDisplacement) s.stepper->reset_displacement();
  }
  return s;
}

inline std::string source_path(const std::string& relative) {
  return std::string(NMMKIT_SOURCE_DIR) + "/" + relative;
}

}  // namespace nmmkit::testing
