// rpr score's prediction files (data/pose_file.h): relative "anchor query qw qx qy qz tx ty tz
// [confidence]" and absolute "name qw qx qy qz tx ty tz [confidence]" lines, or a map-free .zip
// of pose_<scene>.txt members. Each input is read with the format detected and with either
// format given, strict and with skip_invalid.
#include <optional>

#include "data/pose_file.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using rpr::PoseFileFormat;
  const std::string path = rpr::fuzz::write_temp("predictions.txt", data, size);
  const std::optional<PoseFileFormat> formats[] = {std::nullopt, PoseFileFormat::kRelative,
                                                   PoseFileFormat::kAbsolute};
  for (const std::optional<PoseFileFormat>& format : formats) {
    for (const bool skip_invalid : {false, true}) {
      rpr::fuzz::expect_clear_errors(
          [&] { rpr::read_pose_file(path, format, "scene", skip_invalid); });
    }
  }
  return 0;
}
