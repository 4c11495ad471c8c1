// Particles and cracks in the VTK series: the .vtp files and their parts in the .pvd.
#include <gtest/gtest.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>
#include <vtkXMLPolyDataReader.h>

#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/vtk_series.hpp"
#include "temp_dir.hpp"

namespace nmmkit::io {
namespace {

namespace fs = std::filesystem;
using VtpTest = testing::TempDirTest;

// Two particles (two triangles of their own points), values differing per point and
// per cell so a mix-up shows; `scale` makes the frames of two times differ.
ParticleFrame two_particles(double scale = 1.0) {
  ParticleFrame f;
  f.points = {{0, 0}, {1, 0}, {0, 1}, {1, 0}, {1, 1}, {0, 1}};
  for (std::size_t i = 0; i < f.points.size(); ++i) {
    const double d = static_cast<double>(i);
    f.displacement.push_back(scale * Vec2(1e-3 * d + 0.1, -2e-3 * d));
    f.velocity.push_back(Vec2(scale * d + 0.5, -d / 3.0));
  }
  f.stress = {{1e6 * scale, -2e6, 3e5, 4e4}, {-5.5e6, 6.25e6, -7e5, 1.0 / 3.0}};
  f.damage = {0.0, 0.25 * scale};
  f.tensile_strength = {3.1e6, 2.9e6 / 7.0};
  f.modulus = {2.0e10, 1.9e10 + scale};
  f.particle_id = {10, 11};
  f.element_id = {3, 4};
  f.block_id = {0, 2};
  f.material_id = {1, 2147483647};
  return f;
}

// Three crack segments (lines of their own points).
CrackFrame three_cracks(double scale = 1.0) {
  CrackFrame f;
  f.points = {{0.5, 0}, {0.5, 0.5}, {0.5, 0.5}, {0.75, 1}, {0, 0.3}, {0.2, 0.3}};
  for (std::size_t i = 0; i < f.points.size(); ++i) {
    const double d = static_cast<double>(i);
    f.opening.push_back(scale * Vec2(1e-5 * (d + 1), -3e-6 * d));
  }
  f.mode = {1, 2, 1};
  f.time = {1e-4, 2.5e-4 * scale, 1.0 / 3.0};
  f.link_id = {5, 17, -1};
  f.softening = {0.0, 0.25 * scale, 1.0};
  return f;
}

ElementFrame one_triangle() {
  ElementFrame f;
  f.points = {{0, 0}, {1, 0}, {0, 1}};
  f.cell_offsets = {0, 3};
  f.displacement.assign(3, Vec2(0, 0));
  f.velocity.assign(3, Vec2(0, 0));
  f.stress = {{0, 0, 0, 0}};
  f.element_id = {0};
  f.block_id = {0};
  f.method = {1};
  f.cover_ids = {{{0, 1, 2}}};
  return f;
}

vtkSmartPointer<vtkPolyData> read_vtp(const fs::path& file) {
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(file.c_str());
  reader->Update();
  EXPECT_EQ(reader->GetErrorCode(), 0u) << file;
  return reader->GetOutput();
}

vtkDataArray* array_named(vtkFieldData* data, const char* name) {
  vtkDataArray* a = data->GetArray(name);
  EXPECT_NE(a, nullptr) << "no array " << name;
  return a;
}

void expect_points(vtkPolyData* p, const std::vector<Vec2>& want) {
  ASSERT_EQ(p->GetNumberOfPoints(), static_cast<vtkIdType>(want.size()));
  for (vtkIdType i = 0; i < p->GetNumberOfPoints(); ++i) {
    double x[3];
    p->GetPoint(i, x);
    EXPECT_EQ(x[0], want[static_cast<std::size_t>(i)].x());
    EXPECT_EQ(x[1], want[static_cast<std::size_t>(i)].y());
    EXPECT_EQ(x[2], 0.0);
  }
}

// Cells of n own points each, in order: cell c is points c*n .. c*n + n - 1.
void expect_cells(vtkPolyData* p, vtkIdType n, int type) {
  const vtkIdType nc = p->GetNumberOfPoints() / n;
  ASSERT_EQ(p->GetNumberOfCells(), nc);
  for (vtkIdType c = 0; c < nc; ++c) {
    EXPECT_EQ(p->GetCellType(c), type);
    vtkIdType count = 0;
    const vtkIdType* ids = nullptr;
    p->GetCellPoints(c, count, ids);
    ASSERT_EQ(count, n);
    for (vtkIdType k = 0; k < n; ++k) EXPECT_EQ(ids[k], c * n + k);
  }
}

void expect_vectors(vtkFieldData* data, const char* name, const std::vector<Vec2>& want) {
  vtkDataArray* a = array_named(data, name);
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->GetDataType(), VTK_DOUBLE) << name;
  ASSERT_EQ(a->GetNumberOfComponents(), 3) << name;
  ASSERT_EQ(a->GetNumberOfTuples(), static_cast<vtkIdType>(want.size())) << name;
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i) {
    EXPECT_EQ(a->GetComponent(i, 0), want[static_cast<std::size_t>(i)].x()) << name << i;
    EXPECT_EQ(a->GetComponent(i, 1), want[static_cast<std::size_t>(i)].y()) << name << i;
    EXPECT_EQ(a->GetComponent(i, 2), 0.0) << name << i;
  }
}

void expect_doubles(vtkFieldData* data, const char* name, const std::vector<double>& want) {
  vtkDataArray* a = array_named(data, name);
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->GetDataType(), VTK_DOUBLE) << name;
  ASSERT_EQ(a->GetNumberOfComponents(), 1) << name;
  ASSERT_EQ(a->GetNumberOfTuples(), static_cast<vtkIdType>(want.size())) << name;
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
    EXPECT_EQ(a->GetComponent(i, 0), want[static_cast<std::size_t>(i)]) << name << i;
}

void expect_ints(vtkFieldData* data, const char* name, const std::vector<Id>& want) {
  vtkDataArray* a = array_named(data, name);
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->GetDataType(), VTK_TYPE_INT32) << name;
  ASSERT_EQ(a->GetNumberOfComponents(), 1) << name;
  ASSERT_EQ(a->GetNumberOfTuples(), static_cast<vtkIdType>(want.size())) << name;
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
    EXPECT_EQ(a->GetComponent(i, 0), want[static_cast<std::size_t>(i)]) << name << i;
}

void expect_stress(vtkFieldData* data, const std::vector<std::array<double, 4>>& want) {
  vtkDataArray* s = array_named(data, "stress");
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->GetDataType(), VTK_DOUBLE);
  ASSERT_EQ(s->GetNumberOfComponents(), 6);
  const char* names[6] = {"XX", "YY", "ZZ", "XY", "YZ", "XZ"};
  for (int k = 0; k < 6; ++k) {
    ASSERT_NE(s->GetComponentName(k), nullptr);
    EXPECT_STREQ(s->GetComponentName(k), names[k]);
  }
  ASSERT_EQ(s->GetNumberOfTuples(), static_cast<vtkIdType>(want.size()));
  for (vtkIdType c = 0; c < s->GetNumberOfTuples(); ++c) {
    const auto& t = want[static_cast<std::size_t>(c)];
    for (int k = 0; k < 4; ++k) EXPECT_EQ(s->GetComponent(c, k), t[static_cast<std::size_t>(k)]);
    EXPECT_EQ(s->GetComponent(c, 4), 0.0);
    EXPECT_EQ(s->GetComponent(c, 5), 0.0);
  }
}

void expect_time_value(vtkPolyData* p, double time) {
  vtkDataArray* t = array_named(p->GetFieldData(), "TimeValue");
  ASSERT_NE(t, nullptr);
  ASSERT_EQ(t->GetNumberOfTuples(), 1);
  EXPECT_EQ(t->GetComponent(0, 0), time);
}

void expect_binary_appended_zlib(const std::string& text) {
  // The XML header, up to and including the tag that opens the raw bytes.
  const std::size_t appended = text.find("<AppendedData");
  ASSERT_NE(appended, std::string::npos);
  const std::string head = text.substr(0, text.find('>', appended) + 1);
  EXPECT_NE(head.find("type=\"PolyData\""), std::string::npos);
  EXPECT_NE(head.find("compressor=\"vtkZLibDataCompressor\""), std::string::npos);
  EXPECT_NE(head.find("format=\"appended\""), std::string::npos);
  EXPECT_NE(head.find("encoding=\"raw\""), std::string::npos);
}

void expect_particles(const fs::path& file, double time, const ParticleFrame& f) {
  SCOPED_TRACE(file.string());
  vtkSmartPointer<vtkPolyData> p = read_vtp(file);
  ASSERT_NE(p, nullptr);
  expect_points(p, f.points);
  expect_cells(p, 3, VTK_TRIANGLE);
  EXPECT_EQ(p->GetNumberOfPolys(), static_cast<vtkIdType>(f.points.size() / 3));
  EXPECT_EQ(p->GetNumberOfLines(), 0);
  EXPECT_EQ(p->GetNumberOfVerts(), 0);
  EXPECT_EQ(p->GetPointData()->GetNumberOfArrays(), 2);
  expect_vectors(p->GetPointData(), "displacement", f.displacement);
  expect_vectors(p->GetPointData(), "velocity", f.velocity);
  vtkCellData* cd = p->GetCellData();
  EXPECT_EQ(cd->GetNumberOfArrays(), 8);
  expect_stress(cd, f.stress);
  expect_doubles(cd, "damage", f.damage);
  expect_doubles(cd, "tensile_strength", f.tensile_strength);
  expect_doubles(cd, "modulus", f.modulus);
  expect_ints(cd, "particle_id", f.particle_id);
  expect_ints(cd, "element_id", f.element_id);
  expect_ints(cd, "block_id", f.block_id);
  expect_ints(cd, "material_id", f.material_id);
  expect_time_value(p, time);
}

void expect_cracks(const fs::path& file, double time, const CrackFrame& f) {
  SCOPED_TRACE(file.string());
  vtkSmartPointer<vtkPolyData> p = read_vtp(file);
  ASSERT_NE(p, nullptr);
  expect_points(p, f.points);
  expect_cells(p, 2, VTK_LINE);
  EXPECT_EQ(p->GetNumberOfLines(), static_cast<vtkIdType>(f.points.size() / 2));
  EXPECT_EQ(p->GetNumberOfPolys(), 0);
  EXPECT_EQ(p->GetPointData()->GetNumberOfArrays(), 1);
  expect_vectors(p->GetPointData(), "opening", f.opening);
  vtkCellData* cd = p->GetCellData();
  EXPECT_EQ(cd->GetNumberOfArrays(), 4);
  expect_ints(cd, "mode", f.mode);
  expect_doubles(cd, "time", f.time);
  expect_ints(cd, "link_id", f.link_id);
  expect_doubles(cd, "softening", f.softening);
  expect_time_value(p, time);
}

struct Listed {
  double time;
  std::string part, file;
};

std::vector<Listed> read_pvd(const fs::path& pvd) {
  vtkNew<vtkXMLDataParser> parser;
  parser->SetFileName(pvd.c_str());
  EXPECT_EQ(parser->Parse(), 1) << "the .pvd is not well-formed XML";
  std::vector<Listed> out;
  vtkXMLDataElement* root = parser->GetRootElement();
  if (root == nullptr) return out;
  vtkXMLDataElement* collection = root->FindNestedElementWithName("Collection");
  if (collection == nullptr) return out;
  for (int k = 0; k < collection->GetNumberOfNestedElements(); ++k) {
    vtkXMLDataElement* d = collection->GetNestedElement(k);
    EXPECT_STREQ(d->GetName(), "DataSet");
    out.push_back({std::strtod(d->GetAttribute("timestep"), nullptr), d->GetAttribute("part"),
                   d->GetAttribute("file")});
  }
  return out;
}

TEST_F(VtpTest, ParticlesAndCracksReadBackWithEveryArray) {
  VtkSeries series(dir(), "case");
  const double times[2] = {0.0, 0.1 + 0.2};
  for (int k = 0; k < 2; ++k) {
    series.write(times[k], one_triangle());
    series.write(times[k], two_particles(k + 1.0));
    series.write(times[k], three_cracks(k + 1.0));
  }
  EXPECT_EQ(series.steps(), 2u);
  EXPECT_EQ(count_temp_files(), 0);

  for (int k = 0; k < 2; ++k) {
    const std::string s = std::to_string(k);
    const fs::path particles = dir() / ("case_particles_" + s + ".vtp");
    const fs::path cracks = dir() / ("case_cracks_" + s + ".vtp");
    ASSERT_TRUE(fs::exists(particles));
    ASSERT_TRUE(fs::exists(cracks));
    expect_binary_appended_zlib(read(particles));
    expect_binary_appended_zlib(read(cracks));
    expect_particles(particles, times[k], two_particles(k + 1.0));
    expect_cracks(cracks, times[k], three_cracks(k + 1.0));
  }
}

TEST_F(VtpTest, PvdListsThreePartsPerStepAtTheSameTime) {
  VtkSeries series(dir(), "run");
  const double times[2] = {1e-4, 0.1 + 0.2};  // 0.30000000000000004 must survive
  for (int k = 0; k < 2; ++k) {
    series.write(times[k], one_triangle());
    series.write(times[k], two_particles());
    series.write(times[k], three_cracks());
  }
  const std::vector<Listed> listed = read_pvd(series.pvd_path());
  ASSERT_EQ(listed.size(), 6u);
  const char* parts[3] = {"elements", "particles", "cracks"};
  const char* ext[3] = {"vtu", "vtp", "vtp"};
  for (int k = 0; k < 2; ++k)
    for (int p = 0; p < 3; ++p) {
      const Listed& d = listed[static_cast<std::size_t>(3 * k + p)];
      EXPECT_EQ(d.time, times[k]);
      EXPECT_EQ(d.part, std::to_string(p));
      EXPECT_EQ(d.file, std::string("run_") + parts[p] + "_" + std::to_string(k) + "." + ext[p]);
      EXPECT_TRUE(fs::exists(dir() / d.file)) << d.file;
    }
}

TEST_F(VtpTest, PartsJoinAStepInAnyOrder) {
  VtkSeries series(dir(), "o");
  // Step 0: cracks, particles, then elements; step 1: particles, elements, cracks;
  // step 2: only particles; step 3: elements then cracks.
  series.write(0.0, three_cracks());
  series.write(0.0, two_particles());
  series.write(0.0, one_triangle());
  series.write(0.5, two_particles());
  series.write(0.5, one_triangle());
  series.write(0.5, three_cracks());
  series.write(0.75, two_particles());
  series.write(1.0, one_triangle());
  series.write(1.0, three_cracks());
  EXPECT_EQ(series.steps(), 4u);

  const std::vector<Listed> listed = read_pvd(series.pvd_path());
  const std::vector<Listed> want = {
      {0.0, "2", "o_cracks_0.vtp"},    {0.0, "1", "o_particles_0.vtp"},
      {0.0, "0", "o_elements_0.vtu"},  {0.5, "1", "o_particles_1.vtp"},
      {0.5, "0", "o_elements_1.vtu"},  {0.5, "2", "o_cracks_1.vtp"},
      {0.75, "1", "o_particles_2.vtp"}, {1.0, "0", "o_elements_3.vtu"},
      {1.0, "2", "o_cracks_3.vtp"}};
  ASSERT_EQ(listed.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(listed[i].time, want[i].time) << i;
    EXPECT_EQ(listed[i].part, want[i].part) << i;
    EXPECT_EQ(listed[i].file, want[i].file) << i;
    EXPECT_TRUE(fs::exists(dir() / want[i].file)) << want[i].file;
  }
}

TEST_F(VtpTest, SecondWriteOfAPartAtTheSameTimeIsANewStep) {
  VtkSeries series(dir(), "s");
  series.write(0.0, two_particles());
  series.write(0.0, two_particles());
  series.write(0.0, three_cracks());  // joins the last step, which has no cracks yet
  EXPECT_EQ(series.steps(), 2u);
  EXPECT_TRUE(fs::exists(dir() / "s_particles_0.vtp"));
  EXPECT_TRUE(fs::exists(dir() / "s_particles_1.vtp"));
  EXPECT_TRUE(fs::exists(dir() / "s_cracks_1.vtp"));
  EXPECT_FALSE(fs::exists(dir() / "s_cracks_0.vtp"));
}

template <class Frame, class Change>
void expect_rejected(VtkSeries& series, Frame f, Change change, const char* what) {
  change(f);
  try {
    series.write(0.0, f);
    ADD_FAILURE() << what << ": no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("Frame: "), std::string::npos) << e.what();
  } catch (...) {
    ADD_FAILURE() << what << ": not std::invalid_argument";
  }
}

TEST_F(VtpTest, InconsistentParticleFrameThrowsAndWritesNothing) {
  VtkSeries series(dir(), "bad");
  using F = ParticleFrame;
  const ParticleFrame good = two_particles();
  expect_rejected(series, good, [](F& f) { f.points.pop_back(); }, "points not 3 per particle");
  expect_rejected(series, good, [](F& f) { f.points.resize(3); }, "one particle's points");
  expect_rejected(series, good, [](F& f) { f.displacement.pop_back(); }, "displacement");
  expect_rejected(series, good, [](F& f) { f.velocity.push_back(Vec2(0, 0)); }, "velocity");
  expect_rejected(series, good, [](F& f) { f.stress.pop_back(); }, "stress");
  expect_rejected(series, good, [](F& f) { f.damage.push_back(0); }, "damage");
  expect_rejected(series, good, [](F& f) { f.tensile_strength.clear(); }, "tensile_strength");
  expect_rejected(series, good, [](F& f) { f.modulus.pop_back(); }, "modulus");
  expect_rejected(series, good, [](F& f) { f.particle_id.pop_back(); }, "particle_id");
  expect_rejected(series, good, [](F& f) { f.element_id.push_back(1); }, "element_id");
  expect_rejected(series, good, [](F& f) { f.block_id.pop_back(); }, "block_id");
  expect_rejected(series, good, [](F& f) { f.material_id.pop_back(); }, "material_id");
  EXPECT_EQ(series.steps(), 0u);
  EXPECT_TRUE(fs::is_empty(dir()));
}

TEST_F(VtpTest, InconsistentCrackFrameThrowsAndWritesNothing) {
  VtkSeries series(dir(), "bad");
  using F = CrackFrame;
  const CrackFrame good = three_cracks();
  expect_rejected(series, good, [](F& f) { f.points.pop_back(); }, "points not 2 per segment");
  expect_rejected(series, good, [](F& f) { f.opening.pop_back(); }, "opening");
  expect_rejected(series, good, [](F& f) { f.mode.pop_back(); }, "mode");
  expect_rejected(series, good, [](F& f) { f.time.push_back(0); }, "time");
  expect_rejected(series, good, [](F& f) { f.link_id.clear(); }, "link_id");
  expect_rejected(series, good, [](F& f) { f.softening.pop_back(); }, "softening");
  EXPECT_EQ(series.steps(), 0u);
  EXPECT_TRUE(fs::is_empty(dir()));
}

TEST_F(VtpTest, RejectedFrameLeavesAnEarlierSeriesAlone) {
  VtkSeries series(dir(), "keep");
  series.write(0.0, one_triangle());
  ParticleFrame f = two_particles();
  f.damage.pop_back();
  EXPECT_THROW(series.write(0.0, f), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir() / "keep_particles_0.vtp"));
  EXPECT_EQ(read_pvd(series.pvd_path()).size(), 1u);
  series.write(0.0, two_particles());  // the step still has room for the particles
  EXPECT_EQ(series.steps(), 1u);
  EXPECT_EQ(read_pvd(series.pvd_path()).size(), 2u);
  EXPECT_EQ(count_temp_files(), 0);
}

TEST_F(VtpTest, EmptyFramesAreValidFiles) {
  VtkSeries series(dir(), "empty");
  series.write(0.5, ElementFrame{});
  series.write(0.5, ParticleFrame{});
  series.write(0.5, CrackFrame{});
  EXPECT_EQ(series.steps(), 1u);
  expect_particles(dir() / "empty_particles_0.vtp", 0.5, ParticleFrame{});
  expect_cracks(dir() / "empty_cracks_0.vtp", 0.5, CrackFrame{});
  EXPECT_EQ(read_pvd(series.pvd_path()).size(), 3u);
}

}  // namespace
}  // namespace nmmkit::io
