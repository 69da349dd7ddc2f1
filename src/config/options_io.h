#pragma once
// Reads the components' option structs from a Config, section by section, and checks them.
// Range errors name the full key path ("overlap.near must be > 0 (got -1)").

#include "config/config.h"
#include "data/dataset.h"
#include "data/image.h"
#include "data/pair_loader.h"
#include "data/pair_mining.h"
#include "eval/eval_options.h"
#include "geometry/frustum.h"
#include "synth/synth.h"
#include "util/error.h"

namespace rpr {

// <section>.{format, root, name, train_file, test_file, image_root, max_abs_translation,
// rotation_tolerance, scale_intrinsics, camera.{fx, fy, cx, cy, width, height}}; section
// "dataset", or "datasets.<i>" for an element of a datasets list.
DatasetOptions read_dataset_options(Config& config, const std::string& section = "dataset");

// The top-level `threads` key (0: all cores), `fallback` when absent; negative is a ConfigError.
int read_threads(Config& config, int fallback);

// OverlapOptions::outdoor() for Cambridge, OverlapOptions::indoor() otherwise.
OverlapOptions default_overlap_options(DatasetFormat format);

// <section>.{method (frustum | depth), near, far, grid_u, grid_v, grid_depth, depth_spacing,
// near_plane, max_rotation_deg, symmetric} and, for the depth scorer, <section>.depth.{downsample,
// stride, abs_tolerance, rel_tolerance, focal}, each over the value already in *mining (its
// default). Section "overlap", or "datasets.<i>.overlap" over the top-level values.
void read_overlap_section(Config& config, const std::string& section, PairMiningOptions* mining);

// The overlap section over the format's defaults (default_overlap_options).
OverlapOptions read_overlap_options(Config& config, DatasetFormat format);

// pairs.{min_score, max_score}, the overlap section and the top-level threads key.
PairMiningOptions read_pair_mining_options(Config& config, DatasetFormat format);

// pairs.calibrate.{root, max_frames, check_full} and the top-level threads key (the struct is
// in data/pair_calibrate.h).
struct CalibrationOptions;
CalibrationOptions read_calibration_options(Config& config);

// <section>.{width, height, resize_mode, resize, resize_width, resize_height, crop, scale_min,
// scale_max, brightness, contrast, saturation, hue, grayscale, normalize, mean, std}, e.g.
// section "images.train" with defaults ImageTransformOptions::train().
ImageTransformOptions read_image_transform_options(Config& config, const std::string& section,
                                                   const ImageTransformOptions& defaults);

// loader.{batch_size, shuffle, drop_last, workers, prefetch, even_shards, swap_probability,
// cache, cache_max_mb} and the top-level seed; rank and world_size are left to the caller
// (they come from the launcher's environment).
void read_loader_options(Config& config, LoaderOptions* loader, PairDatasetOptions* dataset);

// synth.<every field of synth/synth_fields.h>, in that list's order, and the top-level seed and
// threads (SynthOptions).
SynthOptions read_synth_options(Config& config);

// eval.{thresholds, mase_reference, within_m, within_deg, epsilon} (the sweep; within_m and
// within_deg are equally long lists of the "fraction within" thresholds).
SweepOptions read_sweep_options(Config& config);

// eval.{image_batch, workers, decode_batch} and the top-level threads.
InferenceOptions read_inference_options(Config& config);

// The sweep and inference keys above plus eval.{skip_missing_images, pairs, naive,
// csv_max_pairs} and report.plots.
EvalRunOptions read_eval_run_options(Config& config);

// reloc.{k, method, faiss_nlist, faiss_nprobe, fusion, trim, best_overlap}, the overlap section
// (the true overlap of retrieved anchors), eval.{within_m, within_deg, skip_missing_images,
// naive}, the inference keys and report.plots.
RelocRunOptions read_reloc_run_options(Config& config, DatasetFormat format);

// generalize.{scenes, synthetic_scenes, synth_seeds, scene_dir, train_scenes, train, threshold,
// similarity_samples}; generalize.checkpoints.<scene> is read per scene by the command, once
// the scene names are known (read_generalize_checkpoints; a checkpoint for a name that is not
// one of the scenes is a ConfigError; a scene whose name holds a '.' cannot take one), and so
// are the extra rows generalize.models.<name> (a name that is a scene's, or an empty path, is a
// ConfigError).
GeneralizeOptions read_generalize_options(Config& config);
void read_generalize_checkpoints(Config& config, const std::vector<std::string>& scenes,
                                 GeneralizeOptions* options);

// Runs `check` and rethrows its ConfigError with "<section>." prefixed to the message.
template <typename Check>
void check_section(const std::string& section, Check&& check) {
  try {
    check();
  } catch (const ConfigError& e) {
    throw ConfigError(section + "." + e.what());
  }
}

}  // namespace rpr
