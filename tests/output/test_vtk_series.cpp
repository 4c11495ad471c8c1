#include "io/vtk_series.hpp"

#include <gtest/gtest.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <cstdlib>
#include <stdexcept>
#include <string>

#include "temp_dir.hpp"

namespace nmmkit::io {
namespace {

namespace fs = std::filesystem;
using VtkSeriesTest = testing::TempDirTest;

// A triangle and a pentagon sharing an edge, with their own (unshared) vertices, and
// values that differ per point and per cell so a mix-up shows.
ElementFrame two_polygons(double scale = 1.0) {
  ElementFrame f;
  f.points = {{0, 0}, {1, 0}, {0, 1},                            // triangle
              {1, 0}, {2, 0}, {2.5, 0.8}, {1.5, 1.5}, {1, 1}};   // pentagon
  f.cell_offsets = {0, 3, 8};
  for (std::size_t i = 0; i < f.points.size(); ++i) {
    const double d = static_cast<double>(i);
    f.displacement.push_back(scale * Vec2(1e-3 * d + 0.1, -2e-3 * d));
    f.velocity.push_back(Vec2(d + 0.5, -d / 3.0));
  }
  f.stress = {{1e6 * scale, -2e6, 3e5, 4e4}, {-5.5e6, 6.25e6, -7e5, 1.0 / 3.0}};
  f.element_id = {7, 8};
  f.block_id = {0, 1};
  f.method = {0, 1};
  f.cover_ids = {{{1, 2, 3}}, {{4, 5, 2147483647}}};
  return f;
}

vtkDataArray* array_named(vtkFieldData* data, const char* name) {
  vtkDataArray* a = data->GetArray(name);
  EXPECT_NE(a, nullptr) << "no array " << name;
  return a;
}

TEST_F(VtkSeriesTest, VtuReadsBackWithEveryArray) {
  const ElementFrame f = two_polygons();
  VtkSeries series(dir() / "vtk", "case");
  series.write(0.25, f);
  const fs::path vtu = dir() / "vtk" / "case_elements_0.vtu";
  ASSERT_TRUE(fs::exists(vtu));
  EXPECT_EQ(count_temp_files(), 0);

  // Binary appended, zlib compressed, raw (not base64).
  const std::string head = read(vtu).substr(0, 4096);
  EXPECT_NE(head.find("compressor=\"vtkZLibDataCompressor\""), std::string::npos);
  EXPECT_NE(head.find("format=\"appended\""), std::string::npos);
  EXPECT_NE(head.find("encoding=\"raw\""), std::string::npos);

  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName(vtu.c_str());
  reader->Update();
  vtkUnstructuredGrid* g = reader->GetOutput();
  ASSERT_EQ(g->GetNumberOfPoints(), 8);
  ASSERT_EQ(g->GetNumberOfCells(), 2);
  EXPECT_EQ(g->GetCellType(0), VTK_POLYGON);
  EXPECT_EQ(g->GetCellType(1), VTK_POLYGON);
  for (vtkIdType c = 0; c < 2; ++c) {
    vtkIdType n = 0;
    const vtkIdType* ids = nullptr;
    g->GetCellPoints(c, n, ids);
    ASSERT_EQ(n, c == 0 ? 3 : 5);
    for (vtkIdType k = 0; k < n; ++k) EXPECT_EQ(ids[k], f.cell_offsets[static_cast<std::size_t>(c)] + k);
  }
  for (vtkIdType i = 0; i < 8; ++i) {
    double p[3];
    g->GetPoint(i, p);
    EXPECT_EQ(p[0], f.points[static_cast<std::size_t>(i)].x());
    EXPECT_EQ(p[1], f.points[static_cast<std::size_t>(i)].y());
    EXPECT_EQ(p[2], 0.0);
  }

  // Point data: 3-component vectors, z = 0, values exact (zlib is lossless).
  for (const char* name : {"displacement", "velocity"}) {
    vtkDataArray* a = array_named(g->GetPointData(), name);
    ASSERT_NE(a, nullptr);
    EXPECT_EQ(a->GetDataType(), VTK_DOUBLE);
    ASSERT_EQ(a->GetNumberOfComponents(), 3);
    ASSERT_EQ(a->GetNumberOfTuples(), 8);
    const auto& v = std::string(name) == "displacement" ? f.displacement : f.velocity;
    for (vtkIdType i = 0; i < 8; ++i) {
      EXPECT_EQ(a->GetComponent(i, 0), v[static_cast<std::size_t>(i)].x()) << name << i;
      EXPECT_EQ(a->GetComponent(i, 1), v[static_cast<std::size_t>(i)].y()) << name << i;
      EXPECT_EQ(a->GetComponent(i, 2), 0.0);
    }
  }

  // Cell data: stress with ParaView's symmetric-tensor component names.
  vtkDataArray* s = array_named(g->GetCellData(), "stress");
  ASSERT_NE(s, nullptr);
  ASSERT_EQ(s->GetNumberOfComponents(), 6);
  const char* names[6] = {"XX", "YY", "ZZ", "XY", "YZ", "XZ"};
  for (int k = 0; k < 6; ++k) {
    ASSERT_NE(s->GetComponentName(k), nullptr);
    EXPECT_STREQ(s->GetComponentName(k), names[k]);
  }
  for (vtkIdType c = 0; c < 2; ++c) {
    const auto& t = f.stress[static_cast<std::size_t>(c)];
    for (int k = 0; k < 4; ++k) EXPECT_EQ(s->GetComponent(c, k), t[static_cast<std::size_t>(k)]);
    EXPECT_EQ(s->GetComponent(c, 4), 0.0);
    EXPECT_EQ(s->GetComponent(c, 5), 0.0);
  }

  struct IdArray {
    const char* name;
    int components;
    std::vector<int> values;  // tuple by tuple
  };
  const IdArray id_arrays[] = {{"element_id", 1, {7, 8}},
                               {"block_id", 1, {0, 1}},
                               {"method", 1, {0, 1}},
                               {"cover_ids", 3, {1, 2, 3, 4, 5, 2147483647}}};
  for (const IdArray& want : id_arrays) {
    vtkDataArray* a = array_named(g->GetCellData(), want.name);
    ASSERT_NE(a, nullptr);
    EXPECT_EQ(a->GetDataType(), VTK_TYPE_INT32) << want.name;
    ASSERT_EQ(a->GetNumberOfComponents(), want.components) << want.name;
    ASSERT_EQ(a->GetNumberOfTuples(), 2);
    for (vtkIdType c = 0; c < 2; ++c)
      for (int k = 0; k < want.components; ++k)
        EXPECT_EQ(a->GetComponent(c, k),
                  want.values[static_cast<std::size_t>(c * want.components + k)])
            << want.name;
  }
  EXPECT_EQ(g->GetPointData()->GetNumberOfArrays(), 2);
  EXPECT_EQ(g->GetCellData()->GetNumberOfArrays(), 5);

  vtkDataArray* t = array_named(g->GetFieldData(), "TimeValue");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->GetComponent(0, 0), 0.25);
}

TEST_F(VtkSeriesTest, PvdListsEveryStepWithItsTime) {
  VtkSeries series(dir(), "tunnel");
  const double times[3] = {0.0, 1e-4, 0.1 + 0.2};  // 0.30000000000000004 must survive
  for (int k = 0; k < 3; ++k) series.write(times[k], two_polygons(k + 1.0));
  EXPECT_EQ(series.steps(), 3u);
  EXPECT_EQ(series.pvd_path(), dir() / "tunnel.pvd");
  EXPECT_EQ(count_temp_files(), 0);

  vtkNew<vtkXMLDataParser> parser;
  parser->SetFileName(series.pvd_path().c_str());
  ASSERT_EQ(parser->Parse(), 1) << "the .pvd is not well-formed XML";
  vtkXMLDataElement* root = parser->GetRootElement();
  ASSERT_NE(root, nullptr);
  EXPECT_STREQ(root->GetName(), "VTKFile");
  EXPECT_STREQ(root->GetAttribute("type"), "Collection");
  vtkXMLDataElement* collection = root->FindNestedElementWithName("Collection");
  ASSERT_NE(collection, nullptr);
  ASSERT_EQ(collection->GetNumberOfNestedElements(), 3);
  for (int k = 0; k < 3; ++k) {
    vtkXMLDataElement* d = collection->GetNestedElement(k);
    EXPECT_STREQ(d->GetName(), "DataSet");
    EXPECT_EQ(std::strtod(d->GetAttribute("timestep"), nullptr), times[k]);
    EXPECT_STREQ(d->GetAttribute("part"), "0");
    const std::string file = d->GetAttribute("file");
    EXPECT_EQ(file, "tunnel_elements_" + std::to_string(k) + ".vtu");
    EXPECT_TRUE(fs::exists(dir() / file)) << file;  // relative to the .pvd

    vtkNew<vtkXMLUnstructuredGridReader> reader;
    reader->SetFileName((dir() / file).c_str());
    reader->Update();
    EXPECT_EQ(reader->GetOutput()->GetCellData()->GetArray("stress")->GetComponent(0, 0),
              1e6 * (k + 1.0));
  }
}

TEST_F(VtkSeriesTest, SecondElementsWriteAtTheSameTimeIsANewStep) {
  // A static stage's last output and a dynamic stage's first can share t = 0.
  VtkSeries series(dir(), "s");
  series.write(0.0, two_polygons());
  series.write(0.0, two_polygons());
  EXPECT_EQ(series.steps(), 2u);
  EXPECT_TRUE(fs::exists(dir() / "s_elements_1.vtu"));
}

TEST_F(VtkSeriesTest, FileNamesAreEscapedInThePvd) {
  VtkSeries series(dir(), "a&b \"c\"");
  series.write(1.0, two_polygons());
  vtkNew<vtkXMLDataParser> parser;
  parser->SetFileName(series.pvd_path().c_str());
  ASSERT_EQ(parser->Parse(), 1);
  vtkXMLDataElement* d = parser->GetRootElement()->GetNestedElement(0)->GetNestedElement(0);
  EXPECT_STREQ(d->GetAttribute("file"), "a&b \"c\"_elements_0.vtu");
}

TEST_F(VtkSeriesTest, InconsistentFrameThrowsAndWritesNothing) {
  ElementFrame f = two_polygons();
  f.velocity.pop_back();
  VtkSeries series(dir(), "bad");
  EXPECT_THROW(series.write(0.0, f), std::invalid_argument);
  f = two_polygons();
  f.cell_offsets = {0, 2, 8};  // a 2-point "polygon"
  EXPECT_THROW(series.write(0.0, f), std::invalid_argument);
  f = two_polygons();
  f.cover_ids.pop_back();
  EXPECT_THROW(series.write(0.0, f), std::invalid_argument);
  EXPECT_EQ(series.steps(), 0u);
  EXPECT_TRUE(fs::is_empty(dir()));
}

TEST_F(VtkSeriesTest, EmptyFrameIsAValidFile) {
  VtkSeries series(dir(), "empty");
  series.write(0.0, ElementFrame{});
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName((dir() / "empty_elements_0.vtu").c_str());
  reader->Update();
  EXPECT_EQ(reader->GetOutput()->GetNumberOfCells(), 0);
}

// The worker thread (set_async, as nmmkit run writes): twelve steps written while the
// caller goes on give the same files, byte for byte, and the same .pvd as written one
// by one; after flush() every file is listed. The .pvd never lists a file before it is
// complete: each listed file reads back while the series is still being written.
TEST_F(VtkSeriesTest, AsyncWritesTheSameFilesAsSync) {
  VtkSeries sync(dir() / "sync", "case");
  VtkSeries async(dir() / "async", "case");
  async.set_async(true);
  for (int k = 0; k < 12; ++k) {
    const double t = 1e-3 * k, scale = 1.0 + 0.1 * k;
    sync.write(t, two_polygons(scale));
    async.write(t, two_polygons(scale));
    EXPECT_EQ(async.steps(), static_cast<std::size_t>(k + 1));  // the step is known at once
    // Whatever the .pvd lists now exists whole (the worker lists a file once it is renamed).
    vtkNew<vtkXMLDataParser> parser;
    if (fs::exists(async.pvd_path())) {
      parser->SetFileName(async.pvd_path().c_str());
      ASSERT_EQ(parser->Parse(), 1);
      vtkXMLDataElement* collection = parser->GetRootElement()->GetNestedElement(0);
      for (int i = 0; i < collection->GetNumberOfNestedElements(); ++i)
        EXPECT_TRUE(fs::exists(dir() / "async" / collection->GetNestedElement(i)->GetAttribute("file")));
    }
  }
  async.flush();
  EXPECT_EQ(async.datasets().size(), 12u);
  EXPECT_EQ(read(sync.pvd_path()), read(async.pvd_path()));
  for (int k = 0; k < 12; ++k) {
    const std::string f = "case_elements_" + std::to_string(k) + ".vtu";
    EXPECT_EQ(read(dir() / "sync" / f), read(dir() / "async" / f)) << f;
  }
}

// A write the worker cannot do (its folder removed) is thrown by the next flush, once.
TEST_F(VtkSeriesTest, AsyncErrorSurfacesAtFlush) {
  VtkSeries series(dir() / "gone", "case");
  series.set_async(true);
  series.flush();
  fs::remove_all(dir() / "gone");
  series.write(0.0, two_polygons());
  EXPECT_THROW(series.flush(), std::runtime_error);
  EXPECT_NO_THROW(series.flush());
}

}  // namespace
}  // namespace nmmkit::io
