#include <algorithm>
#include <cmath>
#include <set>

#include "synth/synth.h"
#include "util/error.h"

namespace rpr {

SynthFormat parse_synth_format(const std::string& text) {
  if (text == "7scenes") return SynthFormat::kSevenScenes;
  if (text == "cambridge") return SynthFormat::kCambridge;
  throw ConfigError(str_cat("format must be one of 7scenes, cambridge (got '", text, "')"));
}

std::string to_string(SynthFormat format) {
  return format == SynthFormat::kCambridge ? "cambridge" : "7scenes";
}

Camera SynthOptions::camera() const {
  Camera camera;
  camera.width = width;
  camera.height = height;
  camera.fx = fx > 0 ? fx : 525.0 * width / 640.0;
  camera.fy = fy > 0 ? fy : camera.fx;
  camera.cx = cx > 0 ? cx : 0.5 * width;
  camera.cy = cy > 0 ? cy : 0.5 * height;
  return camera;
}

std::vector<int> SynthOptions::split_sequences(const std::string& split) const {
  std::vector<int> test = test_sequences;
  if (test.empty()) {
    for (int k = 3; k <= sequences; k += 3) test.push_back(k);
    if (test.empty()) test.push_back(sequences);
  }
  std::vector<int> numbers;
  for (int k = 1; k <= sequences; ++k) {
    const bool is_test = std::find(test.begin(), test.end(), k) != test.end();
    if (is_test == (split == "test")) numbers.push_back(k);
  }
  return numbers;
}

namespace {

template <typename T>
void require(bool ok, const char* field, const char* constraint, const T& got) {
  if (!ok) throw ConfigError(str_cat(field, " must be ", constraint, " (got ", got, ")"));
}

}  // namespace

void SynthOptions::check() const {
  constexpr int kMaxSide = 8192;
  require(width > 0 && width <= kMaxSide, "width", "> 0 and <= 8192", width);
  require(height > 0 && height <= kMaxSide, "height", "> 0 and <= 8192", height);
  require(fx >= 0 && std::isfinite(fx), "fx", ">= 0 (0: derived from width)", fx);
  require(fy >= 0 && std::isfinite(fy), "fy", ">= 0 (0: equal to fx)", fy);
  require(cx >= 0 && cx < width, "cx", ">= 0 and < width (0: width / 2)", cx);
  require(cy >= 0 && cy < height, "cy", ">= 0 and < height (0: height / 2)", cy);
  require(near > 0, "near", "> 0", near);
  if (!(far > near))
    throw ConfigError(str_cat("far must be > near (got far ", far, ", near ", near, ")"));
  require(far <= 65.534, "far", "<= 65.534 (uint16 millimetres)", far);
  require(sequences >= 2 && sequences <= 99, "sequences",
          ">= 2 (a train and a test sequence) and <= 99", sequences);
  require(frames_per_sequence > 0 && frames_per_sequence <= 999999, "frames_per_sequence",
          "> 0 and <= 999999", frames_per_sequence);
  std::set<int> seen;
  for (int number : test_sequences) {
    if (number < 1 || number > sequences) {
      throw ConfigError(str_cat("test_sequences: sequence ", number, " is not in 1..", sequences,
                                " (the number of sequences)"));
    }
    if (!seen.insert(number).second) {
      throw ConfigError(str_cat("test_sequences: sequence ", number, " is listed twice"));
    }
  }
  if (static_cast<int>(test_sequences.size()) >= sequences) {
    throw ConfigError(str_cat("test_sequences must leave at least one train sequence (got ",
                              test_sequences.size(), " test sequences of ", sequences, ")"));
  }
  require(room_min_side >= 2.5, "room_min_side", ">= 2.5 m", room_min_side);
  require(room_max_side >= room_min_side && room_max_side <= 30, "room_max_side",
          ">= room_min_side and <= 30 m", room_max_side);
  require(room_min_height >= 2.0, "room_min_height", ">= 2 m", room_min_height);
  require(room_max_height >= room_min_height && room_max_height <= 10, "room_max_height",
          ">= room_min_height and <= 10 m", room_max_height);
  require(furniture >= 0 && furniture <= 40, "furniture", ">= 0 and <= 40", furniture);
  require(small_objects >= 0 && small_objects <= 60, "small_objects", ">= 0 and <= 60",
          small_objects);
  require(posters >= 0 && posters <= 30, "posters", ">= 0 and <= 30", posters);
  require(windows >= 0 && windows <= 6, "windows", ">= 0 and <= 6", windows);
  require(lights >= 1 && lights <= 4, "lights", ">= 1 and <= 4", lights);
  require(speed > 0 && speed <= 0.5, "speed", "> 0 and <= 0.5 m per frame", speed);
  require(keyframe_interval >= 2 && keyframe_interval <= 200, "keyframe_interval",
          ">= 2 and <= 200", keyframe_interval);
  require(shake_translation >= 0 && shake_translation <= 0.1, "shake_translation",
          ">= 0 and <= 0.1 m", shake_translation);
  require(shake_rotation_deg >= 0 && shake_rotation_deg <= 10, "shake_rotation_deg",
          ">= 0 and <= 10", shake_rotation_deg);
  require(min_camera_height >= 0.3, "min_camera_height", ">= 0.3 m", min_camera_height);
  require(max_camera_height >= min_camera_height, "max_camera_height", ">= min_camera_height",
          max_camera_height);
  if (max_camera_height > room_min_height - 0.3) {
    throw ConfigError(str_cat("max_camera_height must be <= room_min_height - 0.3 (got ",
                              max_camera_height, ", room_min_height ", room_min_height, ")"));
  }
  require(ambient >= 0 && ambient <= 2, "ambient", ">= 0 and <= 2", ambient);
  require(texture_samples == 1 || texture_samples == 4, "texture_samples", "1 or 4",
          texture_samples);
  require(noise >= 0 && noise <= 50, "noise", ">= 0 and <= 50", noise);
  require(exposure_jitter >= 0 && exposure_jitter <= 0.5, "exposure_jitter", ">= 0 and <= 0.5",
          exposure_jitter);
  require(vignetting >= 0 && vignetting < 1, "vignetting", ">= 0 and < 1", vignetting);
  require(threads >= 0, "threads", ">= 0 (0: all cores)", threads);
}

}  // namespace rpr
