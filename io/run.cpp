#include "io/run.hpp"

#include <fmt/format.h>

#include <chrono>
#include <stdexcept>

#include "coupling/model.hpp"
#include "coupling/stepper.hpp"
#include "geometry/error.hpp"
#include "io/atomic_file.hpp"
#include "io/deck.hpp"
#include "io/history_csv.hpp"
#include "io/json.hpp"
#include "io/model_frame.hpp"
#include "io/vtk_series.hpp"

#ifndef NMMKIT_VERSION
#define NMMKIT_VERSION "unknown"
#endif

namespace nmmkit::io {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// An InputError from the model layers, located in the deck.
DeckError located(const std::string& deck_path, const InputError& e) {
  if (e.line() > 0) return DeckError(fmt::format("{}:{}: {}", deck_path, e.line(), e.what()));
  return DeckError(fmt::format("{}: {}", deck_path, e.what()));
}

/// Everything a run must refuse before it writes anything.
void check_stages(const coupling::Scene& scene) {
  for (const auto& s : scene.stages)
    if (s.kind == coupling::Stage::Kind::Dynamic)
      throw InputError("dynamic stages (model.solve{time = ..., dt = ...}) are not available in this version; "
                       "use model.solve{static = true}",
                       s.line);
}

Json counts_json(const coupling::Model& m) {
  const auto& c = m.cut;
  return Json::object()
      .set("mesh_nodes", static_cast<long>(c.mesh.nodes.size()))
      .set("mesh_triangles", static_cast<long>(c.mesh.triangles.size()))
      .set("cut_triangles", static_cast<long>(c.n_cut_triangles))
      .set("dropped_slivers", static_cast<long>(c.n_dropped_slivers))
      .set("atoms", static_cast<long>(c.atoms.size()))
      .set("covers", static_cast<long>(c.covers.size()))
      .set("elements", static_cast<long>(c.elements.size()))
      .set("blocks", static_cast<long>(c.n_blocks))
      .set("dofs", static_cast<long>(m.n_dofs()))
      .set("particles", 0L)
      .set("links", 0L);
}

}  // namespace

const char* version() { return NMMKIT_VERSION; }

RunSummary run(const RunOptions& options, const Logger& log) {
  const auto t_start = Clock::now();
  auto info = [&](const std::string& s) {
    if (log) log(LogLevel::Info, s);
  };

  auto t0 = Clock::now();
  const coupling::Scene scene = load_deck(options.deck_path, options.params, log);
  const double deck_s = seconds_since(t0);
  info(fmt::format("deck '{}' read in {:.3f} s", options.deck_path, deck_s));

  std::unique_ptr<coupling::Model> owner;
  try {
    check_stages(scene);
    owner = coupling::build_model(scene, log);
  } catch (const InputError& e) {
    throw located(options.deck_path, e);
  }
  coupling::Model& model = *owner;
  const auto& t = model.times;
  info(fmt::format("model: {} covers, {} elements ({} cut triangles), {} blocks, {} dofs", model.cut.covers.size(),
                   model.n_elements(), model.cut.n_cut_triangles, model.cut.n_blocks, model.n_dofs()));
  info(fmt::format("build: mesh {:.3f} s, cut {:.3f} s, covers {:.3f} s, conditions {:.3f} s", t.mesh, t.cut,
                   t.cover_space, t.setup));

  RunSummary summary;
  summary.n_covers = static_cast<long>(model.cut.covers.size());
  summary.n_elements = model.n_elements();
  summary.n_dofs = model.n_dofs();
  summary.out_dir = options.out_dir.empty() ? std::filesystem::path("out") / scene.deck_name : options.out_dir;
  if (options.check_only) {
    summary.total_s = seconds_since(t_start);
    return summary;
  }

  // Factorise before anything is written: an unsupported model fails here, cleanly.
  coupling::Stepper stepper(model, log);
  const int first_solve_line = scene.stages.empty() ? 0 : scene.stages.front().line;
  try {
    stepper.prepare();
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(fmt::format("{}:{}: model.solve: {}", options.deck_path, first_solve_line, e.what()));
  }

  std::filesystem::create_directories(summary.out_dir / "vtk");
  std::vector<std::string> names;
  for (const auto& p : model.probes) names.push_back(p.name);
  HistoryCsv history(summary.out_dir / "history.csv", names);
  VtkSeries vtk(summary.out_dir / "vtk", scene.deck_name);

  Json stages = Json::array();
  double output_s = 0;
  auto record = [&]() {
    const auto t_out = Clock::now();
    std::vector<double> row;
    for (const auto& p : model.probes) row.push_back(stepper.probe(p));
    history.append(model.time, row);
    vtk.write(model.time, element_frame(model));
    output_s += seconds_since(t_out);
  };
  double stress_s = 0;
  for (const auto& stage : scene.stages) {
    if (stage.kind == coupling::Stage::Kind::ResetDisplacement) {
      stepper.reset_displacement();
      info("reset displacement");
      stages.push(Json::object().set("kind", "reset_displacement").set("line", stage.line));
      continue;
    }
    const auto t_stage = Clock::now();
    const coupling::StageReport r = stepper.static_stage();
    stress_s += r.stress_s;
    const auto& s = stepper.solver_stats();
    info(fmt::format("static stage (line {}): {:.3f} s; assemble {:.3f} s, analyse {:.3f} s, factorise {:.3f} s, "
                     "solve {:.3f} s; residual {:.2e}",
                     stage.line, seconds_since(t_stage), stepper.assemble_seconds(), s.analyse_s, s.factorize_s,
                     s.solve_s, r.residual_ratio));
    stages.push(Json::object()
                    .set("kind", "static")
                    .set("line", stage.line)
                    .set("time", r.time)
                    .set("residual_ratio", r.residual_ratio));
    record();
  }
  history.commit();

  const auto& s = stepper.solver_stats();
  summary.total_s = seconds_since(t_start);
  Json summary_json = Json::object();
  summary_json.set("nmmkit_version", version())
      .set("deck", scene.deck_path)
      .set("title", scene.title)
      .set("plane", scene.plane == coupling::Plane::Strain ? "strain" : "stress")
      .set("counts", counts_json(model))
      .set("timings_s", Json::object()
                            .set("deck", deck_s)
                            .set("validate", t.validate)
                            .set("mesh", t.mesh)
                            .set("cut", t.cut)
                            .set("cover_space", t.cover_space)
                            .set("conditions", t.setup)
                            .set("assemble", stepper.assemble_seconds())
                            .set("analyse", s.analyse_s)
                            .set("factorize", s.factorize_s)
                            .set("solve", s.solve_s)
                            .set("stress", stress_s)
                            .set("output", output_s)
                            .set("total", summary.total_s))
      .set("solver", Json::object()
                         .set("kind", "cholmod")
                         .set("analyses", s.analyses)
                         .set("factorizations", s.factorizations)
                         .set("solves", s.solves))
      .set("penalty_factor", scene.penalty_factor)
      .set("stages", stages)
      .set("deck_text", scene.deck_text);
  write_file_atomic(summary.out_dir / "summary.json", summary_json.dump());
  info(fmt::format("wrote {} (history.csv, vtk/{}.pvd, summary.json) in {:.3f} s total",
                   summary.out_dir.string(), scene.deck_name, summary.total_s));
  return summary;
}

}  // namespace nmmkit::io
