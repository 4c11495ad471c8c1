// nmmkit: the command line. Parses arguments, sets up logging, runs the driver, and
// turns every error into a message and a non-zero exit status.
#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <csignal>
#include <exception>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "io/deck.hpp"
#include "io/run.hpp"

namespace {

constexpr int exit_input_error = 1;  // bad deck, bad model, bad parameters
constexpr int exit_run_error = 2;    // the solve itself failed

std::map<std::string, std::string> parse_params(const std::vector<std::string>& defs) {
  std::map<std::string, std::string> params;
  for (const auto& d : defs) {
    const auto eq = d.find('=');
    if (eq == std::string::npos || eq == 0)
      // A bad deck parameter is an input error (exit 1), not a CLI11 usage error (105).
      throw nmmkit::io::DeckError("-D: expected key=value, got '" + d + "'");
    params[d.substr(0, eq)] = d.substr(eq + 1);
  }
  return params;
}

/// Log lines carry the seconds since the program started, so phase timings read off.
nmmkit::Logger make_logger(std::shared_ptr<spdlog::logger> logger) {
  const auto start = std::chrono::steady_clock::now();
  return [logger, start](nmmkit::LogLevel level, const std::string& message) {
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    switch (level) {
      case nmmkit::LogLevel::Debug: logger->debug("[{:8.3f} s] {}", t, message); break;
      case nmmkit::LogLevel::Info: logger->info("[{:8.3f} s] {}", t, message); break;
      case nmmkit::LogLevel::Warn: logger->warn("[{:8.3f} s] {}", t, message); break;
    }
  };
}

/// A fracture event remakes the big work arrays of a run (the system's pattern and
/// values, the dof vectors); glibc maps each large one fresh from the kernel and unmaps it
/// when freed, so every event touched new pages again: 1.07 million page faults and a
/// quarter of the time of a tunnel burst (examples/tunnel_rockburst to 2.5 ms: 61.8 s,
/// 47.4 s with this, the same bits). Freed memory now stays in the heap for the next
/// event; the resident size stays at its peak, which it reaches anyway.
void keep_freed_memory() {
#ifdef __GLIBC__
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
}

}  // namespace

/// SIGINT / SIGTERM: the first asks the run to stop at the end of its step and write its
/// outputs (io::request_stop); a second one ends the program at once.
static volatile std::sig_atomic_t stop_signal = 0;
extern "C" void on_stop_signal(int sig) {
  if (stop_signal != 0) {
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return;
  }
  stop_signal = sig;
  nmmkit::io::request_stop();
}

int main(int argc, char** argv) {
  keep_freed_memory();
  CLI::App app{"nmmkit: coupled NMM / particle NMM for dynamic rock fracturing"};
  app.set_version_flag("--version", std::string("nmmkit ") + nmmkit::io::version());
  app.require_subcommand(1);

  nmmkit::io::RunOptions options;
  std::vector<std::string> defines;
  bool verbose = false;

  auto* run = app.add_subcommand("run", "run a deck and write its outputs");
  run->add_option("deck", options.deck_path, "the Lua deck")->required()->check(CLI::ExistingFile);
  run->add_option("--out", options.out_dir, "output folder (default out/<deck name>)");
  run->add_option("-D", defines, "deck parameter key=value, read in the deck as param.key");
  run->add_flag("-v,--verbose", verbose, "debug log lines");
  run->add_option("--threads", options.threads, "threads of the step loops (default: all cores; the results are the same)")
      ->check(CLI::PositiveNumber);
  run->add_option("--restart", options.restart,
                  "continue from a checkpoint (output.checkpoint, or the one a Ctrl-C stop writes) with the same deck")
      ->check(CLI::ExistingFile);

  auto* check = app.add_subcommand("check", "read the deck and build the model; solve nothing");
  check->add_option("deck", options.deck_path, "the Lua deck")->required()->check(CLI::ExistingFile);
  check->add_option("-D", defines, "deck parameter key=value");

  CLI11_PARSE(app, argc, argv);

  auto logger = spdlog::stdout_color_mt("nmmkit");
  logger->set_pattern("%^%-5l%$ %v");
  logger->set_level(verbose ? spdlog::level::debug : spdlog::level::info);

  try {
    options.params = parse_params(defines);
    options.check_only = check->parsed();
    std::signal(SIGINT, on_stop_signal);
    std::signal(SIGTERM, on_stop_signal);
    const auto summary = nmmkit::io::run(options, make_logger(logger));
    if (options.check_only)
      std::cout << "ok: " << summary.n_covers << " covers, " << summary.n_elements << " elements, "
                << summary.n_dofs << " dofs\n";
    if (summary.stopped) return 128 + static_cast<int>(stop_signal);  // as the shell reports a signal
    return 0;
  } catch (const nmmkit::io::DeckError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return exit_input_error;
  } catch (const CLI::Error& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return exit_run_error;
  }
}
