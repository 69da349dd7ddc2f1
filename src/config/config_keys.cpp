#include "config/config_keys.h"

#include <algorithm>
#include <deque>
#include <string>

#include "synth/synth_fields.h"
#include "util/text.h"

namespace rpr {

namespace {

constexpr KeyType kNum = KeyType::kNumber;
constexpr KeyType kInt = KeyType::kInteger;
constexpr KeyType kBool = KeyType::kBool;
constexpr KeyType kStr = KeyType::kString;
constexpr KeyType kNums = KeyType::kNumbers;
constexpr KeyType kStrs = KeyType::kStrings;

// The image transform keys, declared for both images.train and images.eval.
#define RPR_IMAGE_KEYS(S, WHICH)                                                                \
  {S ".width", kInt, "network input width in pixels (" WHICH ")"},                              \
      {S ".height", kInt, "network input height in pixels"},                                    \
      {S ".resize_mode", kStr, "shorter_side | exact | none: how the decoded image is scaled"}, \
      {S ".resize", kInt, "shorter_side: the shorter side's length after resizing"},            \
      {S ".resize_width", kInt, "exact: width after resizing (0: the input width)"},            \
      {S ".resize_height", kInt, "exact: height after resizing (0: the input height)"},         \
      {S ".crop", kStr, "center | random: where the input window is cut"},                      \
      {S ".scale_min", kNum, "random-resized-crop: smallest scale factor"},                     \
      {S ".scale_max", kNum, "random-resized-crop: largest scale factor"},                      \
      {S ".brightness", kNum, "colour jitter: brightness factor range +-"},                     \
      {S ".contrast", kNum, "colour jitter: contrast factor range +-"},                         \
      {S ".saturation", kNum, "colour jitter: saturation factor range +-"},                     \
      {S ".hue", kNum, "colour jitter: hue shift range +- (fraction of the hue circle)"},       \
      {S ".grayscale", kNum, "probability of converting the image to grey"},                    \
      {S ".normalize", kBool, "subtract mean and divide by std (ImageNet statistics)"},         \
      {S ".mean", kNums, "per-channel mean (R, G, B) in [0, 1]"}, {                             \
    S ".std", kNums, "per-channel standard deviation (R, G, B)"                                 \
  }

// The type a synth field is read with (options_io.cpp: read_synth_options).
constexpr KeyType synth_key_type(const int*) { return kInt; }
constexpr KeyType synth_key_type(const double*) { return kNum; }
constexpr KeyType synth_key_type(const bool*) { return kBool; }
constexpr KeyType synth_key_type(const SynthFormat*) { return kStr; }
constexpr KeyType synth_key_type(const std::vector<int>*) { return kNums; }

// synth.<key> for every field of the one list (synth/synth_fields.h), in its order.
void append_synth_keys(std::vector<ConfigKey>* keys) {
  static std::deque<std::string> names;  // the keys' text (a deque keeps its elements in place)
  const SynthOptions defaults;
  visit_synth_fields(defaults, [&](const SynthField& field, const auto& value) {
    names.push_back(std::string("synth.") + field.key);
    keys->push_back({names.back(), synth_key_type(&value), field.help});
  });
}

// The keys of the data: the top level, the dataset (or datasets), the overlap and pair mining.
std::vector<ConfigKey> data_keys() {
  return {
      // Top level.
      {"seed", kInt, "the one seed: weights, pair order, augmentation, synthetic scenes",
       "0 (rpr synth: 1)"},
      {"threads", kInt, "CPU threads for torch, pair mining and rendering (0: all cores)"},

      // datasets (several scenes)
      {"datasets", KeyType::kSections,
       "several scenes (rpr train): a list of mappings, each with the dataset.* keys and an "
       "overlap section over the top-level one, or {corpus: DIR} for every room of a corpus; "
       "instead of dataset"},

      // dataset
      {"dataset.format", kStr, "7scenes | cambridge | pose_list: which reader"},
      {"dataset.root", kStr, "the scene directory", "required"},
      {"dataset.corpus", kStr,
       "datasets elements only: a corpus (rpr synth --rooms), each room one scene"},
      {"dataset.name", kStr, "the scene's label in tables (default: the root's last component)"},
      {"dataset.train_file", kStr, "pose_list: the training split's pose list under the root"},
      {"dataset.test_file", kStr, "pose_list: the test split's pose list under the root"},
      {"dataset.image_root", kStr, "pose_list: where image names are resolved (default: root)"},
      {"dataset.max_abs_translation", kNum, "m: poses with a coordinate beyond it are dropped"},
      {"dataset.rotation_tolerance", kNum, "max |R^T R - I| of a pose matrix before it is refused"},
      {"dataset.scale_intrinsics", kBool,
       "scale each frame's intrinsics to its image's size instead of refusing a size mismatch"},
      {"dataset.camera.fx", kNum, "focal length in pixels (overrides intrinsics.txt)",
       "the format's camera"},
      {"dataset.camera.fy", kNum, "focal length in pixels", "the format's camera"},
      {"dataset.camera.cx", kNum, "principal point x in pixels", "the format's camera"},
      {"dataset.camera.cy", kNum, "principal point y in pixels", "the format's camera"},
      {"dataset.camera.width", kInt, "image width in pixels", "the format's camera"},
      {"dataset.camera.height", kInt, "image height in pixels", "the format's camera"},

      // overlap
      {"overlap.method", kStr, "frustum | depth: the pair scorer"},
      {"overlap.near", kNum, "m: near plane of the truncated frustum", "indoor 0.1, outdoor 1"},
      {"overlap.far", kNum, "m: far plane of the truncated frustum", "indoor 3, outdoor 50"},
      {"overlap.grid_u", kInt, "sample points across the image width"},
      {"overlap.grid_v", kInt, "sample points across the image height"},
      {"overlap.grid_depth", kInt, "sample depths between near and far"},
      {"overlap.depth_spacing", kStr,
       "depth | volume: grid depths evenly spaced in depth, or in frustum volume (more far away)"},
      {"overlap.near_plane", kStr,
       "distance | focal: the near plane at overlap.near, or at the focal plane z = 1 m (near "
       "unused)"},
      {"overlap.max_rotation_deg", kNum,
       "degrees (<= 180): pairs whose viewing directions differ by more score 0"},
      {"overlap.symmetric", kStr, "none | mean | min: how the two directions are combined"},
      {"overlap.depth.downsample", kInt, "depth scorer: depth-map pixels per sample per side"},
      {"overlap.depth.stride", kInt, "depth scorer: sample every stride-th downsampled pixel"},
      {"overlap.depth.abs_tolerance", kNum, "depth scorer: m of depth disagreement still visible"},
      {"overlap.depth.rel_tolerance", kNum, "depth scorer: relative depth disagreement allowed"},
      {"overlap.depth.focal", kNum, "depth scorer: the depth camera's focal (0: the colour one)"},

      // pairs
      {"pairs.min_score", kNum, "keep pairs with overlap >= this"},
      {"pairs.max_score", kNum, "keep pairs with overlap <= this"},
      {"pairs.anchor_split", kStr, "rpr pairs: the split of the anchors (train | test)"},
      {"pairs.query_split", kStr, "rpr pairs: the split of the queries (train | test)"},
      {"pairs.calibrate.root", kStr,
       "rpr pairs calibrate: pose data holding 7scenes/<scene>/pgt_dslam and cambridge/<Scene>"},
      {"pairs.calibrate.max_frames", kInt,
       "rpr pairs calibrate: anchor frames per scene (every k-th, each paired with all; 0: all)"},
      {"pairs.calibrate.check_full", kBool,
       "rpr pairs calibrate: re-mine the best setting on all frames to measure the subsample"},
  };
}

// The keys of training: images, loader, model, loss, train, validation, distributed.
std::vector<ConfigKey> training_keys() {
  return {
      // images
      RPR_IMAGE_KEYS("images.train", "training; random crop and jitter by default"),
      RPR_IMAGE_KEYS("images.eval", "evaluation; centre crop, no jitter"),

      // loader
      {"loader.batch_size", kInt, "pairs per batch (per process)"},
      {"loader.shuffle", kBool, "shuffle the pairs every epoch"},
      {"loader.drop_last", kBool, "drop the last incomplete batch"},
      {"loader.workers", kInt, "image decoding threads"},
      {"loader.prefetch", kInt, "batches decoded ahead"},
      {"loader.even_shards", kBool, "distributed: every rank gets as many pairs"},
      {"loader.swap_probability", kNum, "probability of swapping a pair (with the inverted label)"},
      {"loader.rotate_deg", kNum,
       "degrees: random camera turns (image warped, label turned), 0: off"},
      {"loader.shared_window", kBool,
       "one crop window (zoom, place) for both images of a pair; false: one each"},
      {"loader.cache", kBool, "keep decoded images in memory"},
      {"loader.cache_max_mb", kNum, "MiB: the image cache's limit"},

      // model
      {"model.type", kStr, "siamese | naive"},
      {"model.backbone.depth", kInt, "ResNet depth: 18, 34 or 50"},
      {"model.backbone.width", kInt, "channels of the first stage (64: torchvision's)"},
      {"model.backbone.stem", kStr, "standard | light: the first convolution block"},
      {"model.descriptor_dim", kInt, "global descriptor size"},
      {"model.pool_grid", kNums,
       "[rows, cols]: the descriptor's average-pooling grid ([1, 1]: global pooling)"},
      {"model.decoder_hidden", kNums, "hidden layer widths of the pose decoder MLP"},
      {"model.decoder_input", kStr,
       "descriptors | correlation: the decoder reads the two descriptors, or the cosines "
       "between "
       "every cell of the two feature maps"},
      {"model.correlation_dim", kInt, "correlation decoder: channels of each cell's feature"},
      {"model.correlation_grid", kNums,
       "correlation decoder: [rows, cols] of cells the feature map is pooled to"},
      {"model.correlation_stage", kInt,
       "correlation decoder: the backbone stage whose map is correlated (3 or 4)"},
      {"model.correlation_context", kInt,
       "correlation decoder: channels of each image's own cell features beside the cosines (0: "
       "none)"},
      {"model.pretrained", kStr, "a torchvision backbone export to start from (empty: random)"},

      // loss
      {"loss.form", kStr, "squared (alpha^2, beta^2) | kendall (s_t, s_q): the learned weighting"},
      {"loss.init_alpha", kNum, "initial alpha (translation weight parameter)"},
      {"loss.init_beta", kNum, "initial beta (rotation weight parameter)"},

      // train
      {"train.pairs", kStr, "a train x train pair file from rpr pairs instead of mining"},
      {"train.min_overlap", kNum, "training pairs: lowest overlap"},
      {"train.max_overlap", kNum, "training pairs: highest overlap"},
      {"train.max_pairs", kInt, "training pairs: random subset cap (0: all)"},
      {"train.scene_weighting", kStr,
       "several scenes: proportional (every pair once) | balanced (each scene equally often)"},
      {"train.blas_threads", kInt, "BLAS library threads while training (0: its default)"},
      {"train.epochs", kInt, "epochs"},
      {"train.steps_per_epoch", kInt, "steps per epoch (0: one pass over the pairs)"},
      {"train.lr", kNum, "Adam learning rate"},
      {"train.weight_decay", kNum, "Adam weight decay"},
      {"train.adam_beta1", kNum, "Adam beta1"},
      {"train.adam_beta2", kNum, "Adam beta2"},
      {"train.schedule", kStr, "constant | step | cosine: learning-rate schedule"},
      {"train.warmup_steps", kInt, "linear warm-up steps"},
      {"train.step_epochs", kInt, "step schedule: epochs between decays"},
      {"train.step_gamma", kNum, "step schedule: decay factor"},
      {"train.min_lr_factor", kNum, "cosine schedule: final lr / lr"},
      {"train.deterministic", kBool, "one thread, fixed order: exact resume"},
      {"train.freeze_batchnorm", kBool, "BatchNorm statistics fixed (small batches)"},
      {"train.channels_last", kStr,
       "true | false | auto: NHWC or NCHW backbone (auto: NHWC on AVX-512)"},
      {"train.precision", kStr, "fp32 | bf16 | auto: the backbone's convolutions while training"},
      {"train.init_from_naive", kBool, "the decoder starts at the naive prediction"},
      {"train.checkpoint_every_steps", kInt, "steps between checkpoints (0: per epoch only)"},
      {"train.checkpoint_every_epochs", kInt, "epochs between checkpoints"},
      {"train.keep_epoch_checkpoints", kBool, "keep one checkpoint per epoch"},
      {"train.log_every", kInt, "steps between rows of log_steps.csv"},

      // validation
      {"validation.mode", kStr, "sequences | fraction | none: which training pairs validate"},
      {"validation.sequences", kStrs, "sequences mode: held-out sequence names (e.g. seq-10)"},
      {"validation.holdout", kInt, "sequences mode without names: how many last sequences"},
      {"validation.fraction", kNum, "fraction mode: share of the pairs held out"},
      {"validation.max_pairs", kInt, "validation pairs used at most"},
      {"validation.every_epochs", kInt, "epochs between validations"},

      // distributed
      {"distributed.timeout_s", kNum, "s: rendezvous and collective timeout"},

  };
}

// The keys of evaluation: eval, report, reloc, generalize.
std::vector<ConfigKey> evaluation_keys() {
  return {
      // eval
      {"eval.thresholds", kNums, "overlap thresholds of the sweep"},
      {"eval.mase_reference", kStr, "train | evaluated: the pairs the naive mean comes from"},
      {"eval.within_m", kNums, "m: the \"fraction within\" translation thresholds"},
      {"eval.within_deg", kNums, "degrees: the matching rotation thresholds"},
      {"eval.epsilon", kNum, "m: MAPE excludes pairs with ||t|| below it"},
      {"eval.image_batch", kInt, "images per backbone call"},
      {"eval.workers", kInt, "image decoding threads"},
      {"eval.decode_batch", kInt, "pairs per decoder call"},
      {"eval.skip_missing_images", kBool, "skip frames without an image instead of failing"},
      {"eval.pairs", kStr, "a test x train pair file instead of mining"},
      {"eval.naive", kStr, "a naive-model checkpoint (default: the run's naive.pt, else fitted)"},
      {"eval.csv_max_pairs", kInt, "pairs written to predictions.csv at most"},

      // report
      {"report.plots", kBool, "draw the figures (gnuplot)"},

      // reloc
      {"reloc.k", kInt, "anchors retrieved per query"},
      {"reloc.method", kStr, "exact | faiss_ivf: the retrieval index"},
      {"reloc.faiss_nlist", kInt, "faiss_ivf: inverted lists (0: sqrt of the map size)"},
      {"reloc.faiss_nprobe", kInt, "faiss_ivf: lists searched"},
      {"reloc.fusion", kStr, "top1 | median | trimmed_mean: how k estimates are fused"},
      {"reloc.trim", kNum, "trimmed_mean: fraction trimmed from each end"},
      {"reloc.best_overlap", kBool, "also compute each query's best map overlap (the oracle)"},

      // generalize
      {"generalize.scenes", kStrs, "7-Scenes-layout scene directories"},
      {"generalize.synthetic_scenes", kInt, "synthetic scenes to make (-1: 3 when no real scene)"},
      {"generalize.synth_seeds", kNums, "their seeds (default 1, 2, ...)"},
      {"generalize.scene_dir", kStr, "where synthetic scenes are written (default <out>/scenes)"},
      {"generalize.mode", kStr,
       "one_scene (a model per scene) | leave_one_out (per scene, trained on all the others) | "
       "train_on_all_but (one model, trained on every scene not in held_out)"},
      {"generalize.held_out", kStrs, "train_on_all_but: the scenes left out of training"},
      {"generalize.train_scenes", kStrs,
       "one_scene: scenes with a model, the rows (default the first)"},
      {"generalize.train", kBool, "train rows without a checkpoint"},
      {"generalize.threshold", kNum, "the overlap threshold of the scene x scene tables"},
      {"generalize.similarity_samples", kInt, "images per scene for the similarity matrix"},
      {"generalize.checkpoints.*", kStr, "the checkpoint of the scene named by the last part"},
      {"generalize.models.*", kStr,
       "an extra row named by the last part: a checkpoint trained elsewhere, any architecture"},
  };
}

// Every key, in the order of the reference (docs/configuration.md).
std::vector<ConfigKey> make_keys() {
  std::vector<ConfigKey> keys = data_keys();
  append_synth_keys(&keys);  // synth
  for (std::vector<ConfigKey> part : {training_keys(), evaluation_keys()}) {
    keys.insert(keys.end(), part.begin(), part.end());
  }
  return keys;
}

#undef RPR_IMAGE_KEYS

const std::vector<ConfigKey> kKeys = make_keys();

bool matches(std::string_view pattern, std::string_view key) {
  if (pattern == key) return true;
  if (pattern.size() < 2 || pattern.substr(pattern.size() - 2) != ".*") return false;
  const std::string_view stem = pattern.substr(0, pattern.size() - 1);  // "a.b."
  return key.size() > stem.size() && key.substr(0, stem.size()) == stem &&
         key.find('.', stem.size()) == std::string_view::npos;
}

size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string to_string(KeyType type) {
  switch (type) {
    case KeyType::kNumber:
      return "number";
    case KeyType::kInteger:
      return "integer";
    case KeyType::kBool:
      return "bool";
    case KeyType::kString:
      return "string";
    case KeyType::kNumbers:
      return "list of numbers";
    case KeyType::kStrings:
      return "list of strings";
    case KeyType::kSections:
      return "list of sections";
  }
  return "?";
}

const std::vector<ConfigKey>& config_keys() { return kKeys; }

namespace {

constexpr std::string_view kList = "datasets.";          // the elements of the datasets list
constexpr std::string_view kDatasetPrefix = "dataset.";  // the keys an element's keys read as
constexpr std::string_view kOverlapPrefix = "overlap.";

// "datasets.<i>.<rest>" -> the key that declares it ("overlap.<...>" or "dataset.<rest>");
// empty for any other key.
std::string element_key(std::string_view key) {
  if (!starts_with(key, kList)) return "";
  size_t end = kList.size();
  while (end < key.size() && key[end] >= '0' && key[end] <= '9') ++end;
  if (end == kList.size()) return "";
  if (end == key.size()) return "dataset";  // the element itself is a dataset section
  if (key[end] != '.') return "";
  const std::string_view rest = key.substr(end + 1);
  if (rest == "overlap" || starts_with(rest, kOverlapPrefix)) return std::string(rest);
  return std::string(kDatasetPrefix) + std::string(rest);
}

}  // namespace

const ConfigKey* find_config_key(std::string_view key) {
  const std::string element = element_key(key);
  if (!element.empty()) return find_config_key(element);
  for (const ConfigKey& k : kKeys) {
    if (matches(k.key, key)) return &k;
  }
  return nullptr;
}

bool is_config_list(std::string_view key) {
  const ConfigKey* k = find_config_key(key);
  return k != nullptr && k->type == KeyType::kSections;
}

bool is_config_section(std::string_view prefix) {
  const std::string element = element_key(prefix);
  if (!element.empty()) return is_config_section(element);
  for (const ConfigKey& k : kKeys) {
    if (k.key.size() > prefix.size() + 1 && k.key.substr(0, prefix.size()) == prefix &&
        k.key[prefix.size()] == '.') {
      return true;
    }
  }
  return false;
}

std::string closest_config_key(std::string_view key) {
  const std::string element = element_key(key);
  if (!element.empty()) {  // suggest within the element: "datasets.0.rot" -> "datasets.0.root"
    const std::string closest = closest_config_key(element);
    const size_t dot = key.find('.', kList.size());
    if (closest.empty()) return "";
    const std::string stem(key.substr(0, dot + 1));
    return starts_with(closest, kDatasetPrefix) ? stem + closest.substr(kDatasetPrefix.size())
                                                : stem + closest;
  }
  std::string best;
  size_t best_distance = key.size() / 3 + 1;
  // Candidates: every declared key and every section above one ("eval_" -> "eval").
  for (const ConfigKey& k : kKeys) {
    for (size_t end = k.key.find('.');; end = k.key.find('.', end + 1)) {
      const std::string_view candidate = k.key.substr(0, end);
      const size_t d = edit_distance(key, candidate);
      if (d < best_distance) {
        best_distance = d;
        best = std::string(candidate);
      }
      if (end == std::string_view::npos) break;
    }
  }
  return best;
}

}  // namespace rpr
