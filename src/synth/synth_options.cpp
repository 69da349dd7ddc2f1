#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <stdexcept>
#include <type_traits>

#include "synth/synth.h"
#include "synth/synth_fields.h"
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

// The bounds of the field list (synth_fields.h), for the numbers among the fields.
void check_bounds(const SynthOptions& options) {
  visit_synth_fields(options, [](const SynthField& field, const auto& value) {
    using T = std::decay_t<decltype(value)>;
    if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
      require(field.bounds.contains(static_cast<double>(value)), field.key, field.bounds.text,
              value);
    }
  });
}

}  // namespace

SynthField synth_field(std::string_view key) {
  std::optional<SynthField> found;
  const SynthOptions options;
  visit_synth_fields(options, [&](const SynthField& field, const auto&) {
    if (key == field.key) found = field;
  });
  if (!found) throw std::logic_error(str_cat("synth_field: no field '", key, "'"));
  return *found;
}

// The bounds of single fields come from the field list; the relations between fields follow.
void SynthOptions::check() const {
  check_bounds(*this);
  require(cx < width, "cx", ">= 0 and < width (0: width / 2)", cx);
  require(cy < height, "cy", ">= 0 and < height (0: height / 2)", cy);
  if (!(far > near))
    throw ConfigError(str_cat("far must be > near (got far ", far, ", near ", near, ")"));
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
  require(room_max_side >= room_min_side, "room_max_side", ">= room_min_side and <= 30 m",
          room_max_side);
  require(room_max_height >= room_min_height, "room_max_height", ">= room_min_height and <= 10 m",
          room_max_height);
  require(max_camera_height >= min_camera_height, "max_camera_height", ">= min_camera_height",
          max_camera_height);
  if (max_camera_height > room_min_height - 0.3) {
    throw ConfigError(str_cat("max_camera_height must be <= room_min_height - 0.3 (got ",
                              max_camera_height, ", room_min_height ", room_min_height, ")"));
  }
  require(texture_samples == 1 || texture_samples == 4, "texture_samples", "1 or 4",
          texture_samples);
  require(threads >= 0, "threads", ">= 0 (0: all cores)", threads);
}

}  // namespace rpr
