#include "data/pair_loader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <set>

#include "test_util.h"
#include "util/error.h"

namespace rpr {
namespace {

using test::TempDir;

constexpr int kImageWidth = 40;
constexpr int kImageHeight = 30;

// Frame i's image is uniform with R = 10 + 40 i, G = 5 i, B = 0.
int red_of(int frame) { return 10 + 40 * frame; }

// Every ordered pair (a != q) of the frames, score 0.5, with its label: a within-split set.
PairSet all_ordered_pairs(const std::vector<Frame>& frames, const std::string& scene) {
  PairSet set;
  set.info.scene = scene;
  set.info.anchor_split = set.info.query_split = "train";
  for (const Frame& f : frames) set.info.anchor_names.push_back(f.name);
  set.info.query_names = set.info.anchor_names;
  for (uint32_t a = 0; a < frames.size(); ++a) {
    for (uint32_t q = 0; q < frames.size(); ++q) {
      if (a == q) continue;
      PairRecord r;
      r.anchor = a;
      r.query = q;
      r.score = 0.5f;
      set_label(&r, relative_pose(frames[a].world_from_cam, frames[q].world_from_cam));
      set.pairs.push_back(r);
    }
  }
  return set;
}

struct Fixture {
  TempDir dir;
  std::vector<Frame> frames;
  PairSet set;

  explicit Fixture(int n) {
    for (int i = 0; i < n; ++i) {
      Frame f;
      char name[64];
      std::snprintf(name, sizeof(name), "seq-01/frame-%06d", i);
      f.name = name;
      f.sequence = "seq-01";
      f.world_from_cam = test::random_pose();
      f.image_path = dir.file(std::string(name + 7) + ".color.png");
      f.camera.width = kImageWidth;
      f.camera.height = kImageHeight;
      const cv::Mat bgr(kImageHeight, kImageWidth, CV_8UC3, cv::Scalar(0, 5 * i, red_of(i)));
      EXPECT_TRUE(cv::imwrite(f.image_path, bgr));
      frames.push_back(f);
    }
    set = all_ordered_pairs(frames, "fixture");
  }

  std::shared_ptr<PairDataset> dataset(const ImageTransformOptions& t,
                                       const PairDatasetOptions& o = {}) const {
    return std::make_shared<PairDataset>(set, frames, frames, t, o, "fixture_pairs.npy");
  }
};

// Exact 20 x 15, no normalisation: every output pixel of frame i is (10 + 40 i) / 255 in R.
ImageTransformOptions exact_small() {
  ImageTransformOptions t;
  t.resize_mode = ResizeMode::kExact;
  t.width = 20;
  t.height = 15;
  t.normalize = false;
  return t;
}

// The frame whose image fills slot (sample b, image k) of a pair batch.
int frame_in(const Batch& batch, size_t b, int k) {
  const size_t plane = 20 * 15;
  const float red = batch.images[(b * 2 + k) * 3 * plane + plane / 2];
  return static_cast<int>(std::lround((red * 255.0f - 10.0f) / 40.0f));
}

std::vector<Batch> whole_epoch(PairLoader& loader, uint64_t epoch, size_t first = 0) {
  loader.start_epoch(epoch, first);
  std::vector<Batch> batches;
  while (std::optional<Batch> b = loader.next()) batches.push_back(std::move(*b));
  return batches;
}

TEST(PairLoader, ShapesLabelsAndImagesMatchThePairFile) {
  Fixture fx(6);
  LoaderOptions o;
  o.batch_size = 8;
  PairLoader loader(fx.dataset(exact_small()), o);
  const std::vector<Batch> batches = whole_epoch(loader, 0);
  ASSERT_EQ(batches.size(), 4u);  // 30 pairs: 8 + 8 + 8 + 6
  EXPECT_EQ(loader.batches_per_epoch(), 4u);
  EXPECT_EQ(batches[0].image_shape, (std::vector<int64_t>{8, 2, 3, 15, 20}));
  EXPECT_EQ(batches[3].image_shape, (std::vector<int64_t>{6, 2, 3, 15, 20}));
  EXPECT_EQ(batches[0].label_shape, (std::vector<int64_t>{8, 7}));
  EXPECT_EQ(batches[0].images.size(), 8u * 2 * 3 * 15 * 20);
  for (const Batch& batch : batches) {
    ASSERT_EQ(batch.labels.size(), batch.size() * 7);
    for (size_t b = 0; b < batch.size(); ++b) {
      const PairRecord& r = fx.set.pairs[batch.indices[b]];
      const float expected[7] = {r.tx, r.ty, r.tz, r.qw, r.qx, r.qy, r.qz};
      for (int k = 0; k < 7; ++k) EXPECT_EQ(batch.labels[b * 7 + k], expected[k]);
      EXPECT_EQ(frame_in(batch, b, 0), static_cast<int>(r.anchor));
      EXPECT_EQ(frame_in(batch, b, 1), static_cast<int>(r.query));
      EXPECT_EQ(batch.swapped[b], 0);
    }
  }
}

TEST(PairLoader, EveryPairOncePerEpochInANewOrder) {
  Fixture fx(6);
  LoaderOptions o;
  o.batch_size = 7;
  o.seed = 11;
  PairLoader loader(fx.dataset(exact_small()), o);
  std::vector<std::vector<uint32_t>> orders;
  for (uint64_t epoch = 0; epoch < 3; ++epoch) {
    std::vector<uint32_t> order;
    for (const Batch& b : whole_epoch(loader, epoch)) {
      order.insert(order.end(), b.indices.begin(), b.indices.end());
      EXPECT_EQ(b.epoch, epoch);
    }
    std::vector<uint32_t> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    std::vector<uint32_t> all(30);
    std::iota(all.begin(), all.end(), 0u);
    EXPECT_EQ(sorted, all) << "epoch " << epoch << " misses or repeats pairs";
    orders.push_back(order);
  }
  EXPECT_NE(orders[0], orders[1]);
  EXPECT_NE(orders[1], orders[2]);
  // The same seed and epoch give the same order in a new loader.
  PairLoader again(fx.dataset(exact_small()), o);
  std::vector<uint32_t> order;
  for (const Batch& b : whole_epoch(again, 1))
    order.insert(order.end(), b.indices.begin(), b.indices.end());
  EXPECT_EQ(order, orders[1]);
}

TEST(PairLoader, DropLastAndNoShuffle) {
  Fixture fx(6);
  LoaderOptions o;
  o.batch_size = 8;
  o.drop_last = true;
  o.shuffle = false;
  PairLoader loader(fx.dataset(exact_small()), o);
  const std::vector<Batch> batches = whole_epoch(loader, 0);
  ASSERT_EQ(batches.size(), 3u);
  EXPECT_EQ(loader.batches_per_epoch(), 3u);
  for (size_t k = 0; k < batches.size(); ++k) {
    ASSERT_EQ(batches[k].size(), 8u);
    for (size_t b = 0; b < 8; ++b) EXPECT_EQ(batches[k].indices[b], k * 8 + b);
  }
}

TEST(EpochBatches, ShardsAreDisjointAndComplete) {
  for (bool even : {false, true}) {
    for (int world : {1, 3, 4}) {
      std::set<uint32_t> seen;
      size_t total = 0;
      std::set<size_t> sizes;
      for (int rank = 0; rank < world; ++rank) {
        LoaderOptions o;
        o.batch_size = 4;
        o.seed = 5;
        o.rank = rank;
        o.world_size = world;
        o.even_shards = even;
        size_t mine = 0;
        for (const auto& batch : epoch_batches(30, o, 2)) {
          for (uint32_t i : batch) {
            EXPECT_TRUE(seen.insert(i).second) << "sample " << i << " on two ranks";
            ++mine;
          }
        }
        total += mine;
        sizes.insert(mine);
      }
      if (even) {
        EXPECT_EQ(total, 30u - 30u % world);  // the permutation's last N mod W are dropped
        EXPECT_EQ(sizes.size(), 1u) << "ranks must run equal numbers of steps";
      } else {
        EXPECT_EQ(total, 30u);
      }
    }
  }
}

TEST(PairLoader, RankSeesItsShard) {
  Fixture fx(6);
  LoaderOptions o;
  o.batch_size = 4;
  o.world_size = 4;
  o.rank = 3;
  PairLoader loader(fx.dataset(exact_small()), o);
  const std::vector<Batch> batches = whole_epoch(loader, 1);
  const auto plan = epoch_batches(30, o, 1);
  ASSERT_EQ(batches.size(), plan.size());
  EXPECT_EQ(loader.batches_per_epoch(), plan.size());
  for (size_t k = 0; k < plan.size(); ++k) EXPECT_EQ(batches[k].indices, plan[k]);
}

TEST(PairLoader, SwapGivesTheInverseLabel) {
  Fixture fx(4);
  PairDatasetOptions d;
  d.swap_probability = 0.5;
  d.seed = 3;
  LoaderOptions o;
  o.batch_size = 12;
  PairLoader loader(fx.dataset(exact_small(), d), o);
  int swapped = 0;
  for (const Batch& batch : whole_epoch(loader, 0)) {
    for (size_t b = 0; b < batch.size(); ++b) {
      const PairRecord& r = fx.set.pairs[batch.indices[b]];
      const float* l = &batch.labels[b * 7];
      const Rigid3 label =
          Rigid3::from_wxyz(l[3], l[4], l[5], l[6], Eigen::Vector3d(l[0], l[1], l[2]));
      if (batch.swapped[b]) {
        ++swapped;
        EXPECT_THAT(label * r.anchor_from_query(), test::PoseNear(Rigid3(), 1e-3, 1e-5));
        EXPECT_GE(l[3], 0.0f);
        EXPECT_EQ(frame_in(batch, b, 0), static_cast<int>(r.query));
        EXPECT_EQ(frame_in(batch, b, 1), static_cast<int>(r.anchor));
      } else {
        EXPECT_THAT(label, test::PoseNear(r.anchor_from_query(), 1e-4, 1e-6));
        EXPECT_EQ(frame_in(batch, b, 0), static_cast<int>(r.anchor));
      }
    }
  }
  EXPECT_GT(swapped, 0);
  EXPECT_LT(swapped, 12);
}

TEST(PairLoader, TruncatedImageErrorNamesFileAndPair) {
  Fixture fx(6);
  const std::string broken = fx.frames[2].image_path;
  std::filesystem::resize_file(broken, std::filesystem::file_size(broken) / 2);
  LoaderOptions o;
  o.batch_size = 4;
  o.workers = 2;
  o.prefetch = 2;
  PairLoader loader(fx.dataset(exact_small()), o);
  loader.start_epoch(0);
  try {
    while (loader.next()) {
    }
    FAIL() << "the truncated image was not reported";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_THAT(message, testing::HasSubstr(broken));
    EXPECT_THAT(message, testing::HasSubstr("truncated"));
    EXPECT_THAT(message, testing::HasSubstr("fixture_pairs.npy"));
    EXPECT_THAT(message,
                testing::MatchesRegex(".*pair [0-9]+ \\(anchor seq-01/frame-00000[0-5], query "
                                      "seq-01/frame-00000[0-5]\\).*"));
    EXPECT_THAT(message, testing::HasSubstr("seq-01/frame-000002"));
  }
  // The failure stays reported until the next epoch starts.
  EXPECT_THROW(loader.next(), InputError);
}

TEST(PairLoader, FrameWithoutImageIsAnError) {
  Fixture fx(3);
  fx.frames[1].image_path.clear();
  LoaderOptions o;
  o.batch_size = 6;
  PairLoader loader(fx.dataset(exact_small()), o);
  loader.start_epoch(0);
  try {
    loader.next();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("seq-01/frame-000001 has no colour image"));
  }
}

TEST(PairLoader, TwoWorkersGiveTheSameBatchesAsOne) {
  Fixture fx(6);
  ImageTransformOptions t = ImageTransformOptions::train();
  t.resize = 20;
  t.width = 16;
  t.height = 12;
  PairDatasetOptions d;
  d.seed = 9;
  d.swap_probability = 0.5;
  std::vector<Batch> reference;
  for (int workers : {1, 2}) {
    for (int prefetch : {1, 3}) {
      LoaderOptions o;
      o.batch_size = 5;
      o.seed = 9;
      o.workers = workers;
      o.prefetch = prefetch;
      PairLoader loader(fx.dataset(t, d), o);
      const std::vector<Batch> batches = whole_epoch(loader, 4);
      if (reference.empty()) {
        reference = batches;
        continue;
      }
      ASSERT_EQ(batches.size(), reference.size());
      for (size_t k = 0; k < batches.size(); ++k) {
        EXPECT_EQ(batches[k].indices, reference[k].indices);
        EXPECT_EQ(batches[k].images, reference[k].images) << workers << " workers, batch " << k;
        EXPECT_EQ(batches[k].labels, reference[k].labels);
        EXPECT_EQ(batches[k].swapped, reference[k].swapped);
      }
    }
  }
  // Augmentation really differs between epochs.
  LoaderOptions o;
  o.batch_size = 5;
  o.shuffle = false;
  PairLoader loader(fx.dataset(t, d), o);
  EXPECT_NE(whole_epoch(loader, 0)[0].images, whole_epoch(loader, 1)[0].images);
}

TEST(PairLoader, CacheDecodesEachFrameOnceAndChangesNothing) {
  Fixture fx(6);
  const ImageTransformOptions t = ImageTransformOptions::train();
  PairDatasetOptions cached;
  cached.cache = true;
  LoaderOptions o;
  o.batch_size = 8;
  const auto with_cache = fx.dataset(t, cached);
  PairLoader a(with_cache, o);
  PairLoader b(fx.dataset(t), o);
  const std::vector<Batch> x = whole_epoch(a, 0);
  const std::vector<Batch> y = whole_epoch(b, 0);
  EXPECT_EQ(with_cache->cached_images(), 6u);  // 30 pairs, 6 distinct frames
  ASSERT_EQ(x.size(), y.size());
  for (size_t k = 0; k < x.size(); ++k) EXPECT_EQ(x[k].images, y[k].images);
  // Deleting the files after the first epoch is harmless: images come from the cache.
  for (const Frame& f : fx.frames) std::filesystem::remove(f.image_path);
  EXPECT_EQ(whole_epoch(a, 1).size(), x.size());
}

TEST(PairLoader, CacheLimitIsAConfigError) {
  Fixture fx(3);
  PairDatasetOptions d;
  d.cache = true;
  d.cache_max_mb = 0.001;
  try {
    fx.dataset(exact_small(), d);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("cache_max_mb"));
  }
}

TEST(PairLoader, ResumeMidEpochAndRestart) {
  Fixture fx(6);
  LoaderOptions o;
  o.batch_size = 4;
  o.seed = 2;
  PairLoader loader(fx.dataset(exact_small()), o);
  const std::vector<Batch> full = whole_epoch(loader, 3);
  const std::vector<Batch> resumed = whole_epoch(loader, 3, 2);
  ASSERT_EQ(resumed.size(), full.size() - 2);
  for (size_t k = 0; k < resumed.size(); ++k) {
    EXPECT_EQ(resumed[k].index, k + 2);
    EXPECT_EQ(resumed[k].indices, full[k + 2].indices);
    EXPECT_EQ(resumed[k].images, full[k + 2].images);
  }
  // Restarting while batches are in flight discards them.
  loader.start_epoch(7);
  ASSERT_TRUE(loader.next().has_value());
  const std::vector<Batch> restarted = whole_epoch(loader, 3);
  ASSERT_EQ(restarted.size(), full.size());
  for (size_t k = 0; k < full.size(); ++k) EXPECT_EQ(restarted[k].indices, full[k].indices);
}

TEST(PairLoader, PairFileFromAnotherSplitIsRejected) {
  Fixture fx(4);
  std::vector<Frame> other = fx.frames;
  other[2].name = "seq-02/frame-000002";
  try {
    const PairDataset dataset(fx.set, other, other, exact_small(), {},
                              "runs/pairs/pairs_train_train.npy");
    FAIL() << dataset.size() << " pairs accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("runs/pairs/pairs_train_train.npy"));
    EXPECT_THAT(e.what(), testing::HasSubstr("another dataset or split"));
    EXPECT_THAT(e.what(), testing::HasSubstr("seq-02/frame-000002"));
  }
  other.pop_back();
  EXPECT_THROW(check_pairs_match_frames(fx.set, other, other, "p.npy"), InputError);
  EXPECT_NO_THROW(check_pairs_match_frames(fx.set, fx.frames, fx.frames, "p.npy"));
}

// A 64 x 48 pinhole camera, principal point at the centre.
Camera camera_64x48() {
  Camera camera;
  camera.width = 64;
  camera.height = 48;
  camera.fx = camera.fy = 50;
  camera.cx = 32;
  camera.cy = 24;
  return camera;
}

// Frames of one camera that all show the same image (`bgr`, written once per frame) at the
// given poses, and every ordered pair of them with its label.
struct OneImageScene {
  TempDir dir;
  std::vector<Frame> frames;
  PairSet set;

  OneImageScene(const Camera& camera, const cv::Mat& bgr, const std::vector<Rigid3>& poses) {
    for (size_t i = 0; i < poses.size(); ++i) {
      Frame f;
      f.name = "seq-01/frame-00000" + std::to_string(i);
      f.sequence = "seq-01";
      f.world_from_cam = poses[i];
      f.camera = camera;
      f.image_path = dir.file("frame" + std::to_string(i) + ".png");
      EXPECT_TRUE(cv::imwrite(f.image_path, bgr));
      frames.push_back(f);
    }
    set = all_ordered_pairs(frames, "one_image");
  }

  // The images at the camera's own size, not normalised (x / 255).
  ImageTransformOptions plain_transform() const {
    ImageTransformOptions t;
    t.resize_mode = ResizeMode::kNone;
    t.width = frames.front().camera.width;
    t.height = frames.front().camera.height;
    t.normalize = false;
    return t;
  }
  PairDataset dataset(const PairDatasetOptions& options) const {
    return dataset(options, plain_transform());
  }
  PairDataset dataset(const PairDatasetOptions& options, const ImageTransformOptions& t) const {
    return PairDataset(set, frames, frames, t, options, "one_image.npy");
  }
};

TEST(PairLoader, RotationAugmentationTurnsImagesAndLabelTogether) {
  // Two frames at one pose with one smooth image: the pair's label is the identity. With
  // rotate_deg each image is the view of its own turned camera and the label their relative
  // pose, so turning the second image by the label's inverse rotation must give the first one
  // (image content and label agree), and the centres still coincide (t = 0).
  const Camera camera = camera_64x48();
  cv::Mat bgr(camera.height, camera.width, CV_8UC3);
  for (int y = 0; y < camera.height; ++y) {
    for (int x = 0; x < camera.width; ++x) {
      const double v = 128 + 70 * std::sin(x / 9.0) * std::cos(y / 7.0);
      bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(40, static_cast<uint8_t>(v), static_cast<uint8_t>(v));
    }
  }
  const Rigid3 pose = test::random_pose();
  const OneImageScene scene(camera, bgr, {pose, pose});
  PairDatasetOptions d;
  d.rotate_deg = 6;
  d.swap_probability = 0.5;
  d.seed = 11;
  const PairDataset dataset = scene.dataset(d);
  const size_t plane = static_cast<size_t>(camera.width) * camera.height;
  std::vector<float> images(dataset.sample_floats());
  float label[7];
  const auto image_u8 = [&](int k) {
    ImageU8 out(camera.width, camera.height);
    for (size_t i = 0; i < plane; ++i) {
      for (int c = 0; c < 3; ++c) {
        out.pixels[3 * i + c] =
            static_cast<uint8_t>(std::lround(images[(3 * k + c) * plane + i] * 255.0f));
      }
    }
    return out;
  };
  double largest_turn = 0;
  for (uint64_t epoch = 0; epoch < 12; ++epoch) {
    dataset.get(0, epoch, images.data(), label);
    const Rigid3 l = Rigid3::from_wxyz(label[3], label[4], label[5], label[6],
                                       Eigen::Vector3d(label[0], label[1], label[2]));
    EXPECT_LT(l.translation.norm(), 1e-6);
    EXPECT_LE(rotation_angle_deg(l.rotation), 12.0 + 1e-6);  // two turns of at most 6 degrees
    largest_turn = std::max(largest_turn, rotation_angle_deg(l.rotation));
    const ImageU8 first = image_u8(0);
    const ImageU8 back = remap_camera(image_u8(1), camera, l.rotation_matrix().transpose());
    double error = 0;
    int n = 0;
    for (int y = 14; y < camera.height - 14; ++y) {
      for (int x = 18; x < camera.width - 18; ++x) {
        error += std::abs(first.row(y)[3 * x + 1] - back.row(y)[3 * x + 1]);
        ++n;
      }
    }
    EXPECT_LT(error / n, 3.0) << "epoch " << epoch;  // of a 0..255 pattern of amplitude 70
    // The images are the turned views, not the originals: turning back with the identity fails.
    if (rotation_angle_deg(l.rotation) > 4) {
      const ImageU8 second = image_u8(1);
      double unturned = 0;
      for (int y = 14; y < camera.height - 14; ++y) {
        for (int x = 18; x < camera.width - 18; ++x)
          unturned += std::abs(first.row(y)[3 * x + 1] - second.row(y)[3 * x + 1]);
      }
      EXPECT_GT(unturned / n, 3 * error / n + 3.0) << "epoch " << epoch;
    }
  }
  EXPECT_GT(largest_turn, 4.0);
  // The sample is a function of (seed, epoch, index).
  std::vector<float> again(dataset.sample_floats());
  float label_again[7];
  dataset.get(0, 5, images.data(), label);
  dataset.get(0, 5, again.data(), label_again);
  EXPECT_EQ(images, again);
  EXPECT_TRUE(std::equal(label, label + 7, label_again));
}

TEST(PairLoader, SharedWindowCutsBothImagesAsOneCamera) {
  // Two frames showing one textured image. With a scale range, shared_window (the default) cuts
  // both images of a pair with one window: the same zoom, so identical images without colour
  // jitter. shared_window false draws a window per image, exactly as the image transform alone
  // draws it from the image's own key (the loader before the option), so the two differ.
  const Camera camera = camera_64x48();
  cv::Mat bgr(camera.height, camera.width, CV_8UC3);
  for (int y = 0; y < camera.height; ++y) {
    for (int x = 0; x < camera.width; ++x) bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(3 * x, 5 * y, 90);
  }
  const OneImageScene scene(camera, bgr, {test::random_pose(), test::random_pose()});
  ImageTransformOptions t = scene.plain_transform();
  t.scale_min = 0.6;
  PairDatasetOptions shared;
  shared.seed = 3;
  PairDatasetOptions own = shared;
  own.shared_window = false;
  const PairDataset one_window = scene.dataset(shared, t);
  const PairDataset two_windows = scene.dataset(own, t);
  const ImageTransform transform(t);
  const ImageU8 base = transform.base(read_image_rgb(scene.frames[0].image_path));
  std::vector<float> unzoomed(transform.output_floats());
  ImageTransformOptions plain = t;
  plain.scale_min = 1;
  ImageTransform(plain).apply(base, 0, unzoomed.data());

  const size_t half = one_window.sample_floats() / 2;
  std::vector<float> images(2 * half);
  std::vector<float> expected(half);
  float label[7];
  int zoomed = 0;
  int differ = 0;
  for (uint64_t epoch = 0; epoch < 6; ++epoch) {
    for (size_t i = 0; i < scene.set.pairs.size(); ++i) {
      one_window.get(i, epoch, images.data(), label);
      EXPECT_TRUE(std::equal(images.begin(), images.begin() + half, images.begin() + half))
          << "pair " << i << ", epoch " << epoch;
      zoomed += !std::equal(images.begin(), images.begin() + half, unzoomed.begin());
      two_windows.get(i, epoch, images.data(), label);
      differ += !std::equal(images.begin(), images.begin() + half, images.begin() + half);
      for (int k = 0; k < 2; ++k) {
        transform.apply(base, mix_seed(own.seed, epoch, i, k), expected.data());
        EXPECT_TRUE(std::equal(expected.begin(), expected.end(), images.begin() + k * half))
            << "pair " << i << ", epoch " << epoch << ", image " << k;
      }
    }
  }
  EXPECT_GE(zoomed, 10);  // of 12 samples: the window was drawn, not left at f = 1
  EXPECT_GE(differ, 10);

  // Colour jitter stays per image; without a window to draw, both options give the same
  // samples byte for byte (the stream of every config without a scale range or random crop).
  t.scale_min = 1;
  t.brightness = 0.4;
  const PairDataset jitter_shared = scene.dataset(shared, t);
  const PairDataset jitter_own = scene.dataset(own, t);
  std::vector<float> other(2 * half);
  for (uint64_t epoch = 0; epoch < 3; ++epoch) {
    jitter_shared.get(0, epoch, images.data(), label);
    jitter_own.get(0, epoch, other.data(), label);
    EXPECT_EQ(images, other);
    EXPECT_FALSE(std::equal(images.begin(), images.begin() + half, images.begin() + half));
  }
}

TEST(LoaderOptions, CheckNamesTheField) {
  LoaderOptions o;
  o.rank = 2;
  o.world_size = 2;
  try {
    o.check();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("rank"));
  }
  o = LoaderOptions();
  o.workers = 0;
  EXPECT_THROW(o.check(), ConfigError);
  PairDatasetOptions d;
  d.swap_probability = 1.5;
  EXPECT_THROW(d.check(), ConfigError);
  d = PairDatasetOptions();
  d.rotate_deg = 50;
  EXPECT_THAT([&] { d.check(); }, testing::ThrowsMessage<ConfigError>(testing::HasSubstr(
                                      "rotate_deg must be in [0, 45] (got 50)")));
}

TEST(ImageLoader, BatchesFramesInOrder) {
  Fixture fx(6);
  ImageLoader loader(fx.frames, exact_small(), 4, 2, 2);
  ASSERT_EQ(loader.batches(), 2u);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<Batch> batches;
    while (std::optional<Batch> b = loader.next()) batches.push_back(std::move(*b));
    ASSERT_EQ(batches.size(), 2u);
    EXPECT_EQ(batches[0].image_shape, (std::vector<int64_t>{4, 3, 15, 20}));
    EXPECT_EQ(batches[1].image_shape, (std::vector<int64_t>{2, 3, 15, 20}));
    EXPECT_TRUE(batches[0].labels.empty());
    for (const Batch& batch : batches) {
      for (size_t b = 0; b < batch.size(); ++b) {
        const int frame = static_cast<int>(batch.indices[b]);
        EXPECT_EQ(frame, static_cast<int>(batch.index * 4 + b));
        const float red = batch.images[b * 3 * 300 + 150];
        EXPECT_NEAR(red * 255.0f, red_of(frame), 1e-3);
      }
    }
    loader.restart();
  }
}

}  // namespace
}  // namespace rpr
