#include "io/run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <limits>
#include <optional>
#include <stdexcept>

#include "common/clock.hpp"
#include "common/parallel.hpp"
#include "coupling/excavation.hpp"
#include "coupling/model.hpp"
#include "coupling/stepper.hpp"
#include "common/input_error.hpp"
#include "coupling/fragments.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/deck.hpp"
#include "io/history_csv.hpp"
#include "io/json.hpp"
#include "io/model_frame.hpp"
#include "io/vtk_series.hpp"
#include "pnmm/link_measures.hpp"
#include "coupling/fracture.hpp"

#ifndef NMMKIT_VERSION
#define NMMKIT_VERSION "unknown"
#endif

namespace nmmkit::io {
namespace {

/// An InputError from the model layers, located in the deck.
DeckError located(const std::string& deck_path, const InputError& e) {
  if (e.line() > 0) return DeckError(fmt::format("{}:{}: {}", deck_path, e.line(), e.what()));
  return DeckError(fmt::format("{}: {}", deck_path, e.what()));
}

/// When a dynamic stage writes a VTK frame (output.vtk): every `every` steps, or each
/// time model time passes a multiple of `interval`; output.vtk() without either gives
/// 50 frames per stage; without output.vtk only the last step of each stage is written.
/// The last step of a dynamic stage is always written.
class VtkSchedule {
 public:
  VtkSchedule(const coupling::VtkOutput& v, const coupling::Stage& stage, double t0) : v_(v) {
    interval_ = v.interval > 0 ? v.interval : (v.enabled && v.every == 0 ? stage.time / 50 : 0);
    next_ = t0 + interval_;
  }
  bool due(const coupling::StepInfo& s) {
    if (s.last) return true;
    if (!v_.enabled) return false;
    if (v_.every > 0) return s.step % v_.every == 0;
    if (interval_ > 0 && s.time >= next_ - 1e-9 * interval_) {
      while (next_ <= s.time + 1e-9 * interval_) next_ += interval_;
      return true;
    }
    return false;
  }
  /// Model time of the next frame by interval (a checkpoint keeps it).
  double next() const { return next_; }
  void set_next(double t) { next_ = t; }

 private:
  const coupling::VtkOutput& v_;
  double interval_ = 0, next_ = 0;
};

Json counts_json(const coupling::Model& m) {
  const auto& c = m.cut;
  const pnmm::LinkMeasures cracks = m.pnmm.empty() ? pnmm::LinkMeasures{} : pnmm::measure_links(m.pnmm.links, m.pnmm.particles);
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
      .set("particles", static_cast<long>(m.pnmm.particles.size()))
      .set("links", static_cast<long>(m.pnmm.links.size()))
      .set("broken_links_tension", static_cast<long>(cracks.tension))
      .set("broken_links_shear", static_cast<long>(cracks.shear))
      .set("crack_length_m", cracks.crack_length)
      .set("damaged_area_m2", cracks.damaged_area)
      .set("pnmm_elements_split", m.pnmm.splits_elements)
      .set("pnmm_covers_split", m.pnmm.splits_covers)
      .set("pnmm_blocks", static_cast<long>(m.pnmm.n_blocks))
      .set("crack_reached_zone_boundary", m.pnmm.crack_reached_zone_boundary)
      .set("crack_stops", m.pnmm.adaptive.crack_stops);
}

/// zone.adaptive: what converted (coupling/adaptive.hpp).
Json adaptive_json(const coupling::AdaptiveZones& a) {
  return Json::object()
      .set("converted_elements", a.converted)
      .set("conversion_events", a.events)
      .set("waiting_elements", static_cast<long>(a.waiting.size()))
      .set("particles_added", a.particles_added)
      .set("links_added", a.links_added)
      .set("first_conversion_time", a.first_time)
      .set("stiffness_energy_change_J", a.stiffness_energy_change);
}

}  // namespace

const char* version() { return NMMKIT_VERSION; }

namespace {
std::atomic<bool> stop_requested{false};
static_assert(std::atomic<bool>::is_always_lock_free, "request_stop is called from a signal handler");

/// Thrown by the step observer once a stop is requested. Not a std::exception, so that
/// no error handler on its way out of the stepper takes it for a failure.
struct StopAtStep {
  double time;
};
}  // namespace

void request_stop() { stop_requested.store(true, std::memory_order_relaxed); }

RunSummary run(const RunOptions& options, const Logger& log) {
  const auto t_start = Clock::now();
  auto info = [&](const std::string& s) {
    if (log) log(LogLevel::Info, s);
  };

  stop_requested.store(false);  // a stop asked of an earlier run in this process is not this one's
  if (options.threads > 0) set_threads(options.threads);
  info(fmt::format("threads: {}", max_threads()));
  // A restart takes the deck's -D values from the checkpoint and needs the same deck.
  std::optional<Checkpoint> restart;
  std::map<std::string, std::string> params = options.params;
  if (!options.restart.empty()) {
    restart = Checkpoint::read(options.restart);
    if (!params.empty() && params != restart->params()) {
      std::string given;
      for (const auto& [k, v] : restart->params()) given += fmt::format(" -D {}={}", k, v);
      throw DeckError(fmt::format("--restart {}: the checkpoint was written with{}; give the same -D values or none",
                                  options.restart.string(), given.empty() ? " no -D values" : given));
    }
    params = restart->params();
  }
  auto t0 = Clock::now();
  const coupling::Scene scene = load_deck(options.deck_path, params, log);
  const double deck_s = seconds_since(t0);
  info(fmt::format("deck '{}' read in {:.3f} s", options.deck_path, deck_s));
  if (restart && restart->deck_text() != scene.deck_text)
    throw DeckError(fmt::format("--restart {}: {} is not the deck the checkpoint was written from (the text "
                                "differs); continue with that deck (the run that wrote it has its text in summary.json, "
                                "deck_text), or run this one from the start",
                                options.restart.string(), options.deck_path));
  if (restart && restart->nmmkit_version() != version() && log)
    log(LogLevel::Warn, fmt::format("--restart: the checkpoint was written by nmmkit {}, this is {}: the run goes on, "
                                    "but its bits may differ from the run that was never stopped",
                                    restart->nmmkit_version(), version()));

  // The model, its stepper and the scenes they point into; an excavation replaces them.
  coupling::Simulation sim;
  sim.deck = &scene;
  try {
    sim.model = coupling::build_model(scene, log, coupling::ModelSpan{0, coupling::next_excavation(scene, -1)});
  } catch (const InputError& e) {
    throw located(options.deck_path, e);
  }
  // The first model's build times, copied: an excavation replaces the model (and these).
  const coupling::PhaseTimes t = sim.model->times;
  info(fmt::format("model: {} covers, {} elements ({} cut triangles), {} blocks, {} dofs", sim.model->cut.covers.size(),
                   sim.model->n_elements(), sim.model->cut.n_cut_triangles, sim.model->cut.n_blocks, sim.model->n_dofs()));
  info(fmt::format("build: mesh {:.3f} s, cut {:.3f} s, covers {:.3f} s, conditions {:.3f} s", t.mesh, t.cut,
                   t.cover_space, t.setup));

  RunSummary summary;
  summary.n_covers = static_cast<long>(sim.model->cut.covers.size());
  summary.n_elements = sim.model->n_elements();
  summary.n_dofs = sim.model->n_dofs();
  summary.out_dir = options.out_dir.empty() ? std::filesystem::path("out") / scene.deck_name : options.out_dir;
  if (options.check_only) {
    summary.total_s = seconds_since(t_start);
    return summary;
  }

  // Check every stage and factorise before anything is written: a bad time step or an
  // unsupported model fails here, cleanly.
  sim.stepper = std::make_unique<coupling::Stepper>(*sim.model, log);
  // The checks of the stages one model serves (up to the next excavation, which makes a
  // new model and checks its own): a stage's dt against that model's critical step.
  const int n_stages = static_cast<int>(scene.stages.size());
  auto check_span = [&](int from) {
    const int until = std::min(n_stages, coupling::next_excavation(scene, from - 1));
    try {
      for (int i = from; i < until; ++i) sim.stepper->check_stage(scene.stages[i]);
    } catch (const InputError& e) {
      throw located(options.deck_path, e);
    }
    for (int i = from; i < until; ++i) {
      const auto& stage = scene.stages[i];
      if (stage.kind == coupling::Stage::Kind::ResetDisplacement) continue;
      try {
        sim.stepper->prepare_stage(stage);
      } catch (const std::runtime_error& e) {
        throw std::runtime_error(fmt::format("{}:{}: model.solve: {}", options.deck_path, stage.line, e.what()));
      }
      break;
    }
    for (int i = from; i < until; ++i)  // a later static stage must not fail half-way
      if (scene.stages[i].kind == coupling::Stage::Kind::Static) {
        try {
          sim.stepper->prepare();
        } catch (const std::runtime_error& e) {
          throw std::runtime_error(
              fmt::format("{}:{}: model.solve: {}", options.deck_path, scene.stages[i].line, e.what()));
        }
        break;
      }
  };
  check_span(0);

  // A restart: the excavations before the checkpoint's stage made again (on the model as
  // built: the state is the checkpoint's), then its state.
  int first_stage = 0;
  if (restart) {
    const DriverState& d = restart->driver();
    if (d.stage < 0 || d.stage > n_stages || (d.in_stage && d.stage == n_stages))
      throw std::runtime_error(fmt::format("--restart {}: it stands at stage {} of a deck with {} stages",
                                           options.restart.string(), d.stage + 1, n_stages));
    int span = 0;
    for (int i = 0; i < d.stage; ++i)
      if (scene.stages[i].kind == coupling::Stage::Kind::Excavate) {
        try {
          coupling::excavate(sim, i, Logger{});
        } catch (const InputError& e) {
          throw located(options.deck_path, e);
        }
        span = i + 1;
      }
    if (span > 0) check_span(span);
    restart->restore(sim);
    first_stage = d.stage;
    info(fmt::format("restarted from {} at t = {:.6g} s, {} stage {} (line {})", options.restart.string(),
                     sim.model->time, d.in_stage ? "in" : "before", d.stage + 1,
                     d.stage < n_stages ? scene.stages[d.stage].line : 0));
  }

  if (stop_requested.load()) {
    if (log) log(LogLevel::Warn, "stopped on request before the first stage: nothing written");
    summary.stopped = true;
    summary.total_s = seconds_since(t_start);
    return summary;
  }
  std::filesystem::create_directories(summary.out_dir / "vtk");
  std::vector<std::string> names;
  for (const auto& p : sim.model->probes) names.push_back(p.name);
  HistoryCsv history(summary.out_dir / "history.csv", names);
  VtkSeries vtk(summary.out_dir / "vtk", scene.deck_name);
  vtk.set_async(true);  // frames written by a worker while the stages step on

  Json stages = Json::array();
  std::vector<std::string> stage_json;  // the entries' text, for checkpoints
  auto push_stage = [&](Json entry) {
    stage_json.push_back(entry.dump(0));
    stages.push(std::move(entry));
  };
  double output_s = 0;
  std::vector<double> row;
  row.reserve(sim.model->probes.size());
  auto record_history = [&]() {
    const auto t_out = Clock::now();
    row.clear();
    for (const auto& p : sim.model->probes) row.push_back(sim.stepper->probe(p));
    history.append(sim.model->time, row);
    output_s += seconds_since(t_out);
  };
  // fragments.csv: the fragments at every VTK frame (coupling/fragments.hpp), written
  // with summary.json at the end.
  std::string fragments_csv = "time,block,particles,mass,x,y,vx,vy,speed,kinetic_energy\n";
  auto record_vtk = [&]() {
    const auto t_out = Clock::now();
    vtk.write(sim.model->time, element_frame(*sim.model));
    if (!sim.model->pnmm.empty()) {
      vtk.write(sim.model->time, particle_frame(*sim.model));
      vtk.write(sim.model->time, crack_frame(*sim.model, sim.stepper->interface_states()));
      coupling::refresh_blocks(*sim.model);
      for (const auto& f : coupling::fragments(*sim.model))
        fragments_csv += fmt::format("{:.17g},{},{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n",
                                     sim.model->time, f.block, f.particles, f.mass, f.centroid.x(), f.centroid.y(),
                                     f.velocity.x(), f.velocity.y(), f.speed(), f.kinetic_energy);
    }
    output_s += seconds_since(t_out);
  };
  std::vector<std::string> table;  // the final table, one line per stage
  // The outputs a restart continues: history rows, VTK files (copied from the run's
  // folder into this one when they differ), fragments rows, summary entries, timers.
  double stress_s = 0, step_rhs_s = 0, step_solve_s = 0, step_update_s = 0;
  bool vtk_written = false;
  const auto& checkpoints = scene.checkpoint;
  double next_checkpoint = checkpoints.every > 0 ? checkpoints.every : std::numeric_limits<double>::infinity();
  std::int64_t checkpoint_sequence = 0;
  if (restart) {
    const DriverState& d = restart->driver();
    history.append_rows(d.history_rows, d.history_row_count);
    std::error_code same_error;
    if (!std::filesystem::equivalent(d.out_dir, summary.out_dir, same_error))
      for (const auto& f : d.vtk) {
        const auto from = d.out_dir / "vtk" / f.file, to = summary.out_dir / "vtk" / f.file;
        std::error_code copy_error;
        if (std::filesystem::exists(from, copy_error))
          std::filesystem::copy_file(from, to, std::filesystem::copy_options::overwrite_existing, copy_error);
        if (copy_error && log)
          log(LogLevel::Warn, fmt::format("--restart: {} listed by the checkpoint could not be copied: {}",
                                          from.string(), copy_error.message()));
      }
    vtk.continue_from(d.vtk);
    fragments_csv = d.fragments_csv;
    for (const auto& text : d.stage_json) push_stage(Json::raw(text));
    table = d.table;
    vtk_written = d.vtk_written;
    stress_s = d.stress_s, step_rhs_s = d.step_rhs_s, step_solve_s = d.step_solve_s;
    step_update_s = d.step_update_s, output_s = d.output_s;
    next_checkpoint = d.next_checkpoint;
    checkpoint_sequence = d.sequence;
  }
  // Checkpoints: when output.checkpoint asks (model time past a multiple of `every`, or
  // `wall` seconds since the last), and on a stop.
  auto last_checkpoint = Clock::now();
  auto checkpoint_due = [&] {
    bool due = false;
    const double now = sim.model->time;
    if (now >= next_checkpoint - 1e-9 * checkpoints.every) {
      due = true;
      while (next_checkpoint <= now + 1e-9 * checkpoints.every) next_checkpoint += checkpoints.every;
    }
    if (checkpoints.wall > 0 && seconds_since(last_checkpoint) >= checkpoints.wall) due = true;
    return due;
  };
  auto write_checkpoint_now = [&](int stage_index, bool in_stage, double vtk_next) {
    const auto t_out = Clock::now();
    DriverState d;
    d.stage = stage_index;
    d.in_stage = in_stage;
    d.out_dir = std::filesystem::absolute(summary.out_dir);
    d.history_rows = history.rows_text();
    d.history_row_count = history.rows();
    d.vtk = vtk.datasets();
    d.fragments_csv = fragments_csv;
    d.stage_json = stage_json;
    d.table = table;
    d.vtk_written = vtk_written;
    d.vtk_next = vtk_next;
    d.stress_s = stress_s, d.step_rhs_s = step_rhs_s, d.step_solve_s = step_solve_s;
    d.step_update_s = step_update_s, d.output_s = output_s;
    d.next_checkpoint = next_checkpoint;
    d.sequence = ++checkpoint_sequence;
    const auto path =
        summary.out_dir / (checkpoints.keep ? fmt::format("checkpoint_{}.nmmck", d.sequence) : "checkpoint.nmmck");
    write_checkpoint(path, scene.deck_text, params, d, sim);
    summary.checkpoint = path;
    last_checkpoint = Clock::now();
    const double write_s = seconds_since(t_out);
    output_s += write_s;
    info(fmt::format("checkpoint {} at t = {:.6g} s ({} stage {}): {} ({:.3g} MB, {:.2f} s)", d.sequence,
                     sim.model->time, in_stage ? "in" : "before", stage_index + 1, path.string(),
                     static_cast<double>(std::filesystem::file_size(path)) / 1e6, write_s));
  };
  auto table_line = [&](int index, const coupling::Stage& st, const std::string& kind, const std::string& scheme,
                        long steps, double dt, double t_end, double wall, int factorizations, int solves) {
    table.push_back(fmt::format("{:>5} {:>5}  {:<8} {:<20} {:>8} {:>10} {:>11} {:>9.3f} {:>7} {:>8}", index, st.line,
                                kind, scheme, steps > 0 ? std::to_string(steps) : "-",
                                dt > 0 ? fmt::format("{:.3g}", dt) : "-", fmt::format("{:.6g}", t_end), wall,
                                factorizations, solves));
  };
  int index = 0;
  // The table counts each stage's factorisations and solves, the checks before the first
  // stage (its factorisation) included in that stage.
  int factor0 = 0, solves0 = 0;
  auto counted = [&](int& factorizations, int& solves) {
    const int f = sim.stepper->solver_stats().factorizations + sim.stepper->boundary_solver_stats().factorizations;
    const int n = sim.stepper->solver_stats().solves + sim.stepper->boundary_solver_stats().solves;
    factorizations = f - factor0;
    solves = n - solves0;
    factor0 = f;
    solves0 = n;
  };
  Json stopped;  // where a requested stop ended the run (null: it ran to the end)
  auto stop_here = [&](const coupling::Stage& stage, const char* where) {
    stopped = Json::object().set("time", sim.model->time).set("stage", index).set("line", stage.line).set("where", where);
    summary.stopped = true;
    if (log)
      log(LogLevel::Warn, fmt::format("stopped on request at t = {:.6g} s, {} stage {} (line {}): the outputs hold the "
                                      "state reached there (summary.json \"stopped\")",
                                      sim.model->time, where, index, stage.line));
  };
  // After a stage: a checkpoint before the next one, if one is due.
  auto after_stage = [&] {
    if (checkpoint_due() || checkpoints.stages) write_checkpoint_now(index, false, 0);
  };
  for (index = first_stage; index < n_stages;) {
    const auto& stage = scene.stages[index];
    ++index;
    // Restarted inside this stage: it was entered before the checkpoint.
    const bool resuming = restart && index - 1 == first_stage && restart->driver().in_stage;
    if (!resuming) {
      if (stop_requested.load()) {
        stop_here(stage, "before");
        write_checkpoint_now(index - 1, false, 0);
        break;
      }
      sim.stepper->enter_stage(index - 1);  // staged conditions (bc.* after a model.solve, :remove())
    }
    if (stage.kind == coupling::Stage::Kind::ResetDisplacement) {
      sim.stepper->reset_displacement();
      info("reset displacement");
      push_stage(Json::object().set("kind", "reset_displacement").set("line", stage.line));
      table_line(index, stage, "reset", "-", 0, 0, sim.model->time, 0, 0, 0);
      after_stage();
      continue;
    }
    const auto t_stage = Clock::now();
    if (stage.kind == coupling::Stage::Kind::Excavate) {
      try {
        coupling::excavate(sim, index - 1, log);
      } catch (const InputError& e) {
        throw located(options.deck_path, e);
      }
      check_span(index);
      factor0 = solves0 = 0;  // a new stepper counts from zero
      push_stage(Json::object()
                      .set("kind", "excavate")
                      .set("line", stage.line)
                      .set("name", stage.excavation.outline.name)
                      .set("relax", stage.excavation.relax)
                      .set("elements", static_cast<long>(sim.model->n_elements()))
                      .set("dofs", static_cast<long>(sim.model->n_dofs())));
      table_line(index, stage, "excavate", "-", 0, 0, sim.model->time, seconds_since(t_stage), 0, 0);
      after_stage();
      continue;
    }
    if (stage.kind == coupling::Stage::Kind::Static) {
      const coupling::StageReport r = sim.stepper->static_stage();
      stress_s += r.stress_s;
      const auto& s = sim.stepper->solver_stats();
      info(fmt::format("static stage (line {}): {:.3f} s; assemble {:.3f} s, analyse {:.3f} s, factorise {:.3f} s, "
                       "solve {:.3f} s; residual {:.2e}",
                       stage.line, seconds_since(t_stage), sim.stepper->assemble_seconds(), s.analyse_s, s.factorize_s,
                       s.solve_s, r.residual_ratio));
      push_stage(Json::object()
                      .set("kind", "static")
                      .set("line", stage.line)
                      .set("time", r.time)
                      .set("residual_ratio", r.residual_ratio)
                      .set("open_close", r.total_open_close));
      record_history();
      record_vtk();
      vtk_written = true;
      int nf = 0, ns = 0;
      counted(nf, ns);
      table_line(index, stage, "static", "-", 0, 0, sim.model->time, seconds_since(t_stage), nf, ns);
      after_stage();
      continue;
    }

    // A dynamic stage: a history row every step, VTK frames as output.vtk says.
    if (scene.vtk.enabled && !vtk_written && !resuming) {
      record_vtk();  // the initial state
      vtk_written = true;
    }
    VtkSchedule schedule(scene.vtk, stage, sim.model->time);
    if (resuming) schedule.set_next(restart->driver().vtk_next);
    coupling::StageReport r;
    bool frame_now = false;  // the step just recorded wrote a VTK frame
    try {
      r = sim.stepper->dynamic_stage(stage, [&](const coupling::StepInfo& step) {
        record_history();
        frame_now = schedule.due(step);
        if (frame_now) record_vtk();
        const bool stop = stop_requested.load(std::memory_order_relaxed) && !step.last;
        if (stop || checkpoint_due()) write_checkpoint_now(index - 1, true, schedule.next());
        if (stop) throw StopAtStep{step.time};
      });
    } catch (const StopAtStep&) {
      if (scene.vtk.enabled && !frame_now) record_vtk();  // the state it stopped in
      stop_here(stage, "in");
      push_stage(Json::object().set("kind", "dynamic").set("line", stage.line).set("stopped_at", sim.model->time));
      break;
    }
    vtk_written = true;
    step_rhs_s += r.rhs_s;
    step_solve_s += r.solve_s;
    step_update_s += r.update_s;
    const double per_step_ms = 1e3 / static_cast<double>(r.steps);
    const std::string scheme = r.scheme == "explicit" ? "explicit" : fmt::format("newmark {}", r.mass);
    info(fmt::format("dynamic stage (line {}): {}, {} steps of {:.3g} s to t = {:.6g} s in {:.2f} s; factorisations "
                     "{}{}, solves {}; per step: rhs {:.3f} ms, solve {:.3f} ms, update {:.3f} ms, output {:.3f} "
                     "ms; energy {:.6g} -> {:.6g} J",
                     stage.line, scheme, r.steps, r.dt, r.time, r.wall_s, r.factorizations,
                     r.factor_reused ? " (factor reused)" : "", r.solves, r.rhs_s * per_step_ms,
                     r.solve_s * per_step_ms, r.update_s * per_step_ms, r.observe_s * per_step_ms, r.energy_start,
                     r.energy_end));
    if (r.scheme == "explicit" && r.explicit_substeps > r.steps * r.base_substeps)
      info(fmt::format("dynamic stage (line {}): contacts needed sub-steps: {} in all for {} steps{}, the smallest "
                       "{:.3g} s",
                       stage.line, r.explicit_substeps, r.steps,
                       r.base_substeps > 1 ? fmt::format(" of {} sub-steps each", r.base_substeps) : "",
                       r.min_explicit_substep));
    if (r.scheme == "explicit" && r.subcycled_steps > 0)
      info(fmt::format("dynamic stage (line {}): subcycled: {} of {} steps took their fine sub-steps on the light "
                       "pieces' dofs alone (at most {} dofs, {} elements), {} of them ended early where a link failed "
                       "(model.solve subcycle = false: one step for all)",
                       stage.line, r.subcycled_steps, r.coarse_steps, r.max_fine_dofs, r.max_active_elements,
                       r.subcycle_early_ends));
    if (r.scheme == "explicit" && r.subcycle_undamped > 0)
      info(fmt::format("dynamic stage (line {}): {} steps were taken as one step for all where the fine region held "
                       "undamped elements (subcycling is weakly unstable without damping; fracture_damping damps the "
                       "PNMM elements, docs/deck.md \"Subcycling\")",
                       stage.line, r.subcycle_undamped));
    if (r.scheme == "explicit") {
      const auto& e = r.budget;
      // The error in % of the largest energy the budget moves (the work against an
      // initial stress can be the only source: start and external work both zero).
      const double scale = std::max({std::abs(e.start) + std::abs(e.external), std::abs(e.kinetic),
                                     std::abs(e.internal), std::abs(e.contact) + std::abs(e.fixity),
                                     e.friction + e.contact_dashpots + e.damping + e.radiated + e.fracture, 1e-300});
      info(fmt::format("dynamic stage (line {}): energy (J): start {:.6g} + external work {:.6g} = kinetic {:.6g} + "
                       "internal {:.6g} + contact springs {:.6g} + fixity springs {:.6g} + friction {:.6g} + contact "
                       "dashpots {:.6g} + damping {:.6g} + radiated through viscous boundaries {:.6g}{} + closing "
                       "error {:.3g} ({:.2g} % of the largest term)",
                       stage.line, e.start, e.external, e.kinetic, e.internal, e.contact, e.fixity, e.friction,
                       e.contact_dashpots, e.damping, e.radiated,
                       e.fracture > 0 ? fmt::format(" + fracture work {:.6g}", e.fracture) : std::string(),
                       e.closing, 100 * e.closing / scale));
    }
    if (r.scheme == "explicit" && r.scaled_dofs > 0)
      info(fmt::format("dynamic stage (line {}): mass scaling added {:.3g} % of the mass on {} dofs of small covers",
                       stage.line, 100 * r.added_mass, r.scaled_dofs));
    if (r.step_cuts > 0)
      info(fmt::format("dynamic stage (line {}): {} times a step was halved because its contact states did not "
                       "settle; {} sub-steps in all, the smallest {:.3g} s (contact.params max_step_halvings)",
                       stage.line, r.step_cuts, r.substeps, r.min_substep));
    Json st = Json::object();
    st.set("kind", "dynamic")
        .set("line", stage.line)
        .set("scheme", r.scheme)
        .set("mass", r.mass)
        .set("steps", r.steps)
        .set("dt", r.dt)
        .set("time", r.time)
        .set("damping", Json::object().set("alpha", stage.damping_alpha).set("beta", stage.damping_beta));
    if (r.scheme == "newmark") st.set("beta", stage.beta).set("gamma", stage.gamma);
    if (r.scheme == "explicit")
      st.set("critical_dt", r.critical_dt)
          .set("dt_auto", r.dt_auto)
          .set("explicit_substeps", r.explicit_substeps)
          .set("base_substeps", r.base_substeps)
          .set("min_explicit_substep", r.min_explicit_substep)
          .set("added_mass_fraction", r.added_mass)
          .set("mass_scaled_dofs", r.scaled_dofs)
          .set("capped_contact_points", r.capped_contacts)
          .set("subcycling", Json::object()
                                 .set("enabled", stage.subcycle)
                                 .set("subcycled_steps", r.subcycled_steps)
                                 .set("steps", r.coarse_steps)
                                 .set("early_ends", r.subcycle_early_ends)
                                 .set("undamped_steps", r.subcycle_undamped)
                                 .set("max_fine_dofs", r.max_fine_dofs)
                                 .set("max_active_elements", r.max_active_elements))
          .set("fracture_damping", Json::object()
                                       .set("ratio", r.fracture_damping_beta > 0 ? stage.fracture_damping : 0.0)
                                       .set("beta_s", r.fracture_damping_beta)
                                       .set("trigger", stage.fracture_damping_trigger)
                                       .set("damped_elements", r.damped_elements))
          .set("energy_budget", Json::object()
                                    .set("start", r.budget.start)
                                    .set("external_work", r.budget.external)
                                    .set("kinetic", r.budget.kinetic)
                                    .set("internal", r.budget.internal)
                                    .set("contact_springs", r.budget.contact)
                                    .set("fixity_springs", r.budget.fixity)
                                    .set("friction", r.budget.friction)
                                    .set("contact_dashpots", r.budget.contact_dashpots)
                                    .set("damping", r.budget.damping)
                                    .set("radiated", r.budget.radiated)
                                    .set("fracture_work", r.budget.fracture)
                                    .set("closing_error", r.budget.closing));
    st.set("factorizations", r.factorizations)
        .set("factor_reused", r.factor_reused)
        .set("solves", r.solves)
        .set("initial_acceleration", r.initial_acceleration)
        .set("max_open_close", r.max_open_close)
        .set("total_open_close", r.total_open_close)
        .set("step_cuts", r.step_cuts)
        .set("substeps", r.substeps)
        .set("min_substep", r.min_substep)
        .set("energy_start", r.energy_start)
        .set("energy_end", r.energy_end)
        .set("timings_s", Json::object()
                              .set("rhs", r.rhs_s)
                              .set("solve", r.solve_s)
                              .set("update", r.update_s)
                              .set("output", r.observe_s)
                              .set("total", r.wall_s));
    push_stage(st);
    int nf = 0, ns = 0;
    counted(nf, ns);
    table_line(index, stage, "dynamic", scheme, r.steps, r.dt, sim.model->time, seconds_since(t_stage), nf, ns);
    after_stage();
  }
  history.commit();
  info(fmt::format("{:>5} {:>5}  {:<8} {:<20} {:>8} {:>10} {:>11} {:>9} {:>7} {:>8}", "stage", "line", "kind",
                   "scheme", "steps", "dt_s", "t_end_s", "wall_s", "factor", "solves"));
  for (const auto& l : table) info(l);

  const auto& s = sim.stepper->solver_stats();
  Json fragments_json = Json::object();
  if (!sim.model->pnmm.empty()) {
    coupling::refresh_blocks(*sim.model);
    const auto& z = sim.model->pnmm;
    info(fmt::format("PNMM: {} particles, {} links, broken {} in tension and {} in shear; {} elements and {} covers "
                     "split; {} blocks{}",
                     z.particles.size(), z.links.size(), z.n_broken(pnmm::LinkState::Tension),
                     z.n_broken(pnmm::LinkState::Shear), z.splits_elements, z.splits_covers, z.n_blocks,
                     z.crack_reached_zone_boundary ? "; a crack reached the PNMM zone boundary (it stops there)" : ""));
    if (z.adaptive.converted > 0 || z.adaptive.any_waiting())
      info(fmt::format("zone.adaptive: {} elements became PNMM in {} events (first at t = {:.4g} s), {} particles and {} "
                       "links added; {} elements still wait",
                       z.adaptive.converted, z.adaptive.events, z.adaptive.first_time, z.adaptive.particles_added,
                       z.adaptive.links_added, z.adaptive.waiting.size()));
    const coupling::FragmentSummary fs = coupling::summarize(coupling::fragments(*sim.model), scene.fragments.ejection_speed,
                                                            coupling::surface_centre(*sim.model));
    info(fmt::format("fragments: {} separated from the rock mass, {:.4g} kg, kinetic energy {:.4g} J; ejected (faster "
                     "than {} m/s): {}, {:.4g} kg, fastest {:.4g} m/s, mean {:.4g} m/s, kinetic energy {:.4g} J",
                     fs.count, fs.mass, fs.kinetic_energy, scene.fragments.ejection_speed, fs.ejected, fs.ejected_mass,
                     fs.max_speed, fs.mean_speed, fs.ejected_kinetic_energy));
    fragments_json = Json::object()
                         .set("count", fs.count)
                         .set("mass_kg", fs.mass)
                         .set("kinetic_energy_j", fs.kinetic_energy)
                         .set("ejection_speed_m_s", scene.fragments.ejection_speed)
                         .set("ejected", Json::object()
                                             .set("count", fs.ejected)
                                             .set("mass_kg", fs.ejected_mass)
                                             .set("max_speed_m_s", fs.max_speed)
                                             .set("mean_speed_m_s", fs.mean_speed)
                                             .set("kinetic_energy_j", fs.ejected_kinetic_energy));
    const std::vector<double> depth = coupling::failure_depth(*sim.model, scene.fragments.sectors);
    if (!depth.empty()) {
      Json sectors = Json::array();
      std::string listed;
      for (double d : depth) sectors.push(d), listed += fmt::format(" {:.3g}", d);
      fragments_json.set("failure_depth_m", Json::object()
                                                .set("surface", scene.fragments.surface)
                                                .set("max", *std::max_element(depth.begin(), depth.end()))
                                                .set("sectors", sectors));
      info(fmt::format("failure depth from '{}' (m) in {} sectors counter-clockwise from +x:{}", scene.fragments.surface,
                       depth.size(), listed));
    }
    write_file_atomic(summary.out_dir / "fragments.csv", fragments_csv);
  }
  vtk.flush();  // every frame written and listed (a writer's error surfaces here)
  summary.total_s = seconds_since(t_start);
  Json summary_json = Json::object();
  summary_json.set("nmmkit_version", version())
      .set("deck", scene.deck_path)
      .set("title", scene.title)
      .set("plane", scene.plane == coupling::Plane::Strain ? "strain" : "stress")
      .set("counts", counts_json(*sim.model).set("fracture_events", sim.stepper->fracture_events())
                                        .set("unsettled_contact_steps", sim.stepper->unsettled_contact_steps()))
      .set("timings_s", Json::object()
                            .set("deck", deck_s)
                            .set("validate", t.validate)
                            .set("mesh", t.mesh)
                            .set("cut", t.cut)
                            .set("cover_space", t.cover_space)
                            .set("conditions", t.setup)
                            .set("assemble", sim.stepper->assemble_seconds())
                            .set("analyse", s.analyse_s)
                            .set("factorize", s.factorize_s)
                            .set("solve", s.solve_s + sim.stepper->boundary_solver_stats().solve_s)
                            .set("stress", stress_s)
                            .set("step_rhs", step_rhs_s)
                            .set("step_solve", step_solve_s)
                            .set("step_update", step_update_s)
                            .set("output", output_s)
                            .set("total", summary.total_s))
      .set("solver", Json::object()
                         .set("kind", "cholmod")
                         .set("analyses", s.analyses)
                         .set("factorizations", s.factorizations)
                         .set("solves", s.solves)
                         .set("explicit_system", Json::object()
                                                     .set("analyses", sim.stepper->boundary_solver_stats().analyses)
                                                     .set("factorizations",
                                                          sim.stepper->boundary_solver_stats().factorizations)
                                                     .set("solves", sim.stepper->boundary_solver_stats().solves)))
      .set("penalty_factor", scene.penalty_factor)
      .set("fragments", fragments_json)
      .set("adaptive", adaptive_json(sim.model->pnmm.adaptive))
      .set("stages", stages)
      .set("stopped", stopped)
      .set("checkpoint", summary.checkpoint.empty() ? Json() : Json(summary.checkpoint.string()))
      .set("restarted_from", restart ? Json::object()
                                           .set("file", options.restart.string())
                                           .set("time", restart->time())
                                           .set("stage", restart->driver().stage + 1)
                                           .set("in_stage", restart->driver().in_stage)
                                     : Json())
      .set("deck_text", scene.deck_text);
  write_file_atomic(summary.out_dir / "summary.json", summary_json.dump());
  info(fmt::format("wrote {} (history.csv, vtk/{}.pvd, {}summary.json) in {:.3f} s total", summary.out_dir.string(),
                   scene.deck_name, sim.model->pnmm.empty() ? "" : "fragments.csv, ", summary.total_s));
  return summary;
}

}  // namespace nmmkit::io
