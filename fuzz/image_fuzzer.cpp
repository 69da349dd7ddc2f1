// The image decode path (data/image.h): read_image_size (PNG IHDR / JPEG SOF headers, else a
// decode), read_image_rgb and read_depth_png (file checks, then OpenCV's decoders).
#include "data/image.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = rpr::fuzz::write_temp("image", data, size);
  rpr::fuzz::expect_clear_errors([&] { rpr::read_image_size(path); });
  rpr::fuzz::expect_clear_errors([&] { rpr::read_image_rgb(path); });
  rpr::fuzz::expect_clear_errors([&] {
    int width = 0;
    int height = 0;
    rpr::read_depth_png(path, &width, &height);
  });
  return 0;
}
