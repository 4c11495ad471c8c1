#include "io/checkpoint.hpp"

#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "common/archive.hpp"
#include "coupling/model_state.hpp"
#include "io/atomic_file.hpp"
#include "io/run.hpp"

namespace nmmkit::io {
namespace {

constexpr const char* kMagic = "nmmkit checkpoint";

/// The sizes of the types stored as raw bytes: a build whose layout differs (another
/// compiler, another Id width) cannot read them.
std::uint64_t layout_fingerprint() {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the sizes
  for (std::uint64_t s : {sizeof(Id), sizeof(Vec2), sizeof(Eigen::Vector3d), sizeof(Eigen::Matrix3d),
                          sizeof(pnmm::ContactPoint), sizeof(pnmm::ContactState), sizeof(nmm::InterfaceState),
                          sizeof(nmm::ExplicitTotals), sizeof(coupling::StageReport::Energy), sizeof(pnmm::LinkState),
                          sizeof(coupling::Stage::Kind), sizeof(long), sizeof(VtkSeries::Part)}) {
    h ^= s;
    h *= 1099511628211ull;
  }
  return h;
}

/// FNV-1a over the file's bytes before the checksum: a copy cut short or altered is
/// refused before anything in it is trusted.
std::uint64_t checksum(std::string_view bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

void put_driver(ArchiveWriter& out, const DriverState& d) {
  out.section("driver");
  out.put(d.stage), out.put(d.in_stage), out.put(d.out_dir.string());
  out.put(d.history_rows), out.put(d.history_row_count);
  out.put(static_cast<std::uint64_t>(d.vtk.size()));
  for (const auto& v : d.vtk) out.put(static_cast<std::uint64_t>(v.step)), out.put(v.time), out.put(v.part), out.put(v.file);
  out.put(d.fragments_csv), out.put(d.stage_json), out.put(d.table);
  out.put(d.vtk_written), out.put(d.vtk_next);
  for (double x : {d.stress_s, d.step_rhs_s, d.step_solve_s, d.step_update_s, d.output_s}) out.put(x);
  out.put(d.next_checkpoint), out.put(d.sequence);
}

void get_driver(ArchiveReader& in, DriverState& d) {
  in.section("driver");
  in.get(d.stage), in.get(d.in_stage);
  d.out_dir = in.take<std::string>();
  in.get(d.history_rows), in.get(d.history_row_count);
  d.vtk.resize(in.take<std::uint64_t>());
  for (auto& v : d.vtk) v.step = in.take<std::uint64_t>(), in.get(v.time), in.get(v.part), in.get(v.file);
  in.get(d.fragments_csv), in.get(d.stage_json), in.get(d.table);
  in.get(d.vtk_written), in.get(d.vtk_next);
  for (double* x : {&d.stress_s, &d.step_rhs_s, &d.step_solve_s, &d.step_update_s, &d.output_s}) in.get(*x);
  in.get(d.next_checkpoint), in.get(d.sequence);
}

}  // namespace

void write_checkpoint(const std::filesystem::path& path, const std::string& deck_text,
                      const std::map<std::string, std::string>& params, const DriverState& driver,
                      const coupling::Simulation& sim) {
  ArchiveWriter out;
  out.put(std::string(kMagic));
  out.put(kCheckpointFormat);
  out.put(layout_fingerprint());
  out.put(std::string(version()));
  out.put(deck_text), out.put(params);
  out.put(sim.model->time);
  put_driver(out, driver);
  out.section("state");
  coupling::save_model_state(*sim.model, out);
  sim.stepper->save_state(out);
  out.section("end");
  out.put(checksum(out.bytes()));
  write_file_atomic(path, out.bytes());
}

Checkpoint Checkpoint::read(const std::filesystem::path& path) {
  Checkpoint c;
  c.path_ = path;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read the checkpoint " + path.string());
  c.bytes_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  const std::string where = path.string() + ": ";
  try {
    // The magic and the format first: a file of another format may differ from here on.
    const std::string_view all(c.bytes_);
    ArchiveReader head(all);
    std::string magic;
    try {
      head.get(magic);
    } catch (const std::runtime_error&) {
    }
    if (magic != kMagic) throw std::runtime_error("not an nmmkit checkpoint");
    const auto format = head.take<std::uint32_t>();
    if (format != kCheckpointFormat)
      throw std::runtime_error("checkpoint format " + std::to_string(format) + ", this nmmkit (" + version() +
                               ") reads format " + std::to_string(kCheckpointFormat) +
                               ": continue it with the nmmkit that wrote it, or run the deck again");
    std::uint64_t stored = 0;
    const bool fits = all.size() >= head.position() + sizeof stored;
    if (fits) std::memcpy(&stored, all.data() + all.size() - sizeof stored, sizeof stored);
    if (!fits || stored != checksum(all.substr(0, all.size() - sizeof stored)))
      throw std::runtime_error("checkpoint damaged: its checksum does not match its contents (cut short or "
                               "altered); use an earlier checkpoint");
    c.bytes_.resize(c.bytes_.size() - sizeof stored);
    ArchiveReader r(c.bytes_);
    r.take<std::string>(), r.take<std::uint32_t>();
    if (r.take<std::uint64_t>() != layout_fingerprint())
      throw std::runtime_error("written by a build with another data layout (compiler or platform): continue it "
                               "with the build that wrote it");
    r.get(c.version_);
    r.get(c.deck_text_), r.get(c.params_);
    r.get(c.time_);
    get_driver(r, c.driver_);
    r.section("state");
    c.state_at_ = r.position();
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(where + e.what());
  }
  return c;
}

void Checkpoint::restore(coupling::Simulation& sim) const {
  try {
    ArchiveReader r(std::string_view(bytes_).substr(state_at_));
    coupling::load_model_state(*sim.model, r);
    sim.stepper->load_state(r);
    r.section("end");
    if (!r.at_end()) throw std::runtime_error("checkpoint damaged: bytes after its end");
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path_.string() + ": " + e.what());
  }
}

}  // namespace nmmkit::io
