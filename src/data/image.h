#pragma once
// The image pipeline (SPEC section 5, training data): decoding, resizing and cropping, colour
// augmentation and ImageNet normalisation, with every random choice drawn from a key derived
// from the seed (mix_seed), so a sample looks the same whichever thread decodes it.
//
// Two steps, so that the deterministic part can be cached:
//   1. base = resize(decode(file))          uint8 RGB, deterministic (ImageTransform::base)
//   2. out  = normalise(colour(crop(base)))  float32 CHW (ImageTransform::apply, keyed)
// Data layer: no torch. Outputs are plain float buffers that the model layer wraps with
// torch::from_blob.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "geometry/camera.h"

namespace rpr {

// An 8-bit RGB image, rows top to bottom, pixels interleaved R, G, B (HWC).
struct ImageU8 {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> pixels;  // width * height * 3 bytes, RGB order

  ImageU8() = default;
  ImageU8(int width, int height)
      : width(width), height(height), pixels(size_t(width) * height * 3) {}
  uint8_t* row(int y) { return pixels.data() + size_t(y) * width * 3; }
  const uint8_t* row(int y) const { return pixels.data() + size_t(y) * width * 3; }
  size_t bytes() const { return pixels.size(); }
};

// Decodes a colour image (PNG or JPEG) to RGB. OpenCV decodes BGR and fills a truncated JPEG
// with grey (a warning on stderr, not an error), so the file is read here first and checked: it
// must exist and be non-empty, start with a PNG or JPEG signature (other formats are refused by
// name, "not a PNG or JPEG image (TIFF)", before any decoder sees them), a PNG must end with its
// IEND chunk and a JPEG with its EOI marker, and the decoder must return an image. Each failure
// throws InputError naming the file and what is wrong ("truncated PNG: no IEND chunk ...").
ImageU8 read_image_rgb(const std::string& path);

// The pixel size of an image file (colour or depth), read from its header without decoding
// the pixels: PNG (IHDR chunk) and JPEG (SOF marker). Throws InputError naming the file when it
// is missing, empty, another format, or its header is corrupt.
struct ImageSize {
  int width = 0;
  int height = 0;
};
ImageSize read_image_size(const std::string& path);

// Decodes a 16-bit single-channel PNG (a depth map) into row-major values, with the same
// file checks as read_image_rgb; throws InputError when the file is not 16-bit 1-channel.
std::vector<uint16_t> read_depth_png(const std::string& path, int* width, int* height);

// A 64-bit key for a random stream from the seed and up to three indices (SplitMix64 mixing):
// The image the same camera would see with its axes mapped by `cam_from_new` (x_cam =
// cam_from_new x_new): a rotation turns the camera about its centre (world_from_new =
// world_from_cam * cam_from_new), diag(-1, 1, 1) mirrors it left-right. Pixel p' of the result
// samples the input at K cam_from_new K^-1 p' (bilinear), and where that falls outside the
// input the nearest edge pixel is repeated. `camera` holds the intrinsics at the input's size
// (scale them with the image). Exact whatever the scene's depth, since the centre does not
// move: the rotation and mirror augmentations of PairDatasetOptions.
ImageU8 remap_camera(const ImageU8& image, const Camera& camera,
                     const Eigen::Matrix3d& cam_from_new);

// mix_seed(seed, epoch, sample, slot) differs for every argument tuple in practice.
uint64_t mix_seed(uint64_t seed, uint64_t a, uint64_t b = 0, uint64_t c = 0);

// A small counter-based generator (SplitMix64) with platform-independent helpers (the standard
// distributions differ between library implementations; these do not).
class Rng {
 public:
  explicit Rng(uint64_t key) : state_(key) {}
  uint64_t next();
  double uniform();                         // [0, 1)
  double uniform(double low, double high);  // [low, high)
  uint64_t below(uint64_t n);               // [0, n), n > 0, unbiased
  bool bernoulli(double p) { return uniform() < p; }

 private:
  uint64_t state_;
};

enum class ResizeMode {
  kShorterSide,  // scale so that the shorter side is `resize` pixels (aspect kept)
  kExact,        // scale to exactly resize_width x resize_height
  kNone,         // keep the decoded size
};
// "shorter_side" / "exact" / "none"; throws ConfigError otherwise.
ResizeMode parse_resize_mode(const std::string& text);
std::string to_string(ResizeMode mode);

enum class CropMode {
  kCenter,  // the crop window is centred (eval)
  kRandom,  // uniformly random position (train)
};
// "center" / "random"; throws ConfigError otherwise.
CropMode parse_crop_mode(const std::string& text);
std::string to_string(CropMode mode);

// One transform (train or eval). Geometry: the base image is resized (resize_mode), then a
// window is cut and resized to width x height: the window is (width * f) x (height * f)
// base pixels, f drawn uniformly from [scale_min, scale_max] (capped so the window fits), placed
// by crop_mode. f = 1 is a plain crop; f < 1 zooms in. Photometric, in this order:
// ColorJitter (brightness, contrast, saturation, hue in a random order, exactly as torchvision's
// ColorJitter), random grayscale, then (x / 255 - mean) / std per channel.
struct ImageTransformOptions {
  int width = 224;                                    // output width in pixels, >= 1
  int height = 224;                                   // output height in pixels, >= 1
  ResizeMode resize_mode = ResizeMode::kShorterSide;  // how the decoded image is scaled first
  int resize = 256;                   // shorter_side: the shorter side's length, >= 1
  int resize_width = 0;               // exact: base width (0 = width)
  int resize_height = 0;              // exact: base height (0 = height)
  CropMode crop = CropMode::kCenter;  // where the window is cut
  double scale_min = 1.0;             // window size factor range f, 0 < min <= max
  double scale_max = 1.0;             //   (the window must fit: f * size <= base size)
  double brightness = 0.0;            // factor in [max(0, 1 - b), 1 + b], b >= 0
  double contrast = 0.0;              // factor in [max(0, 1 - c), 1 + c], c >= 0
  double saturation = 0.0;            // factor in [max(0, 1 - s), 1 + s], s >= 0
  double hue = 0.0;                   // shift in [-h, h] turns, 0 <= h <= 0.5
  double grayscale = 0.0;             // probability of converting to grey, [0, 1]
  bool normalize = true;              // ImageNet normalisation; false: x / 255
  std::array<float, 3> mean = {0.485f, 0.456f, 0.406f};  // per channel, RGB order
  std::array<float, 3> std = {0.229f, 0.224f, 0.225f};   // per channel, RGB order, > 0

  // Eval: shorter side 256, centre crop 224 x 224, no augmentation.
  static ImageTransformOptions eval();
  // Train: shorter side 256, random crop 224 x 224 with f in [0.9, 1], ColorJitter(0.3, 0.3,
  // 0.3, 0.05), no grayscale.
  static ImageTransformOptions train();

  // True when apply() uses its random key (random crop, scale range, jitter or grayscale).
  bool is_random() const;
  // Throws ConfigError naming the field ("scale_min must be in (0, scale_max] (got 0)").
  void check() const;
};

class ImageTransform {
 public:
  explicit ImageTransform(const ImageTransformOptions& options);
  const ImageTransformOptions& options() const { return options_; }

  // The size base() gives an image of width x height (for cache size estimates).
  void base_size(int width, int height, int* base_width, int* base_height) const;
  // Step 1 (deterministic, cacheable): the resized image. Throws InputError when the base is
  // smaller than the output (e.g. exact 100x100 base for a 224x224 output).
  ImageU8 base(const ImageU8& decoded) const;
  // Step 2: crop, colour and normalise `base`, drawing every random choice from `key`; writes
  // 3 * height * width floats, channel-major (CHW, RGB), into `out`.
  void apply(const ImageU8& base, uint64_t key, float* out) const;
  // The same with the window (its size f and, for a random crop, its place) drawn from
  // `window_key` and the photometric choices from `colour_key`: the two images of a pair given
  // one window_key are cut as by one camera (the same zoom), each with its own colours.
  void apply(const ImageU8& base, uint64_t window_key, uint64_t colour_key, float* out) const;
  // base() then apply().
  void operator()(const ImageU8& decoded, uint64_t key, float* out) const;

  size_t output_floats() const { return size_t(3) * options_.width * options_.height; }

 private:
  void apply(const ImageU8& base, Rng& window_rng, Rng& colour_rng, float* out) const;

  ImageTransformOptions options_;
};

}  // namespace rpr
