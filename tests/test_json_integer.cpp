// base/json_integer.h: a JSON value becomes an integer only when JSON holds it as a whole number
// inside the asked range. Everything else (fractions, floats that happen to be whole, numbers past
// 64 bits, negatives for unsigned types, strings, booleans) is refused without a conversion, so
// the readers built on it (profiles, model configs, layout files) have no undefined casts.
// pagc-sanitize: host code
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <string>

#include <nlohmann/json.hpp>

#include "base/json_integer.h"

namespace pagc {
namespace {

nlohmann::json parse(const std::string& text) { return nlohmann::json::parse(text); }

TEST(JsonInteger, WholeNumbersInRangeReadExactly) {
  EXPECT_EQ(json_integer<int>(parse("0")), 0);
  EXPECT_EQ(json_integer<int>(parse("-0")), 0);
  EXPECT_EQ(json_integer<int>(parse("2147483647")), std::numeric_limits<int>::max());
  EXPECT_EQ(json_integer<int>(parse("-2147483648")), std::numeric_limits<int>::min());
  EXPECT_EQ(json_integer<int64_t>(parse("-9223372036854775808")), std::numeric_limits<int64_t>::min());
  EXPECT_EQ(json_integer<int64_t>(parse("9223372036854775807")), std::numeric_limits<int64_t>::max());
  EXPECT_EQ(json_integer<uint64_t>(parse("18446744073709551615")), std::numeric_limits<uint64_t>::max());
  EXPECT_EQ(json_integer<uint32_t>(parse("4294967295")), std::numeric_limits<uint32_t>::max());
  EXPECT_EQ(json_integer<uint8_t>(parse("255")), 255);
}

TEST(JsonInteger, OutOfTheTypesRangeIsRefused) {
  EXPECT_FALSE(json_integer<int>(parse("2147483648")));
  EXPECT_FALSE(json_integer<int>(parse("-2147483649")));
  EXPECT_FALSE(json_integer<int64_t>(parse("9223372036854775808")));  // held unsigned
  EXPECT_FALSE(json_integer<uint32_t>(parse("4294967296")));
  EXPECT_FALSE(json_integer<uint8_t>(parse("256")));
  EXPECT_FALSE(json_integer<uint64_t>(parse("-1")));
  EXPECT_FALSE(json_integer<size_t>(parse("-9223372036854775808")));
  // Past 2^64 JSON parsing keeps a double: refused, not cast.
  EXPECT_FALSE(json_integer<uint64_t>(parse("18446744073709551616")));
  EXPECT_FALSE(json_integer<int64_t>(parse("-9223372036854775809")));
  EXPECT_FALSE(json_integer<uint64_t>(parse("1e300")));
}

TEST(JsonInteger, AGivenRangeIsInclusive) {
  EXPECT_EQ(json_integer<size_t>(parse("3"), 0, 3), 3u);
  EXPECT_FALSE(json_integer<size_t>(parse("4"), 0, 3));
  EXPECT_EQ(json_integer<int>(parse("-5"), -5, 5), -5);
  EXPECT_FALSE(json_integer<int>(parse("-6"), -5, 5));
  EXPECT_FALSE(json_integer<int>(parse("6"), -5, 5));
  EXPECT_FALSE(json_integer<int>(parse("0"), 1, 10));  // a positive range refuses 0
  EXPECT_FALSE(json_integer<int>(parse("3"), -10, -1));  // a negative range refuses positives
  EXPECT_EQ(json_integer<int>(parse("-3"), -10, -1), -3);
}

TEST(JsonInteger, AnythingButAWholeJsonNumberIsRefused) {
  for (const char* text : {"1.5", "-0.5", "1.0", "2e3", "\"7\"", "true", "null", "[1]", "{\"a\":1}"}) {
    SCOPED_TRACE(text);
    EXPECT_FALSE(json_integer<int>(parse(text)));
    EXPECT_FALSE(json_integer<uint64_t>(parse(text)));
  }
}

}  // namespace
}  // namespace pagc
