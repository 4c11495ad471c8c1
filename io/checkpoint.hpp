#pragma once
// Checkpoints (output.checkpoint, nmmkit run --restart FILE): a file from which a run
// continues with the very same bits as if it had never stopped.
//
// What it holds, in order (common/archive.hpp, binary, this build's layout):
//   the header   magic, format version, the nmmkit version and a fingerprint of the data
//                layout that wrote it, the deck's text and its -D values;
//   the driver   where the run stood (the stage, and whether inside it), the outputs so
//                far (history rows, the VTK files listed, fragments rows, the summary's
//                stage entries) and the timers;
//   the state    the model's (coupling/model_state.hpp: topology events, then the state
//                vectors) and the stepper's (Stepper::save_state).
// A restart builds the model from the same deck, makes the excavations and topology
// events again, and overwrites the state with the stored bits. A checkpoint of another
// format version, layout, deck or -D values is refused with the reason.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "coupling/excavation.hpp"
#include "io/vtk_series.hpp"

namespace nmmkit::io {

/// Bump when anything written changes; a file of another version is refused.
constexpr std::uint32_t kCheckpointFormat = 7;

/// Where the run stood and what it had written.
struct DriverState {
  int stage = 0;          // index into Scene::stages: the stage under way, or the next one
  bool in_stage = false;  // inside stage `stage` (a dynamic stage's step loop continues)
  std::filesystem::path out_dir;  // the run's output folder (its VTK files)
  std::string history_rows;       // history.csv after its header
  std::uint64_t history_row_count = 0;
  std::vector<VtkSeries::DataSet> vtk;
  std::string fragments_csv;
  std::vector<std::string> stage_json;  // summary.json "stages" entries so far (JSON text)
  std::vector<std::string> table;       // the log's final table lines so far
  bool vtk_written = false;
  double vtk_next = 0;  // the stage under way: model time of its next VTK frame (s)
  double stress_s = 0, step_rhs_s = 0, step_solve_s = 0, step_update_s = 0, output_s = 0;
  double next_checkpoint = 0;  // model time of the next periodic checkpoint (s)
  std::int64_t sequence = 0;   // checkpoints written by the run so far, this one included
};

/// Writes the checkpoint atomically (io/atomic_file.hpp): a run stopped while writing
/// leaves the previous one.
void write_checkpoint(const std::filesystem::path& path, const std::string& deck_text,
                      const std::map<std::string, std::string>& params, const DriverState& driver,
                      const coupling::Simulation& sim);

/// A checkpoint read back: header and driver parsed, the state kept for restore().
class Checkpoint {
 public:
  /// Throws std::runtime_error naming the file when it cannot be read, is not a
  /// checkpoint, or was written by another format version or data layout.
  static Checkpoint read(const std::filesystem::path& path);

  const std::string& nmmkit_version() const { return version_; }
  const std::string& deck_text() const { return deck_text_; }
  const std::map<std::string, std::string>& params() const { return params_; }
  const DriverState& driver() const { return driver_; }
  double time() const { return time_; }

  /// The state into sim, whose model and stepper the deck built for the span that holds
  /// driver().stage (the excavations before it made again). Throws std::runtime_error
  /// when the state does not fit.
  void restore(coupling::Simulation& sim) const;

 private:
  std::filesystem::path path_;
  std::string bytes_;
  size_t state_at_ = 0;  // where the state starts in bytes_
  std::string version_, deck_text_;
  std::map<std::string, std::string> params_;
  DriverState driver_;
  double time_ = 0;
};

}  // namespace nmmkit::io
