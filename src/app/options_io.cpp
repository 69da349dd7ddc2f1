#include "app/options_io.h"

#include "util/error.h"

namespace rpr {

DatasetOptions read_dataset_options(Config& config) {
  DatasetOptions options;
  std::string format = to_string(options.format);
  config.read("dataset.format", &format);
  check_section("dataset", [&] { options.format = parse_dataset_format(format); });
  config.read("dataset.root", &options.root);
  config.read("dataset.name", &options.name);
  config.read("dataset.train_file", &options.train_file);
  config.read("dataset.test_file", &options.test_file);
  config.read("dataset.image_root", &options.image_root);
  config.read("dataset.max_abs_translation", &options.max_abs_translation);
  config.read("dataset.rotation_tolerance", &options.rotation_tolerance);
  if (config.has("dataset.camera")) {
    Camera camera = options.default_camera();
    config.read("dataset.camera.fx", &camera.fx);
    config.read("dataset.camera.fy", &camera.fy);
    config.read("dataset.camera.cx", &camera.cx);
    config.read("dataset.camera.cy", &camera.cy);
    config.read("dataset.camera.width", &camera.width);
    config.read("dataset.camera.height", &camera.height);
    options.camera = camera;
  }
  check_section("dataset", [&] { options.check(); });
  return options;
}

OverlapOptions read_overlap_options(Config& config, DatasetFormat format) {
  OverlapOptions options =
      format == DatasetFormat::kCambridge ? OverlapOptions::outdoor() : OverlapOptions::indoor();
  std::string method = "frustum";
  config.read("overlap.method", &method);
  if (method != "frustum") {
    throw ConfigError(str_cat("overlap.method must be 'frustum' (got '", method, "')"));
  }
  config.read("overlap.near", &options.frustum.near);
  config.read("overlap.far", &options.frustum.far);
  config.read("overlap.grid_u", &options.frustum.grid_u);
  config.read("overlap.grid_v", &options.frustum.grid_v);
  config.read("overlap.grid_depth", &options.frustum.grid_depth);
  config.read("overlap.max_rotation_deg", &options.max_rotation_deg);
  std::string symmetric = to_string(options.symmetry);
  config.read("overlap.symmetric", &symmetric);
  check_section("overlap", [&] {
    options.symmetry = parse_overlap_symmetry(symmetric);
    options.check();
  });
  return options;
}

PairMiningOptions read_pair_mining_options(Config& config, DatasetFormat format) {
  PairMiningOptions options;
  options.overlap = read_overlap_options(config, format);
  config.read("pairs.min_score", &options.min_score);
  config.read("pairs.max_score", &options.max_score);
  config.read("threads", &options.threads);
  try {
    options.check();
  } catch (const ConfigError& e) {
    const std::string message = e.what();
    throw ConfigError(message.rfind("threads", 0) == 0 ? message : "pairs." + message);
  }
  return options;
}

}  // namespace rpr
