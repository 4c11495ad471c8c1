#include "io/history_csv.hpp"

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "temp_dir.hpp"

namespace nmmkit::io {
namespace {

namespace fs = std::filesystem;
using HistoryCsvTest = testing::TempDirTest;

std::uint64_t bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

TEST_F(HistoryCsvTest, DoublesRoundTripBitForBit) {
  // Values whose shortest decimal form is long, plus the extremes of the format.
  const std::vector<std::vector<double>> rows = {
      {0.1, 1.0 / 3.0, 0.1 + 0.2},
      {-0.0, DBL_MIN, std::numeric_limits<double>::denorm_min()},
      {DBL_MAX, -1e-300, 123456789.12345679},
      {M_PI, std::nextafter(1.0, 2.0), -2.5e-7},
  };
  const fs::path p = dir() / "history.csv";
  HistoryCsv h(p, {"crown_uy", "P", "kinetic_energy"});
  for (std::size_t r = 0; r < rows.size(); ++r) h.append(1e-5 * static_cast<double>(r), rows[r]);
  EXPECT_EQ(h.rows(), rows.size());
  h.commit();

  const std::vector<std::string> text = lines(read(p));
  ASSERT_EQ(text.size(), rows.size() + 1);
  EXPECT_EQ(text[0], "time,crown_uy,P,kinetic_energy");
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const char* c = text[r + 1].c_str();
    char* end = nullptr;
    const double time = std::strtod(c, &end);
    EXPECT_EQ(bits(time), bits(1e-5 * static_cast<double>(r)));
    for (double want : rows[r]) {
      ASSERT_EQ(*end, ',') << text[r + 1];
      const double got = std::strtod(end + 1, &end);
      EXPECT_EQ(bits(got), bits(want)) << text[r + 1];
    }
    EXPECT_EQ(*end, '\0');
  }
  EXPECT_EQ(count_temp_files(), 0);
}

TEST_F(HistoryCsvTest, WrongValueCountThrows) {
  HistoryCsv h(dir() / "h.csv", {"a", "b"});
  EXPECT_THROW(h.append(0.0, {1.0}), std::invalid_argument);
  EXPECT_THROW(h.append(0.0, {1.0, 2.0, 3.0}), std::invalid_argument);
  h.append(0.0, {1.0, 2.0});
  EXPECT_EQ(h.rows(), 1u);
  h.commit();
  EXPECT_THROW(h.append(1.0, {1.0, 2.0}), std::logic_error);
  EXPECT_EQ(lines(read(dir() / "h.csv")).size(), 2u);
}

TEST_F(HistoryCsvTest, UncommittedLeavesNoFile) {
  const fs::path p = dir() / "history.csv";
  {
    HistoryCsv h(p, {"a"});
    h.append(0.0, {1.0});
    EXPECT_FALSE(fs::exists(p));
    EXPECT_EQ(count_temp_files(), 1);
  }  // the run stopped before its end
  EXPECT_FALSE(fs::exists(p));
  EXPECT_EQ(count_temp_files(), 0);
}

TEST_F(HistoryCsvTest, OddNamesAreQuoted) {
  const fs::path p = dir() / "h.csv";
  HistoryCsv h(p, {"plain", "a,b", "say \"x\""});
  h.commit();
  EXPECT_EQ(read(p), "time,plain,\"a,b\",\"say \"\"x\"\"\"\n");
}

}  // namespace
}  // namespace nmmkit::io
