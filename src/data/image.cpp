#include "data/image.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "util/error.h"

namespace rpr {

namespace {

std::vector<uint8_t> read_file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw InputError(str_cat(path, ": image file not found or unreadable"));
  const std::streamoff size = in.tellg();
  if (size <= 0) throw InputError(str_cat(path, ": image file is empty (0 bytes)"));
  std::vector<uint8_t> bytes(static_cast<size_t>(size));
  in.seekg(0);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), size)) {
    throw InputError(str_cat(path, ": read error after ", in.gcount(), " of ", size, " bytes"));
  }
  return bytes;
}

bool starts_with(const std::vector<uint8_t>& bytes, const char* magic, size_t length) {
  return bytes.size() >= length && std::memcmp(bytes.data(), magic, length) == 0;
}

// True when `pattern` occurs within the last `window` bytes.
bool tail_contains(const std::vector<uint8_t>& bytes, const char* pattern, size_t length,
                   size_t window) {
  if (bytes.size() < length) return false;
  const size_t from = bytes.size() > window ? bytes.size() - window : 0;
  const auto begin = bytes.begin() + static_cast<std::ptrdiff_t>(from);
  const auto* p = reinterpret_cast<const uint8_t*>(pattern);  // compare bytes, not signed chars
  return std::search(begin, bytes.end(), p, p + length) != bytes.end();
}

// Checks that a PNG or JPEG file is complete; decoders accept some truncated files silently.
void check_complete(const std::vector<uint8_t>& bytes, const std::string& path) {
  if (starts_with(bytes, "\x89PNG\r\n\x1a\n", 8)) {
    // The IEND chunk (length 0, "IEND", CRC) closes every PNG; some writers append padding.
    if (!tail_contains(bytes, "IEND\xae\x42\x60\x82", 8, 1024)) {
      throw InputError(str_cat(path, ": truncated or corrupt PNG (", bytes.size(),
                               " bytes, no IEND chunk at the end)"));
    }
  } else if (starts_with(bytes, "\xff\xd8\xff", 3)) {
    if (!tail_contains(bytes, "\xff\xd9", 2, 64)) {
      throw InputError(
          str_cat(path, ": truncated JPEG (", bytes.size(), " bytes, no end-of-image marker)"));
    }
  }
}

// The name of a format rpr does not read, recognised by its signature, for the error message.
std::string other_format(const std::vector<uint8_t>& bytes) {
  const auto at = [&](size_t offset, std::initializer_list<uint8_t> magic) {
    return bytes.size() >= offset + magic.size() &&
           std::equal(magic.begin(), magic.end(), bytes.begin() + static_cast<ptrdiff_t>(offset));
  };
  if (at(0, {'I', 'I', '*', 0}) || at(0, {'M', 'M', 0, '*'})) return "TIFF";
  if (at(0, {'B', 'M'})) return "BMP";
  if (at(0, {'R', 'I', 'F', 'F'}) && at(8, {'W', 'E', 'B', 'P'})) return "WebP";
  if (at(0, {'G', 'I', 'F', '8'})) return "GIF";
  if (at(4, {'j', 'P', ' ', ' '}) || at(0, {0xff, 0x4f, 0xff, 0x51})) return "JPEG 2000";
  if (at(0, {0x76, 0x2f, 0x31, 0x01})) return "OpenEXR";
  if (at(128, {'D', 'I', 'C', 'M'})) return "DICOM";
  if (at(0, {'#', '?'})) return "Radiance HDR";
  if (bytes.size() >= 2 && bytes[0] == 'P' && bytes[1] >= '1' && bytes[1] <= '7') return "PNM";
  std::string hex = "first bytes";
  for (size_t i = 0; i < std::min<size_t>(bytes.size(), 8); ++i) {
    static const char digits[] = "0123456789abcdef";
    hex += ' ';
    hex += digits[bytes[i] >> 4];
    hex += digits[bytes[i] & 15];
  }
  return hex;
}

// Only PNG and JPEG reach OpenCV: its other decoders (DICOM through GDCM, JPEG 2000, TIFF, EXR,
// ...) would widen the input surface to libraries that abort on malformed files.
void check_format(const std::vector<uint8_t>& bytes, const std::string& path) {
  if (starts_with(bytes, "\x89PNG\r\n\x1a\n", 8) || starts_with(bytes, "\xff\xd8\xff", 3)) return;
  throw InputError(str_cat(path, ": not a PNG or JPEG image (", other_format(bytes),
                           "); rpr reads PNG and JPEG files only"));
}

cv::Mat decode(const std::string& path, int flags) {
  const std::vector<uint8_t> bytes = read_file_bytes(path);
  check_format(bytes, path);
  check_complete(bytes, path);
  cv::Mat image;
  try {
    image = cv::imdecode(cv::_InputArray(bytes.data(), static_cast<int>(bytes.size())), flags);
  } catch (const cv::Exception& e) {
    throw InputError(str_cat(path, ": corrupt image (OpenCV: ", e.what(), ")"));
  }
  if (image.empty()) {
    throw InputError(str_cat(path, ": corrupt or unsupported image (", bytes.size(),
                             " bytes; OpenCV could not decode it)"));
  }
  return image;
}

std::string describe_type(const cv::Mat& m) {
  const int depth = m.depth();
  const char* bits = depth == CV_8U ? "8-bit" : depth == CV_16U ? "16-bit" : "non-integer";
  return str_cat(bits, " ", m.channels(), "-channel");
}

uint64_t splitmix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Area averaging when shrinking (no aliasing), bilinear when enlarging.
int interpolation_for(int from_w, int from_h, int to_w, int to_h) {
  return to_w < from_w && to_h < from_h ? cv::INTER_AREA : cv::INTER_LINEAR;
}

cv::Mat as_mat(const ImageU8& image) {
  return cv::Mat(image.height, image.width, CV_8UC3, const_cast<uint8_t*>(image.pixels.data()));
}

// ColorJitter on an HWC float image in [0, 1], torchvision's tensor formulas.
constexpr float kGrayR = 0.2989f;
constexpr float kGrayG = 0.587f;
constexpr float kGrayB = 0.114f;

void adjust_brightness(std::vector<float>& img, float factor) {
  for (float& x : img) x = std::clamp(x * factor, 0.0f, 1.0f);
}

void adjust_contrast(std::vector<float>& img, float factor) {
  double sum = 0.0;
  for (size_t p = 0; p < img.size(); p += 3) {
    sum += kGrayR * img[p] + kGrayG * img[p + 1] + kGrayB * img[p + 2];
  }
  const float mean = static_cast<float>(sum / (static_cast<double>(img.size()) / 3.0));
  const float offset = (1.0f - factor) * mean;
  for (float& x : img) x = std::clamp(factor * x + offset, 0.0f, 1.0f);
}

void adjust_saturation(std::vector<float>& img, float factor) {
  for (size_t p = 0; p < img.size(); p += 3) {
    const float gray = kGrayR * img[p] + kGrayG * img[p + 1] + kGrayB * img[p + 2];
    const float offset = (1.0f - factor) * gray;
    for (int c = 0; c < 3; ++c) img[p + c] = std::clamp(factor * img[p + c] + offset, 0.0f, 1.0f);
  }
}

// torchvision's _rgb2hsv, hue shift modulo 1, _hsv2rgb, with the algebra done once: in
// sixths of a turn, hue is (g - b) / c, 2 + (b - r) / c or 4 + (r - g) / c for the largest
// channel (c = max - min), and back p = v (1 - s) = min, q = max - c f, t = min + c f.
void adjust_hue(std::vector<float>& img, float shift) {
  const float shift6 = 6.0f * shift;
  for (size_t p = 0; p < img.size(); p += 3) {
    const float r = img[p], g = img[p + 1], b = img[p + 2];
    const float maxc = std::max({r, g, b});
    const float minc = std::min({r, g, b});
    if (maxc == minc) continue;  // grey: hue undefined, unchanged
    const float cr = maxc - minc;
    const float inv = 1.0f / cr;
    float h = maxc == r ? (g - b) * inv : maxc == g ? 2.0f + (b - r) * inv : 4.0f + (r - g) * inv;
    h += shift6;  // in [-4, 8]: one wrap brings it into [0, 6)
    if (h < 0.0f) h += 6.0f;
    if (h >= 6.0f) h -= 6.0f;
    const int sector = std::min(static_cast<int>(h), 5);
    const float f = h - static_cast<float>(sector);
    const float q = maxc - cr * f;
    const float t = minc + cr * f;
    float* out = &img[p];
    switch (sector) {
      case 0:
        out[0] = maxc, out[1] = t, out[2] = minc;
        break;
      case 1:
        out[0] = q, out[1] = maxc, out[2] = minc;
        break;
      case 2:
        out[0] = minc, out[1] = maxc, out[2] = t;
        break;
      case 3:
        out[0] = minc, out[1] = q, out[2] = maxc;
        break;
      case 4:
        out[0] = t, out[1] = minc, out[2] = maxc;
        break;
      default:
        out[0] = maxc, out[1] = minc, out[2] = q;
        break;
    }
  }
}

void to_grayscale(std::vector<float>& img) {
  for (size_t p = 0; p < img.size(); p += 3) {
    const float gray = kGrayR * img[p] + kGrayG * img[p + 1] + kGrayB * img[p + 2];
    img[p] = img[p + 1] = img[p + 2] = gray;
  }
}

}  // namespace

ImageU8 read_image_rgb(const std::string& path) {
  const cv::Mat bgr = decode(path, cv::IMREAD_COLOR);
  if (bgr.type() != CV_8UC3) {
    throw InputError(str_cat(path, ": decoded to ", describe_type(bgr), ", expected 8-bit colour"));
  }
  ImageU8 image(bgr.cols, bgr.rows);
  cv::Mat rgb(image.height, image.width, CV_8UC3, image.pixels.data());
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return image;
}

namespace {

uint32_t big_endian(const uint8_t* p, int bytes) {
  uint32_t value = 0;
  for (int i = 0; i < bytes; ++i) value = (value << 8) | p[i];
  return value;
}

// Reads `count` bytes at `offset`; false when the file ends first.
bool read_at(std::ifstream& in, std::streamoff offset, uint8_t* out, std::streamsize count) {
  in.clear();
  in.seekg(offset);
  return static_cast<bool>(in.read(reinterpret_cast<char*>(out), count));
}

// The size in a JPEG's first start-of-frame segment (SOF0..SOF15 except DHT, JPG and DAC),
// walking the marker segments from the start of the file.
ImageSize jpeg_size(std::ifstream& in, const std::string& path) {
  auto corrupt = [&](const char* what) {
    return InputError(str_cat(path, ": corrupt JPEG header (", what, ")"));
  };
  std::streamoff offset = 2;  // after SOI
  uint8_t head[9];
  while (true) {
    if (!read_at(in, offset, head, 2)) throw corrupt("no frame header before the end of file");
    if (head[0] != 0xff) throw corrupt("bytes between marker segments");
    const uint8_t marker = head[1];
    if (marker == 0xff) {  // fill byte
      offset += 1;
      continue;
    }
    if (marker == 0x01 || marker == 0xd8 || (marker >= 0xd0 && marker <= 0xd7)) {
      offset += 2;  // markers without a length
      continue;
    }
    if (marker == 0xd9 || marker == 0xda) throw corrupt("no frame header before the scan");
    if (!read_at(in, offset + 2, head, 2)) throw corrupt("segment length cut off");
    const uint32_t length = big_endian(head, 2);
    if (length < 2) throw corrupt("segment length below 2");
    const bool frame_header =
        marker >= 0xc0 && marker <= 0xcf && marker != 0xc4 && marker != 0xc8 && marker != 0xcc;
    if (frame_header) {
      // length (2), precision (1), height (2), width (2)
      if (length < 7 || !read_at(in, offset + 2, head, 7)) throw corrupt("frame header cut off");
      return {static_cast<int>(big_endian(head + 5, 2)), static_cast<int>(big_endian(head + 3, 2))};
    }
    offset += 2 + static_cast<std::streamoff>(length);
  }
}

}  // namespace

ImageSize read_image_size(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(str_cat(path, ": image file not found or unreadable"));
  uint8_t head[24];
  in.read(reinterpret_cast<char*>(head), sizeof(head));
  const std::streamsize got = in.gcount();
  if (got == 0) throw InputError(str_cat(path, ": image file is empty (0 bytes)"));
  ImageSize size;
  const std::vector<uint8_t> start(head, head + got);
  if (starts_with(start, "\x89PNG\r\n\x1a\n", 8)) {
    // Signature (8), then the IHDR chunk: length (4), "IHDR", width (4), height (4).
    if (got < 24 || std::memcmp(head + 12, "IHDR", 4) != 0) {
      throw InputError(str_cat(path, ": corrupt PNG header (no IHDR chunk after the signature)"));
    }
    size = {static_cast<int>(big_endian(head + 16, 4)), static_cast<int>(big_endian(head + 20, 4))};
  } else if (starts_with(start, "\xff\xd8\xff", 3)) {
    size = jpeg_size(in, path);
  } else {
    check_format(read_file_bytes(path), path);  // throws: rpr reads PNG and JPEG only
  }
  if (size.width <= 0 || size.height <= 0) {
    throw InputError(
        str_cat(path, ": corrupt image header (size ", size.width, "x", size.height, ")"));
  }
  return size;
}

std::vector<uint16_t> read_depth_png(const std::string& path, int* width, int* height) {
  const cv::Mat depth = decode(path, cv::IMREAD_UNCHANGED);
  if (depth.type() != CV_16UC1) {
    throw InputError(str_cat(path, ": depth map is ", describe_type(depth),
                             ", expected a 16-bit single-channel PNG (millimetres)"));
  }
  std::vector<uint16_t> values(size_t(depth.rows) * depth.cols);
  for (int y = 0; y < depth.rows; ++y) {
    std::memcpy(values.data() + size_t(y) * depth.cols, depth.ptr<uint16_t>(y),
                sizeof(uint16_t) * depth.cols);
  }
  *width = depth.cols;
  *height = depth.rows;
  return values;
}

uint64_t mix_seed(uint64_t seed, uint64_t a, uint64_t b, uint64_t c) {
  uint64_t h = splitmix(seed ^ 0x243f6a8885a308d3ULL);
  h = splitmix(h ^ a);
  h = splitmix(h ^ b);
  return splitmix(h ^ c);
}

uint64_t Rng::next() {
  state_ += 0x9e3779b97f4a7c15ULL;
  uint64_t z = state_;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

double Rng::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

double Rng::uniform(double low, double high) { return low + (high - low) * uniform(); }

uint64_t Rng::below(uint64_t n) {
  const uint64_t threshold = (0 - n) % n;  // 2^64 mod n: reject below it for no bias
  while (true) {
    const uint64_t r = next();
    if (r >= threshold) return r % n;
  }
}

ResizeMode parse_resize_mode(const std::string& text) {
  if (text == "shorter_side") return ResizeMode::kShorterSide;
  if (text == "exact") return ResizeMode::kExact;
  if (text == "none") return ResizeMode::kNone;
  throw ConfigError(
      str_cat("resize_mode must be one of shorter_side, exact, none (got '", text, "')"));
}

std::string to_string(ResizeMode mode) {
  switch (mode) {
    case ResizeMode::kShorterSide:
      return "shorter_side";
    case ResizeMode::kExact:
      return "exact";
    case ResizeMode::kNone:
      return "none";
  }
  return "shorter_side";
}

CropMode parse_crop_mode(const std::string& text) {
  if (text == "center") return CropMode::kCenter;
  if (text == "random") return CropMode::kRandom;
  throw ConfigError(str_cat("crop must be center or random (got '", text, "')"));
}

std::string to_string(CropMode mode) { return mode == CropMode::kRandom ? "random" : "center"; }

ImageTransformOptions ImageTransformOptions::eval() { return ImageTransformOptions{}; }

ImageTransformOptions ImageTransformOptions::train() {
  ImageTransformOptions options;
  options.crop = CropMode::kRandom;
  options.scale_min = 0.9;
  options.brightness = 0.3;
  options.contrast = 0.3;
  options.saturation = 0.3;
  options.hue = 0.05;
  return options;
}

bool ImageTransformOptions::is_random() const {
  return crop == CropMode::kRandom || scale_min != scale_max || brightness > 0 || contrast > 0 ||
         saturation > 0 || hue > 0 || grayscale > 0;
}

void ImageTransformOptions::check() const {
  if (width < 1) throw ConfigError(str_cat("width must be >= 1 (got ", width, ")"));
  if (height < 1) throw ConfigError(str_cat("height must be >= 1 (got ", height, ")"));
  if (resize_mode == ResizeMode::kShorterSide && resize < 1) {
    throw ConfigError(
        str_cat("resize must be >= 1 with resize_mode shorter_side (got ", resize, ")"));
  }
  if (resize_width < 0 || resize_height < 0) {
    throw ConfigError(str_cat("resize_width and resize_height must be >= 0 (got ", resize_width,
                              ", ", resize_height, "; 0 = the output size)"));
  }
  if (!(scale_min > 0 && scale_min <= scale_max && std::isfinite(scale_max))) {
    throw ConfigError(str_cat("scale_min must be in (0, scale_max] (got scale_min=", scale_min,
                              ", scale_max=", scale_max, ")"));
  }
  const std::pair<const char*, double> factors[] = {
      {"brightness", brightness}, {"contrast", contrast}, {"saturation", saturation}};
  for (const auto& [name, value] : factors) {
    if (!(value >= 0 && std::isfinite(value))) {
      throw ConfigError(str_cat(name, " must be >= 0 (got ", value, ")"));
    }
  }
  if (!(hue >= 0 && hue <= 0.5))
    throw ConfigError(str_cat("hue must be in [0, 0.5] (got ", hue, ")"));
  if (!(grayscale >= 0 && grayscale <= 1)) {
    throw ConfigError(str_cat("grayscale must be a probability in [0, 1] (got ", grayscale, ")"));
  }
  for (int c = 0; c < 3; ++c) {
    if (!(std[c] > 0 && std::isfinite(std[c]) && std::isfinite(mean[c]))) {
      throw ConfigError(str_cat("std must be > 0 and mean finite (channel ", c, ": mean ", mean[c],
                                ", std ", std[c], ")"));
    }
  }
}

ImageTransform::ImageTransform(const ImageTransformOptions& options) : options_(options) {
  options_.check();
}

void ImageTransform::base_size(int width, int height, int* base_width, int* base_height) const {
  switch (options_.resize_mode) {
    case ResizeMode::kShorterSide: {
      // torchvision Resize(int): the longer side is truncated, int(size * long / short).
      const int size = options_.resize;
      if (width <= height) {
        *base_width = size;
        *base_height = static_cast<int>(static_cast<int64_t>(size) * height / width);
      } else {
        *base_height = size;
        *base_width = static_cast<int>(static_cast<int64_t>(size) * width / height);
      }
      return;
    }
    case ResizeMode::kExact:
      *base_width = options_.resize_width > 0 ? options_.resize_width : options_.width;
      *base_height = options_.resize_height > 0 ? options_.resize_height : options_.height;
      return;
    case ResizeMode::kNone:
      *base_width = width;
      *base_height = height;
      return;
  }
}

ImageU8 remap_camera(const ImageU8& image, const Camera& camera,
                     const Eigen::Matrix3d& cam_from_new) {
  // OpenCV's pixel (0, 0) is the centre of the first pixel; SPEC's pixel centres are at + 0.5.
  Eigen::Matrix3d k;
  k << camera.fx, 0, camera.cx - 0.5, 0, camera.fy, camera.cy - 0.5, 0, 0, 1;
  const Eigen::Matrix3d new_to_input = k * cam_from_new * k.inverse();
  cv::Mat map(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) map.at<double>(r, c) = new_to_input(r, c);
  }
  ImageU8 out(image.width, image.height);
  cv::Mat dst = as_mat(out);
  cv::warpPerspective(as_mat(image), dst, map, dst.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                      cv::BORDER_REPLICATE);
  return out;
}

ImageU8 ImageTransform::base(const ImageU8& decoded) const {
  int bw = 0, bh = 0;
  base_size(decoded.width, decoded.height, &bw, &bh);
  if (bw == decoded.width && bh == decoded.height) return decoded;
  ImageU8 out(bw, bh);
  cv::Mat dst = as_mat(out);
  cv::resize(as_mat(decoded), dst, cv::Size(bw, bh), 0, 0,
             interpolation_for(decoded.width, decoded.height, bw, bh));
  return out;
}

void ImageTransform::apply(const ImageU8& base, uint64_t key, float* out) const {
  Rng rng(key);
  apply(base, rng, rng, out);
}

void ImageTransform::apply(const ImageU8& base, uint64_t window_key, uint64_t colour_key,
                           float* out) const {
  Rng window(window_key);
  Rng colour(colour_key);
  apply(base, window, colour, out);
}

void ImageTransform::apply(const ImageU8& base, Rng& window_rng, Rng& colour_rng,
                           float* out) const {
  const ImageTransformOptions& o = options_;
  Rng& rng = colour_rng;  // the photometric draws below (the same generator for one key)
  // Window size: f in [scale_min, scale_max], capped so that the window fits in the base.
  double f =
      o.scale_min == o.scale_max ? o.scale_min : window_rng.uniform(o.scale_min, o.scale_max);
  f = std::min(
      {f, static_cast<double>(base.width) / o.width, static_cast<double>(base.height) / o.height});
  const int ww = std::clamp(static_cast<int>(std::lround(o.width * f)), 1, base.width);
  const int wh = std::clamp(static_cast<int>(std::lround(o.height * f)), 1, base.height);
  int x0 = (base.width - ww) / 2;
  int y0 = (base.height - wh) / 2;
  if (o.crop == CropMode::kRandom) {
    x0 = static_cast<int>(window_rng.below(static_cast<uint64_t>(base.width - ww) + 1));
    y0 = static_cast<int>(window_rng.below(static_cast<uint64_t>(base.height - wh) + 1));
  }
  ImageU8 crop(o.width, o.height);
  const cv::Mat window = as_mat(base)(cv::Rect(x0, y0, ww, wh));
  cv::Mat dst = as_mat(crop);
  if (ww == o.width && wh == o.height) {
    window.copyTo(dst);
  } else {
    cv::resize(window, dst, cv::Size(o.width, o.height), 0, 0,
               interpolation_for(ww, wh, o.width, o.height));
  }

  // Photometric parameters, drawn in a fixed order whatever is enabled (torchvision's
  // ColorJitter.get_params draws the permutation first, then the four factors).
  int order[4] = {0, 1, 2, 3};
  for (int i = 3; i > 0; --i) std::swap(order[i], order[rng.below(i + 1)]);
  auto factor = [&](double amount) {
    return static_cast<float>(rng.uniform(std::max(0.0, 1.0 - amount), 1.0 + amount));
  };
  const float brightness = factor(o.brightness);
  const float contrast = factor(o.contrast);
  const float saturation = factor(o.saturation);
  const float hue = static_cast<float>(rng.uniform(-o.hue, o.hue));
  const bool gray = rng.bernoulli(o.grayscale);

  const size_t plane = size_t(o.width) * o.height;
  float scale[3], offset[3];
  for (int c = 0; c < 3; ++c) {
    scale[c] = o.normalize ? 1.0f / o.std[c] : 1.0f;
    offset[c] = o.normalize ? -o.mean[c] / o.std[c] : 0.0f;
  }
  const bool jitter = o.brightness > 0 || o.contrast > 0 || o.saturation > 0 || o.hue > 0;
  if (!jitter && !gray) {
    // Fast path: a lookup table per channel from uint8 to the normalised value.
    float table[3][256];
    for (int c = 0; c < 3; ++c) {
      for (int v = 0; v < 256; ++v) table[c][v] = v / 255.0f * scale[c] + offset[c];
    }
    const uint8_t* src = crop.pixels.data();
    for (size_t p = 0; p < plane; ++p) {
      for (int c = 0; c < 3; ++c) out[c * plane + p] = table[c][src[3 * p + c]];
    }
    return;
  }
  std::vector<float> img(crop.pixels.size());
  for (size_t i = 0; i < img.size(); ++i) img[i] = crop.pixels[i] / 255.0f;
  for (int op : order) {
    if (op == 0 && o.brightness > 0) adjust_brightness(img, brightness);
    if (op == 1 && o.contrast > 0) adjust_contrast(img, contrast);
    if (op == 2 && o.saturation > 0) adjust_saturation(img, saturation);
    if (op == 3 && o.hue > 0) adjust_hue(img, hue);
  }
  if (gray) to_grayscale(img);
  for (size_t p = 0; p < plane; ++p) {
    for (int c = 0; c < 3; ++c) out[c * plane + p] = img[3 * p + c] * scale[c] + offset[c];
  }
}

void ImageTransform::operator()(const ImageU8& decoded, uint64_t key, float* out) const {
  apply(base(decoded), key, out);
}

}  // namespace rpr
