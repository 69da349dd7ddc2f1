#include "data/pair_loader.h"
#include "util/constants.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <functional>
#include <map>
#include <mutex>
#include <numeric>
#include <thread>

#include "util/constants.h"
#include "util/error.h"

namespace rpr {

void check_pairs_match_frames(const PairSet& pairs, const std::vector<Frame>& anchors,
                              const std::vector<Frame>& queries, const std::string& pair_file) {
  const PairSetInfo& info = pairs.info;
  auto check = [&](const std::vector<std::string>& names, const std::vector<Frame>& frames,
                   const char* role, const std::string& split) {
    const std::string what =
        str_cat(pair_file, ": pair file from another dataset or split: its sidecar lists ",
                names.size(), " ", role, " frames (scene '", info.scene, "', split '", split, "')");
    if (names.size() != frames.size()) {
      throw InputError(str_cat(what, ", the dataset's split has ", frames.size()));
    }
    for (size_t i = 0; i < names.size(); ++i) {
      if (names[i] != frames[i].name) {
        throw InputError(str_cat(what, "; ", role, " frame ", i, " is '", names[i],
                                 "' in the pair file but '", frames[i].name, "' in the dataset"));
      }
    }
  };
  check(info.anchor_names, anchors, "anchor", info.anchor_split);
  check(info.query_names, queries, "query", info.query_split);
}

void PairDatasetOptions::check() const {
  if (!(swap_probability >= 0 && swap_probability <= 1)) {
    throw ConfigError(str_cat("swap_probability must be in [0, 1] (got ", swap_probability, ")"));
  }
  if (!(rotate_deg >= 0 && rotate_deg <= 45)) {
    throw ConfigError(str_cat("rotate_deg must be in [0, 45] (got ", rotate_deg, ")"));
  }
  if (!(cache_max_mb > 0)) {
    throw ConfigError(str_cat("cache_max_mb must be > 0 (got ", cache_max_mb, ")"));
  }
}

void LoaderOptions::check() const {
  if (batch_size < 1) throw ConfigError(str_cat("batch_size must be >= 1 (got ", batch_size, ")"));
  if (workers < 1) throw ConfigError(str_cat("workers must be >= 1 (got ", workers, ")"));
  if (prefetch < 1) throw ConfigError(str_cat("prefetch must be >= 1 (got ", prefetch, ")"));
  if (world_size < 1) throw ConfigError(str_cat("world_size must be >= 1 (got ", world_size, ")"));
  if (rank < 0 || rank >= world_size) {
    throw ConfigError(str_cat("rank must be in [0, world_size) (got rank ", rank, ", world_size ",
                              world_size, ")"));
  }
}

std::vector<std::vector<uint32_t>> epoch_batches(size_t n, const LoaderOptions& options,
                                                 uint64_t epoch) {
  options.check();
  std::vector<uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  if (options.shuffle) {
    Rng rng(mix_seed(options.seed, epoch, 0x7065726dULL));  // "perm"
    for (size_t i = n; i > 1; --i) std::swap(order[i - 1], order[rng.below(i)]);
  }
  const size_t world = static_cast<size_t>(options.world_size);
  const size_t used = options.even_shards ? n - n % world : n;
  std::vector<uint32_t> mine;
  for (size_t position = options.rank; position < used; position += world) {
    mine.push_back(order[position]);
  }
  std::vector<std::vector<uint32_t>> batches;
  const size_t b = static_cast<size_t>(options.batch_size);
  for (size_t start = 0; start < mine.size(); start += b) {
    const size_t end = std::min(mine.size(), start + b);
    if (end - start < b && options.drop_last) break;
    batches.emplace_back(mine.begin() + start, mine.begin() + end);
  }
  return batches;
}

// ---------------------------------------------------------------------------------------------
// PairDataset

namespace {

// One frame's cached base image; filled once (a failed decode leaves it empty and rethrows).
struct CacheSlot {
  std::once_flag once;
  std::shared_ptr<const ImageU8> image;
};

// A rotation about a uniformly random axis by an angle uniform in [0, max_deg] degrees.
Rigid3 random_turn(uint64_t key, double max_deg) {
  Rng rng(key);
  const double z = rng.uniform(-1.0, 1.0);
  const double phi = rng.uniform(0.0, 2.0 * kPi);
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  const Eigen::Vector3d axis(r * std::cos(phi), r * std::sin(phi), z);
  const double angle = rng.uniform(0.0, max_deg) * kPi / 180.0;
  return Rigid3(Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis)), Eigen::Vector3d::Zero());
}

}  // namespace

struct PairDataset::Impl {
  PairSet pairs;
  std::vector<Frame> anchors;
  std::vector<Frame> queries;  // empty for a within-split set: queries are the anchors
  ImageTransform transform;
  PairDatasetOptions options;
  std::string pair_file;
  std::unique_ptr<CacheSlot[]> anchor_cache;
  std::unique_ptr<CacheSlot[]> query_cache;
  std::atomic<size_t> cached{0};

  Impl(PairSet p, std::vector<Frame> a, std::vector<Frame> q, const ImageTransformOptions& t,
       const PairDatasetOptions& o, std::string file)
      : pairs(std::move(p)),
        anchors(std::move(a)),
        queries(std::move(q)),
        transform(t),
        options(o),
        pair_file(std::move(file)) {}

  const std::vector<Frame>& query_frames() const { return queries.empty() ? anchors : queries; }

  std::shared_ptr<const ImageU8> load(const Frame& frame) const {
    if (frame.image_path.empty()) {
      throw InputError(str_cat("frame ", frame.name, " has no colour image on disk"));
    }
    return std::make_shared<const ImageU8>(transform.base(read_image_rgb(frame.image_path)));
  }

  std::shared_ptr<const ImageU8> base(const Frame& frame, CacheSlot* slot) {
    if (!slot) return load(frame);
    std::call_once(slot->once, [&] {
      slot->image = load(frame);
      cached.fetch_add(1);
    });
    return slot->image;
  }
};

PairDataset::PairDataset(PairSet pairs, std::vector<Frame> anchors, std::vector<Frame> queries,
                         const ImageTransformOptions& transform, const PairDatasetOptions& options,
                         std::string pair_file) {
  options.check();
  check_pairs_match_frames(pairs, anchors, queries, pair_file);
  const bool same = pairs.info.same_split();
  impl_ = std::make_unique<Impl>(std::move(pairs), std::move(anchors),
                                 same ? std::vector<Frame>() : std::move(queries), transform,
                                 options, std::move(pair_file));
  if (options.cache) {
    // Estimate the cache from the frames' intrinsics (the image size they were calibrated at).
    double bytes = 0.0;
    int bw = 0, bh = 0;
    auto add = [&](const std::vector<Frame>& frames) {
      for (const Frame& f : frames) {
        impl_->transform.base_size(f.camera.width, f.camera.height, &bw, &bh);
        bytes += 3.0 * bw * bh;
      }
    };
    add(impl_->anchors);
    add(impl_->queries);
    const double mb = bytes / (1024.0 * 1024.0);
    if (mb > options.cache_max_mb) {
      throw ConfigError(str_cat("cache_max_mb: the image cache would need about ", std::ceil(mb),
                                " MB for ", impl_->anchors.size() + impl_->queries.size(),
                                " frames at ", bw, "x", bh, " (limit ", options.cache_max_mb,
                                " MB); raise cache_max_mb, lower the resolution or disable cache"));
    }
    impl_->anchor_cache = std::make_unique<CacheSlot[]>(impl_->anchors.size());
    if (!same) impl_->query_cache = std::make_unique<CacheSlot[]>(impl_->queries.size());
  }
}

PairDataset::~PairDataset() = default;

size_t PairDataset::size() const { return impl_->pairs.pairs.size(); }
const PairSet& PairDataset::pairs() const { return impl_->pairs; }
const ImageTransformOptions& PairDataset::transform_options() const {
  return impl_->transform.options();
}
size_t PairDataset::sample_floats() const { return 2 * impl_->transform.output_floats(); }
size_t PairDataset::cached_images() const { return impl_->cached.load(); }

bool PairDataset::get(size_t index, uint64_t epoch, float* images, float* label) const {
  Impl& impl = *impl_;
  if (index >= impl.pairs.pairs.size()) {
    throw InputError(str_cat(impl.pair_file, ": sample ", index, " out of range (",
                             impl.pairs.pairs.size(), " pairs)"));
  }
  const PairRecord& pair = impl.pairs.pairs[index];
  const Frame& anchor = impl.anchors[pair.anchor];
  const Frame& query = impl.query_frames()[pair.query];
  std::shared_ptr<const ImageU8> anchor_image, query_image;
  try {
    CacheSlot* anchor_slot = impl.anchor_cache ? &impl.anchor_cache[pair.anchor] : nullptr;
    CacheSlot* query_slot = !impl.anchor_cache ? nullptr
                            : impl.query_cache ? &impl.query_cache[pair.query]
                                               : &impl.anchor_cache[pair.query];
    anchor_image = impl.base(anchor, anchor_slot);
    query_image = impl.base(query, query_slot);
  } catch (const InputError& e) {
    throw InputError(str_cat(impl.pair_file, ": pair ", index, " (anchor ", anchor.name, ", query ",
                             query.name, "): ", e.what()));
  }
  const uint64_t seed = impl.options.seed;
  const bool swap = impl.options.swap_probability > 0 &&
                    Rng(mix_seed(seed, epoch, index, 2)).bernoulli(impl.options.swap_probability);
  const size_t floats = impl.transform.output_floats();
  float* anchor_out = images + (swap ? floats : 0);
  float* query_out = images + (swap ? 0 : floats);
  // Slot 0 / 1: each image's own draws; with shared_window the crop window comes from slot 6,
  // the same for both images.
  auto cut = [&](const ImageU8& image, uint64_t slot, float* out) {
    if (impl.options.shared_window) {
      impl.transform.apply(image, mix_seed(seed, epoch, index, 6),
                           mix_seed(seed, epoch, index, slot), out);
    } else {
      impl.transform.apply(image, mix_seed(seed, epoch, index, slot), out);
    }
  };
  if (impl.options.rotate_deg > 0) {
    // Each camera's frame mapped by its own turn T (x_original = T x_new); the label becomes
    // T_a^-1 anchor_from_query T_q.
    const Rigid3 turn_a = random_turn(mix_seed(seed, epoch, index, 3), impl.options.rotate_deg);
    const Rigid3 turn_q = random_turn(mix_seed(seed, epoch, index, 4), impl.options.rotate_deg);
    const Rigid3 changed = turn_a.inverse() * pair.anchor_from_query() * turn_q;
    const Eigen::Matrix3d map_a = turn_a.rotation_matrix();
    const Eigen::Matrix3d map_q = turn_q.rotation_matrix();
    cut(remap_camera(*anchor_image,
                     anchor.camera.scaled_to(anchor_image->width, anchor_image->height), map_a),
        0, anchor_out);
    cut(remap_camera(*query_image, query.camera.scaled_to(query_image->width, query_image->height),
                     map_q),
        1, query_out);
    encode_pose(swap ? changed.inverse() : changed, label);
    return swap;
  }
  cut(*anchor_image, 0, anchor_out);
  cut(*query_image, 1, query_out);
  if (swap) {
    encode_pose(pair.anchor_from_query().inverse(), label);
  } else {
    pair.label_values(label);  // the pair file's own numbers, bit for bit
  }
  return swap;
}

// ---------------------------------------------------------------------------------------------
// BatchPipeline: worker threads filling batch slots ahead of the consumer.

class BatchPipeline {
 public:
  // fill(sample, epoch, images, label) writes one sample and returns its swapped flag.
  using Fill = std::function<bool(uint32_t, uint64_t, float*, float*)>;

  BatchPipeline(std::vector<int64_t> sample_shape, int label_floats, Fill fill, int workers,
                int prefetch)
      : sample_shape_(std::move(sample_shape)),
        label_floats_(label_floats),
        fill_(std::move(fill)),
        prefetch_(static_cast<size_t>(prefetch)) {
    sample_floats_ = 1;
    for (int64_t d : sample_shape_) sample_floats_ *= static_cast<size_t>(d);
    for (int w = 0; w < workers; ++w) threads_.emplace_back([this] { work(); });
  }

  ~BatchPipeline() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    work_cv_.notify_all();
    for (std::thread& t : threads_) t.join();
  }

  void start(uint64_t epoch, std::vector<std::vector<uint32_t>> plan, size_t first_batch) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++generation_;
      epoch_ = epoch;
      plan_ = std::move(plan);
      slots_.clear();
      failure_ = nullptr;
      consumer_next_ = std::min(first_batch, plan_.size());
      job_batch_ = consumer_next_;
      job_position_ = 0;
    }
    work_cv_.notify_all();
  }

  std::optional<Batch> next() {
    std::unique_lock<std::mutex> lock(mutex_);
    if (failure_) std::rethrow_exception(failure_);
    if (consumer_next_ >= plan_.size()) return std::nullopt;
    const size_t k = consumer_next_;
    ready_cv_.wait(lock, [&] {
      const auto it = slots_.find(k);
      return it != slots_.end() && it->second->remaining == 0;
    });
    std::shared_ptr<Slot> slot = slots_[k];
    slots_.erase(k);
    ++consumer_next_;
    if (slot->error) {
      failure_ = slot->error;
      job_batch_ = plan_.size();  // stop producing this epoch
      std::rethrow_exception(failure_);
    }
    lock.unlock();
    work_cv_.notify_all();
    return std::move(slot->batch);
  }

 private:
  struct Slot {
    Batch batch;
    size_t remaining = 0;
    std::exception_ptr error;
    std::once_flag allocated;
  };

  bool has_job() const {
    return job_batch_ < plan_.size() && job_batch_ < consumer_next_ + prefetch_;
  }

  void work() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (true) {
      work_cv_.wait(lock, [&] { return stop_ || has_job(); });
      if (stop_) return;
      const size_t k = job_batch_;
      const size_t position = job_position_;
      if (++job_position_ == plan_[k].size()) {
        ++job_batch_;
        job_position_ = 0;
      }
      std::shared_ptr<Slot>& entry = slots_[k];
      if (!entry) {
        entry = std::make_shared<Slot>();
        entry->remaining = plan_[k].size();
        entry->batch.epoch = epoch_;
        entry->batch.index = k;
        entry->batch.indices = plan_[k];
      }
      const std::shared_ptr<Slot> slot = entry;
      const uint64_t generation = generation_;
      const uint64_t epoch = epoch_;
      const uint32_t sample = plan_[k][position];
      lock.unlock();

      Batch& batch = slot->batch;
      std::exception_ptr error;
      try {
        std::call_once(slot->allocated, [&] { allocate(&batch); });
        batch.swapped[position] =
            fill_(sample, epoch, batch.images.data() + position * sample_floats_,
                  label_floats_ ? batch.labels.data() + position * label_floats_ : nullptr);
      } catch (...) {
        error = std::current_exception();
      }

      lock.lock();
      if (generation != generation_) continue;  // a restarted epoch: discard
      if (error && !slot->error) slot->error = error;
      if (--slot->remaining == 0) ready_cv_.notify_all();
    }
  }

  void allocate(Batch* batch) const {
    const int64_t b = static_cast<int64_t>(batch->indices.size());
    batch->image_shape = {b};
    batch->image_shape.insert(batch->image_shape.end(), sample_shape_.begin(), sample_shape_.end());
    batch->images.resize(batch->indices.size() * sample_floats_);
    if (label_floats_ > 0) {
      batch->label_shape = {b, label_floats_};
      batch->labels.resize(batch->indices.size() * label_floats_);
    }
    batch->swapped.assign(batch->indices.size(), 0);
  }

  const std::vector<int64_t> sample_shape_;
  const int label_floats_;
  const Fill fill_;
  const size_t prefetch_;
  size_t sample_floats_ = 0;

  std::mutex mutex_;
  std::condition_variable work_cv_;   // workers: a job is available or stop
  std::condition_variable ready_cv_;  // consumer: a slot completed
  bool stop_ = false;
  uint64_t generation_ = 0;
  uint64_t epoch_ = 0;
  std::vector<std::vector<uint32_t>> plan_;
  std::map<size_t, std::shared_ptr<Slot>> slots_;
  std::exception_ptr failure_;
  size_t consumer_next_ = 0;
  size_t job_batch_ = 0;
  size_t job_position_ = 0;
  std::vector<std::thread> threads_;  // last: started after every member above exists
};

// ---------------------------------------------------------------------------------------------
// PairLoader

PairLoader::PairLoader(std::shared_ptr<const PairDataset> dataset, const LoaderOptions& options)
    : dataset_(std::move(dataset)), options_(options) {
  options_.check();
  const ImageTransformOptions& t = dataset_->transform_options();
  const PairDataset* data = dataset_.get();
  pipeline_ = std::make_unique<BatchPipeline>(
      std::vector<int64_t>{2, 3, t.height, t.width}, kPoseValues,
      [data](uint32_t sample, uint64_t epoch, float* images, float* label) {
        return data->get(sample, epoch, images, label);
      },
      options_.workers, options_.prefetch);
}

PairLoader::~PairLoader() = default;

size_t PairLoader::batches_per_epoch() const {
  const size_t n = dataset_->size();
  const size_t world = static_cast<size_t>(options_.world_size);
  const size_t used = options_.even_shards ? n - n % world : n;
  const size_t rank = static_cast<size_t>(options_.rank);
  const size_t mine = used > rank ? (used - rank + world - 1) / world : 0;
  const size_t b = static_cast<size_t>(options_.batch_size);
  return options_.drop_last ? mine / b : (mine + b - 1) / b;
}

void PairLoader::start_epoch(uint64_t epoch, size_t first_batch) {
  pipeline_->start(epoch, epoch_batches(dataset_->size(), options_, epoch), first_batch);
}

std::optional<Batch> PairLoader::next() { return pipeline_->next(); }

// ---------------------------------------------------------------------------------------------
// ImageLoader

struct ImageLoader::Impl {
  std::vector<Frame> frames;
  ImageTransform transform;
  std::vector<std::vector<uint32_t>> plan;
  std::unique_ptr<BatchPipeline> pipeline;

  Impl(std::vector<Frame> f, const ImageTransformOptions& t) : frames(std::move(f)), transform(t) {}

  bool fill(uint32_t index, float* images) const {
    const Frame& frame = frames[index];
    try {
      if (frame.image_path.empty()) throw InputError("no colour image on disk");
      transform(read_image_rgb(frame.image_path), index, images);
    } catch (const InputError& e) {
      throw InputError(str_cat("frame ", index, " (", frame.name, "): ", e.what()));
    }
    return false;
  }
};

ImageLoader::ImageLoader(std::vector<Frame> frames, const ImageTransformOptions& transform,
                         int batch_size, int workers, int prefetch) {
  LoaderOptions check;
  check.batch_size = batch_size;
  check.workers = workers;
  check.prefetch = prefetch;
  check.check();
  impl_ = std::make_unique<Impl>(std::move(frames), transform);
  Impl* impl = impl_.get();
  for (size_t start = 0; start < impl->frames.size(); start += batch_size) {
    std::vector<uint32_t> batch;
    for (size_t i = start; i < std::min(impl->frames.size(), start + batch_size); ++i) {
      batch.push_back(static_cast<uint32_t>(i));
    }
    impl->plan.push_back(std::move(batch));
  }
  impl->pipeline = std::make_unique<BatchPipeline>(
      std::vector<int64_t>{3, transform.height, transform.width}, 0,
      [impl](uint32_t index, uint64_t, float* images, float*) { return impl->fill(index, images); },
      workers, prefetch);
  restart();
}

ImageLoader::~ImageLoader() = default;

size_t ImageLoader::batches() const { return impl_->plan.size(); }

void ImageLoader::restart() { impl_->pipeline->start(0, impl_->plan, 0); }

std::optional<Batch> ImageLoader::next() { return impl_->pipeline->next(); }

}  // namespace rpr
