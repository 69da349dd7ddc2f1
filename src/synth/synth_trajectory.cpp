// Camera paths of the synthetic scenes. A sequence is a chain of segments (walks between points
// of interest, orbits around free-standing furniture, pure rotations on the spot, close-ups of
// posters and objects) given as control points of camera centre, viewing direction (towards a
// look-at target, turning at most 40 degrees between control points), roll, shake weight and
// exposure gain, every keyframe_interval frames. Frames follow a uniform cubic
// B-spline through them (C2-smooth; four equal centre control points give a pure rotation) plus
// a smooth hand-held shake made of random sinusoids.
#include <algorithm>
#include <array>
#include <cmath>

#include "geometry/vector_angle.h"
#include "synth/synth_internal.h"
#include "util/constants.h"
#include "util/error.h"

namespace rpr {

namespace synth {

namespace {

using Eigen::Vector3d;

constexpr uint64_t kSequenceStream = 1000;
constexpr double kControlMargin = 0.35;  // m: control points keep this from every surface
constexpr double kFrameMargin = 0.15;    // m: every frame's centre keeps this (SynthScene::is_free)
constexpr double kDegree = kRadiansPerDegree;
constexpr int kAttempts = 60;
constexpr double kMaxTurn = 40.0 * kDegree;       // largest change of view between control points
constexpr double kMaxElevation = 45.0 * kDegree;  // steepest view up or down at a control point

// The unit vector with its elevation clamped to +-kMaxElevation (steep views would make small
// changes of heading spin the camera about its own axis).
Vector3d limit_elevation(const Vector3d& view) {
  const double elevation = std::asin(std::clamp(view.z(), -1.0, 1.0));
  if (std::abs(elevation) <= kMaxElevation) return view;
  Eigen::Vector2d horizontal = view.head<2>();
  if (horizontal.norm() < 1e-9) horizontal = Eigen::Vector2d(1, 0);
  horizontal.normalize();
  const double e = std::copysign(kMaxElevation, elevation);
  return Vector3d(horizontal.x() * std::cos(e), horizontal.y() * std::cos(e), std::sin(e));
}

// Turns unit vector `from` towards `to` by at most max_angle.
Vector3d turn_towards(const Vector3d& from, const Vector3d& to, double max_angle) {
  const double angle = vector_angle(from, to);
  if (angle <= max_angle) return to;
  Vector3d axis = from.cross(to);
  if (axis.norm() < 1e-9)
    axis = from.cross(Vector3d::UnitZ());  // opposite: turn about the vertical
  return Eigen::AngleAxisd(max_angle, axis.normalized()) * from;
}

struct ControlPoint {
  Vector3d centre;
  Vector3d view;       // unit viewing direction (towards the look-at target)
  double roll = 0.0;   // radians about the optical axis
  double shake = 1.0;  // weight of the hand-held shake
  double gain = 1.0;   // exposure gain
};

enum class Segment { kWalk, kOrbit, kPan, kCloseUp };

class PathBuilder {
 public:
  PathBuilder(const SynthScene& scene, Rng* rng)
      : scene_(scene), options_(scene.options), rng_(*rng) {
    step_ = options_.speed * options_.keyframe_interval;
    max_height_ = std::min(options_.max_camera_height, scene.room.size.z() - 0.3);
  }

  // Control points for a sequence of `count` spline control points.
  bool build(size_t count, std::vector<ControlPoint>* points) {
    points_.clear();
    Vector3d start;
    if (!random_free_position(&start)) return false;
    target_ = random_target(start, nullptr);
    push(start, target_, 1.0);
    std::array<Segment, 4> order = {Segment::kWalk, Segment::kOrbit, Segment::kPan,
                                    Segment::kCloseUp};
    for (size_t i = order.size() - 1; i > 0; --i) {
      std::swap(order[i], order[static_cast<size_t>(rng_.integer(0, static_cast<int>(i)))]);
    }
    int segments = 0;
    int stalls = 0;
    while (points_.size() < count) {
      Segment kind;
      if (segments < 4) {
        kind = order[segments];
      } else {
        const double p = rng_.uniform();
        kind = p < 0.35   ? Segment::kWalk
               : p < 0.6  ? Segment::kOrbit
               : p < 0.75 ? Segment::kPan
                          : Segment::kCloseUp;
      }
      ++segments;
      const size_t before = points_.size();
      switch (kind) {
        case Segment::kWalk:
          walk(rng_.integer(3, 7));
          break;
        case Segment::kOrbit:
          orbit(rng_.integer(5, 10));
          break;
        case Segment::kPan:
          pan(rng_.integer(5, 8));
          break;
        case Segment::kCloseUp:
          close_up();
          break;
      }
      if (points_.size() == before && ++stalls > 40) return false;
    }
    points_.resize(count);
    *points = points_;
    return true;
  }

 private:
  const Vector3d& here() const { return points_.back().centre; }
  bool free(const Vector3d& p) const { return scene_.is_free(p, kControlMargin); }
  bool segment_free(const Vector3d& a, const Vector3d& b) const {
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.05)));
    for (int i = 1; i <= steps; ++i) {
      if (!free(a + (b - a) * (static_cast<double>(i) / steps))) return false;
    }
    return true;
  }
  double random_height() {
    return rng_.uniform(std::max(options_.min_camera_height, 1.1), std::max(1.1, max_height_));
  }
  double clamp_height(double z) const {
    return std::clamp(z, options_.min_camera_height, max_height_);
  }

  bool random_free_position(Vector3d* out) {
    const Eigen::Vector3d size = scene_.room.size.cast<double>();
    for (int attempt = 0; attempt < 500; ++attempt) {
      const Vector3d p(rng_.uniform(0.5, size.x() - 0.5), rng_.uniform(0.5, size.y() - 0.5),
                       random_height());
      if (free(p)) {
        *out = p;
        return true;
      }
    }
    return false;
  }

  // A point of interest at a comfortable distance from p (when predicate allows), else the room
  // centre at eye height.
  template <typename Predicate>
  const SynthPointOfInterest* random_poi(const Vector3d& p, double min_distance,
                                         double max_distance, Predicate&& predicate) {
    std::vector<const SynthPointOfInterest*> candidates;
    for (const SynthPointOfInterest& poi : scene_.points_of_interest) {
      const double d = (poi.position - p).norm();
      if (d >= min_distance && d <= max_distance && predicate(poi)) candidates.push_back(&poi);
    }
    if (candidates.empty()) return nullptr;
    return candidates[static_cast<size_t>(
        rng_.integer(0, static_cast<int>(candidates.size()) - 1))];
  }
  Vector3d random_target(const Vector3d& p, const Vector3d* heading) {
    // In front, and not steeply below or above (looking down on a point nearly under the camera
    // would spin the view as the camera passes it).
    const SynthPointOfInterest* poi = random_poi(p, 1.0, 8.0, [&](const SynthPointOfInterest& q) {
      const Vector3d d = q.position - p;
      return std::abs(d.z()) < 0.8 * d.head<2>().norm() &&
             (heading == nullptr || d.dot(*heading) > 0.0);
    });
    if (poi == nullptr)
      poi = random_poi(p, 0.8, 20.0, [](const SynthPointOfInterest&) { return true; });
    const Vector3d jitter(rng_.uniform(-0.15, 0.15), rng_.uniform(-0.15, 0.15),
                          rng_.uniform(-0.1, 0.1));
    if (poi != nullptr) return poi->position + jitter;
    return Vector3d(scene_.room.size.x() * 0.5, scene_.room.size.y() * 0.5, 1.0) + jitter;
  }

  // Adds a control point looking towards `target`, turning at most kMaxTurn from the last one.
  void push(const Vector3d& centre, const Vector3d& target, double shake) {
    ControlPoint point;
    point.centre = centre;
    Vector3d view = target - centre;
    if (view.norm() < 0.3) {
      view = points_.empty() ? Vector3d::UnitX() : points_.back().view;
    } else {
      view.normalize();
      if (!points_.empty() && std::abs(view.z()) > std::sin(kMaxElevation)) {
        // A target steeply below or above: keep the heading and tilt to the limit (following
        // its heading would spin the camera as it passes over the target).
        const Vector3d& previous = points_.back().view;
        view = Vector3d(previous.x(), previous.y(), std::copysign(1.0, view.z()));
      }
      view = limit_elevation(view.normalized());
      // (The great circle of a turn can pass steeper than both ends: limit again.)
      if (!points_.empty())
        view = limit_elevation(turn_towards(points_.back().view, view, kMaxTurn));
    }
    point.view = view;
    point.roll = rng_.normal() * 2.5 * kDegree;
    point.shake = shake;
    point.gain = std::clamp(1.0 + options_.exposure_jitter * rng_.normal(), 0.6, 1.5);
    points_.push_back(point);
  }

  // Straight to `goal` in steps of at most 1.2 step_, turning towards `target` (at most kMaxTurn
  // per control point); false (and nothing added) when the way is blocked.
  bool move_to(const Vector3d& goal, const Vector3d& target) {
    const Vector3d from = here();
    const double distance = (goal - from).norm();
    const int steps = static_cast<int>(std::ceil(distance / (1.2 * step_)));
    if (!segment_free(from, goal)) return false;
    for (int i = 1; i <= steps; ++i)
      push(from + (goal - from) * (static_cast<double>(i) / steps), target, 1.0);
    target_ = target;
    return true;
  }

  void walk(int count) {
    double heading =
        std::atan2(target_.y() - here().y(), target_.x() - here().x()) + rng_.normal() * 0.6;
    for (int k = 0; k < count; ++k) {
      bool moved = false;
      for (int attempt = 0; attempt < 12 && !moved; ++attempt) {
        const double h = heading + rng_.normal() * 35.0 * kDegree;
        const double length = step_ * rng_.uniform(0.7, 1.3);
        Vector3d next = here() + length * Vector3d(std::cos(h), std::sin(h), 0.0);
        next.z() = clamp_height(here().z() + rng_.normal() * 0.08);
        if (free(next) && segment_free(here(), next)) {
          heading = h;
          const Vector3d direction(std::cos(h), std::sin(h), 0.0);
          if (rng_.chance(0.35) || (target_ - next).norm() < 0.9)
            target_ = random_target(next, &direction);
          push(next, target_, 1.0);
          moved = true;
        } else {
          heading += rng_.uniform(0.5 * kPi, 1.5 * kPi);
        }
      }
      if (!moved) return;
    }
  }

  void orbit(int count) {
    const SynthPointOfInterest* poi =
        random_poi(here(), 0.8, 4.0, [](const SynthPointOfInterest& q) { return q.orbitable; });
    if (poi == nullptr) return walk(3);
    const Vector3d centre = poi->position;
    const Eigen::Vector2d offset = (here() - centre).head<2>();
    const double radius = std::clamp(offset.norm(), std::max(1.0, poi->size * 0.8), 2.5);
    const double start = std::atan2(offset.y(), offset.x());
    const double direction = rng_.chance(0.5) ? 1.0 : -1.0;
    const double step = direction * step_ / radius * rng_.uniform(0.8, 1.2);
    const double height = clamp_height(here().z() + rng_.normal() * 0.15);
    const Vector3d first(centre.x() + radius * std::cos(start),
                         centre.y() + radius * std::sin(start), height);
    if (!free(first) || !move_to(first, centre)) return;
    for (int k = 1; k <= count; ++k) {
      const double angle = start + step * k;
      const Vector3d p(centre.x() + radius * std::cos(angle), centre.y() + radius * std::sin(angle),
                       clamp_height(height + 0.1 * std::sin(0.7 * k)));
      if (!free(p) || !segment_free(here(), p)) return;
      target_ = centre +
                Vector3d(rng_.uniform(-0.1, 0.1), rng_.uniform(-0.1, 0.1), rng_.uniform(-0.1, 0.1));
      push(p, target_, 1.0);
    }
  }

  // Pure rotation: the centre stays (no shake), the view sweeps round.
  void pan(int count) {
    const Vector3d centre = here();
    const Vector3d view = points_.back().view;
    const double yaw0 = std::atan2(view.y(), view.x());
    const double sweep = (rng_.chance(0.5) ? 1.0 : -1.0) * rng_.uniform(60.0, 200.0) * kDegree;
    const int steps =
        std::max(count, static_cast<int>(std::ceil(std::abs(sweep) / (35.0 * kDegree))));
    points_.back().shake = 0.0;
    for (int k = 1; k <= steps; ++k) {
      const double yaw = yaw0 + sweep * k / steps;
      const double pitch = std::clamp(rng_.normal() * 12.0, -35.0, 35.0) * kDegree;
      target_ = centre + 2.5 * Vector3d(std::cos(yaw) * std::cos(pitch),
                                        std::sin(yaw) * std::cos(pitch), std::sin(pitch));
      push(centre, target_, 0.0);
    }
  }

  // Approach a poster or an object, hold, and back away.
  void close_up() {
    const SynthPointOfInterest* poi =
        random_poi(here(), 0.6, 6.0, [](const SynthPointOfInterest&) { return true; });
    if (poi == nullptr) return walk(3);
    Vector3d view;  // from the point of interest towards the camera
    if (poi->normal.squaredNorm() > 0) {
      const double turn = rng_.uniform(-35.0, 35.0) * kDegree;
      const Vector3d n = poi->normal;
      view = Vector3d(std::cos(turn) * n.x() - std::sin(turn) * n.y(),
                      std::sin(turn) * n.x() + std::cos(turn) * n.y(), 0.0);
    } else {
      view = here() - poi->position;
      view.z() = 0.0;
      if (view.norm() < 1e-6) view = Vector3d(1, 0, 0);
      view.normalize();
    }
    const double near = std::clamp(0.9 * poi->size, 0.5, 1.0);
    const double far = rng_.uniform(1.5, 2.2);
    auto at = [&](double distance, double lateral) {
      Vector3d p = poi->position + distance * view + lateral * Vector3d(-view.y(), view.x(), 0.0);
      p.z() = clamp_height(poi->position.z() + 0.3 * distance + 0.15);
      return p;
    };
    const Vector3d target = poi->position;
    if (!free(at(far, 0.0)) || !move_to(at(far, 0.0), target)) return;
    const std::array<std::pair<double, double>, 6> path = {{{0.5 * (far + near), 0.0},
                                                            {near, 0.05},
                                                            {near, -0.08},
                                                            {near * 1.1, 0.1},
                                                            {0.5 * (far + near), 0.0},
                                                            {far, -0.1}}};
    for (const auto& [distance, lateral] : path) {
      const Vector3d p = at(distance, lateral);
      if (!free(p) || !segment_free(here(), p)) return;
      target_ = target + Vector3d(rng_.uniform(-0.05, 0.05), rng_.uniform(-0.05, 0.05),
                                  rng_.uniform(-0.05, 0.05));
      push(p, target_, 1.0);
    }
  }

  const SynthScene& scene_;
  const SynthOptions& options_;
  Rng& rng_;
  double step_ = 0.3;
  double max_height_ = 1.8;
  Vector3d target_ = Vector3d::Zero();
  std::vector<ControlPoint> points_;
};

// Smooth shake: three random sinusoids per degree of freedom, unit standard deviation.
class Shake {
 public:
  explicit Shake(Rng& rng) {
    for (auto& dof : waves_) {
      for (Wave& wave : dof) {
        wave.omega = 2.0 * kPi / rng.uniform(12.0, 60.0);
        wave.phase = rng.uniform(0.0, 2.0 * kPi);
      }
    }
  }
  double operator()(int dof, double frame) const {
    double sum = 0.0;
    for (const Wave& wave : waves_[dof]) sum += std::sin(wave.omega * frame + wave.phase);
    return sum / std::sqrt(1.5);  // three unit sines have variance 3/2
  }

 private:
  struct Wave {
    double omega, phase;
  };
  std::array<std::array<Wave, 3>, 6> waves_{};
};

Eigen::Matrix3d look_at(const Vector3d& view, double roll) {
  const Vector3d forward = limit_elevation(view.normalized());
  const Vector3d right = forward.cross(Vector3d::UnitZ()).normalized();
  const Vector3d down = forward.cross(right);
  Eigen::Matrix3d rotation;
  rotation << right, down, forward;
  return rotation * Eigen::AngleAxisd(roll, Vector3d::UnitZ()).toRotationMatrix();
}

bool sample_frames(const SynthScene& scene, const std::vector<ControlPoint>& points, Rng& rng,
                   std::vector<SynthFrame>* frames) {
  const SynthOptions& options = scene.options;
  const int count = options.frames_per_sequence;
  const double spans = static_cast<double>(points.size() - 3);
  const Shake shake(rng);
  frames->clear();
  for (int f = 0; f < count; ++f) {
    const double s = 1.0 + spans * f / count;
    const int i = std::min(static_cast<int>(s), static_cast<int>(points.size()) - 3);
    const double t = s - i;
    const double w[4] = {(1 - t) * (1 - t) * (1 - t) / 6.0, (3 * t * t * t - 6 * t * t + 4) / 6.0,
                         (-3 * t * t * t + 3 * t * t + 3 * t + 1) / 6.0, t * t * t / 6.0};
    ControlPoint p;
    p.centre.setZero();
    p.view.setZero();
    p.roll = p.shake = p.gain = 0.0;
    for (int k = 0; k < 4; ++k) {
      const ControlPoint& c = points[i - 1 + k];
      p.centre += w[k] * c.centre;
      p.view += w[k] * c.view;
      p.roll += w[k] * c.roll;
      p.shake += w[k] * c.shake;
      p.gain += w[k] * c.gain;
    }
    if (p.view.norm() < 0.5) return false;  // cannot happen with turns of at most 40 degrees
    Eigen::Matrix3d rotation = look_at(p.view, p.roll);
    Vector3d centre = p.centre;
    // Translation shake fades out in pure rotations; rotation shake keeps them pure rotations.
    centre += options.shake_translation * p.shake * Vector3d(shake(0, f), shake(1, f), shake(2, f));
    const double r = options.shake_rotation_deg * kDegree;
    rotation = rotation * (Eigen::AngleAxisd(r * shake(3, f), Vector3d::UnitX()) *
                           Eigen::AngleAxisd(r * shake(4, f), Vector3d::UnitY()) *
                           Eigen::AngleAxisd(r * shake(5, f), Vector3d::UnitZ()))
                              .toRotationMatrix();
    if (!scene.is_free(centre, kFrameMargin)) return false;
    SynthFrame frame;
    frame.world_from_cam = Rigid3(Eigen::Quaterniond(rotation).normalized(), centre);
    frame.gain = options.exposure_jitter > 0 ? p.gain : 1.0;
    frames->push_back(frame);
  }
  return true;
}

}  // namespace

}  // namespace synth

std::vector<SynthSequence> make_synth_trajectories(const SynthScene& scene) {
  const SynthOptions& options = scene.options;
  const size_t control_points =
      static_cast<size_t>((options.frames_per_sequence + options.keyframe_interval - 1) /
                          options.keyframe_interval) +
      3;
  const std::vector<int> test = options.split_sequences("test");
  std::vector<SynthSequence> sequences;
  for (int number = 1; number <= options.sequences; ++number) {
    synth::Rng rng(options.seed, synth::kSequenceStream + static_cast<uint64_t>(number));
    SynthSequence sequence;
    sequence.number = number;
    sequence.test = std::find(test.begin(), test.end(), number) != test.end();
    bool ok = false;
    for (int attempt = 0; attempt < synth::kAttempts && !ok; ++attempt) {
      std::vector<synth::ControlPoint> points;
      synth::PathBuilder builder(scene, &rng);
      ok = builder.build(control_points, &points) &&
           synth::sample_frames(scene, points, rng, &sequence.frames);
    }
    if (!ok) {
      throw ConfigError(str_cat("synth: no collision-free camera path found for sequence ", number,
                                " in a room of ", scene.room.size.x(), " x ", scene.room.size.y(),
                                " m; lower synth.furniture or raise synth.room_min_side"));
    }
    sequences.push_back(std::move(sequence));
  }
  return sequences;
}

}  // namespace rpr
