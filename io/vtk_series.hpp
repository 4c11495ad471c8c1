#pragma once
// The VTK output of a run: one ParaView collection (<name>.pvd) listing, per output
// step, the files of that step: the elements (<name>_elements_<k>.vtu, polygons, part 0),
// the particles (<name>_particles_<k>.vtp, triangles, part 1) and the cracks
// (<name>_cracks_<k>.vtp, lines, part 2), each part optional.
//
// Every file is written to a temporary name and renamed, and the .pvd is rewritten
// atomically after each file, so a run stopped at any moment leaves a series ParaView
// can open: every listed file is complete. No VTK type appears in this header.
//
// With set_async(true) (nmmkit run) the files are made and written by a worker thread,
// one after the other in the order of the write() calls, while the caller steps on: a
// frame's VTK arrays, their zlib compression and the disk cost the step loop nothing but
// the frame's copy (the 975 000-particle tunnel spent 35 of its 120 s there). The .pvd
// lists a file only once it is complete, as without; flush() waits for the written ones
// and rethrows a writer's error.
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <filesystem>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "io/frame.hpp"

namespace nmmkit::io {

class VtkSeries {
 public:
  /// What one file of a step holds; its value is the `part` attribute in the .pvd,
  /// which is how ParaView tells several files of one time step apart.
  enum class Part : int { elements = 0, particles = 1, cracks = 2 };

  /// Creates vtk_dir if needed. Nothing is written before the first write(); that one
  /// replaces a <name>.pvd left by an earlier run.
  VtkSeries(std::filesystem::path vtk_dir, std::string name);
  /// Waits for the files queued (their errors are dropped: call flush() first to see them).
  ~VtkSeries();
  VtkSeries(const VtkSeries&) = delete;
  VtkSeries& operator=(const VtkSeries&) = delete;

  /// Writes from a worker thread from now on (see above); off: each write() returns once
  /// its file is written and listed.
  void set_async(bool on);
  /// Returns once every queued file is written and listed; throws the first error a
  /// queued write met (std::runtime_error), once.
  void flush();

  /// Writes <vtk_dir>/<name>_elements_<k>.vtu (unstructured grid of polygons, binary
  /// appended, zlib) and rewrites <name>.pvd to list it at `time`. k is the step index:
  /// a write at the time of the last step that has no elements yet joins that step
  /// (so particles or cracks written first at the same time share it), any other starts
  /// a new one.
  /// Throws std::invalid_argument if the frame's arrays disagree in size,
  /// std::runtime_error if a file cannot be written.
  ///
  /// Arrays: point data "displacement", "velocity" (3 components, z = 0); cell data
  /// "stress" (6 components XX YY ZZ XY YZ XZ, YZ = XZ = 0), Int32 "element_id",
  /// "block_id", "method", "cover_ids" (3 components); field data "TimeValue".
  void write(double time, ElementFrame frame);

  /// Writes <vtk_dir>/<name>_particles_<k>.vtp (poly data, one triangle of its own three
  /// points per particle, binary appended, zlib) and lists it in <name>.pvd as part 1 at
  /// `time`; k follows the same rule as for the elements, whichever part comes first.
  /// Throws std::invalid_argument (before writing anything) if points is not 3 per
  /// particle or an array disagrees in size, std::runtime_error if a file cannot be written.
  ///
  /// Arrays: point data "displacement", "velocity" (3 components, z = 0); cell data
  /// "stress" (6 components XX YY ZZ XY YZ XZ), Float64 "damage", "tensile_strength",
  /// "modulus", Int32 "particle_id", "element_id", "block_id", "material_id"; field data
  /// "TimeValue". A frame without particles gives a valid file without cells.
  void write(double time, ParticleFrame frame);

  /// Writes <vtk_dir>/<name>_cracks_<k>.vtp (poly data, one line of its own two points
  /// per crack segment) and lists it in <name>.pvd as part 2 at `time`, with the same
  /// step rule and exceptions as above.
  ///
  /// Arrays: point data "opening" (3 components, z = 0); cell data Int32 "mode", Float64
  /// "time", Int32 "link_id"; field data "TimeValue". A frame without cracks gives a
  /// valid file without cells.
  void write(double time, CrackFrame frame);

  const std::filesystem::path& pvd_path() const { return pvd_; }
  /// Number of time steps written or queued so far.
  std::size_t steps() const { return planned_.empty() ? 0 : planned_.back().step + 1; }

  struct DataSet {
    std::size_t step;
    double time;
    Part part;
    std::string file;  // relative to the .pvd's folder
  };
  /// Checkpoints: the files listed so far (after a flush()), and a series that continues
  /// such a list (the files must be in the folder; the .pvd listing them is written at
  /// once).
  const std::vector<DataSet>& datasets() {
    flush();
    return datasets_;
  }
  void continue_from(std::vector<DataSet> listed);

 private:
  /// Runs `task` (the file `planned`) now, or queues it for the worker (at most kQueued
  /// waiting).
  void submit(DataSet planned, std::function<void()> task);
  void work();

  std::size_t step_for(double time, Part part) const;
  std::string file_name(std::size_t step, Part part) const;
  /// Lists a completely written file and rewrites the .pvd.
  void record(std::size_t step, double time, Part part, std::string file);
  void write_pvd() const;

  std::filesystem::path dir_, pvd_;
  std::string name_;
  std::vector<DataSet> datasets_;  // written and listed (the worker's, when async)
  std::vector<DataSet> planned_;   // written or queued: the caller's, for step_for

  static constexpr std::size_t kQueued = 3;  // one frame's parts
  bool async_ = false, stop_ = false, busy_ = false;
  std::deque<std::function<void()>> queue_;
  std::exception_ptr error_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::thread worker_;
};

}  // namespace nmmkit::io
