#include "util/text.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_util.h"
#include "util/error.h"

namespace rpr {
namespace {

TEST(Text, SplitWhitespaceHandlesTabsSpacesAndCr) {
  const auto f = split_whitespace(" 1.0\t 2e-3  x\r");
  ASSERT_EQ(f.size(), 3u);
  EXPECT_EQ(f[0], "1.0");
  EXPECT_EQ(f[1], "2e-3");
  EXPECT_EQ(f[2], "x");
  EXPECT_TRUE(split_whitespace("   ").empty());
}

TEST(Text, SplitCharKeepsEmptyFields) {
  const auto f = split_char("a,,b\r", ',');
  ASSERT_EQ(f.size(), 3u);
  EXPECT_EQ(f[1], "");
  EXPECT_EQ(f[2], "b");
}

TEST(Text, ParseDoubleIsStrict) {
  double v = 0;
  EXPECT_TRUE(parse_double("-1.5e2", &v));
  EXPECT_EQ(v, -150.0);
  EXPECT_FALSE(parse_double("1.0abc", &v));
  EXPECT_FALSE(parse_double("", &v));
  EXPECT_FALSE(parse_double("abc", &v));
  EXPECT_TRUE(parse_double("nan", &v));
  EXPECT_TRUE(std::isnan(v));
  try {
    parse_double_or_throw("z", "f.txt:3", "value");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "f.txt:3: value 'z' is not a number");
  }
}

TEST(Text, ReadLinesStripsCrlf) {
  test::TempDir dir;
  test::write_file(dir.file("a.txt"), "x\r\ny\n");
  const auto lines = read_lines(dir.file("a.txt"));
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], "x");
  EXPECT_THROW(read_lines(dir.file("missing.txt")), InputError);
}

TEST(Text, EndsWith) {
  EXPECT_TRUE(ends_with("pose_x.txt", ".txt"));
  EXPECT_TRUE(ends_with("a", ""));
  EXPECT_TRUE(ends_with(".txt", ".txt"));
  EXPECT_FALSE(ends_with("txt", ".txt"));
  EXPECT_FALSE(ends_with("a.txt.gz", ".txt"));
}

}  // namespace
}  // namespace rpr
