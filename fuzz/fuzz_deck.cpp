// fuzz_deck: libFuzzer over the deck reader and the model build (fuzz/README.md).
//
// Each input is a deck: written to a file of this process, read by io::load_deck with a
// Lua instruction and memory limit, and, when it loads and its model is small enough,
// built and run as io::run would (the stage checks, then the stages in order up to the
// first dynamic one, of which only a few steps).
//
// Accepted outcomes, what the app (app/main.cpp, io/run.cpp) reports as a message:
//   * io::DeckError anywhere (a bad deck, or a Lua function of the deck failing later);
//   * InputError from the model build, the stage checks and excavations (run turns it
//     into "deck.lua:<line>: ...");
//   * std::runtime_error from preparing and running a stage (a rigid-body mode, a
//     diverging solution: run reports "error: deck.lua:<line>: model.solve: ...").
// Anything else is a finding: a crash or sanitizer report, any other exception (the
// harness prints it and aborts: std::invalid_argument, std::logic_error,
// std::out_of_range, std::bad_alloc... are internal checks a deck must never reach), or
// an input running past libFuzzer's -timeout.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <memory>
#include <string>
#include <typeinfo>

#include "common/input_error.hpp"
#include "common/parallel.hpp"
#include "coupling/excavation.hpp"
#include "coupling/model.hpp"
#include "coupling/model_size.hpp"
#include "coupling/stepper.hpp"
#include "io/deck.hpp"

namespace {

using namespace nmmkit;

// Limits of one input (fuzz/README.md).
constexpr long long kMaxLuaInstructions = 20'000'000;
constexpr std::size_t kMaxLuaMemory = 256u << 20;  // bytes
constexpr double kMaxElements = 20'000;            // estimated cover-mesh triangles
constexpr double kMaxParticles = 20'000;           // estimated PNMM particles
constexpr long kDynamicSteps = 3;                  // steps of the first dynamic stage
constexpr int kMaxStages = 4;                      // stages run at most

std::string g_path;      // this process's deck file
bool g_verbose = false;  // FUZZ_DECK_VERBOSE set: say what each input did (triage)

void note(const std::string& what) {
  if (g_verbose) std::fprintf(stderr, "fuzz_deck: %s\n", what.c_str());
}

struct StopStage {};  // thrown by the step observer after kDynamicSteps

// Whether the model is small enough to build here. Throws what the build would throw for
// a size field it cannot make (InputError).
bool small_enough(const coupling::Scene& scene) {
  if (!(scene.cover.size > 0)) return true;  // the build refuses it
  const coupling::ModelSizeEstimate e =
      coupling::estimate_model_size(scene, std::max(kMaxElements, kMaxParticles));
  note("estimated elements: " + std::to_string(e.triangles) + ", particles: " + std::to_string(e.particles));
  return e.triangles <= kMaxElements && e.particles <= kMaxParticles;
}

[[noreturn]] void finding(const char* phase, const std::exception* e) {
  std::fprintf(stderr, "fuzz_deck: %s threw %s: %s\n", phase, e ? typeid(*e).name() : "a non-std exception",
               e ? e->what() : "");
  std::abort();
}

// The stages as io::run runs them, up to the first dynamic one (a few steps of it).
void run_stages(const coupling::Scene& scene, const Logger& log) {
  coupling::Simulation sim;
  sim.deck = &scene;
  try {
    sim.model = coupling::build_model(scene, log, coupling::ModelSpan{0, coupling::next_excavation(scene, -1)});
    note("built: " + std::to_string(sim.model->n_elements()) + " elements, " +
         std::to_string(sim.model->pnmm.particles.size()) + " particles");
  } catch (const InputError& e) {
    note(std::string("build: InputError: ") + e.what());
    return;
  } catch (const io::DeckError& e) {
    note(std::string("build: DeckError: ") + e.what());
    return;
  } catch (const std::exception& e) {
    finding("build_model", &e);
  }

  const int n_stages = static_cast<int>(scene.stages.size());
  auto check_span = [&](int from) {  // io::run's check_span
    const int until = std::min(n_stages, coupling::next_excavation(scene, from - 1));
    for (int i = from; i < until; ++i) sim.stepper->check_stage(scene.stages[i]);
    for (int i = from; i < until; ++i)
      if (scene.stages[i].kind != coupling::Stage::Kind::ResetDisplacement) {
        sim.stepper->prepare_stage(scene.stages[i]);
        break;
      }
    for (int i = from; i < until; ++i)
      if (scene.stages[i].kind == coupling::Stage::Kind::Static) {
        sim.stepper->prepare();
        break;
      }
  };
  try {
    sim.stepper = std::make_unique<coupling::Stepper>(*sim.model, log);
    check_span(0);
    for (int i = 0; i < std::min(n_stages, kMaxStages); ++i) {
      const auto& stage = scene.stages[i];
      sim.stepper->enter_stage(i);
      switch (stage.kind) {
        case coupling::Stage::Kind::ResetDisplacement:
          sim.stepper->reset_displacement();
          break;
        case coupling::Stage::Kind::Excavate:
          coupling::excavate(sim, i, log);
          check_span(i + 1);
          break;
        case coupling::Stage::Kind::Static:
          sim.stepper->static_stage();
          break;
        case coupling::Stage::Kind::Dynamic:
          try {
            sim.stepper->dynamic_stage(stage, [](const coupling::StepInfo& s) {
              if (s.step >= kDynamicSteps) throw StopStage{};
            });
          } catch (const StopStage&) {
          }
          note("stopped after the first steps of stage " + std::to_string(i + 1));
          return;
      }
      note("ran stage " + std::to_string(i + 1));
    }
  } catch (const std::runtime_error& e) {
    // InputError, DeckError, and the solver's and the divergence guard's runtime errors.
    note(std::string("stages: ") + typeid(e).name() + ": " + e.what());
  } catch (const std::exception& e) {
    finding("a stage", &e);
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  set_threads(1);  // one worker, one core
  g_verbose = std::getenv("FUZZ_DECK_VERBOSE") != nullptr;
  g_path = "/tmp/fuzz_deck-" + std::to_string(getpid()) + ".lua";
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  {
    std::ofstream out(g_path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out) {
      std::fprintf(stderr, "fuzz_deck: cannot write %s\n", g_path.c_str());
      std::abort();
    }
  }
  const Logger log = [](LogLevel, const std::string&) {};  // formatted, then dropped
  io::DeckLimits limits;
  limits.max_instructions = kMaxLuaInstructions;
  limits.max_memory = kMaxLuaMemory;
  coupling::Scene scene;
  try {
    scene = io::load_deck(g_path, {}, log, limits);
  } catch (const io::DeckError& e) {
    note(std::string("load_deck: ") + e.what());
    return 0;
  } catch (const std::exception& e) {
    finding("load_deck", &e);
  }

  try {
    if (!small_enough(scene)) {
      note("skipped: too large to build here");
      return 0;
    }
  } catch (const InputError&) {
    return 0;  // build_model throws the same
  } catch (const io::DeckError&) {
    return 0;  // a range.fn of the deck failed
  } catch (const std::exception&) {
    // Left to the build, which either throws it too (a finding) or does not.
  }
  run_stages(scene, log);
  return 0;
}
