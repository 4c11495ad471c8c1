#include "io/json.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>

namespace nmmkit::io {
namespace {

std::uint64_t bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

TEST(Json, StringsAreEscaped) {
  const std::string s = "say \"hi\" C:\\dir\nnext\tcol\x01 end";
  EXPECT_EQ(Json(s).dump(), R"("say \"hi\" C:\\dir\nnext\tcol\u0001 end")");
  EXPECT_EQ(Json(std::string("\r\b\f\x1f\x7f", 5)).dump(), "\"\\r\\b\\f\\u001f\x7f\"");
  EXPECT_EQ(Json(std::string(1, '\0')).dump(), R"("\u0000")");
  EXPECT_EQ(Json("UTF-8 stays: \xc2\xb5m").dump(), "\"UTF-8 stays: \xc2\xb5m\"");
}

TEST(Json, NumbersRoundTrip) {
  EXPECT_EQ(Json(0.1).dump(), "0.1");
  EXPECT_EQ(Json(1e-300).dump(), "1e-300");
  EXPECT_EQ(bits(std::strtod(Json(1e-300).dump().c_str(), nullptr)), bits(1e-300));
  std::mt19937_64 rng(42);
  for (int i = 0; i < 10000; ++i) {
    // Random bit patterns cover every exponent, denormals included.
    double x;
    const std::uint64_t b = rng();
    std::memcpy(&x, &b, sizeof x);
    if (!std::isfinite(x)) continue;
    const std::string text = Json(x).dump();
    ASSERT_EQ(bits(std::strtod(text.c_str(), nullptr)), bits(x)) << text;
  }
  EXPECT_EQ(Json(std::numeric_limits<double>::quiet_NaN()).dump(), "null");
  EXPECT_EQ(Json(-std::numeric_limits<double>::infinity()).dump(), "null");
}

TEST(Json, IntegersKeepEveryDigit) {
  EXPECT_EQ(Json(42).dump(), "42");
  EXPECT_EQ(Json(std::int64_t{9007199254740993}).dump(), "9007199254740993");
  EXPECT_EQ(Json(std::numeric_limits<std::uint64_t>::max()).dump(), "18446744073709551615");
  EXPECT_EQ(Json(std::size_t{3}).dump(), "3");
}

TEST(Json, ScalarsOfEveryKind) {
  EXPECT_EQ(Json().dump(), "null");
  EXPECT_EQ(Json(nullptr).dump(), "null");
  EXPECT_EQ(Json(true).dump(), "true");
  EXPECT_EQ(Json(false).dump(), "false");
  EXPECT_EQ(Json("text").dump(), "\"text\"");  // a literal is a string, not a bool
}

TEST(Json, NestedObjectsKeepInsertionOrder) {
  Json summary = Json::object();
  summary.set("version", "0.1.0")
      .set("counts", Json::object().set("covers", 12).set("elements", 7))
      .set("timings", Json::array().push(0.5).push(Json::object()).push(Json::array()))
      .set("ok", true);
  EXPECT_EQ(summary.dump(),
            "{\n"
            "  \"version\": \"0.1.0\",\n"
            "  \"counts\": {\n"
            "    \"covers\": 12,\n"
            "    \"elements\": 7\n"
            "  },\n"
            "  \"timings\": [\n"
            "    0.5,\n"
            "    {},\n"
            "    []\n"
            "  ],\n"
            "  \"ok\": true\n"
            "}");
  EXPECT_EQ(summary.dump(0),
            R"({"version":"0.1.0","counts":{"covers":12,"elements":7},"timings":[0.5,{},[]],"ok":true})");
  EXPECT_EQ(summary.size(), 4u);
}

TEST(Json, SetReplacesInPlaceAndKeysAreEscaped) {
  Json o = Json::object();
  o.set("a", 1).set("b\"", 2).set("a", 3);
  EXPECT_EQ(o.dump(0), R"({"a":3,"b\"":2})");
}

TEST(Json, WrongKindThrows) {
  Json a = Json::array();
  EXPECT_THROW(a.set("k", 1), std::logic_error);
  Json o = Json::object();
  EXPECT_THROW(o.push(1), std::logic_error);
  Json s = 1.5;
  EXPECT_THROW(s.push(1), std::logic_error);
}

}  // namespace
}  // namespace nmmkit::io
