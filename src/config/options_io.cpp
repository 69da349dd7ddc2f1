#include "config/options_io.h"

#include <algorithm>
#include <cmath>

#include "data/pair_calibrate.h"
#include "synth/synth_fields.h"
#include "util/error.h"

namespace rpr {

int read_threads(Config& config, int fallback) {
  int threads = fallback;
  config.read("threads", &threads);
  if (threads < 0) {
    throw ConfigError(str_cat("threads must be >= 0 (0: all cores) (got ", threads, ")"));
  }
  return threads;
}

DatasetOptions read_dataset_options(Config& config, const std::string& section) {
  DatasetOptions options;
  const std::string p = section + ".";
  std::string format = to_string(options.format);
  config.read(p + "format", &format);
  check_section(section, [&] { options.format = parse_dataset_format(format); });
  config.read(p + "root", &options.root);
  config.read(p + "name", &options.name);
  config.read(p + "train_file", &options.train_file);
  config.read(p + "test_file", &options.test_file);
  config.read(p + "image_root", &options.image_root);
  config.read(p + "max_abs_translation", &options.max_abs_translation);
  config.read(p + "rotation_tolerance", &options.rotation_tolerance);
  config.read(p + "scale_intrinsics", &options.scale_intrinsics);
  if (config.has(p + "camera")) {
    Camera camera = options.default_camera();
    config.read(p + "camera.fx", &camera.fx);
    config.read(p + "camera.fy", &camera.fy);
    config.read(p + "camera.cx", &camera.cx);
    config.read(p + "camera.cy", &camera.cy);
    config.read(p + "camera.width", &camera.width);
    config.read(p + "camera.height", &camera.height);
    options.camera = camera;
  }
  check_section(section, [&] { options.check(); });
  return options;
}

void read_overlap_section(Config& config, const std::string& section, PairMiningOptions* mining) {
  const std::string p = section + ".";
  OverlapOptions& options = mining->overlap;
  std::string method = to_string(mining->method);
  config.read(p + "method", &method);
  config.read(p + "near", &options.frustum.near);
  config.read(p + "far", &options.frustum.far);
  config.read(p + "grid_u", &options.frustum.grid_u);
  config.read(p + "grid_v", &options.frustum.grid_v);
  config.read(p + "grid_depth", &options.frustum.grid_depth);
  std::string depth_spacing = to_string(options.frustum.depth_spacing);
  config.read(p + "depth_spacing", &depth_spacing);
  std::string near_plane = to_string(options.frustum.near_plane);
  config.read(p + "near_plane", &near_plane);
  config.read(p + "max_rotation_deg", &options.max_rotation_deg);
  std::string symmetric = to_string(options.symmetry);
  config.read(p + "symmetric", &symmetric);
  check_section(section, [&] {
    mining->method = parse_overlap_method(method);
    options.frustum.depth_spacing = parse_depth_spacing(depth_spacing);
    options.frustum.near_plane = parse_near_plane(near_plane);
    options.symmetry = parse_overlap_symmetry(symmetric);
    options.check();
  });
  if (mining->method == OverlapMethod::kDepth) {
    DepthOverlapOptions& depth = mining->depth;
    config.read(p + "depth.downsample", &depth.downsample);
    config.read(p + "depth.stride", &depth.stride);
    config.read(p + "depth.abs_tolerance", &depth.abs_tolerance);
    config.read(p + "depth.rel_tolerance", &depth.rel_tolerance);
    config.read(p + "depth.focal", &depth.focal);
    check_section(p + "depth", [&] { depth.check(); });
  }
}

OverlapOptions default_overlap_options(DatasetFormat format) {
  return format == DatasetFormat::kCambridge ? OverlapOptions::outdoor() : OverlapOptions::indoor();
}

OverlapOptions read_overlap_options(Config& config, DatasetFormat format) {
  PairMiningOptions mining;
  mining.overlap = default_overlap_options(format);
  read_overlap_section(config, "overlap", &mining);
  return mining.overlap;
}

PairMiningOptions read_pair_mining_options(Config& config, DatasetFormat format) {
  PairMiningOptions options;
  options.overlap = default_overlap_options(format);
  read_overlap_section(config, "overlap", &options);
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

CalibrationOptions read_calibration_options(Config& config) {
  CalibrationOptions options;
  config.read("pairs.calibrate.root", &options.root);
  config.read("pairs.calibrate.max_frames", &options.max_frames);
  config.read("pairs.calibrate.check_full", &options.check_full);
  options.threads = read_threads(config, options.threads);
  check_section("pairs.calibrate", [&] { options.check(); });
  return options;
}

ImageTransformOptions read_image_transform_options(Config& config, const std::string& section,
                                                   const ImageTransformOptions& defaults) {
  ImageTransformOptions options = defaults;
  const std::string p = section + ".";
  config.read(p + "width", &options.width);
  config.read(p + "height", &options.height);
  std::string resize_mode = to_string(options.resize_mode);
  config.read(p + "resize_mode", &resize_mode);
  config.read(p + "resize", &options.resize);
  config.read(p + "resize_width", &options.resize_width);
  config.read(p + "resize_height", &options.resize_height);
  std::string crop = to_string(options.crop);
  config.read(p + "crop", &crop);
  config.read(p + "scale_min", &options.scale_min);
  config.read(p + "scale_max", &options.scale_max);
  config.read(p + "brightness", &options.brightness);
  config.read(p + "contrast", &options.contrast);
  config.read(p + "saturation", &options.saturation);
  config.read(p + "hue", &options.hue);
  config.read(p + "grayscale", &options.grayscale);
  config.read(p + "normalize", &options.normalize);
  std::vector<double> mean(options.mean.begin(), options.mean.end());
  std::vector<double> stddev(options.std.begin(), options.std.end());
  config.read(p + "mean", &mean);
  config.read(p + "std", &stddev);
  check_section(section, [&] {
    options.resize_mode = parse_resize_mode(resize_mode);
    options.crop = parse_crop_mode(crop);
    if (mean.size() != 3 || stddev.size() != 3) {
      throw ConfigError(str_cat("mean and std must have 3 values (R, G, B) (got ", mean.size(),
                                " and ", stddev.size(), ")"));
    }
    for (int c = 0; c < 3; ++c) {
      options.mean[c] = static_cast<float>(mean[c]);
      options.std[c] = static_cast<float>(stddev[c]);
    }
    options.check();
  });
  return options;
}

void read_loader_options(Config& config, LoaderOptions* loader, PairDatasetOptions* dataset) {
  int seed = static_cast<int>(loader->seed);
  config.read("seed", &seed);
  loader->seed = static_cast<uint64_t>(seed);
  dataset->seed = static_cast<uint64_t>(seed);
  config.read("loader.batch_size", &loader->batch_size);
  config.read("loader.shuffle", &loader->shuffle);
  config.read("loader.drop_last", &loader->drop_last);
  config.read("loader.workers", &loader->workers);
  config.read("loader.prefetch", &loader->prefetch);
  config.read("loader.even_shards", &loader->even_shards);
  config.read("loader.swap_probability", &dataset->swap_probability);
  config.read("loader.rotate_deg", &dataset->rotate_deg);
  config.read("loader.shared_window", &dataset->shared_window);
  config.read("loader.cache", &dataset->cache);
  config.read("loader.cache_max_mb", &dataset->cache_max_mb);
  check_section("loader", [&] {
    loader->check();
    dataset->check();
  });
}

namespace {

// One field of the synth section (synth/synth_fields.h) by its type.
template <typename T>
void read_synth_field(Config& config, const std::string& key, T* value) {
  config.read(key, value);
}
void read_synth_field(Config& config, const std::string& key, SynthFormat* value) {
  std::string format = to_string(*value);
  config.read(key, &format);
  check_section("synth", [&] { *value = parse_synth_format(format); });
}
void read_synth_field(Config& config, const std::string& key, std::vector<int>* value) {
  std::vector<double> numbers(value->begin(), value->end());
  config.read(key, &numbers);
  value->clear();
  for (double number : numbers) {
    if (number != std::floor(number)) {
      throw ConfigError(str_cat(key, ": expected sequence numbers, got ", number));
    }
    value->push_back(static_cast<int>(number));
  }
}

}  // namespace

SynthOptions read_synth_options(Config& config) {
  SynthOptions options;
  visit_synth_fields(options, [&](const SynthField& field, auto& value) {
    read_synth_field(config, str_cat("synth.", field.key), &value);
  });
  int seed = static_cast<int>(options.seed);
  config.read("seed", &seed);
  if (seed < 0) throw ConfigError(str_cat("seed must be >= 0 (got ", seed, ")"));
  options.seed = static_cast<uint64_t>(seed);
  options.threads = read_threads(config, options.threads);
  check_section("synth", [&] { options.check(); });
  return options;
}

SweepOptions read_sweep_options(Config& config) {
  SweepOptions options;
  config.read("eval.thresholds", &options.thresholds);
  std::string reference = to_string(options.mase_reference);
  config.read("eval.mase_reference", &reference);
  std::vector<double> within_m, within_deg;
  for (const auto& [metres, degrees] : options.metrics.thresholds) {
    within_m.push_back(metres);
    within_deg.push_back(degrees);
  }
  config.read("eval.within_m", &within_m);
  config.read("eval.within_deg", &within_deg);
  config.read("eval.epsilon", &options.metrics.epsilon);
  check_section("eval", [&] {
    options.mase_reference = parse_mase_reference(reference);
    if (within_m.size() != within_deg.size()) {
      throw ConfigError(str_cat("within_m and within_deg must be equally long (got ",
                                within_m.size(), " and ", within_deg.size(), ")"));
    }
    options.metrics.thresholds.clear();
    for (size_t i = 0; i < within_m.size(); ++i) {
      options.metrics.thresholds.emplace_back(within_m[i], within_deg[i]);
    }
    options.check();
  });
  return options;
}

InferenceOptions read_inference_options(Config& config) {
  InferenceOptions options;
  config.read("eval.image_batch", &options.image_batch);
  config.read("eval.workers", &options.workers);
  config.read("eval.decode_batch", &options.decode_batch);
  options.threads = read_threads(config, options.threads);
  check_section("eval", [&] { options.check(); });
  return options;
}

EvalRunOptions read_eval_run_options(Config& config) {
  EvalRunOptions options;
  options.eval.sweep = read_sweep_options(config);
  options.eval.inference = read_inference_options(config);
  config.read("eval.skip_missing_images", &options.eval.skip_missing_images);
  config.read("eval.pairs", &options.pairs);
  config.read("eval.naive", &options.naive);
  int csv_max = static_cast<int>(options.csv_max_pairs);
  config.read("eval.csv_max_pairs", &csv_max);
  if (csv_max < 0) {
    throw ConfigError(str_cat("eval.csv_max_pairs must be >= 0 (got ", csv_max, ")"));
  }
  options.csv_max_pairs = static_cast<size_t>(csv_max);
  config.read("report.plots", &options.plots);
  check_section("eval", [&] { options.check(); });
  return options;
}

RelocRunOptions read_reloc_run_options(Config& config, DatasetFormat format) {
  RelocRunOptions options;
  RelocOptions& r = options.reloc;
  config.read("reloc.k", &r.retrieval.k);
  config.read("reloc.method", &r.retrieval.method);
  config.read("reloc.faiss_nlist", &r.retrieval.faiss_nlist);
  config.read("reloc.faiss_nprobe", &r.retrieval.faiss_nprobe);
  std::string fusion = to_string(r.fusion.method);
  config.read("reloc.fusion", &fusion);
  config.read("reloc.trim", &r.fusion.trim);
  config.read("reloc.best_overlap", &r.best_overlap);
  r.overlap = read_overlap_options(config, format);
  r.thresholds = read_sweep_options(config).metrics.thresholds;
  options.inference = read_inference_options(config);
  r.retrieval.threads = options.inference.threads;
  config.read("eval.skip_missing_images", &options.skip_missing_images);
  config.read("eval.naive", &options.naive);
  config.read("report.plots", &options.plots);
  check_section("reloc", [&] {
    r.fusion.method = parse_fusion_method(fusion);
    r.retrieval.check();
    r.fusion.check();
  });
  options.check();
  return options;
}

GeneralizeOptions read_generalize_options(Config& config) {
  GeneralizeOptions options;
  config.read("generalize.scenes", &options.scene_roots);
  config.read("generalize.synthetic_scenes", &options.synthetic_scenes);
  std::vector<double> seeds;
  config.read("generalize.synth_seeds", &seeds);
  for (double seed : seeds) {
    if (seed < 0 || seed != std::floor(seed)) {
      throw ConfigError(
          str_cat("generalize.synth_seeds: expected non-negative integers, got ", seed));
    }
    options.synth_seeds.push_back(static_cast<int>(seed));
  }
  config.read("generalize.scene_dir", &options.scene_dir);
  config.read("generalize.mode", &options.mode);
  config.read("generalize.held_out", &options.held_out);
  config.read("generalize.train_scenes", &options.train_scenes);
  config.read("generalize.train", &options.train);
  config.read("generalize.threshold", &options.threshold);
  config.read("generalize.similarity_samples", &options.similarity_samples);
  check_section("generalize", [&] { options.check(); });
  return options;
}

void read_generalize_checkpoints(Config& config, const std::vector<std::string>& scenes,
                                 GeneralizeOptions* options) {
  for (const std::string& name : config.children("generalize.checkpoints")) {
    if (std::find(scenes.begin(), scenes.end(), name) == scenes.end()) {
      std::string list;
      for (const std::string& scene : scenes) list += (list.empty() ? "" : ", ") + scene;
      throw ConfigError(str_cat("generalize.checkpoints.", name, ": no scene is named '", name,
                                "' (scenes: ", list, ")"));
    }
  }
  for (const std::string& scene : scenes) {
    // A name with a '.' cannot be a key (it would be a deeper path): such a scene is trained.
    if (scene.find('.') != std::string::npos) continue;
    std::string path;
    config.read("generalize.checkpoints." + scene, &path);
    if (!path.empty()) options->checkpoints[scene] = path;
  }
  for (const std::string& name : config.children("generalize.models")) {
    if (std::find(scenes.begin(), scenes.end(), name) != scenes.end()) {
      throw ConfigError(str_cat("generalize.models.", name, ": '", name,
                                "' is already a scene's or row's name (a scene's model goes under "
                                "generalize.checkpoints.",
                                name, ")"));
    }
    std::string path;
    config.read("generalize.models." + name, &path);
    if (path.empty()) {
      throw ConfigError(str_cat("generalize.models.", name, ": expected a checkpoint path"));
    }
    options->models[name] = path;
  }
}

}  // namespace rpr
