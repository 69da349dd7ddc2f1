// Loader throughput: images/s of PairLoader (decode, resize, crop, jitter, normalise) at
// 224x224 and at a small training resolution, for 1 and 2 worker threads, with and without the
// image cache, on 640x480 PNGs generated into a temporary directory.
// usage: bench_loader [images=48] [pairs=192] [batch=32]
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "data/pair_loader.h"

namespace {

using rpr::Frame;

// A room-like picture: smooth shading, a few textured rectangles and sensor noise, so that PNG
// compression and decoding cost about what camera images do.
cv::Mat make_image(int index, std::mt19937& rng) {
  cv::Mat image(480, 640, CV_8UC3);
  for (int y = 0; y < 480; ++y) {
    for (int x = 0; x < 640; ++x) {
      image.at<cv::Vec3b>(y, x) =
          cv::Vec3b(static_cast<uint8_t>(80 + x / 8 + index), static_cast<uint8_t>(60 + y / 6),
                    static_cast<uint8_t>(120 + (x + y) / 12));
    }
  }
  std::uniform_int_distribution<int> coord(0, 600), size(20, 200), colour(0, 255);
  for (int k = 0; k < 12; ++k) {
    const cv::Rect box(coord(rng), coord(rng) * 480 / 640, size(rng), size(rng));
    const cv::Scalar c(colour(rng), colour(rng), colour(rng));
    cv::rectangle(image, box, c, cv::FILLED);
    for (int s = 0; s < box.width; s += 8) {
      cv::line(image, {box.x + s, box.y}, {box.x + s, box.y + box.height}, c * 0.7, 1);
    }
  }
  cv::Mat noise(image.size(), CV_8UC3);
  cv::randn(noise, cv::Scalar(0, 0, 0), cv::Scalar(4, 4, 4));
  cv::add(image, noise, image);
  return image;
}

struct Setup {
  std::string name;
  rpr::ImageTransformOptions transform;
};

// CPU seconds (user + system) of the process so far: unlike wall time, not inflated when other
// processes share the cores.
double cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  auto seconds = [](const timeval& t) { return t.tv_sec + 1e-6 * t.tv_usec; };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

struct EpochTime {
  double wall = 0.0;
  double cpu = 0.0;
  size_t images = 0;
};

EpochTime run_epoch(rpr::PairLoader& loader, uint64_t epoch) {
  const auto start = std::chrono::steady_clock::now();
  const double cpu_start = cpu_seconds();
  loader.start_epoch(epoch);
  EpochTime t;
  while (std::optional<rpr::Batch> batch = loader.next()) t.images += 2 * batch->size();
  t.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  t.cpu = cpu_seconds() - cpu_start;
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  const int n_images = argc > 1 ? std::atoi(argv[1]) : 48;
  const int n_pairs = argc > 2 ? std::atoi(argv[2]) : 192;
  const int batch_size = argc > 3 ? std::atoi(argv[3]) : 32;
  std::string dir = (std::filesystem::temp_directory_path() / "rpr_bench_loader_XXXXXX").string();
  if (!::mkdtemp(dir.data())) {
    std::perror("mkdtemp");
    return 1;
  }
  std::mt19937 rng(7);
  std::vector<Frame> frames;
  double png_bytes = 0;
  for (int i = 0; i < n_images; ++i) {
    Frame f;
    char name[64];
    std::snprintf(name, sizeof(name), "seq-01/frame-%06d", i);
    f.name = name;
    f.image_path = dir + "/" + std::string(name + 7) + ".color.png";
    cv::imwrite(f.image_path, make_image(i, rng));
    png_bytes += static_cast<double>(std::filesystem::file_size(f.image_path));
    frames.push_back(f);
  }
  rpr::PairSet set;
  set.info.anchor_split = set.info.query_split = "train";
  for (const Frame& f : frames) set.info.anchor_names.push_back(f.name);
  set.info.query_names = set.info.anchor_names;
  std::uniform_int_distribution<int> pick(0, n_images - 1);
  for (int k = 0; k < n_pairs; ++k) {
    rpr::PairRecord r;
    r.anchor = pick(rng);
    r.query = (r.anchor + 1 + pick(rng) % (n_images - 1)) % n_images;
    r.score = 0.5f;
    set.pairs.push_back(r);
  }

  // Decoding alone, for scale.
  const auto decode_start = std::chrono::steady_clock::now();
  for (const Frame& f : frames) rpr::read_image_rgb(f.image_path);
  const double decode_ms =
      1000.0 *
      std::chrono::duration<double>(std::chrono::steady_clock::now() - decode_start).count() /
      n_images;

  const Setup large{"224x224 (shorter side 256, random crop, jitter)",
                    rpr::ImageTransformOptions::train()};
  Setup small{"128x96 (exact 128x96, scale 0.9-1, jitter)", rpr::ImageTransformOptions::train()};
  small.transform.resize_mode = rpr::ResizeMode::kExact;
  small.transform.width = 128;
  small.transform.height = 96;

  std::printf(
      "%d PNGs of 640x480 (%.0f KB each, decode %.1f ms each), %d pairs, batch %d, "
      "%u hardware threads\n\n",
      n_images, png_bytes / n_images / 1024.0, decode_ms, n_pairs, batch_size,
      std::thread::hardware_concurrency());
  std::printf(
      "images/s: images delivered per wall-clock second; CPU ms/image: process CPU time "
      "per image (not inflated by other load on the machine).\n\n");
  std::printf(
      "| resolution | workers | cache | images/s, epoch 1 | CPU ms/image, epoch 1 | "
      "images/s, epoch 2 | CPU ms/image, epoch 2 |\n");
  std::printf("|---|---:|---|---:|---:|---:|---:|\n");
  for (const Setup& setup : {large, small}) {
    for (bool cache : {false, true}) {
      for (int workers : {1, 2}) {
        rpr::PairDatasetOptions dataset_options;
        dataset_options.cache = cache;
        auto dataset = std::make_shared<rpr::PairDataset>(set, frames, frames, setup.transform,
                                                          dataset_options, "bench");
        rpr::LoaderOptions options;
        options.batch_size = batch_size;
        options.workers = workers;
        options.prefetch = 4;
        rpr::PairLoader loader(dataset, options);
        const EpochTime first = run_epoch(loader, 0);
        const EpochTime second = run_epoch(loader, 1);
        std::printf("| %s | %d | %s | %.0f | %.2f | %.0f | %.2f |\n", setup.name.c_str(), workers,
                    cache ? "on" : "off", first.images / first.wall,
                    1000.0 * first.cpu / first.images, second.images / second.wall,
                    1000.0 * second.cpu / second.images);
      }
    }
  }
  std::filesystem::remove_all(dir);
  return 0;
}
