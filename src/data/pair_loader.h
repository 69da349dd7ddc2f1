#pragma once
// Training and evaluation inputs (SPEC section 5): a pair file plus the frames of its splits
// become samples (two transformed images and the label anchor_from_query), batched by a
// multi-threaded loader that decodes ahead of the consumer.
//
// Data layer, no torch: a Batch holds contiguous float buffers with their shapes, for
//   torch::from_blob(batch.images.data(), batch.image_shape, torch::kFloat32)
//
// Determinism: the epoch's order comes from (seed, epoch), each sample's augmentation and swap
// from (seed, epoch, pair index), so batches are identical for any number of workers and a
// pair looks the same on whichever rank it lands.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "data/dataset.h"
#include "data/image.h"
#include "data/pair_file.h"
#include "data/pose_codec.h"

namespace rpr {

// The label of a pair is anchor_from_query (the query camera in the anchor's frame) as
// kPoseValues floats in the layout of data/pose_codec.h.

// Throws InputError naming `pair_file` when the pair set's sidecar frame names differ from the
// frames given (a pair file from another dataset or split): counts, and the first mismatch.
void check_pairs_match_frames(const PairSet& pairs, const std::vector<Frame>& anchors,
                              const std::vector<Frame>& queries, const std::string& pair_file);

struct PairDatasetOptions {
  double swap_probability = 0.0;  // chance that a sample is (query, anchor) with the inverse
                                  // label query_from_anchor; [0, 1]
  double rotate_deg = 0.0;        // each image's camera turned about its centre by a random
                                  // rotation (uniform axis, angle uniform in [0, rotate_deg]),
                                  // the image warped as that camera sees it (remap_camera) and
                                  // the label turned exactly with it; [0, 45], 0: off
  bool shared_window = true;      // both images cut with one crop window (its size f drawn
                                  // once from the transform's scale range, and its place): the
                                  // pair seen by one camera, as in the data. false: each image
                                  // its own window, so a zoom between the two, which a forward
                                  // move also makes, comes with an unchanged label
  bool cache = false;             // keep each frame's decoded, resized (base) image in memory
  double cache_max_mb = 4096.0;   // refuse a cache whose estimated size exceeds this, > 0
  uint64_t seed = 0;              // augmentation and swap randomness

  void check() const;  // throws ConfigError naming the field
};

// The samples of a pair set. Sample i is pair i of the set: images [2, 3, H, W] (anchor
// first, or query first when swapped) and its label. Thread-safe: get() may run concurrently.
class PairDataset {
 public:
  // `pair_file` names the set in error messages. anchors / queries: the frames of the set's
  // splits (the same list for a within-split set), checked with check_pairs_match_frames.
  PairDataset(PairSet pairs, std::vector<Frame> anchors, std::vector<Frame> queries,
              const ImageTransformOptions& transform, const PairDatasetOptions& options,
              std::string pair_file = "<pairs>");
  ~PairDataset();
  PairDataset(const PairDataset&) = delete;
  PairDataset& operator=(const PairDataset&) = delete;

  size_t size() const;
  const PairSet& pairs() const;
  const ImageTransformOptions& transform_options() const;
  // Floats of one sample's images: 2 * 3 * height * width.
  size_t sample_floats() const;

  // Writes sample `index` of `epoch`: 2*3*H*W floats to images, 7 to label; returns whether it
  // was swapped. A missing, truncated or corrupt image throws InputError naming the file and
  // the pair ("pair 12 (anchor seq-01/frame-000003, query seq-02/frame-000040): ...").
  bool get(size_t index, uint64_t epoch, float* images, float* label) const;

  // Number of frames whose base image is cached (0 without cache).
  size_t cached_images() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct LoaderOptions {
  int batch_size = 32;      // samples per batch, >= 1
  bool shuffle = true;      // a new permutation every epoch from (seed, epoch); false: file order
  bool drop_last = false;   // drop the last, incomplete batch of the epoch
  int workers = 2;          // decoding threads, >= 1
  int prefetch = 4;         // batches decoded ahead of the consumer, >= 1
  uint64_t seed = 0;        // the permutation's seed
  int rank = 0;             // this process's shard, 0 <= rank < world_size
  int world_size = 1;       // number of shards (distributed data-parallel processes), >= 1
  bool even_shards = true;  // with world_size > 1: drop the permutation's last N mod world_size
                            // samples so every rank runs the same number of steps

  void check() const;  // throws ConfigError naming the field
};

// The sample indices of every batch that `options.rank` gets in `epoch`, for n samples: the
// epoch's permutation (or 0..n-1), its positions rank, rank + world_size, ... (disjoint across
// ranks), cut into batches of batch_size (the last one dropped when incomplete and drop_last).
std::vector<std::vector<uint32_t>> epoch_batches(size_t n, const LoaderOptions& options,
                                                 uint64_t epoch);

// One batch, contiguous and row-major.
struct Batch {
  uint64_t epoch = 0;
  size_t index = 0;                  // batch index within the epoch (this rank)
  std::vector<int64_t> image_shape;  // [B, 2, 3, H, W] (pairs) or [B, 3, H, W] (images)
  std::vector<float> images;
  std::vector<int64_t> label_shape;  // [B, 7] (pairs) or empty (images)
  std::vector<float> labels;         // pairs: tx ty tz qw qx qy qz, anchor_from_query of the
                                     // sample as given (query_from_anchor when swapped)
  std::vector<uint32_t> indices;     // [B] pair index in the pair set / frame index
  std::vector<uint8_t> swapped;      // [B] pairs: 1 when the sample is (query, anchor)

  size_t size() const { return indices.size(); }
};

class BatchPipeline;  // the worker threads and prefetch queue (pair_loader.cpp)

// Batches of a PairDataset. Usage:
//   loader.start_epoch(epoch);
//   while (std::optional<Batch> batch = loader.next()) { ... }
// Workers decode up to `prefetch` batches ahead; next() blocks only when none is ready. An
// InputError in a worker (a corrupt image) is rethrown by next() on the consumer's thread.
class PairLoader {
 public:
  PairLoader(std::shared_ptr<const PairDataset> dataset, const LoaderOptions& options);
  ~PairLoader();
  PairLoader(const PairLoader&) = delete;
  PairLoader& operator=(const PairLoader&) = delete;

  // Batches per epoch for this rank.
  size_t batches_per_epoch() const;
  // Starts (or restarts) `epoch` at batch `first_batch` (> 0 to resume mid-epoch); batches of a
  // previous epoch still in flight are discarded.
  void start_epoch(uint64_t epoch, size_t first_batch = 0);
  // The next batch, or nullopt at the end of the epoch.
  std::optional<Batch> next();

 private:
  std::shared_ptr<const PairDataset> dataset_;
  LoaderOptions options_;
  std::unique_ptr<BatchPipeline> pipeline_;
};

// Single images of a frame list in list order (descriptor computation, retrieval): batches
// [B, 3, H, W] with indices = frame indices, same workers and prefetch as PairLoader (shuffle,
// sharding and drop_last are ignored; the transform's random key is the frame index).
class ImageLoader {
 public:
  ImageLoader(std::vector<Frame> frames, const ImageTransformOptions& transform, int batch_size,
              int workers = 2, int prefetch = 4);
  ~ImageLoader();
  ImageLoader(const ImageLoader&) = delete;
  ImageLoader& operator=(const ImageLoader&) = delete;

  size_t batches() const;
  // Restarts from the first batch.
  void restart();
  std::optional<Batch> next();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rpr
