// The one pose-line tokenizer (data/pose_line.h): a dataset's pose list and rpr score's pose
// files read the same line the same way (quotes, escapes, a byte-order mark, the zero
// quaternion), and names written by write_absolute_pose_file read back as themselves.
#include "data/pose_line.h"

#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "data/dataset.h"
#include "data/pose_file.h"
#include "test_util.h"
#include "util/error.h"

namespace rpr {
namespace {

using test::TempDir;
using test::write_file;

// The names a pose list (format pose_list) reads from `text`.
std::vector<std::string> pose_list_names(const std::string& text) {
  TempDir dir;
  write_file(dir.file("list.txt"), text);
  DatasetOptions options;
  options.format = DatasetFormat::kPoseList;
  options.root = dir.path();
  options.train_file = options.test_file = "list.txt";
  std::vector<std::string> names;
  for (const Frame& f : read_split(options, "train").frames) names.push_back(f.name);
  return names;
}

// The names an absolute pose file of rpr score reads from `text`.
std::vector<std::string> pose_file_names(const std::string& text) {
  std::vector<std::string> names;
  const PoseFile file = parse_pose_text(text, "preds.txt", PoseFileFormat::kAbsolute, false);
  for (const PoseEntry& e : file.entries) names.push_back(e.first);
  return names;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(PoseLine, PoseListAndPoseFileReadQuotedNamesAlike) {
  const std::string text =
      "\"seq 1/a b.png\" 1 0 0 0 0 0 0\n"
      "\"say \\\"hi\\\".png\" 1 0 0 0 0 0 0\n"
      "\"back\\\\slash.png\"\t1 0 0 0 0 0 0\n"
      "plain\\name.png 1 0 0 0 0 0 0\n"
      "\"#hash.png\" 1 0 0 0 0 0 0\n";
  const std::vector<std::string> expected = {"seq 1/a b.png", "say \"hi\".png", "back\\slash.png",
                                             "plain\\name.png", "#hash.png"};
  EXPECT_EQ(pose_list_names(text), expected);
  EXPECT_EQ(pose_file_names(text), expected);
}

TEST(PoseLine, BadQuotesAreTheSameErrorInBoth) {
  for (const std::string& line :
       {std::string("\"a b.png 1 0 0 0 0 0 0\n"), std::string("\"\" 1 0 0 0 0 0 0\n"),
        std::string("\"a\"b.png 1 0 0 0 0 0 0\n")}) {
    const std::string from_file = error_of([&] { pose_file_names(line); });
    std::string from_list = error_of([&] { pose_list_names(line); });
    // Both name their own file and line; the reason after it is the same.
    ASSERT_NE(from_file.find("preds.txt:1: "), std::string::npos) << from_file;
    ASSERT_NE(from_list.find("list.txt:1: "), std::string::npos) << from_list;
    EXPECT_EQ(from_file.substr(from_file.find(":1: ")), from_list.substr(from_list.find(":1: ")))
        << line;
  }
}

TEST(PoseLine, ByteOrderMarkIsDroppedByBoth) {
  const std::string text =
      "\xEF\xBB\xBF"
      "first.png 1 0 0 0 0 0 0\nsecond.png 1 0 0 0 0 0 0\n";
  const std::vector<std::string> expected = {"first.png", "second.png"};
  EXPECT_EQ(pose_list_names(text), expected);
  EXPECT_EQ(pose_file_names(text), expected);
  // A byte-order mark before a comment leaves it a comment.
  EXPECT_EQ(pose_file_names("\xEF\xBB\xBF# header\nfirst.png 1 0 0 0 0 0 0\n"),
            std::vector<std::string>{"first.png"});
}

TEST(PoseLine, ZeroQuaternionThresholdIsOneForBoth) {
  // Norm 1e-10: below kZeroQuaternionNorm, refused by both readers.
  const std::string tiny = "a.png 1e-10 0 0 0 0 0 0\n";
  EXPECT_NE(error_of([&] { pose_list_names(tiny); }).find("quaternion is zero"), std::string::npos);
  EXPECT_NE(error_of([&] { pose_file_names(tiny); }).find("quaternion (qw qx qy qz) is zero"),
            std::string::npos);
  // Norm 1e-8: a rotation (normalised) for both.
  const std::string small = "a.png 1e-8 0 0 0 0 0 0\n";
  EXPECT_EQ(pose_list_names(small).size(), 1u);
  EXPECT_EQ(pose_file_names(small).size(), 1u);
  EXPECT_TRUE(is_zero_quaternion(0, 0, 0, 0));
  EXPECT_TRUE(is_zero_quaternion(NAN, 1, 0, 0));
  EXPECT_FALSE(is_zero_quaternion(0, 0, 0, 1));
}

TEST(PoseLine, WrittenNamesReadBackAsThemselves) {
  TempDir dir;
  const std::vector<std::string> names = {"plain.png",
                                          "with space.png",
                                          "quote\"inside.png",
                                          "#starts-with-hash.png",
                                          "back\\slash and space.png",
                                          "trailing\\",
                                          "\"quoted\"",
                                          "tab\tname.png"};
  std::vector<Rigid3> poses;
  for (size_t i = 0; i < names.size(); ++i) {
    poses.push_back(Rigid3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(double(i), 0, 0)));
  }
  write_absolute_pose_file(dir.file("poses.txt"), names, poses, "test");
  const PoseFile file = read_pose_file(dir.file("poses.txt"), std::nullopt, "", false);
  ASSERT_EQ(file.entries.size(), names.size());
  for (size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(file.entries[i].first, names[i]);
    EXPECT_EQ(file.entries[i].pose.translation.x(), double(i));
  }
  for (const std::string& name : names) {
    EXPECT_EQ(split_pose_fields(quote_pose_name(name) + " 1", "x").front(), name) << name;
  }
  EXPECT_EQ(quote_pose_name("plain.png"), "plain.png");
  EXPECT_EQ(quote_pose_name("#a"), "\"#a\"");
  EXPECT_EQ(quote_pose_name("a\"b"), "\"a\\\"b\"");
}

// A long file is parsed in parallel chunks: the entries keep the file's order, the error
// thrown is the earliest bad line's, and skipped lines are listed in file order.
TEST(PoseFileChunks, LongFilesKeepTheOrderAndTheEarliestError) {
  std::string text = "# name qw qx qy qz tx ty tz\n";
  const size_t lines = 70000;  // several chunks of the parser
  for (size_t i = 0; i < lines; ++i) {
    text += "frame" + std::to_string(i) + ".png 1 0 0 0 " + std::to_string(i) + " 0 0\n";
  }
  const PoseFile file = parse_pose_text(text, "preds.txt", std::nullopt, false);
  ASSERT_EQ(file.entries.size(), lines);
  for (size_t i = 0; i < lines; i += 9999) {
    EXPECT_EQ(file.entries[i].first, "frame" + std::to_string(i) + ".png");
    EXPECT_EQ(file.entries[i].where, "preds.txt:" + std::to_string(i + 2));
    EXPECT_EQ(file.entries[i].pose.translation.x(), static_cast<double>(i));
  }
  // Bad lines far apart (different chunks): the first one in the file is the error.
  std::string bad = text;
  const auto break_line = [&](size_t i) {
    const std::string line = "frame" + std::to_string(i) + ".png 1 0 0 0 ";
    bad.replace(bad.find(line), line.size(), "frame" + std::to_string(i) + ".png 1 0 0 x ");
  };
  break_line(60000);
  break_line(20000);
  EXPECT_EQ(error_of([&] { parse_pose_text(bad, "preds.txt", std::nullopt, false); }),
            "preds.txt:20002: qz 'x' is not a number");
  const PoseFile skipped = parse_pose_text(bad, "preds.txt", std::nullopt, true);
  EXPECT_EQ(skipped.entries.size(), lines - 2);
  ASSERT_EQ(skipped.invalid.size(), 2u);
  EXPECT_EQ(skipped.invalid[0].rfind("preds.txt:20002:", 0), 0u);
  EXPECT_EQ(skipped.invalid[1].rfind("preds.txt:60002:", 0), 0u);
}

}  // namespace
}  // namespace rpr
