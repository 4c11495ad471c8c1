#include "io/vtk_series.hpp"

#include <fmt/format.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkCommand.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkTypeInt32Array.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <array>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <utility>

#include "io/atomic_file.hpp"

namespace nmmkit::io {

namespace fs = std::filesystem;

namespace {

const char* part_name(VtkSeries::Part part) {
  switch (part) {
    case VtkSeries::Part::elements: return "elements";
    case VtkSeries::Part::particles: return "particles";
    case VtkSeries::Part::cracks: return "cracks";
  }
  return "unknown";
}

void check_frame(const ElementFrame& f) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("ElementFrame: " + what); };
  const std::size_t np = f.points.size();
  const std::size_t nc = f.cell_offsets.empty() ? 0 : f.cell_offsets.size() - 1;
  if (f.displacement.size() != np || f.velocity.size() != np)
    fail(fmt::format("{} points but {} displacements and {} velocities", np,
                     f.displacement.size(), f.velocity.size()));
  if (f.cell_offsets.empty() ? np != 0
                             : f.cell_offsets.front() != 0 ||
                                   static_cast<std::size_t>(f.cell_offsets.back()) != np)
    fail(fmt::format("cell_offsets must run from 0 to the number of points ({})", np));
  for (std::size_t c = 0; c < nc; ++c)
    if (f.cell_offsets[c + 1] - f.cell_offsets[c] < 3)
      fail(fmt::format("cell {} has {} points, a polygon needs 3", c,
                       f.cell_offsets[c + 1] - f.cell_offsets[c]));
  if (f.stress.size() != nc || f.element_id.size() != nc || f.block_id.size() != nc ||
      f.method.size() != nc || f.cover_ids.size() != nc)
    fail(fmt::format("{} cells but per-cell arrays of sizes stress {}, element_id {}, "
                     "block_id {}, method {}, cover_ids {}",
                     nc, f.stress.size(), f.element_id.size(), f.block_id.size(),
                     f.method.size(), f.cover_ids.size()));
  if (!f.converted_at.empty() && f.converted_at.size() != nc)
    fail(fmt::format("{} cells but converted_at has {} values", nc, f.converted_at.size()));
}

void check_frame(const ParticleFrame& f) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("ParticleFrame: " + what); };
  const std::size_t np = f.points.size();
  if (np % 3 != 0)
    fail(fmt::format("{} points, not 3 per particle", np));
  const std::size_t nc = np / 3;
  if (f.displacement.size() != np || f.velocity.size() != np)
    fail(fmt::format("{} points but {} displacements and {} velocities", np,
                     f.displacement.size(), f.velocity.size()));
  if (f.stress.size() != nc || f.damage.size() != nc || f.tensile_strength.size() != nc ||
      f.modulus.size() != nc || f.particle_id.size() != nc || f.element_id.size() != nc ||
      f.block_id.size() != nc || f.material_id.size() != nc)
    fail(fmt::format("{} particles ({} points) but per-particle arrays of sizes stress {}, "
                     "damage {}, tensile_strength {}, modulus {}, particle_id {}, "
                     "element_id {}, block_id {}, material_id {}",
                     nc, np, f.stress.size(), f.damage.size(), f.tensile_strength.size(),
                     f.modulus.size(), f.particle_id.size(), f.element_id.size(),
                     f.block_id.size(), f.material_id.size()));
}

void check_frame(const CrackFrame& f) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("CrackFrame: " + what); };
  const std::size_t np = f.points.size();
  if (np % 2 != 0)
    fail(fmt::format("{} points, not 2 per crack segment", np));
  const std::size_t nc = np / 2;
  if (f.opening.size() != np)
    fail(fmt::format("{} points but {} openings", np, f.opening.size()));
  if (f.mode.size() != nc || f.time.size() != nc || f.link_id.size() != nc || f.softening.size() != nc)
    fail(fmt::format("{} segments ({} points) but per-segment arrays of sizes mode {}, "
                     "time {}, link_id {}, softening {}",
                     nc, np, f.mode.size(), f.time.size(), f.link_id.size(), f.softening.size()));
}

// In-plane points at z = 0, in double precision.
vtkNew<vtkPoints> plane_points(const std::vector<Vec2>& p) {
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(p.size()));
  for (std::size_t i = 0; i < p.size(); ++i)
    points->SetPoint(static_cast<vtkIdType>(i), p[i].x(), p[i].y(), 0.0);
  return points;
}

// Cells of `n` own points each: offsets 0, n, 2n, ..., connectivity 0, 1, 2, ...
vtkNew<vtkCellArray> fixed_size_cells(vtkIdType points, vtkIdType n) {
  const vtkIdType nc = points / n;
  vtkNew<vtkIdTypeArray> offsets, connectivity;
  offsets->SetNumberOfValues(nc + 1);
  for (vtkIdType c = 0; c <= nc; ++c) offsets->SetValue(c, c * n);
  connectivity->SetNumberOfValues(points);
  for (vtkIdType i = 0; i < points; ++i) connectivity->SetValue(i, i);
  vtkNew<vtkCellArray> cells;
  cells->SetData(offsets, connectivity);
  return cells;
}

vtkNew<vtkDoubleArray> scalars(const char* name, const std::vector<double>& v) {
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfValues(static_cast<vtkIdType>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) a->SetValue(static_cast<vtkIdType>(i), v[i]);
  return a;
}

// The time also inside each file, for when one file is opened without the .pvd.
void add_time_value(vtkDataObject& data, double time) {
  vtkNew<vtkDoubleArray> t;
  t->SetName("TimeValue");
  t->InsertNextValue(time);
  data.GetFieldData()->AddArray(t);
}

// 2D vectors as 3-component arrays: ParaView's Warp By Vector and glyphs expect 3.
vtkNew<vtkDoubleArray> vectors(const char* name, const std::vector<Vec2>& v) {
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfComponents(3);
  a->SetNumberOfTuples(static_cast<vtkIdType>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) {
    const double t[3] = {v[i].x(), v[i].y(), 0.0};
    a->SetTypedTuple(static_cast<vtkIdType>(i), t);
  }
  return a;
}

// Symmetric tensors in ParaView's 6-component order XX YY ZZ XY YZ XZ; a 2D model has
// no out-of-plane shear.
vtkNew<vtkDoubleArray> stresses(const std::vector<std::array<double, 4>>& s) {
  static const char* const names[6] = {"XX", "YY", "ZZ", "XY", "YZ", "XZ"};
  vtkNew<vtkDoubleArray> a;
  a->SetName("stress");
  a->SetNumberOfComponents(6);
  for (int k = 0; k < 6; ++k) a->SetComponentName(k, names[k]);
  a->SetNumberOfTuples(static_cast<vtkIdType>(s.size()));
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double t[6] = {s[i][0], s[i][1], s[i][2], s[i][3], 0.0, 0.0};
    a->SetTypedTuple(static_cast<vtkIdType>(i), t);
  }
  return a;
}

template <std::size_t N>
vtkNew<vtkTypeInt32Array> ids(const char* name, const std::vector<std::array<Id, N>>& v) {
  vtkNew<vtkTypeInt32Array> a;
  a->SetName(name);
  a->SetNumberOfComponents(static_cast<int>(N));
  a->SetNumberOfTuples(static_cast<vtkIdType>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i)
    a->SetTypedTuple(static_cast<vtkIdType>(i), v[i].data());
  return a;
}

vtkNew<vtkTypeInt32Array> ids(const char* name, const std::vector<Id>& v) {
  vtkNew<vtkTypeInt32Array> a;
  a->SetName(name);
  a->SetNumberOfValues(static_cast<vtkIdType>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) a->SetValue(static_cast<vtkIdType>(i), v[i]);
  return a;
}

vtkNew<vtkUnstructuredGrid> element_grid(double time, const ElementFrame& f) {
  const auto np = static_cast<vtkIdType>(f.points.size());
  const auto nc = static_cast<vtkIdType>(f.cell_offsets.empty() ? 0 : f.cell_offsets.size() - 1);

  vtkNew<vtkPoints> points = plane_points(f.points);

  // Points are not shared between cells, so the connectivity is simply 0, 1, 2, ...
  vtkNew<vtkIdTypeArray> offsets, connectivity;
  offsets->SetNumberOfValues(nc + 1);
  offsets->SetValue(0, 0);
  for (vtkIdType c = 1; c <= nc; ++c) offsets->SetValue(c, f.cell_offsets[static_cast<std::size_t>(c)]);
  connectivity->SetNumberOfValues(np);
  for (vtkIdType i = 0; i < np; ++i) connectivity->SetValue(i, i);
  vtkNew<vtkCellArray> cells;
  cells->SetData(offsets, connectivity);

  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(points);
  grid->SetCells(VTK_POLYGON, cells);

  grid->GetPointData()->AddArray(vectors("displacement", f.displacement));
  grid->GetPointData()->AddArray(vectors("velocity", f.velocity));
  vtkCellData* cd = grid->GetCellData();
  cd->AddArray(stresses(f.stress));
  cd->AddArray(ids("element_id", f.element_id));
  cd->AddArray(ids("block_id", f.block_id));
  cd->AddArray(ids("method", f.method));
  cd->AddArray(ids("cover_ids", f.cover_ids));
  if (!f.converted_at.empty()) cd->AddArray(scalars("converted_at", f.converted_at));

  add_time_value(*grid, time);
  return grid;
}

vtkNew<vtkPolyData> particle_polys(double time, const ParticleFrame& f) {
  const auto np = static_cast<vtkIdType>(f.points.size());
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(plane_points(f.points));
  poly->SetPolys(fixed_size_cells(np, 3));

  poly->GetPointData()->AddArray(vectors("displacement", f.displacement));
  poly->GetPointData()->AddArray(vectors("velocity", f.velocity));
  vtkCellData* cd = poly->GetCellData();
  cd->AddArray(stresses(f.stress));
  cd->AddArray(scalars("damage", f.damage));
  cd->AddArray(scalars("tensile_strength", f.tensile_strength));
  cd->AddArray(scalars("modulus", f.modulus));
  cd->AddArray(ids("particle_id", f.particle_id));
  cd->AddArray(ids("element_id", f.element_id));
  cd->AddArray(ids("block_id", f.block_id));
  cd->AddArray(ids("material_id", f.material_id));
  add_time_value(*poly, time);
  return poly;
}

vtkNew<vtkPolyData> crack_lines(double time, const CrackFrame& f) {
  const auto np = static_cast<vtkIdType>(f.points.size());
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(plane_points(f.points));
  poly->SetLines(fixed_size_cells(np, 2));

  poly->GetPointData()->AddArray(vectors("opening", f.opening));
  vtkCellData* cd = poly->GetCellData();
  cd->AddArray(ids("mode", f.mode));
  cd->AddArray(scalars("time", f.time));
  cd->AddArray(ids("link_id", f.link_id));
  cd->AddArray(scalars("softening", f.softening));
  add_time_value(*poly, time);
  return poly;
}

// Keeps VTK's error text for our exception instead of letting VTK print it: an observed
// ErrorEvent is not shown by vtkOutputWindow, and library code does not print.
class ErrorCatcher : public vtkCommand {
 public:
  static ErrorCatcher* New() { return new ErrorCatcher; }
  void Execute(vtkObject*, unsigned long, void* data) override {
    if (data != nullptr) message = static_cast<const char*>(data);
  }
  std::string message;
};

// Writes `data` with a VTK XML writer of type Writer (.vtu or .vtp) to a temporary
// beside `path`, then renames it into place.
template <class Writer, class Data>
void write_xml(const fs::path& path, const vtkNew<Data>& data) {
  const fs::path temp = temp_path_for(path);
  vtkNew<ErrorCatcher> errors;
  vtkNew<Writer> writer;
  writer->AddObserver(vtkCommand::ErrorEvent, errors);
  writer->SetInputData(data);
  writer->SetFileName(temp.c_str());
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();   // raw bytes: base64 would add a third to the size
  writer->SetCompressorTypeToZLib();
  // Level 1 of 9: the default 5 took 18 % of the default tunnel's run (nine frames of
  // 130 000 elements) for files about a tenth smaller.
  writer->SetCompressionLevel(1);
  writer->SetHeaderTypeToUInt64();   // arrays beyond 4 GiB stay addressable
  if (writer->Write() != 1) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    throw std::runtime_error(fmt::format("cannot write '{}': {}", path.string(),
                                         errors->message.empty() ? "VTK writer failed"
                                                                 : errors->message));
  }
  std::error_code ec;
  fs::rename(temp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    throw std::runtime_error(fmt::format("cannot rename '{}' to '{}': {}", temp.string(),
                                         path.string(), ec.message()));
  }
}

std::string xml_attribute(std::string_view s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace

VtkSeries::VtkSeries(fs::path vtk_dir, std::string name)
    : dir_(std::move(vtk_dir)), name_(std::move(name)) {
  if (name_.empty() || name_.find('/') != std::string::npos)
    throw std::invalid_argument("VtkSeries: name must be a plain file name, got '" + name_ + "'");
  fs::create_directories(dir_);
  pvd_ = dir_ / (name_ + ".pvd");
}

VtkSeries::~VtkSeries() {
  try {
    flush();
  } catch (...) {  // an error the caller did not flush for: its run is failing already
  }
  if (worker_.joinable()) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    changed_.notify_all();
    worker_.join();
  }
}

void VtkSeries::set_async(bool on) {
  if (!on) flush();
  async_ = on;
  if (on && !worker_.joinable()) worker_ = std::thread([this] { work(); });
}

void VtkSeries::submit(DataSet planned, std::function<void()> task) {
  if (!async_) {
    task();  // a file that fails is not planned either
    planned_.push_back(std::move(planned));
    return;
  }
  planned_.push_back(std::move(planned));
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return queue_.size() < kQueued || error_; });
  if (error_) {
    lock.unlock();
    flush();  // rethrows
  }
  queue_.push_back(std::move(task));
  changed_.notify_all();
}

void VtkSeries::work() {
  for (;;) {
    std::function<void()> task;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [&] { return stop_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stop_
      task = std::move(queue_.front());
      queue_.pop_front();
      busy_ = true;
    }
    std::exception_ptr failed;
    try {
      task();
    } catch (...) {
      failed = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      busy_ = false;
      if (failed && !error_) error_ = failed, queue_.clear();  // later files would not be listed in order
    }
    changed_.notify_all();
  }
}

void VtkSeries::flush() {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return queue_.empty() && !busy_; });
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

void VtkSeries::continue_from(std::vector<DataSet> listed) {
  flush();
  datasets_ = std::move(listed);
  planned_ = datasets_;
  if (!datasets_.empty()) write_pvd();
}

void VtkSeries::write(double time, ElementFrame frame) {
  check_frame(frame);
  const std::size_t step = step_for(time, Part::elements);
  std::string file = file_name(step, Part::elements);
  submit({step, time, Part::elements, file}, [this, time, step, file = std::move(file), frame = std::move(frame)]() mutable {
    write_xml<vtkXMLUnstructuredGridWriter>(dir_ / file, element_grid(time, frame));
    record(step, time, Part::elements, std::move(file));
  });
}

void VtkSeries::write(double time, ParticleFrame frame) {
  check_frame(frame);
  const std::size_t step = step_for(time, Part::particles);
  std::string file = file_name(step, Part::particles);
  submit({step, time, Part::particles, file}, [this, time, step, file = std::move(file), frame = std::move(frame)]() mutable {
    write_xml<vtkXMLPolyDataWriter>(dir_ / file, particle_polys(time, frame));
    record(step, time, Part::particles, std::move(file));
  });
}

void VtkSeries::write(double time, CrackFrame frame) {
  check_frame(frame);
  const std::size_t step = step_for(time, Part::cracks);
  std::string file = file_name(step, Part::cracks);
  submit({step, time, Part::cracks, file}, [this, time, step, file = std::move(file), frame = std::move(frame)]() mutable {
    write_xml<vtkXMLPolyDataWriter>(dir_ / file, crack_lines(time, frame));
    record(step, time, Part::cracks, std::move(file));
  });
}

std::size_t VtkSeries::step_for(double time, Part part) const {
  if (planned_.empty()) return 0;
  const std::size_t last = planned_.back().step;
  // Exact comparison on purpose: parts of one step are written with the same double.
  if (planned_.back().time != time) return last + 1;
  for (auto it = planned_.rbegin(); it != planned_.rend() && it->step == last; ++it)
    if (it->part == part) return last + 1;  // this part is already in the last step
  return last;
}

std::string VtkSeries::file_name(std::size_t step, Part part) const {
  return fmt::format("{}_{}_{}.{}", name_, part_name(part), step,
                     part == Part::elements ? "vtu" : "vtp");
}

void VtkSeries::record(std::size_t step, double time, Part part, std::string file) {
  datasets_.push_back({step, time, part, std::move(file)});
  write_pvd();
}

void VtkSeries::write_pvd() const {
  // Rewritten whole each time (a few hundred bytes per step): simpler than appending,
  // and it is always a complete, well-formed document.
  std::string xml =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"Collection\" version=\"1.0\">\n"
      "  <Collection>\n";
  for (const DataSet& d : datasets_)
    // "{}" is the shortest text that reads back as the same double.
    xml += fmt::format("    <DataSet timestep=\"{}\" group=\"\" part=\"{}\" file=\"{}\"/>\n",
                       d.time, static_cast<int>(d.part), xml_attribute(d.file));
  xml += "  </Collection>\n</VTKFile>\n";
  write_file_atomic(pvd_, xml);
}

}  // namespace nmmkit::io
