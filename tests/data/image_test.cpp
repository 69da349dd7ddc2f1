#include "data/image.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "test_util.h"
#include "util/error.h"

namespace rpr {
namespace {

using test::TempDir;

// Writes a BGR image with OpenCV and returns the path.
std::string write_png(const TempDir& dir, const std::string& name, const cv::Mat& bgr) {
  std::string path = dir.file(name);
  EXPECT_TRUE(cv::imwrite(path, bgr));
  return path;
}

void truncate_file(const std::string& path, double keep_fraction) {
  const auto size = std::filesystem::file_size(path);
  std::filesystem::resize_file(path, static_cast<uintmax_t>(size * keep_fraction));
}

// A textured BGR test image (smooth gradients plus a pattern), so compression is not trivial.
cv::Mat textured(int width, int height) {
  cv::Mat image(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      image.at<cv::Vec3b>(y, x) =
          cv::Vec3b(static_cast<uint8_t>(x * 255 / width), static_cast<uint8_t>(y * 255 / height),
                    static_cast<uint8_t>(((x / 4 + y / 4) % 2) * 200));
    }
  }
  return image;
}

ImageU8 solid(int width, int height, uint8_t r, uint8_t g, uint8_t b) {
  ImageU8 image(width, height);
  for (size_t p = 0; p < image.pixels.size(); p += 3) {
    image.pixels[p] = r;
    image.pixels[p + 1] = g;
    image.pixels[p + 2] = b;
  }
  return image;
}

void set_pixel(ImageU8* image, int x, int y, uint8_t r, uint8_t g, uint8_t b) {
  uint8_t* p = image->row(y) + 3 * x;
  p[0] = r;
  p[1] = g;
  p[2] = b;
}

// Value of channel c at (x, y) of a CHW output of width w, height h.
float at(const std::vector<float>& chw, int w, int h, int c, int x, int y) {
  return chw[size_t(c) * w * h + size_t(y) * w + x];
}

// Runs one transform (a helper: "ImageTransform(o)(...)" would declare a variable o).
void transform(const ImageTransformOptions& o, const ImageU8& image, uint64_t key, float* out) {
  const ImageTransform t(o);
  t(image, key, out);
}

ImageTransformOptions plain(int width, int height) {
  ImageTransformOptions o;
  o.width = width;
  o.height = height;
  o.resize_mode = ResizeMode::kNone;
  o.normalize = false;
  return o;
}

TEST(ReadImage, DecodesRgbOrder) {
  TempDir dir;
  cv::Mat bgr(5, 7, CV_8UC3, cv::Scalar(0, 0, 0));
  bgr.at<cv::Vec3b>(2, 3) = cv::Vec3b(10, 20, 30);  // B, G, R
  const ImageU8 image = read_image_rgb(write_png(dir, "a.png", bgr));
  ASSERT_EQ(image.width, 7);
  ASSERT_EQ(image.height, 5);
  const uint8_t* p = image.row(2) + 3 * 3;
  EXPECT_EQ(p[0], 30);  // R
  EXPECT_EQ(p[1], 20);
  EXPECT_EQ(p[2], 10);  // B
}

TEST(ReadImage, TruncatedPngIsAnErrorNamingTheFile) {
  TempDir dir;
  const std::string path = write_png(dir, "frame-000001.color.png", textured(64, 48));
  truncate_file(path, 0.6);
  try {
    read_image_rgb(path);
    FAIL() << "a truncated PNG was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr(path));
    EXPECT_THAT(e.what(), testing::HasSubstr("truncated"));
  }
}

TEST(ReadImage, TruncatedJpegIsAnError) {
  // OpenCV decodes a truncated JPEG to a grey-filled image with only a warning.
  TempDir dir;
  const std::string path = dir.file("a.jpg");
  ASSERT_TRUE(cv::imwrite(path, textured(64, 48)));
  truncate_file(path, 0.7);
  EXPECT_THROW(read_image_rgb(path), InputError);
}

TEST(ReadImage, CorruptPngDataIsAnError) {
  TempDir dir;
  const std::string path = write_png(dir, "a.png", textured(64, 48));
  std::fstream file(path, std::ios::in | std::ios::out | std::ios::binary);
  file.seekp(60);  // inside the IDAT chunk; the IEND trailer stays intact
  const std::string garbage(40, '\x5a');
  file.write(garbage.data(), static_cast<std::streamsize>(garbage.size()));
  file.close();
  try {
    read_image_rgb(path);
    FAIL() << "a corrupt PNG was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr(path));
  }
}

TEST(ReadImage, MissingAndEmptyFilesAreErrors) {
  TempDir dir;
  EXPECT_THROW(read_image_rgb(dir.file("missing.png")), InputError);
  test::write_file(dir.file("empty.png"), "");
  try {
    read_image_rgb(dir.file("empty.png"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("empty"));
  }
  test::write_file(dir.file("text.png"), "not an image at all");
  EXPECT_THROW(read_image_rgb(dir.file("text.png")), InputError);
}

TEST(ReadImage, OtherFormatsAreRefusedByNameBeforeAnyDecoder) {
  // OpenCV would decode these; rpr reads PNG and JPEG only, and says which format it found.
  TempDir dir;
  const cv::Mat bgr = textured(16, 12);
  for (const auto& [name, format] : std::vector<std::pair<std::string, std::string>>{
           {"a.bmp", "BMP"}, {"a.tiff", "TIFF"}, {"a.ppm", "PNM"}}) {
    const std::string path = dir.file(name);
    ASSERT_TRUE(cv::imwrite(path, bgr)) << name;
    for (int reader = 0; reader < 3; ++reader) {
      try {
        int w = 0, h = 0;
        if (reader == 0) read_image_rgb(path);
        if (reader == 1) read_image_size(path);
        if (reader == 2) read_depth_png(path, &w, &h);
        FAIL() << name << " was accepted by reader " << reader;
      } catch (const InputError& e) {
        std::string expected = path;
        expected += ": not a PNG or JPEG image (" + format + "); rpr reads PNG and JPEG files only";
        EXPECT_THAT(e.what(), testing::HasSubstr(expected));
      }
    }
  }
  // An unknown signature is shown as its first bytes.
  test::write_file(dir.file("x.png"), std::string("\x00\x01\xabZ", 4));
  try {
    read_image_size(dir.file("x.png"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("(first bytes 00 01 ab 5a)"));
  }
}

TEST(ReadDepth, Reads16BitAndRejects8Bit) {
  TempDir dir;
  cv::Mat depth(4, 6, CV_16UC1, cv::Scalar(1500));
  depth.at<uint16_t>(1, 2) = 65535;
  ASSERT_TRUE(cv::imwrite(dir.file("d.png"), depth));
  int w = 0, h = 0;
  const std::vector<uint16_t> values = read_depth_png(dir.file("d.png"), &w, &h);
  EXPECT_EQ(w, 6);
  EXPECT_EQ(h, 4);
  EXPECT_EQ(values[1 * 6 + 2], 65535);
  EXPECT_EQ(values[0], 1500);
  ASSERT_TRUE(cv::imwrite(dir.file("c.png"), textured(6, 4)));
  try {
    read_depth_png(dir.file("c.png"), &w, &h);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("16-bit"));
  }
}

TEST(ImageTransform, ImageNetNormalisationOfAKnownPixel) {
  ImageTransformOptions o = plain(8, 6);
  o.normalize = true;
  ImageU8 image = solid(8, 6, 255, 128, 0);
  set_pixel(&image, 5, 2, 10, 200, 40);
  std::vector<float> out(3 * 8 * 6);
  transform(o, image, 0, out.data());
  // (x / 255 - mean) / std with mean (0.485, 0.456, 0.406), std (0.229, 0.224, 0.225), RGB.
  EXPECT_NEAR(at(out, 8, 6, 0, 0, 0), (1.0 - 0.485) / 0.229, 1e-5);
  EXPECT_NEAR(at(out, 8, 6, 1, 0, 0), (128 / 255.0 - 0.456) / 0.224, 1e-5);
  EXPECT_NEAR(at(out, 8, 6, 2, 0, 0), (0.0 - 0.406) / 0.225, 1e-5);
  EXPECT_NEAR(at(out, 8, 6, 0, 5, 2), (10 / 255.0 - 0.485) / 0.229, 1e-5);
  EXPECT_NEAR(at(out, 8, 6, 1, 5, 2), (200 / 255.0 - 0.456) / 0.224, 1e-5);
  EXPECT_NEAR(at(out, 8, 6, 2, 5, 2), (40 / 255.0 - 0.406) / 0.225, 1e-5);
}

TEST(ImageTransform, FileToTensorKeepsRgbOrder) {
  // Through OpenCV's BGR decoder: a pure red pixel must land in channel 0.
  TempDir dir;
  cv::Mat bgr(6, 8, CV_8UC3, cv::Scalar(0, 0, 255));
  const ImageU8 image = read_image_rgb(write_png(dir, "red.png", bgr));
  std::vector<float> out(3 * 8 * 6);
  ImageTransform(plain(8, 6))(image, 0, out.data());
  EXPECT_FLOAT_EQ(at(out, 8, 6, 0, 3, 3), 1.0f);
  EXPECT_FLOAT_EQ(at(out, 8, 6, 1, 3, 3), 0.0f);
  EXPECT_FLOAT_EQ(at(out, 8, 6, 2, 3, 3), 0.0f);
}

TEST(ImageTransform, ShorterSideResizeLikeTorchvision) {
  ImageTransformOptions o;  // shorter side 256
  const ImageTransform t(o);
  int w = 0, h = 0;
  t.base_size(640, 480, &w, &h);
  EXPECT_EQ(w, 341);  // int(256 * 640 / 480)
  EXPECT_EQ(h, 256);
  t.base_size(480, 640, &w, &h);
  EXPECT_EQ(w, 256);
  EXPECT_EQ(h, 341);
  const ImageU8 base = t.base(solid(640, 480, 1, 2, 3));
  EXPECT_EQ(base.width, 341);
  EXPECT_EQ(base.height, 256);
  o.resize_mode = ResizeMode::kExact;
  o.resize_width = 160;
  o.resize_height = 120;
  ImageTransform(o).base_size(640, 480, &w, &h);
  EXPECT_EQ(w, 160);
  EXPECT_EQ(h, 120);
}

TEST(ImageTransform, CentreCropPlacesTheWindowInTheMiddle) {
  // Base 12 x 10, output 8 x 6: window origin ((12 - 8) / 2, (10 - 6) / 2) = (2, 2).
  ImageU8 image = solid(12, 10, 0, 0, 0);
  set_pixel(&image, 3, 3, 255, 255, 255);
  std::vector<float> out(3 * 8 * 6);
  ImageTransform(plain(8, 6))(image, 0, out.data());
  EXPECT_FLOAT_EQ(at(out, 8, 6, 0, 1, 1), 1.0f);
  float total = 0;
  for (float v : out) total += v;
  EXPECT_FLOAT_EQ(total, 3.0f);  // only that pixel is lit
}

TEST(ImageTransform, RandomCropIsDeterministicFromTheKeyAndStaysInside) {
  ImageTransformOptions o = plain(8, 6);
  o.crop = CropMode::kRandom;
  ImageU8 image = solid(16, 12, 0, 0, 0);
  // Encode the position in the pixel values: R = x, G = y.
  for (int y = 0; y < 12; ++y) {
    for (int x = 0; x < 16; ++x) set_pixel(&image, x, y, x, y, 0);
  }
  const ImageTransform t(o);
  std::set<std::pair<int, int>> origins;
  for (uint64_t key = 0; key < 40; ++key) {
    std::vector<float> a(3 * 8 * 6), b(3 * 8 * 6);
    t(image, key, a.data());
    t(image, key, b.data());
    EXPECT_EQ(a, b);
    const int x0 = static_cast<int>(std::lround(at(a, 8, 6, 0, 0, 0) * 255));
    const int y0 = static_cast<int>(std::lround(at(a, 8, 6, 1, 0, 0) * 255));
    EXPECT_GE(x0, 0);
    EXPECT_LE(x0, 16 - 8);
    EXPECT_GE(y0, 0);
    EXPECT_LE(y0, 12 - 6);
    // The window is a plain crop: the far corner is offset by (7, 5).
    EXPECT_EQ(std::lround(at(a, 8, 6, 0, 7, 5) * 255), x0 + 7);
    EXPECT_EQ(std::lround(at(a, 8, 6, 1, 7, 5) * 255), y0 + 5);
    origins.insert({x0, y0});
  }
  EXPECT_GT(origins.size(), 10u);
}

TEST(ImageTransform, ScaleBelowOneZoomsIn) {
  // A window of half the output size is enlarged 2x: a 2x2 block becomes 4x4.
  ImageTransformOptions o = plain(8, 8);
  o.scale_min = o.scale_max = 0.5;
  ImageU8 image = solid(16, 16, 0, 0, 0);
  for (int y = 6; y < 8; ++y) {
    for (int x = 6; x < 8; ++x) set_pixel(&image, x, y, 255, 255, 255);
  }
  std::vector<float> out(3 * 8 * 8);
  transform(o, image, 0, out.data());
  // Window 4 x 4 at (6, 6): the block fills its top-left 2x2 base pixels = output 0..3.
  EXPECT_NEAR(at(out, 8, 8, 0, 1, 1), 1.0f, 1e-6);
  EXPECT_NEAR(at(out, 8, 8, 0, 7, 7), 0.0f, 1e-6);
}

TEST(ImageTransform, JitterChangesAppearanceNotGeometry) {
  ImageTransformOptions o = plain(32, 24);
  o.brightness = 0.4;
  o.contrast = 0.4;
  o.saturation = 0.4;
  o.hue = 0.1;
  ImageU8 image = solid(32, 24, 120, 60, 30);
  set_pixel(&image, 21, 7, 255, 255, 255);
  const ImageTransform jitter(o);
  std::vector<float> reference(3 * 32 * 24);
  ImageTransform(plain(32, 24))(image, 0, reference.data());
  int changed_keys = 0;
  for (uint64_t key = 0; key < 20; ++key) {
    std::vector<float> out(3 * 32 * 24);
    jitter(image, key, out.data());
    // The dot stays the brightest pixel, at the same place.
    int best = -1;
    float best_value = -1;
    for (int p = 0; p < 32 * 24; ++p) {
      const float lum = out[p] + out[32 * 24 + p] + out[2 * 32 * 24 + p];
      if (lum > best_value) best_value = lum, best = p;
    }
    EXPECT_EQ(best, 7 * 32 + 21) << "key " << key;
    double diff = 0;
    for (size_t i = 0; i < out.size(); ++i) diff += std::abs(out[i] - reference[i]);
    if (diff / out.size() > 0.01) ++changed_keys;
    std::vector<float> again(out.size());
    jitter(image, key, again.data());
    EXPECT_EQ(out, again) << "not deterministic for key " << key;
  }
  EXPECT_GE(changed_keys, 18);
}

TEST(ImageTransform, BrightnessScalesEveryPixelByOneFactor) {
  ImageTransformOptions o = plain(4, 4);
  o.brightness = 0.5;
  ImageU8 image = solid(4, 4, 100, 50, 20);
  std::vector<float> out(3 * 16);
  transform(o, image, 7, out.data());
  const float factor = out[0] / (100 / 255.0f);
  EXPECT_GE(factor, 0.5f);
  EXPECT_LE(factor, 1.5f);
  EXPECT_NEAR(out[16], 50 / 255.0f * factor, 1e-6);
  EXPECT_NEAR(out[32], 20 / 255.0f * factor, 1e-6);
}

TEST(ImageTransform, ContrastKeepsTheMeanGreyAndSaturationHueKeepGrey) {
  // Contrast blends towards the mean grey level: without clipping, that mean is unchanged.
  ImageTransformOptions o = plain(4, 2);
  o.contrast = 0.5;
  ImageU8 image = solid(4, 2, 100, 100, 100);
  for (int x = 0; x < 4; ++x) set_pixel(&image, x, 0, 140, 140, 140);
  std::vector<float> out(3 * 8);
  transform(o, image, 3, out.data());
  double mean = 0;
  for (int p = 0; p < 8; ++p) mean += out[p];
  EXPECT_NEAR(mean / 8, 120 / 255.0, 1e-4);                  // grey weights sum to 0.9999
  EXPECT_GT(std::abs(out[0] - out[4] - 40 / 255.0f), 1e-4);  // the spread did change

  // Saturation and hue leave grey pixels grey.
  ImageTransformOptions s = plain(4, 2);
  s.saturation = 0.8;
  s.hue = 0.5;
  transform(s, image, 5, out.data());
  for (int p = 0; p < 8; ++p) {
    EXPECT_NEAR(out[p], out[8 + p], 1e-6);
    EXPECT_NEAR(out[p], out[16 + p], 1e-6);
  }
}

TEST(ImageTransform, HueKeepsValueAndSaturation) {
  // A hue rotation keeps the largest and smallest channel values of every pixel.
  ImageTransformOptions o = plain(1, 1);
  o.hue = 0.5;
  const ImageU8 image = solid(1, 1, 200, 80, 20);
  std::set<int> dominant;
  for (uint64_t key = 0; key < 20; ++key) {
    std::vector<float> out(3);
    transform(o, image, key, out.data());
    EXPECT_NEAR(std::max({out[0], out[1], out[2]}), 200 / 255.0f, 1e-5);
    EXPECT_NEAR(std::min({out[0], out[1], out[2]}), 20 / 255.0f, 1e-5);
    dominant.insert(static_cast<int>(std::max_element(out.begin(), out.end()) - out.begin()));
  }
  EXPECT_GE(dominant.size(), 2u);  // the hue did move
}

// torchvision's _rgb2hsv / _hsv2rgb (functional_tensor.py), transcribed literally.
std::array<float, 3> reference_rgb2hsv(float r, float g, float b) {
  const float maxc = std::max({r, g, b}), minc = std::min({r, g, b});
  const bool eqc = maxc == minc;
  const float cr = maxc - minc;
  const float s = cr / (eqc ? 1.0f : maxc);
  const float d = eqc ? 1.0f : cr;
  const float rc = (maxc - r) / d, gc = (maxc - g) / d, bc = (maxc - b) / d;
  const float hr = (maxc == r) * (bc - gc);
  const float hg = ((maxc == g) && (maxc != r)) * (2.0f + rc - bc);
  const float hb = ((maxc != g) && (maxc != r)) * (4.0f + gc - rc);
  const float h = std::fmod((hr + hg + hb) / 6.0f + 1.0f, 1.0f);
  return {h, s, maxc};
}

std::array<float, 3> reference_hsv2rgb(float h, float s, float v) {
  const float i = std::floor(h * 6.0f);
  const float f = h * 6.0f - i;
  const float p = std::clamp(v * (1.0f - s), 0.0f, 1.0f);
  const float q = std::clamp(v * (1.0f - s * f), 0.0f, 1.0f);
  const float t = std::clamp(v * (1.0f - s * (1.0f - f)), 0.0f, 1.0f);
  const float a1[6] = {v, q, p, p, t, v}, a2[6] = {t, v, v, q, p, p}, a3[6] = {p, p, t, v, v, q};
  const int k = static_cast<int>(i) % 6;
  return {a1[k], a2[k], a3[k]};
}

TEST(ImageTransform, HueMatchesTorchvisionFormulas) {
  // Pixel 0 is pure red (hue 0): its output hue is the drawn shift. Every other pixel must then
  // be torchvision's adjust_hue with that shift.
  ImageTransformOptions o = plain(16, 16);
  o.hue = 0.5;
  ImageU8 image(16, 16);
  std::uniform_int_distribution<int> byte(0, 255);
  for (uint8_t& v : image.pixels) v = static_cast<uint8_t>(byte(test::rng()));
  set_pixel(&image, 0, 0, 255, 0, 0);
  for (uint64_t key = 0; key < 10; ++key) {
    std::vector<float> out(3 * 256);
    transform(o, image, key, out.data());
    const float shift = reference_rgb2hsv(out[0], out[256], out[512])[0];
    for (int p = 1; p < 256; ++p) {
      const uint8_t* in = image.pixels.data() + 3 * p;
      std::array<float, 3> hsv = reference_rgb2hsv(in[0] / 255.0f, in[1] / 255.0f, in[2] / 255.0f);
      const float h = std::fmod(hsv[0] + shift, 1.0f);
      const std::array<float, 3> rgb = reference_hsv2rgb(h, hsv[1], hsv[2]);
      for (int c = 0; c < 3; ++c) {
        ASSERT_NEAR(out[c * 256 + p], rgb[c], 2e-5) << "key " << key << " pixel " << p;
      }
    }
  }
}

TEST(ImageTransform, GrayscaleWithProbabilityOne) {
  ImageTransformOptions o = plain(2, 1);
  o.grayscale = 1.0;
  ImageU8 image = solid(2, 1, 200, 100, 50);
  std::vector<float> out(6);
  transform(o, image, 1, out.data());
  const float expected = (0.2989f * 200 + 0.587f * 100 + 0.114f * 50) / 255.0f;
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(out[c * 2], expected, 1e-5);
}

TEST(ImageTransform, TrainAndEvalDefaults) {
  EXPECT_FALSE(ImageTransformOptions::eval().is_random());
  EXPECT_TRUE(ImageTransformOptions::train().is_random());
  EXPECT_NO_THROW(ImageTransformOptions::train().check());
}

TEST(ImageTransform, CheckNamesTheField) {
  auto message = [](const ImageTransformOptions& o) {
    try {
      o.check();
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  ImageTransformOptions o;
  o.width = 0;
  EXPECT_THAT(message(o), testing::HasSubstr("width"));
  o = ImageTransformOptions();
  o.hue = 0.7;
  EXPECT_THAT(message(o), testing::HasSubstr("hue"));
  o = ImageTransformOptions();
  o.scale_min = 1.2;
  EXPECT_THAT(message(o), testing::HasSubstr("scale_min"));
  o = ImageTransformOptions();
  o.std[1] = 0;
  EXPECT_THAT(message(o), testing::HasSubstr("std"));
  EXPECT_THROW(parse_resize_mode("bilinear"), ConfigError);
  EXPECT_THROW(parse_crop_mode("corner"), ConfigError);
}

TEST(RemapCamera, EachPixelSamplesTheProjectionOfItsTurnedRay) {
  // A linear ramp in SPEC pixel coordinates (centres at + 0.5): bilinear sampling of it is
  // exact, so every output pixel must equal the ramp at the pixel where its ray, turned into
  // the original camera, projects (Camera::project / backproject: a second route to the map).
  Camera camera;
  camera.width = 64;
  camera.height = 48;
  camera.fx = 55;
  camera.fy = 50;
  camera.cx = 30;
  camera.cy = 25;
  const auto ramp = [](double u, double v) { return 20.0 + 2.5 * u + 1.5 * v; };
  ImageU8 image(camera.width, camera.height);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const uint8_t value = static_cast<uint8_t>(std::lround(ramp(x + 0.5, y + 0.5)));
      for (int c = 0; c < 3; ++c) image.row(y)[3 * x + c] = value;
    }
  }
  const Eigen::Matrix3d cam_from_turned =
      Eigen::AngleAxisd(0.12, Eigen::Vector3d(0.3, -1.0, 0.4).normalized()).toRotationMatrix();
  const ImageU8 turned = remap_camera(image, camera, cam_from_turned);
  ASSERT_EQ(turned.width, image.width);
  ASSERT_EQ(turned.height, image.height);
  int checked = 0;
  for (int y = 0; y < turned.height; ++y) {
    for (int x = 0; x < turned.width; ++x) {
      const Eigen::Vector3d ray = cam_from_turned * camera.backproject(x + 0.5, y + 0.5, 1.0);
      const Eigen::Vector2d source = camera.project(ray);
      if (source.x() < 1 || source.y() < 1 || source.x() > camera.width - 1 ||
          source.y() > camera.height - 1) {
        continue;  // the repeated edge
      }
      EXPECT_NEAR(turned.row(y)[3 * x], ramp(source.x(), source.y()), 1.01) << x << ", " << y;
      ++checked;
    }
  }
  EXPECT_GT(checked, turned.width * turned.height / 2);
  // A turn of nothing is the image itself.
  EXPECT_EQ(remap_camera(image, camera, Eigen::Matrix3d::Identity()).pixels, image.pixels);
}

TEST(Rng, BelowIsInRangeAndCoversIt) {
  Rng rng(mix_seed(1, 2, 3));
  std::set<uint64_t> seen;
  for (int i = 0; i < 1000; ++i) {
    const uint64_t v = rng.below(7);
    ASSERT_LT(v, 7u);
    seen.insert(v);
  }
  EXPECT_EQ(seen.size(), 7u);
  EXPECT_NE(mix_seed(1, 2, 3), mix_seed(1, 3, 2));
  EXPECT_NE(mix_seed(1, 2, 3), mix_seed(2, 2, 3));
}

}  // namespace
}  // namespace rpr
