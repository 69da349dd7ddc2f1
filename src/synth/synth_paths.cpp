// Synthetic rooms around given camera paths: reading the source, the room frame, the scene with
// furniture clear of the cameras, and writing it with the source's names and poses.
#include "synth/synth_paths.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>

#include "data/dataset.h"
#include "synth/synth_internal.h"
#include "util/error.h"
#include "util/files.h"

namespace rpr {

namespace {

namespace fs = std::filesystem;

constexpr double kFrameMargin = 0.15;  // m: as the generator's own paths (SynthScene::is_free)

// The dataset a source path names (see synth_paths.h).
DatasetOptions source_dataset(const SynthPathsOptions& options) {
  const std::string& path = options.path;
  DatasetOptions dataset;
  if (is_directory(path)) {
    dataset.root = path;
    if (is_file(join_path(path, "TrainSplit.txt"))) {
      dataset.format = DatasetFormat::kSevenScenes;
    } else if (is_file(join_path(path, "dataset_train.txt"))) {
      dataset.format = DatasetFormat::kCambridge;
    } else {
      throw InputError(str_cat(path,
                               ": neither a 7-Scenes scene (no TrainSplit.txt) nor a Cambridge "
                               "scene (no dataset_train.txt)"));
    }
    return dataset;
  }
  if (!is_file(path)) throw InputError(str_cat(path, ": trajectory source not found"));
  const fs::path file(path);
  const std::string name = file.filename().string();
  const std::string parent = file.has_parent_path() ? file.parent_path().string() : ".";
  if (name == "TrainSplit.txt" || name == "TestSplit.txt") {
    dataset.format = DatasetFormat::kSevenScenes;
    dataset.root = parent;
    return dataset;
  }
  if (name == "dataset_train.txt" || name == "dataset_test.txt") {
    dataset.format = DatasetFormat::kCambridge;
    dataset.root = parent;
    return dataset;
  }
  // A pose list (or an rpr absolute pose file: the same columns) of the train split.
  std::string test = options.test_path;
  if (test.empty()) {
    const size_t at = name.rfind("train");
    std::string sibling = name;
    if (at != std::string::npos) sibling.replace(at, 5, "test");
    test = (fs::path(parent) / sibling).string();
    if (at == std::string::npos || !is_file(test)) {
      throw InputError(str_cat(path,
                               ": a pose list of the train split; give the test split's list "
                               "with --trajectory-test (none found beside it as ",
                               at == std::string::npos ? "<name with train -> test>" : test, ")"));
    }
  }
  if (!is_file(test)) throw InputError(str_cat(test, ": test split pose list not found"));
  dataset.format = DatasetFormat::kPoseList;
  dataset.root = parent;
  dataset.train_file = name;
  dataset.test_file = fs::absolute(test).lexically_relative(fs::absolute(parent)).string();
  return dataset;
}

// The sequence number and file index of a frame name in the layout of `format`, when the
// layout writes exactly that name: 7scenes "seq-XX/frame-XXXXXX" (anything after a '.'
// following it is an extension), cambridge "seqN/frameXXXXX.png" (files count from 1, so the
// index is XXXXX - 1).
bool parse_frame_name(SynthFormat format, const std::string& name, int* sequence, int* index) {
  int s = -1;
  int f = -1;
  char formatted[64];
  if (format == SynthFormat::kCambridge) {
    if (std::sscanf(name.c_str(), "seq%d/frame%d", &s, &f) != 2 || s < 0 || f < 1) return false;
    std::snprintf(formatted, sizeof(formatted), "seq%d/frame%05d.png", s, f);
    if (name != formatted) return false;
    *sequence = s;
    *index = f - 1;
    return true;
  }
  if (std::sscanf(name.c_str(), "seq-%d/frame-%d", &s, &f) != 2 || s < 0 || f < 0) return false;
  std::snprintf(formatted, sizeof(formatted), "seq-%02d/frame-%06d", s, f);
  const size_t n = std::strlen(formatted);
  if (name.compare(0, n, formatted) != 0 || (name.size() > n && name[n] != '.')) return false;
  *sequence = s;
  *index = f;
  return true;
}

std::string expected_names(SynthFormat format) {
  return format == SynthFormat::kCambridge
             ? "names like seqN/frameXXXXX.png (the Cambridge layout, synth.format cambridge)"
             : "names like seq-XX/frame-XXXXXX (the 7-Scenes layout, synth.format 7scenes)";
}

// Adds the frames of one split to `by_number` (sequence number -> sequence).
void add_split(const SplitFrames& split, bool test, SynthFormat format, int step,
               std::map<int, SynthSequence>* by_number) {
  for (const Frame& frame : split.frames) {
    int number = 0;
    int index = 0;
    if (!parse_frame_name(format, frame.name, &number, &index)) {
      throw InputError(str_cat(split.source, ": frame '", frame.name, "' is not named as ",
                               to_string(format), " names its frames (expected ",
                               expected_names(format), ")"));
    }
    if (index % step != 0) continue;
    auto [it, added] = by_number->try_emplace(number);
    SynthSequence& sequence = it->second;
    if (added) {
      sequence.number = number;
      sequence.test = test;
    } else if (sequence.test != test) {
      throw InputError(str_cat(split.source, ": sequence ", number, " (frame '", frame.name,
                               "') is in both the train and the test split; the ",
                               to_string(format), " layout splits by sequence"));
    }
    for (const SynthFrame& other : sequence.frames) {
      if (other.number == index) {
        throw InputError(str_cat(split.source, ": frame '", frame.name,
                                 "' names the same file as another frame of sequence ", number));
      }
    }
    SynthFrame synth_frame;
    synth_frame.world_from_cam = frame.world_from_cam;
    synth_frame.number = index;
    sequence.frames.push_back(synth_frame);
  }
}

int count_frames(const std::vector<SynthSequence>& sequences, bool test) {
  int count = 0;
  for (const SynthSequence& sequence : sequences) {
    if (sequence.test == test) count += static_cast<int>(sequence.frames.size());
  }
  return count;
}

// The rotation room_from_source: z along the cameras' mean up (minus the mean camera y axis),
// x along the principal horizontal direction of the camera centres (sign: its largest
// component positive), y = z x x.
Eigen::Matrix3d room_rotation(const std::vector<SynthSequence>& sequences) {
  Eigen::Vector3d up = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double count = 0;
  for (const SynthSequence& sequence : sequences) {
    for (const SynthFrame& frame : sequence.frames) {
      up -= frame.world_from_cam.rotation_matrix().col(1);
      mean += frame.world_from_cam.translation;
      count += 1;
    }
  }
  // Cameras rolled every way (no mean up): the source's own z axis.
  up = up.norm() > 1e-3 * count ? up.normalized() : Eigen::Vector3d::UnitZ();
  mean /= count;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  const Eigen::Matrix3d horizontal = Eigen::Matrix3d::Identity() - up * up.transpose();
  for (const SynthSequence& sequence : sequences) {
    for (const SynthFrame& frame : sequence.frames) {
      const Eigen::Vector3d d = horizontal * (frame.world_from_cam.translation - mean);
      scatter += d * d.transpose();
    }
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(scatter);
  Eigen::Vector3d x = horizontal * solver.eigenvectors().col(2);  // the largest eigenvalue
  if (x.norm() < 1e-6) {  // all centres on one vertical line: any horizontal direction
    x = up.unitOrthogonal();
  }
  x.normalize();
  Eigen::Index largest = 0;
  x.cwiseAbs().maxCoeff(&largest);
  if (x[largest] < 0) x = -x;
  const Eigen::Vector3d y = up.cross(x);
  Eigen::Matrix3d rotation;
  rotation.row(0) = x.transpose();
  rotation.row(1) = y.transpose();
  rotation.row(2) = up.transpose();
  return rotation;
}

// Removes every object within kFrameMargin of a camera centre (room frame): furniture keeps
// its clearance by footprint already, this catches parts reaching beyond a footprint (foliage).
void remove_objects_at(const std::vector<Eigen::Vector3d>& cameras, SynthScene* scene) {
  auto holds_camera = [&](SynthScene& probe) {
    probe.room = scene->room;
    for (const Eigen::Vector3d& camera : cameras) {
      if (!probe.is_free(camera, kFrameMargin)) return true;
    }
    return false;
  };
  auto& boxes = scene->boxes;
  boxes.erase(std::remove_if(boxes.begin(), boxes.end(),
                             [&](const SynthBox& box) {
                               SynthScene probe;
                               probe.boxes.push_back(box);
                               return holds_camera(probe);
                             }),
              boxes.end());
  auto& cylinders = scene->cylinders;
  cylinders.erase(std::remove_if(cylinders.begin(), cylinders.end(),
                                 [&](const SynthCylinder& cylinder) {
                                   SynthScene probe;
                                   probe.cylinders.push_back(cylinder);
                                   return holds_camera(probe);
                                 }),
                  cylinders.end());
  auto& spheres = scene->spheres;
  spheres.erase(std::remove_if(spheres.begin(), spheres.end(),
                               [&](const SynthSphere& sphere) {
                                 SynthScene probe;
                                 probe.spheres.push_back(sphere);
                                 return holds_camera(probe);
                               }),
                spheres.end());
}

// The sequences with every pose mapped into the room.
std::vector<SynthSequence> in_room(const std::vector<SynthSequence>& sequences,
                                   const Rigid3& room_from_source) {
  std::vector<SynthSequence> mapped = sequences;
  for (SynthSequence& sequence : mapped) {
    for (SynthFrame& frame : sequence.frames)
      frame.world_from_cam = room_from_source * frame.world_from_cam;
  }
  return mapped;
}

}  // namespace

void SynthPathsOptions::check() const {
  if (path.empty()) throw ConfigError("--trajectory: no pose source given");
  if (step < 1) throw ConfigError(str_cat("--trajectory-step must be >= 1 (got ", step, ")"));
}

int SynthPaths::train_frames() const { return count_frames(sequences, false); }
int SynthPaths::test_frames() const { return count_frames(sequences, true); }

SynthPaths read_synth_paths(const SynthPathsOptions& options, SynthFormat format) {
  options.check();
  const DatasetOptions dataset = source_dataset(options);
  const SplitFrames train = read_split(dataset, "train");
  const SplitFrames test = read_split(dataset, "test");
  SynthPaths paths;
  paths.train_source = train.source;
  paths.test_source = test.source;
  paths.warnings = train.warnings;
  paths.warnings.insert(paths.warnings.end(), test.warnings.begin(), test.warnings.end());
  std::map<int, SynthSequence> by_number;
  add_split(train, false, format, options.step, &by_number);
  add_split(test, true, format, options.step, &by_number);
  for (auto& [number, sequence] : by_number) {
    std::sort(sequence.frames.begin(), sequence.frames.end(),
              [](const SynthFrame& a, const SynthFrame& b) { return a.number < b.number; });
    paths.sequences.push_back(std::move(sequence));
  }
  for (const SplitFrames* split : {&train, &test}) {
    if (count_frames(paths.sequences, split == &test) == 0) {
      throw InputError(str_cat(split->source, ": no frame of the ", split->split,
                               " split left with --trajectory-step ", options.step,
                               " (frames whose index is a multiple of it are kept)"));
    }
  }
  return paths;
}

SynthSceneAround make_synth_scene_around(const SynthOptions& options,
                                         const std::vector<SynthSequence>& sequences) {
  options.check();
  if (sequences.empty()) throw InputError("synth: no camera poses to build a room around");
  const Eigen::Matrix3d rotation = room_rotation(sequences);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const SynthSequence& sequence : sequences) {
    for (const SynthFrame& frame : sequence.frames) {
      const Eigen::Vector3d p = rotation * frame.world_from_cam.translation;
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  const Eigen::Vector3d mid = 0.5 * (lo + hi);
  const double floor_gap = options.min_camera_height;  // the lowest centre above the floor
  synth::RoomConstraints constraints;
  constraints.min_size = Eigen::Vector3d(hi.x() - lo.x() + 2 * kSynthPathMargin,
                                         hi.y() - lo.y() + 2 * kSynthPathMargin,
                                         hi.z() - lo.z() + floor_gap + kSynthPathHeadroom)
                             .cast<float>();
  for (const SynthSequence& sequence : sequences) {
    for (const SynthFrame& frame : sequence.frames) {
      const Eigen::Vector3d p = rotation * frame.world_from_cam.translation;
      constraints.cameras.emplace_back(static_cast<float>(p.x() - mid.x()),
                                       static_cast<float>(p.y() - mid.y()),
                                       static_cast<float>(p.z() - lo.z() + floor_gap));
    }
  }
  SynthSceneAround around;
  around.scene.options = options;
  synth::build_room(&around.scene, &constraints);
  const Eigen::Vector3d size = around.scene.room.size.cast<double>();
  const Eigen::Vector3d offset(0.5 * size.x() - mid.x(), 0.5 * size.y() - mid.y(),
                               floor_gap - lo.z());
  around.room_from_source = Rigid3(Eigen::Quaterniond(rotation).normalized(), offset);
  std::vector<Eigen::Vector3d> cameras;
  for (const SynthSequence& sequence : sequences) {
    for (const SynthFrame& frame : sequence.frames)
      cameras.push_back(around.room_from_source * frame.world_from_cam.translation);
  }
  remove_objects_at(cameras, &around.scene);
  for (size_t k = 0; k < cameras.size(); ++k) {
    if (!around.scene.is_free(cameras[k], kFrameMargin)) {  // the room itself: cannot happen
      throw InputError(str_cat("synth: camera centre ", k, " is not in free space in a room of ",
                               size.x(), " x ", size.y(), " x ", size.z(), " m"));
    }
  }
  if (options.shadows) synth::build_shadow_maps(&around.scene, options.threads);
  return around;
}

SynthSummary write_synth_scene_along(const SynthOptions& options, const SynthPaths& paths,
                                     const SynthOutputOptions& output,
                                     const std::function<void()>& on_frame) {
  using Clock = std::chrono::steady_clock;
  options.check();
  check_synth_output_dir(output);
  const auto start = Clock::now();
  const SynthSceneAround around = make_synth_scene_around(options, paths.sequences);
  const std::vector<SynthSequence> rendered = in_room(paths.sequences, around.room_from_source);
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return synth::write_scene_files({around.scene, rendered, paths.sequences, true}, output, on_frame,
                                  seconds);
}

}  // namespace rpr
