// Previews of a synthetic scene: a contact sheet of sampled frames and a top-down plot of the
// room and the camera paths, drawn with OpenCV.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "synth/synth.h"
#include "util/error.h"
#include "util/files.h"

namespace rpr {

namespace {

void write_png(const std::string& path, const cv::Mat& image) {
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", image, bytes, {cv::IMWRITE_PNG_COMPRESSION, 3})) {
    throw InputError(str_cat(path, ": PNG encoding failed"));
  }
  write_bytes_atomic(path, bytes.data(), bytes.size());
}

// Colours (BGR) per sequence: cool for train, warm for test.
cv::Scalar sequence_colour(int rank, bool test) {
  static const cv::Scalar kTrain[] = {
      {200, 90, 20}, {60, 160, 20},  {180, 160, 0},  {140, 60, 90}, {220, 140, 70},
      {90, 120, 40}, {160, 40, 140}, {120, 200, 60}, {230, 60, 60}, {100, 100, 200}};
  static const cv::Scalar kTest[] = {{30, 30, 220}, {0, 140, 255}, {160, 0, 200},
                                     {20, 90, 160}, {80, 80, 255}, {0, 200, 230}};
  return test ? kTest[rank % 6] : kTrain[rank % 10];
}

void label(cv::Mat& image, const std::string& text, cv::Point at, double scale,
           const cv::Scalar& colour, int thickness = 1) {
  cv::putText(image, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, thickness, cv::LINE_AA);
}

}  // namespace

void write_synth_contact_sheet(const std::string& path, const std::vector<SynthThumbnail>& frames) {
  if (frames.empty()) throw InputError(str_cat(path, ": no frames for the contact sheet"));
  constexpr int kColumns = 4;
  constexpr int kLabel = 20;
  const int width = frames.front().render.width;
  const int height = frames.front().render.height;
  // Thumbnails about 320 px wide: big frames are shrunk, tiny (test) frames enlarged.
  const double scale = width > 320 ? 320.0 / width : std::max(1.0, std::floor(256.0 / width));
  const int tw = static_cast<int>(std::lround(width * scale));
  const int th = static_cast<int>(std::lround(height * scale));
  const int rows = (static_cast<int>(frames.size()) + kColumns - 1) / kColumns;
  cv::Mat sheet(rows * (th + kLabel) + 4, kColumns * (tw + 4) + 4, CV_8UC3, cv::Scalar(40, 40, 40));
  for (size_t k = 0; k < frames.size(); ++k) {
    const SynthRender& render = frames[k].render;
    cv::Mat rgb(render.height, render.width, CV_8UC3, const_cast<uint8_t*>(render.rgb.data()));
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    cv::Mat thumb;
    cv::resize(bgr, thumb, cv::Size(tw, th), 0, 0, scale < 1 ? cv::INTER_AREA : cv::INTER_NEAREST);
    const int x = 4 + static_cast<int>(k % kColumns) * (tw + 4);
    const int y = 4 + static_cast<int>(k / kColumns) * (th + kLabel);
    thumb.copyTo(sheet(cv::Rect(x, y, tw, th)));
    char text[64];
    std::snprintf(text, sizeof(text), "seq-%02d  frame %06d", frames[k].sequence, frames[k].frame);
    label(sheet, text, cv::Point(x + 2, y + th + 14), 0.42, cv::Scalar(230, 230, 230));
  }
  write_png(path, sheet);
}

namespace {

// The top-down view of the trajectory plot: room coordinates (m, z up) to panel pixels.
struct PlotView {
  static constexpr int kPlot = 520;
  static constexpr int kMargin = 40;
  static constexpr int kHeader = 30;
  double sx = 0, sy = 0, scale = 1;
  int pw = 0, ph = 0;

  explicit PlotView(const SynthScene& scene)
      : sx(scene.room.size.x()), sy(scene.room.size.y()), scale(kPlot / std::max(sx, sy)) {
    pw = static_cast<int>(sx * scale) + 2 * kMargin;
    ph = static_cast<int>(sy * scale) + 2 * kMargin + kHeader;
  }
  cv::Point to_pixel(double x, double y) const {
    return cv::Point(kMargin + static_cast<int>(std::lround(x * scale)),
                     kHeader + kMargin + static_cast<int>(std::lround((sy - y) * scale)));
  }
};

// Furniture and objects, darker when taller.
void draw_objects(const SynthScene& scene, const PlotView& view, cv::Mat* image) {
  for (const SynthBox& b : scene.boxes) {
    const double c = std::cos(b.yaw);
    const double s = std::sin(b.yaw);
    std::vector<cv::Point> corners;
    for (const auto& [ux, uy] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
      const double lx = ux * b.half.x();
      const double ly = uy * b.half.y();
      corners.push_back(
          view.to_pixel(b.centre.x() + c * lx - s * ly, b.centre.y() + s * lx + c * ly));
    }
    const int shade = std::clamp(200 - static_cast<int>(60 * (b.centre.z() + b.half.z())), 70, 200);
    cv::fillConvexPoly(*image, corners, cv::Scalar(shade, shade, shade), cv::LINE_AA);
  }
  for (const SynthCylinder& c : scene.cylinders) {
    const int shade = std::clamp(200 - static_cast<int>(60 * c.z_max), 70, 200);
    cv::circle(*image, view.to_pixel(c.centre.x(), c.centre.y()),
               std::max(1, static_cast<int>(c.radius * view.scale)),
               cv::Scalar(shade, shade, shade), cv::FILLED, cv::LINE_AA);
  }
  for (const SynthSphere& s : scene.spheres) {
    cv::circle(*image, view.to_pixel(s.centre.x(), s.centre.y()),
               std::max(1, static_cast<int>(s.radius * view.scale)), cv::Scalar(120, 170, 120),
               cv::FILLED, cv::LINE_AA);
  }
}

// Wall decals: posters orange, windows light blue, the door brown.
void draw_wall_decals(const SynthScene& scene, const PlotView& view, cv::Mat* image) {
  for (const SynthDecal& d : scene.decals) {
    if (d.face > 3) continue;
    const SynthMaterial::Kind kind = scene.materials[d.material].kind;
    const cv::Scalar colour = kind == SynthMaterial::Kind::kSky     ? cv::Scalar(240, 200, 120)
                              : kind == SynthMaterial::Kind::kImage ? cv::Scalar(0, 140, 255)
                                                                    : cv::Scalar(40, 80, 140);
    cv::Point a, b;
    switch (d.face) {
      case 0:
        a = view.to_pixel(0, d.min.x());
        b = view.to_pixel(0, d.max.x());
        break;
      case 1:
        a = view.to_pixel(view.sx, d.min.x());
        b = view.to_pixel(view.sx, d.max.x());
        break;
      case 2:
        a = view.to_pixel(d.min.x(), 0);
        b = view.to_pixel(d.max.x(), 0);
        break;
      default:
        a = view.to_pixel(d.min.x(), view.sy);
        b = view.to_pixel(d.max.x(), view.sy);
        break;
    }
    cv::line(*image, a, b, colour, 6);
  }
}

// The camera paths of one split with their labels; returns (sequences, frames) drawn.
std::pair<int, int> draw_paths(const std::vector<SynthSequence>& sequences, bool test,
                               const PlotView& view, cv::Mat* image) {
  int rank = 0;
  int frames = 0;
  for (const SynthSequence& sequence : sequences) {
    if (sequence.test != test) continue;
    const cv::Scalar colour = sequence_colour(rank, test);
    std::vector<cv::Point> path;
    for (const SynthFrame& frame : sequence.frames) {
      path.push_back(view.to_pixel(frame.world_from_cam.translation.x(),
                                   frame.world_from_cam.translation.y()));
    }
    cv::polylines(*image, path, false, colour, 2, cv::LINE_AA);
    for (size_t f = 0; f < sequence.frames.size(); f += 25) {
      const Rigid3& pose = sequence.frames[f].world_from_cam;
      const Eigen::Vector3d tip = pose * Eigen::Vector3d(0, 0, 0.35);  // 35 cm along the view
      cv::line(*image, path[f], view.to_pixel(tip.x(), tip.y()), colour, 1, cv::LINE_AA);
    }
    cv::circle(*image, path.front(), 5, colour, cv::FILLED, cv::LINE_AA);
    cv::rectangle(*image, path.back() - cv::Point(4, 4), path.back() + cv::Point(4, 4), colour,
                  cv::FILLED);
    char name[16];
    std::snprintf(name, sizeof(name), "seq-%02d", sequence.number);
    label(*image, name, cv::Point(8 + 62 * (rank % 8), PlotView::kHeader + 16 + 16 * (rank / 8)),
          0.42, colour, 1);
    frames += static_cast<int>(sequence.frames.size());
    ++rank;
  }
  return {rank, frames};
}

}  // namespace

void write_synth_trajectory_plot(const std::string& path, const SynthScene& scene,
                                 const std::vector<SynthSequence>& sequences) {
  const PlotView view(scene);
  auto panel = [&](bool test) {
    cv::Mat image(view.ph, view.pw, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::rectangle(image, view.to_pixel(0, view.sy), view.to_pixel(view.sx, 0),
                  cv::Scalar(235, 235, 235), cv::FILLED);
    draw_objects(scene, view, &image);
    draw_wall_decals(scene, view, &image);
    cv::rectangle(image, view.to_pixel(0, view.sy), view.to_pixel(view.sx, 0), cv::Scalar(0, 0, 0),
                  2);
    const auto [rank, frames] = draw_paths(sequences, test, view, &image);
    label(image, str_cat(test ? "test" : "train", ": ", rank, " sequences, ", frames, " frames"),
          cv::Point(8, 22), 0.6, cv::Scalar(0, 0, 0), 1);
    char size[64];
    std::snprintf(size, sizeof(size), "room %.1f x %.1f m (dot: start, square: end)", view.sx,
                  view.sy);
    label(image, size, cv::Point(8, view.ph - 10), 0.42, cv::Scalar(60, 60, 60));
    return image;
  };
  cv::Mat plot;
  cv::hconcat(panel(false), panel(true), plot);
  write_png(path, plot);
}

}  // namespace rpr
