// Writing a synthetic scene to disk in the 7-Scenes or Cambridge layout. Frames are rendered and
// written in parallel into "<out>.incomplete", which is renamed onto <out> once complete.
#include <fcntl.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "data/dataset.h"
#include "synth/synth.h"
#include "synth/synth_internal.h"
#include "util/error.h"
#include "util/files.h"
#include "util/parallel.h"

namespace rpr {

namespace {

namespace fs = std::filesystem;

// PNG settings are fixed: the same pixels always give the same bytes.
constexpr int kPngCompression = 1;
constexpr const char* kMarkerName = "synth.yaml";
constexpr const char* kIncompleteMarker = ".rpr_synth_incomplete";
constexpr int kPreviewFrames = 16;

bool is_empty_directory(const std::string& path) {
  std::error_code ec;
  return fs::is_empty(path, ec) && !ec;
}

// Atomic, so a frame is complete or absent even inside the staging directory; a failed write
// (a full disk) throws InputError naming the file and the system's reason.
void write_bytes(const std::string& path, const std::vector<uchar>& bytes) {
  write_bytes_atomic(path, bytes.data(), bytes.size());
}

void write_text(const std::string& path, const std::string& text) {
  write_bytes(path, std::vector<uchar>(text.begin(), text.end()));
}

// Colour images (sensor noise leaves few repeated strings) use Huffman coding only: faster and
// smaller than the default strategy; depth maps compress better with the default.
std::vector<uchar> encode_png(const cv::Mat& image, const std::string& what) {
  std::vector<uchar> bytes;
  const int strategy = image.channels() == 3 ? cv::IMWRITE_PNG_STRATEGY_HUFFMAN_ONLY
                                             : cv::IMWRITE_PNG_STRATEGY_DEFAULT;
  const std::vector<int> params = {cv::IMWRITE_PNG_COMPRESSION, kPngCompression,
                                   cv::IMWRITE_PNG_STRATEGY, strategy};
  if (!cv::imencode(".png", image, bytes, params))
    throw InputError(str_cat(what, ": PNG encoding failed"));
  return bytes;
}

cv::Mat to_bgr(const SynthRender& render) {
  cv::Mat image(render.height, render.width, CV_8UC3);
  for (int r = 0; r < render.height; ++r) {
    uchar* row = image.ptr<uchar>(r);
    const uint8_t* rgb = &render.rgb[3 * static_cast<size_t>(r) * render.width];
    for (int c = 0; c < render.width; ++c) {
      row[3 * c + 0] = rgb[3 * c + 2];
      row[3 * c + 1] = rgb[3 * c + 1];
      row[3 * c + 2] = rgb[3 * c + 0];
    }
  }
  return image;
}

std::string sequence_dir(SynthFormat format, int number) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), format == SynthFormat::kCambridge ? "seq%d" : "seq-%02d",
                number);
  return buffer;
}

std::string frame_stem(SynthFormat format, int index) {
  char buffer[32];
  if (format == SynthFormat::kCambridge) {
    std::snprintf(buffer, sizeof(buffer), "frame%05d", index + 1);  // Cambridge counts from 1
  } else {
    std::snprintf(buffer, sizeof(buffer), "frame-%06d", index);
  }
  return buffer;
}

// The file index of frame `position` of a sequence.
int frame_number(const SynthSequence& sequence, size_t position) {
  const int number = sequence.frames[position].number;
  return number >= 0 ? number : static_cast<int>(position);
}

// exact: 17 significant digits (the value read back is the double written), else 10.
std::string pose_text(const Rigid3& world_from_cam, bool exact) {
  const Eigen::Matrix4d m = world_from_cam.matrix();
  std::string text;
  char buffer[40];
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      std::snprintf(buffer, sizeof(buffer), exact ? "%.17g\t" : "%.9e\t", m(r, c));
      text += buffer;
    }
    text += "\n";
  }
  return text;
}

std::string cambridge_list(const std::vector<SynthSequence>& sequences, bool test, uint64_t seed,
                           bool exact) {
  std::string text =
      str_cat("Synthetic scene (rpr synth, seed ", seed, ")\n",
              "ImageFile, Camera Position [X Y Z], Camera Orientation [W P Q R]\n\n");
  char buffer[512];
  const char* row = exact ? "%s/%s.png %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n"
                          : "%s/%s.png %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n";
  for (const SynthSequence& sequence : sequences) {
    if (sequence.test != test) continue;
    for (size_t f = 0; f < sequence.frames.size(); ++f) {
      const Rigid3& pose = sequence.frames[f].world_from_cam;
      const Eigen::Vector4d q = pose.inverse().quaternion_wxyz();  // world-to-camera rotation
      const Eigen::Vector3d& c = pose.translation;                 // camera centre
      std::snprintf(buffer, sizeof(buffer), row,
                    sequence_dir(SynthFormat::kCambridge, sequence.number).c_str(),
                    frame_stem(SynthFormat::kCambridge, frame_number(sequence, f)).c_str(), c.x(),
                    c.y(), c.z(), q[0], q[1], q[2], q[3]);
      text += buffer;
    }
  }
  return text;
}

std::string split_list(const std::vector<SynthSequence>& sequences, bool test) {
  std::string text;
  for (const SynthSequence& sequence : sequences) {
    if (sequence.test == test) text += str_cat("sequence", sequence.number, "\n");
  }
  return text;
}

// Writes frame `index` of `sequence` (its pose as written: the sequence's world_from_cam).
void write_frame(const SynthScene& scene, const SynthSequence& sequence, int index,
                 const SynthRender& render, const std::string& root, bool exact) {
  const SynthFormat format = scene.options.format;
  const std::string base = join_path(join_path(root, sequence_dir(format, sequence.number)),
                                     frame_stem(format, frame_number(sequence, index)));
  if (format == SynthFormat::kCambridge) {
    write_bytes(base + ".png", encode_png(to_bgr(render), base + ".png"));
    return;
  }
  write_bytes(base + ".color.png", encode_png(to_bgr(render), base + ".color.png"));
  const cv::Mat depth(render.height, render.width, CV_16UC1,
                      const_cast<uint16_t*>(render.depth.data()));
  write_bytes(base + ".depth.png", encode_png(depth, base + ".depth.png"));
  write_text(base + ".pose.txt", pose_text(sequence.frames[index].world_from_cam, exact));
}

// Moves the finished staging directory onto out (replacing an old scene when allowed). An old
// scene is swapped with the new one in one step (renameat2 RENAME_EXCHANGE), so <out> holds a
// complete scene at every moment, and the old one, now in the staging directory, is removed;
// where the filesystem cannot exchange, it is moved aside first.
void commit(const std::string& staging, const std::string& out) {
  std::error_code ec;
  std::string replaced;
  if (fs::exists(out) && !is_empty_directory(out) &&
      ::renameat2(AT_FDCWD, staging.c_str(), AT_FDCWD, out.c_str(), RENAME_EXCHANGE) == 0) {
    fs::remove_all(staging, ec);
    return;
  }
  if (fs::exists(out)) {
    if (is_empty_directory(out)) {
      fs::remove(out, ec);
    } else {
      replaced = out + ".replaced";
      if (fs::exists(join_path(replaced, kMarkerName)))
        fs::remove_all(replaced, ec);  // an old leftover
      fs::rename(out, replaced, ec);
      if (ec)
        throw InputError(str_cat(out, ": cannot move the old scene aside (", ec.message(), ")"));
    }
  }
  fs::rename(staging, out, ec);
  if (ec) {
    std::error_code ignored;
    if (!replaced.empty()) fs::rename(replaced, out, ignored);  // put the old scene back
    throw InputError(str_cat(out, ": cannot move the finished scene into place from ", staging,
                             " (", ec.message(), ")"));
  }
  if (!replaced.empty()) fs::remove_all(replaced, ec);
}

}  // namespace

void check_synth_output_dir(const SynthOutputOptions& output) {
  if (output.out_dir.empty()) throw InputError("synth: no output directory given (--out DIR)");
  const std::string out = normalise_path(output.out_dir);
  const std::string name = fs::path(out).filename().string();
  if (name.empty() || name == "." || name == "..") {
    throw InputError(str_cat(output.out_dir, ": give the scene its own directory (--out DIR)"));
  }
  if (!fs::exists(out)) return;
  if (!fs::is_directory(out)) throw InputError(str_cat(out, ": exists and is not a directory"));
  if (is_empty_directory(out)) return;
  if (!output.force) {
    throw InputError(
        str_cat(out, ": directory exists and is not empty; use --force to replace it"));
  }
  if (!fs::exists(join_path(out, kMarkerName))) {
    throw InputError(str_cat(out, ": not replaced even with --force: it is not empty and has no ",
                             kMarkerName, ", so it was not written by rpr synth"));
  }
}

std::vector<std::pair<int, int>> synth_preview_samples(const std::vector<SynthSequence>& sequences,
                                                       int count) {
  std::vector<std::pair<int, int>> all;
  for (size_t s = 0; s < sequences.size(); ++s) {
    for (size_t f = 0; f < sequences[s].frames.size(); ++f)
      all.emplace_back(static_cast<int>(s), static_cast<int>(f));
  }
  std::vector<std::pair<int, int>> samples;
  const size_t n = std::min(all.size(), static_cast<size_t>(std::max(count, 0)));
  for (size_t k = 0; k < n; ++k) samples.push_back(all[(2 * k + 1) * all.size() / (2 * n)]);
  return samples;
}

namespace synth {

namespace {

// Removes <out>.incomplete left by an interrupted run: a partial scene (its marker) or, killed
// after the exchange in commit(), the replaced old scene (its synth.yaml); anything else there
// is an InputError.
void clear_staging(const std::string& staging) {
  if (!fs::exists(staging)) return;
  if (!fs::exists(join_path(staging, kIncompleteMarker)) &&
      !fs::exists(join_path(staging, kMarkerName))) {
    throw InputError(str_cat(
        staging, ": exists and was not left by rpr synth; remove it or choose another --out"));
  }
  std::error_code ec;
  fs::remove_all(staging, ec);
}

// Renders every frame (or, preview_only, the preview samples only), writes the frames into
// `staging` and returns the thumbnails of the preview samples; *frames_written counts the
// frames written.
std::vector<SynthThumbnail> render_frames(const SceneFiles& files, const SynthOutputOptions& output,
                                          const std::string& staging,
                                          const std::function<void()>& on_frame,
                                          int* frames_written) {
  const SynthOptions& options = files.scene.options;
  const std::vector<SynthSequence>& sequences = files.rendered;
  const std::vector<std::pair<int, int>> samples = synth_preview_samples(sequences, kPreviewFrames);
  std::vector<SynthThumbnail> thumbnails(samples.size());
  std::vector<std::pair<int, int>> jobs;
  if (output.preview_only) {
    jobs = samples;
  } else {
    for (const SynthSequence& sequence : sequences)
      ensure_directory(join_path(staging, sequence_dir(options.format, sequence.number)));
    for (size_t s = 0; s < sequences.size(); ++s) {
      for (size_t f = 0; f < sequences[s].frames.size(); ++f)
        jobs.emplace_back(static_cast<int>(s), static_cast<int>(f));
    }
  }
  parallel_for(jobs.size(), options.threads, 1, [&](size_t begin, size_t end, int) {
    for (size_t j = begin; j < end; ++j) {
      const auto [s, f] = jobs[j];
      const SynthSequence& sequence = sequences[s];
      const uint64_t noise_seed =
          static_cast<uint64_t>(sequence.number) * 1000003ull + static_cast<uint64_t>(f);
      SynthRender render = render_synth_frame(files.scene, sequence.frames[f].world_from_cam,
                                              sequence.frames[f].gain, noise_seed);
      if (!output.preview_only) {
        write_frame(files.scene, files.written[s], f, render, staging, files.exact_poses);
        if (on_frame) on_frame();
      }
      const auto slot = std::find(samples.begin(), samples.end(), jobs[j]);
      if (slot != samples.end()) {
        thumbnails[slot - samples.begin()] = {sequence.number, f, std::move(render)};
      }
    }
  });
  *frames_written = output.preview_only ? 0 : static_cast<int>(jobs.size());
  return thumbnails;
}

// intrinsics.txt and the split files of the layout.
void write_split_files(const SceneFiles& files, const std::string& staging) {
  const SynthOptions& options = files.scene.options;
  const Camera camera = options.camera();
  char line[160];
  std::snprintf(line, sizeof(line), "%.10g %.10g %.10g %.10g %d %d\n", camera.fx, camera.fy,
                camera.cx, camera.cy, camera.width, camera.height);
  write_text(join_path(staging, kIntrinsicsFileName),
             std::string("# fx fy cx cy width height (written by rpr synth)\n") + line);
  if (options.format == SynthFormat::kCambridge) {
    write_text(join_path(staging, "dataset_train.txt"),
               cambridge_list(files.written, false, options.seed, files.exact_poses));
    write_text(join_path(staging, "dataset_test.txt"),
               cambridge_list(files.written, true, options.seed, files.exact_poses));
  } else {
    write_text(join_path(staging, "TrainSplit.txt"), split_list(files.written, false));
    write_text(join_path(staging, "TestSplit.txt"), split_list(files.written, true));
  }
}

}  // namespace

SynthSummary write_scene_files(const SceneFiles& files, const SynthOutputOptions& output,
                               const std::function<void()>& on_frame, double scene_seconds) {
  using Clock = std::chrono::steady_clock;
  const SynthOptions& options = files.scene.options;
  check_synth_output_dir(output);
  const std::string out = normalise_path(output.out_dir);
  const std::string staging = out + ".incomplete";
  clear_staging(staging);
  SynthSummary summary;
  summary.out_dir = out;
  summary.scene_seconds = scene_seconds;
  for (const SynthSequence& sequence : files.written) {
    (sequence.test ? summary.test_frames : summary.train_frames) +=
        static_cast<int>(sequence.frames.size());
  }

  ensure_directory(staging);
  std::error_code ec;
  try {
    write_text(join_path(staging, kIncompleteMarker), "rpr synth is writing this scene\n");
    const auto render_start = Clock::now();
    const std::vector<SynthThumbnail> thumbnails =
        render_frames(files, output, staging, on_frame, &summary.frames_written);
    summary.render_seconds = std::chrono::duration<double>(Clock::now() - render_start).count();
    if (!output.preview_only) write_split_files(files, staging);
    const std::string preview_dir = join_path(staging, "preview");
    ensure_directory(preview_dir);
    write_synth_contact_sheet(join_path(preview_dir, "contact_sheet.png"), thumbnails);
    write_synth_trajectory_plot(join_path(preview_dir, "trajectories.png"), files.scene,
                                files.rendered);
    write_text(join_path(staging, kMarkerName),
               output.config_yaml.empty()
                   ? str_cat("# written by rpr synth\nseed: ", options.seed, "\n")
                   : output.config_yaml);
    fs::remove(join_path(staging, kIncompleteMarker));
    check_synth_output_dir(output);  // still writable (nothing appeared meanwhile)
    commit(staging, out);
  } catch (...) {
    fs::remove_all(staging, ec);
    throw;
  }
  summary.contact_sheet = join_path(join_path(out, "preview"), "contact_sheet.png");
  summary.trajectory_plot = join_path(join_path(out, "preview"), "trajectories.png");
  return summary;
}

}  // namespace synth

SynthSummary write_synth_scene(const SynthOptions& options, const SynthOutputOptions& output,
                               const std::function<void()>& on_frame) {
  using Clock = std::chrono::steady_clock;
  options.check();
  check_synth_output_dir(output);
  const auto start = Clock::now();
  const SynthScene scene = make_synth_scene(options);
  const std::vector<SynthSequence> sequences = make_synth_trajectories(scene);
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return synth::write_scene_files({scene, sequences, sequences, false}, output, on_frame, seconds);
}

}  // namespace rpr
