// Issue 11, "no silent data loss": inputs the dataset readers used to accept silently (an image
// of another size than the camera, a Cambridge list without its header, a name listed twice,
// a second intrinsics line, ...) each give one InputError naming the file, the line, what was
// found and what was expected; and paths with spaces and non-ASCII characters work throughout.
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "data/dataset.h"
#include "data/depth_overlap.h"
#include "data/image.h"
#include "synth/synth.h"
#include "test_util.h"
#include "util/error.h"
#include "util/text.h"

namespace rpr {
namespace {

using test::TempDir;
using test::write_file;
using testing::HasSubstr;

const std::string kIdentityPose = "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n";

std::string input_error_of(const DatasetOptions& options, const std::string& split = "train") {
  try {
    read_split(options, split);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string all_warnings(const SplitFrames& split) {
  std::string text;
  for (const std::string& w : split.warnings) text += w + "\n";
  return text;
}

// A colour image with a horizontal gradient in red (so a decode can be checked).
void write_colour(const std::string& path, int width, int height) {
  cv::Mat bgr(height, width, CV_8UC3, cv::Scalar(0, 0, 0));
  for (int x = 0; x < width; ++x) bgr.col(x).setTo(cv::Scalar(20, 40, 4 * x));
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  ASSERT_TRUE(cv::imwrite(path, bgr)) << path;
}

void write_depth(const std::string& path, int width, int height, uint16_t mm) {
  ASSERT_TRUE(cv::imwrite(path, cv::Mat(height, width, CV_16UC1, cv::Scalar(mm)))) << path;
}

// A 7-Scenes-layout root: one sequence of `frames` identity poses with a colour image of
// image_width x image_height, and intrinsics.txt for a 64x48 camera (f 32, c (32, 24)).
DatasetOptions seven_scenes(const std::string& root, int image_width = 64, int image_height = 48,
                            int frames = 2) {
  write_file(root + "/TrainSplit.txt", "sequence1\n");
  write_file(root + "/TestSplit.txt", "sequence1\n");
  write_file(root + "/intrinsics.txt", "32 32 32 24 64 48\n");
  for (int k = 0; k < frames; ++k) {
    const std::string stem = root + "/seq-01/frame-00000" + std::to_string(k);
    write_file(stem + ".pose.txt", kIdentityPose);
    write_colour(stem + ".color.png", image_width, image_height);
  }
  DatasetOptions options;
  options.format = DatasetFormat::kSevenScenes;
  options.root = root;
  return options;
}

// ---- image sizes ----

TEST(ImageSize, ReadFromPngAndJpegHeaders) {
  TempDir dir;
  for (const char* ext : {"png", "jpg"}) {
    const std::string path = dir.file(std::string("a.") + ext);
    write_colour(path, 37, 21);
    const ImageSize size = read_image_size(path);
    EXPECT_EQ(size.width, 37) << ext;
    EXPECT_EQ(size.height, 21) << ext;
  }
  write_depth(dir.file("d.png"), 30, 10, 1000);
  EXPECT_EQ(read_image_size(dir.file("d.png")).width, 30);
  // A PNG cut inside its header, an empty file, a missing file, a file that is no image, a BMP
  // (OpenCV reads it; rpr reads PNG and JPEG only).
  write_file(dir.file("cut.png"), std::string("\x89PNG\r\n\x1a\n\0\0\0\x0dIH", 14));
  write_file(dir.file("empty.png"), "");
  write_file(dir.file("text.png"), "not an image");
  write_colour(dir.file("a.bmp"), 37, 21);
  for (const char* name : {"cut.png", "empty.png", "missing.png", "text.png", "a.bmp"}) {
    try {
      read_image_size(dir.file(name));
      ADD_FAILURE() << name << " was accepted";
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(dir.file(name))) << name;
    }
  }
}

TEST(ImageSizeCheck, ColourImageOfAnotherSizeIsAnErrorNamingImageSizesAndLine) {
  TempDir dir;
  const DatasetOptions options = seven_scenes(dir.file("scene"), 32, 24);
  const std::string image = dir.file("scene/seq-01/frame-000000.color.png");
  EXPECT_EQ(input_error_of(options),
            image +
                ": image is 32x24 pixels, expected 64x48 (the camera of frame "
                "'seq-01/frame-000000' listed at " +
                dir.file("scene/TrainSplit.txt") +
                ":1); give the intrinsics at this size (dataset.camera or intrinsics.txt) or set "
                "dataset.scale_intrinsics: true to scale the intrinsics to it");
}

TEST(ImageSizeCheck, ScaleIntrinsicsScalesFxCxByWidthAndFyCyByHeight) {
  TempDir dir;
  DatasetOptions options = seven_scenes(dir.file("scene"), 16, 36);
  options.scale_intrinsics = true;
  const SplitFrames split = read_split(options, "train");
  ASSERT_EQ(split.frames.size(), 2u);
  // 64x48 -> 16x36: width ratio 0.25, height ratio 0.75.
  EXPECT_EQ(split.frames[0].camera, (Camera{8, 24, 8, 18, 16, 36}));
  // Images of the camera's own size are left alone.
  TempDir same;
  options = seven_scenes(same.file("scene"));
  options.scale_intrinsics = true;
  EXPECT_EQ(read_split(options, "train").frames[1].camera, (Camera{32, 32, 32, 24, 64, 48}));
}

TEST(ImageSizeCheck, DepthMapOfAnotherSizeIsAnErrorUnlessScaled) {
  TempDir dir;
  DatasetOptions options = seven_scenes(dir.file("scene"));
  const std::string depth = dir.file("scene/seq-01/frame-000001.depth.png");
  write_depth(dir.file("scene/seq-01/frame-000000.depth.png"), 64, 48, 2000);
  write_depth(depth, 32, 24, 2000);
  const std::string e = input_error_of(options);
  EXPECT_THAT(e, HasSubstr(depth + ": depth map is 32x24 pixels, expected 64x48"));
  EXPECT_THAT(e, HasSubstr("frame 'seq-01/frame-000001' listed at " +
                           dir.file("scene/TrainSplit.txt") + ":1"));
  EXPECT_THAT(e, HasSubstr("write the depth map at the camera's size (registered to the colour "
                           "image) or set dataset.scale_intrinsics: true"));
  // Allowed: the depth loader scales the colour intrinsics to the depth map.
  options.scale_intrinsics = true;
  const SplitFrames split = read_split(options, "train");
  const DepthFrame frame = load_depth_frame(split.frames[1], DepthOverlapOptions());
  EXPECT_EQ(frame.camera, (Camera{16, 16, 16, 12, 32, 24}));
}

TEST(ImageSizeCheck, PoseListAndCambridgeImagesAreCheckedAtTheirListLine) {
  TempDir dir;
  DatasetOptions list;
  list.format = DatasetFormat::kPoseList;
  list.root = dir.path();
  list.train_file = list.test_file = "list.txt";
  list.camera = Camera{32, 32, 32, 24, 64, 48};
  write_file(dir.file("list.txt"), "# name q t f\na.png 1 0 0 0 0 0 0\nb.png 1 0 0 0 0 0 0 40\n");
  write_colour(dir.file("a.png"), 64, 48);
  write_colour(dir.file("b.png"), 128, 96);
  const std::string e = input_error_of(list);
  EXPECT_THAT(e, HasSubstr(dir.file("b.png") + ": image is 128x96 pixels, expected 64x48"));
  EXPECT_THAT(e, HasSubstr("listed at " + dir.file("list.txt") + ":3"));
  // The f column is the focal at the camera's size; scaling follows it.
  list.scale_intrinsics = true;
  EXPECT_EQ(read_split(list, "train").frames[1].camera, (Camera{80, 80, 64, 48, 128, 96}));

  DatasetOptions cambridge;
  cambridge.format = DatasetFormat::kCambridge;
  cambridge.root = dir.file("cam");
  write_file(dir.file("cam/dataset_train.txt"),
             "Title\nImageFile, Camera Position [X Y Z W P Q R]\n\nseq1/frame00001.png 0 0 0 1 0 0 "
             "0\n");
  write_colour(dir.file("cam/seq1/frame00001.png"), 1920, 1080);  // the original resolution
  EXPECT_THAT(input_error_of(cambridge),
              HasSubstr(dir.file("cam/seq1/frame00001.png") +
                        ": image is 1920x1080 pixels, expected 852x480 (the camera of frame "
                        "'seq1/frame00001.png' listed at " +
                        dir.file("cam/dataset_train.txt") + ":4)"));
  cambridge.scale_intrinsics = true;
  const Camera scaled = read_split(cambridge, "train").frames[0].camera;
  EXPECT_DOUBLE_EQ(scaled.fx, 744.375 * 1920 / 852);
  EXPECT_DOUBLE_EQ(scaled.cy, 540.0);
}

TEST(ImageSizeCheck, CambridgeRootUsesItsIntrinsicsFile) {
  TempDir dir;
  DatasetOptions cambridge;
  cambridge.format = DatasetFormat::kCambridge;
  cambridge.root = dir.path();
  write_file(dir.file("dataset_train.txt"), "a\nb\n\nseq1/frame00001.png 0 0 0 1 0 0 0\n");
  write_file(dir.file("intrinsics.txt"), "40 40 16 12 32 24\n");
  write_colour(dir.file("seq1/frame00001.png"), 32, 24);
  EXPECT_EQ(read_split(cambridge, "train").frames[0].camera, (Camera{40, 40, 16, 12, 32, 24}));
}

// ---- Cambridge header ----

// The lines of a real Cambridge list (ShopFacade train), from `first` (0-based) on.
std::string shop_facade_from(size_t first) {
  const std::vector<std::string> lines =
      read_lines(test::real_poses_dir() + "/cambridge/ShopFacade/dataset_train.txt");
  std::string text;
  for (size_t i = first; i < lines.size(); ++i) text += lines[i] + "\n";
  return text;
}

TEST(CambridgeHeader, MissingHeaderLinesAreAnErrorNotThreeLostPoses) {
  TempDir dir;
  DatasetOptions options;
  options.format = DatasetFormat::kCambridge;
  options.root = dir.path();
  write_file(dir.file("dataset_train.txt"), shop_facade_from(0));
  EXPECT_EQ(read_split(options, "train").frames.size(), 231u);
  write_file(dir.file("dataset_train.txt"), shop_facade_from(3));  // no header at all
  EXPECT_EQ(input_error_of(options),
            dir.file("dataset_train.txt") +
                ":1: found a pose row where header line 1 was expected: the 3 "
                "header lines appear to be missing (expected 3 lines of text, "
                "then 'image X Y Z W P Q R' rows)");
  write_file(dir.file("dataset_train.txt"), shop_facade_from(1));  // first header line lost
  EXPECT_THAT(input_error_of(options),
              HasSubstr("dataset_train.txt:3: found a pose row where header"));
}

// ---- duplicates ----

TEST(Duplicates, PoseListNamingAnImageTwice) {
  TempDir dir;
  const std::vector<std::string> lines =
      read_lines(test::real_poses_dir() + "/7scenes/heads/pgt_dslam/heads_train.txt");
  std::string text;
  for (const std::string& line : lines) text += line + "\n";
  write_file(dir.file("train.txt"), text + lines[2] + "\n");
  DatasetOptions options;
  options.format = DatasetFormat::kPoseList;
  options.root = dir.path();
  options.train_file = options.test_file = "train.txt";
  EXPECT_EQ(input_error_of(options),
            str_cat(dir.file("train.txt"), ":", lines.size() + 1,
                    ": image 'seq-02/frame-000975.color.png' already listed at line 3"));
}

TEST(Duplicates, CambridgeListNamingAnImageTwice) {
  TempDir dir;
  DatasetOptions options;
  options.format = DatasetFormat::kCambridge;
  options.root = dir.path();
  // Line 4 is seq2/frame00001.png; repeat it (another pose) at the end.
  write_file(dir.file("dataset_train.txt"),
             shop_facade_from(0) + "seq2/frame00001.png 1 2 3 1 0 0 0\n");
  EXPECT_EQ(
      input_error_of(options),
      dir.file("dataset_train.txt") + ":235: image 'seq2/frame00001.png' already listed at line 4");
}

TEST(Duplicates, SevenScenesSplitNamingASequenceTwice) {
  TempDir dir;
  const DatasetOptions options = seven_scenes(dir.file("scene"));
  write_file(dir.file("scene/TrainSplit.txt"), "sequence1\n\nseq-01\n");
  EXPECT_EQ(input_error_of(options),
            dir.file("scene/TrainSplit.txt") + ":3: sequence 'seq-01' already listed at line 1");
}

// ---- other readers ----

TEST(IntrinsicsFile, SecondLineAndFractionalSizeAreErrors) {
  TempDir dir;
  const DatasetOptions options = seven_scenes(dir.file("scene"));
  const std::string path = dir.file("scene/intrinsics.txt");
  write_file(path, "# fx fy cx cy width height\n32 32 32 24 64 48\n\n525 525 320 240 640 480\n");
  EXPECT_EQ(input_error_of(options),
            path +
                ":4: a second intrinsics line (the first is line 2); expected "
                "exactly one 'fx fy cx cy width height'");
  write_file(path, "32 32 32 24 64.5 48\n");
  EXPECT_EQ(input_error_of(options), path + ":1: width '64.5' is not a whole number of pixels > 0");
  write_file(path, "32 32 32 24 64 1e12\n");
  EXPECT_THAT(input_error_of(options), HasSubstr(":1: height '1e12' is not a whole number"));
}

TEST(SevenScenesFrames, ImagesWithoutPoseAndPosesWithoutImageAreReported) {
  TempDir dir;
  const DatasetOptions options = seven_scenes(dir.file("scene"), 64, 48, 3);
  std::filesystem::remove(dir.file("scene/seq-01/frame-000001.color.png"));
  write_colour(dir.file("scene/seq-01/frame-000009.color.png"), 64, 48);
  const SplitFrames split = read_split(options, "train");
  ASSERT_EQ(split.frames.size(), 3u);
  EXPECT_TRUE(split.frames[1].image_path.empty());
  const std::string w = all_warnings(split);
  EXPECT_THAT(w, HasSubstr(dir.file("scene/TrainSplit.txt") + ":1: skipped 1 colour images in " +
                           dir.file("scene/seq-01") +
                           " without a pose file, e.g. frame-000009.color.png (expected "
                           "frame-000009.pose.txt)"));
  EXPECT_THAT(w, HasSubstr(dir.file("scene/TrainSplit.txt") +
                           ": 1 image files named in the list are missing on disk: "
                           "seq-01/frame-000001"));
}

TEST(SevenScenesFrames, HugeSequenceNumberIsAnInputError) {
  TempDir dir;
  const DatasetOptions options = seven_scenes(dir.file("scene"));
  write_file(dir.file("scene/TrainSplit.txt"), "sequence99999999999\n");
  EXPECT_EQ(input_error_of(options), dir.file("scene/TrainSplit.txt") +
                                         ":1: expected a sequence name like 'sequence1', found "
                                         "'sequence99999999999'");
}

TEST(PoseListRows, ZeroAndNonUnitQuaternionsAndQuotes) {
  TempDir dir;
  DatasetOptions options;
  options.format = DatasetFormat::kPoseList;
  options.root = dir.path();
  options.train_file = options.test_file = "list.txt";
  write_file(dir.file("list.txt"), "a.png 1 0 0 0 0 0 0\nb.png 0 0 0 0 1 2 3\n");
  EXPECT_EQ(input_error_of(options), dir.file("list.txt") + ":2: quaternion is zero");
  write_file(dir.file("list.txt"), "a.png 2 0 0 0 0 0 0\n");
  const SplitFrames split = read_split(options, "train");
  EXPECT_THAT(all_warnings(split),
              HasSubstr(dir.file("list.txt") + ":1: quaternion of a.png has norm 2; normalised"));
  EXPECT_THAT(all_warnings(split), HasSubstr("(poses only)"));
  write_file(dir.file("list.txt"), "\"a b.png 1 0 0 0 0 0 0\n");
  EXPECT_EQ(input_error_of(options),
            dir.file("list.txt") + ":1: unterminated quoted name (expected a closing '\"')");
  write_file(dir.file("list.txt"), "a b.png 1 0 0 0 0 0 0\n");
  EXPECT_EQ(input_error_of(options),
            dir.file("list.txt") +
                ":1: value 'b.png' after the name 'a' is not a number (write a "
                "name with spaces in double quotes)");
  write_file(dir.file("list.txt"), "a b c.png 1 0 0 0 0 0 0\n");
  EXPECT_EQ(input_error_of(options),
            dir.file("list.txt") +
                ":1: expected 8 or 9 columns 'name qw qx qy qz tx ty tz [f]', "
                "found 10 (write a name with spaces in double quotes)");
}

// ---- paths with spaces and non-ASCII characters ----

TEST(Paths, SpacesAndNonAsciiInRootsImageNamesAndOutputDirs) {
  TempDir dir;
  const std::string root = dir.file("my scène/données 7 scenes");
  DatasetOptions options = seven_scenes(root, 64, 48, 2);
  write_depth(root + "/seq-01/frame-000000.depth.png", 64, 48, 1500);
  const SplitFrames split = read_split(options, "train");
  ASSERT_EQ(split.frames.size(), 2u);
  EXPECT_EQ(options.scene_name(), "données 7 scenes");
  EXPECT_EQ(split.frames[0].image_path, root + "/seq-01/frame-000000.color.png");
  const ImageU8 image = read_image_rgb(split.frames[0].image_path);
  EXPECT_EQ(image.width, 64);
  EXPECT_EQ(image.row(0)[3 * 10], 40);  // red = 4 x at column 10
  EXPECT_EQ(load_depth_frame(split.frames[0], DepthOverlapOptions()).at(0, 0), 1500);
  EXPECT_TRUE(split.warnings.empty()) << all_warnings(split);

  // A pose list whose image names hold spaces (quoted) and non-ASCII characters.
  DatasetOptions list;
  list.format = DatasetFormat::kPoseList;
  list.root = root;
  list.image_root = dir.file("images ü");
  list.train_file = list.test_file = "poses é.txt";
  list.camera = Camera{32, 32, 32, 24, 64, 48};
  write_file(root + "/poses é.txt",
             "\"seq 1/frame 0.png\" 1 0 0 0 0 0 0\ncafé/ß.png 1 0 0 0 1 0 0\n"
             "\"東京/名前.png\"\t1 0 0 0 0 1 0 40\n");
  write_colour(list.image_root + "/seq 1/frame 0.png", 64, 48);
  write_colour(list.image_root + "/café/ß.png", 64, 48);
  write_colour(list.image_root + "/東京/名前.png", 64, 48);
  const SplitFrames listed = read_split(list, "train");
  ASSERT_EQ(listed.frames.size(), 3u);
  EXPECT_EQ(listed.frames[0].name, "seq 1/frame 0.png");
  EXPECT_EQ(listed.frames[0].sequence, "seq 1");
  EXPECT_EQ(listed.frames[1].image_path, list.image_root + "/café/ß.png");
  EXPECT_EQ(listed.frames[2].name, "東京/名前.png");
  EXPECT_DOUBLE_EQ(listed.frames[2].camera.fx, 40.0);
  for (const Frame& f : listed.frames) EXPECT_EQ(read_image_rgb(f.image_path).height, 48);
  EXPECT_TRUE(listed.warnings.empty()) << all_warnings(listed);
  // The same name twice, once quoted, is still a duplicate.
  write_file(root + "/poses é.txt", "café/ß.png 1 0 0 0 0 0 0\n\"café/ß.png\" 1 0 0 0 0 0 0\n");
  EXPECT_EQ(input_error_of(list),
            root + "/poses é.txt:2: image 'café/ß.png' already listed at line 1");

  // rpr synth writing into such an output directory, read back by the 7-Scenes reader.
  SynthOptions synth;
  synth.width = 32;
  synth.height = 24;
  synth.sequences = 2;
  synth.frames_per_sequence = 3;
  synth.test_sequences = {2};
  synth.furniture = 1;
  synth.small_objects = 1;
  synth.posters = 1;
  synth.shadows = false;
  synth.threads = 1;
  SynthOutputOptions output;
  output.out_dir = dir.file("sortie à/scène synthétique");
  write_synth_scene(synth, output);
  DatasetOptions written;
  written.root = output.out_dir;
  const SplitFrames test_split = read_split(written, "test");
  ASSERT_EQ(test_split.frames.size(), 3u);
  EXPECT_EQ(test_split.frames[2].camera.width, 32);
  EXPECT_EQ(read_image_rgb(test_split.frames[2].image_path).width, 32);
  EXPECT_TRUE(test_split.warnings.empty()) << all_warnings(test_split);
}

}  // namespace
}  // namespace rpr
