#pragma once
// Synthetic indoor scenes in the 7-Scenes layout (SPEC section 3, issue 3).
//
// A scene is a closed, axis-aligned room with textured walls, floor and ceiling, wall decals
// (posters and paintings with high-frequency structure, a door, windows that open onto a sky at
// infinity), floor rugs, furniture made of boxes (yaw-rotated), vertical cylinders and spheres,
// lit by point lights near the ceiling (Lambertian shading, shadows from cube shadow maps).
// It is rendered by analytic ray casting in plain C++ (no OpenGL): each pixel's colour and depth
// come from the ray through the pixel centre and the surface it hits first, so image, depth and
// pose agree exactly (up to the 1 mm depth quantisation).
//
// Conventions:
// - World frame: metres, z up; the room spans [0, size.x] x [0, size.y] x [0, size.z], so the
//   floor is the plane z = 0 and the ceiling z = size.z.
// - Camera frame: OpenCV (x right, y down, z forward). Poses are world_from_cam (camera-to-
//   world). Pixel (u, v) has its centre at (col + 0.5, row + 0.5).
// - Depth: z-depth along the optical axis (like 7-Scenes), uint16 millimetres, 65535 where no
//   surface (the sky through a window) or outside [near, far].
// - Randomness: everything derives from SynthOptions::seed through our own generators (not
//   <random> distributions, whose output differs between standard libraries), and each frame is
//   rendered independently, so the same seed gives byte-identical files for any thread count.
//
// Output (write_synth_scene):
//   7scenes:   <out>/seq-XX/frame-XXXXXX.color.png (8-bit RGB), .depth.png (uint16 mm),
//              .pose.txt (4x4 camera-to-world), TrainSplit.txt / TestSplit.txt ("sequenceN"),
//              intrinsics.txt ("fx fy cx cy width height", read by the 7-Scenes reader)
//   cambridge: <out>/seqN/frameXXXXX.png and dataset_train.txt / dataset_test.txt (three header
//              lines, then "seqN/frameXXXXX.png X Y Z W P Q R": camera centre and the (w,x,y,z)
//              quaternion of the world-to-camera rotation), plus intrinsics.txt
//   both:      synth.yaml (the configuration it was made with; marks an rpr synth output) and
//              preview/contact_sheet.png, preview/trajectories.png.
// The scene is rendered into "<out>.incomplete" and renamed onto <out> when complete, so an
// interrupted run never leaves a half-written scene at <out>.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "geometry/camera.h"
#include "geometry/rigid3.h"

namespace rpr {

enum class SynthFormat { kSevenScenes, kCambridge };

// "7scenes" / "cambridge"; throws ConfigError for anything else.
SynthFormat parse_synth_format(const std::string& text);
std::string to_string(SynthFormat format);

// Options of the generator. Defaults make the default scene: 40 sequences (test: 3, 6, ..., 39)
// of 75 frames at 320x240, 3000 frames that render in about 45 s on 2 free cores. 320x240 is
// what RPR networks are trained on after resizing anyway (7-Scenes images are usually downscaled
// to 256 px and cropped to 224), so a larger default would only cost time. Many short paths
// rather than a few long ones: what a regressor learns from a scene is bounded by the variety
// of viewpoints, not the number of frames (with 6 training paths of 250 frames the quick config
// memorises them and stays at validation MASE 0.7-0.8; with 27 paths of 75 frames it reaches
// 0.49 / 0.38 in the same 7 minutes).
struct SynthOptions {
  // Output.
  SynthFormat format = SynthFormat::kSevenScenes;  // on-disk layout: 7scenes or cambridge

  // Camera (one pinhole camera for all frames).
  int width = 320;    // image width in pixels
  int height = 240;   // image height in pixels
  double fx = 0.0;    // focal length in pixels; 0: 525 * width / 640 (the 7-Scenes field of view)
  double fy = 0.0;    // focal length in pixels; 0: equal to fx
  double cx = 0.0;    // principal point; 0: width / 2
  double cy = 0.0;    // principal point; 0: height / 2
  double near = 0.1;  // m: surfaces closer than this get depth 65535 (like a sensor's min range)
  double far = 15.0;  // m: surfaces farther than this get depth 65535; at most 65.534

  // Sequences and splits.
  int sequences = 40;            // number of sequences (camera paths), at least 2
  int frames_per_sequence = 75;  // frames in each sequence
  // 1-based sequence numbers of the test split, the others are train; empty: every third
  // sequence (3, 6, 9, ...), or the last one when there are fewer than three.
  std::vector<int> test_sequences;

  // Room and content. Different seeds give different rooms: size, layout, textures, colours.
  double room_min_side = 4.5;    // m: shortest room side drawn
  double room_max_side = 7.5;    // m: longest room side drawn
  double room_min_height = 2.5;  // m: lowest ceiling drawn
  double room_max_height = 3.1;  // m: highest ceiling drawn
  int furniture = 9;       // furniture pieces (shelves, cabinets, tables, sofas, lamps, plants...)
  int small_objects = 10;  // objects on tables and the floor (boxes, cylinders, spheres)
  int posters = 7;         // posters and paintings on the walls
  int windows = 1;         // windows onto a sky at infinity (depth 65535)
  int lights = 2;          // point lights near the ceiling (1..4)

  // Camera motion. Each sequence chains segments of four kinds: walks between points of
  // interest, orbits around furniture, pure rotations on the spot and close-ups of posters and
  // objects, smoothed by a cubic B-spline through control points and shaken like a hand-held
  // camera.
  double speed = 0.03;               // m per frame while walking (mean)
  int keyframe_interval = 10;        // frames between two trajectory control points
  double shake_translation = 0.004;  // m: amplitude of the hand-held shake (0 in pure rotations)
  double shake_rotation_deg = 0.4;   // degrees: amplitude of the hand-held rotational shake
  double min_camera_height = 0.8;    // m: lowest camera centre
  double max_camera_height = 1.8;    // m: highest camera centre (also kept 0.3 m below the ceiling)

  // Appearance.
  double ambient = 0.35;          // ambient light relative to the point lights
  bool shadows = true;            // cast shadows from the point lights
  int texture_samples = 4;        // texture samples per pixel (1 or 4), taken on the hit surface
                                  // only, so colour and depth still come from the same surface
                                  // (plaster, lamps and leaves are smooth: always 1)
  double noise = 1.5;             // std of the sensor noise in 8-bit grey levels (0: none)
  double exposure_jitter = 0.08;  // relative std of the smooth per-frame exposure gain (0: none)
  double vignetting = 0.2;        // relative darkening in the image corners (0: none)

  // Run.
  uint64_t seed = 1;  // the one seed of the scene: layout, textures, trajectories and noise
  int threads = 0;    // rendering threads (0 = all cores); the output does not depend on it

  // The intrinsics with the derived defaults (fx = 0 etc.) filled in.
  Camera camera() const;
  // 1-based sequence numbers of a split ("train" / "test"), ascending.
  std::vector<int> split_sequences(const std::string& split) const;
  // Throws ConfigError naming the field, e.g. "width must be > 0 (got 0)".
  void check() const;
};

// --- Scene description (made by make_synth_scene; exposed for tests and tools) -------------

// Linear RGB in [0, 1].
using SynthColor = Eigen::Vector3f;

// A procedural surface appearance; (u, v) are surface coordinates in metres.
struct SynthMaterial {
  enum class Kind {
    kPlaster,   // base colour a with low-frequency mottling and grain
    kTiles,     // tiles of scale_u x scale_v with grout colour b; param: offset of odd rows
    kWood,      // planks of length scale_u and width scale_v, colours a..b, grain
    kCarpet,    // mottled a/b with fine fibres, pattern c
    kStripes,   // wallpaper: stripes of period scale_u in a/b with a pinstripe c
    kChecker,   // checkerboard of squares scale_u in a/b
    kBooks,     // bookshelf front: rows of scale_v high, books of about scale_u wide
    kPanels,    // doors / drawers: panels of scale_u x scale_v with gaps b and knobs c
    kFabric,    // woven fabric in a with weave period scale_u
    kFoliage,   // leaves: a/b noise blobs
    kImage,     // a bitmap (posters, paintings) stretched over the decal
    kEmissive,  // a lamp: colour a, not shaded
    kSky,       // a window onto the sky at infinity (no depth)
  };
  Kind kind = Kind::kPlaster;
  SynthColor a = SynthColor(0.7f, 0.7f, 0.7f);
  SynthColor b = SynthColor(0.4f, 0.4f, 0.4f);
  SynthColor c = SynthColor(0.1f, 0.1f, 0.1f);
  float scale_u = 0.3f;  // pattern size along u (m), meaning per kind above
  float scale_v = 0.3f;  // pattern size along v (m)
  float param =
      0.0f;  // kTiles: row offset (0 grid, 0.5 bricks); kCarpet, kFabric: > 0 adds a pattern
  float param2 = 0.0f;  // kTiles: grout width (m)
  uint32_t seed = 0;    // noise seed of this material
  int image = -1;       // kImage: index into SynthScene::images
};

// A bitmap in linear RGB, row-major, 3 floats per pixel.
struct SynthImage {
  int width = 0;
  int height = 0;
  std::vector<float> rgb;
};

// A rectangle on one of the room's six faces, in that face's (u, v) coordinates (metres):
// walls x = 0 and x = size.x use (y, z); walls y = 0 and y = size.y use (x, z); floor and
// ceiling use (x, y). A border of `border` metres uses border_material.
struct SynthDecal {
  int face = 0;  // SynthRoom face index
  Eigen::Vector2f min = Eigen::Vector2f::Zero();
  Eigen::Vector2f max = Eigen::Vector2f::Zero();
  int material = 0;
  float border = 0.0f;
  int border_material = -1;
};

// A solid box, rotated by yaw about the vertical axis through its centre. Faces in the box frame:
// 0 -x, 1 +x, 2 -y, 3 +y, 4 bottom (-z), 5 top (+z), each with its material.
struct SynthBox {
  Eigen::Vector3f centre = Eigen::Vector3f::Zero();
  Eigen::Vector3f half = Eigen::Vector3f::Constant(0.5f);  // half extents in the box frame
  float yaw = 0.0f;                                        // radians, about +z
  int materials[6] = {0, 0, 0, 0, 0, 0};
};

// A solid vertical cylinder (side and both caps).
struct SynthCylinder {
  Eigen::Vector2f centre = Eigen::Vector2f::Zero();  // x, y
  float radius = 0.1f;
  float z_min = 0.0f;
  float z_max = 1.0f;
  int side_material = 0;
  int cap_material = 0;
};

struct SynthSphere {
  Eigen::Vector3f centre = Eigen::Vector3f::Zero();
  float radius = 0.1f;
  int material = 0;
};

struct SynthLight {
  Eigen::Vector3f position = Eigen::Vector3f::Zero();
  SynthColor intensity = SynthColor::Ones();  // irradiance scale at 1 m
};

// Room faces: 0 x = 0, 1 x = size.x, 2 y = 0, 3 y = size.y, 4 floor z = 0, 5 ceiling z = size.z.
struct SynthRoom {
  Eigen::Vector3f size = Eigen::Vector3f(5, 5, 2.8f);
  int materials[6] = {0, 0, 0, 0, 0, 0};
};

// Something a camera may look at: a poster, a piece of furniture, an object, a door, a window.
struct SynthPointOfInterest {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // preferred viewing side; zero: any
  double size = 0.5;                                 // m: rough extent (close-up distance)
  bool orbitable = false;                            // free-standing: can be walked around
};

// Shadow cube map of one light: for each face the z-depth of the nearest surface along the face
// axis, on a grid of resolution x resolution texels.
struct SynthShadowMap {
  int resolution = 0;
  std::array<std::vector<float>, 6> depth;
};

struct SynthScene {
  SynthOptions options;
  SynthRoom room;
  std::vector<SynthMaterial> materials;
  std::vector<SynthImage> images;
  std::vector<SynthDecal> decals;
  std::vector<SynthBox> boxes;
  std::vector<SynthCylinder> cylinders;
  std::vector<SynthSphere> spheres;
  std::vector<SynthLight> lights;
  std::vector<SynthShadowMap> shadow_maps;  // one per light when options.shadows
  std::vector<SynthPointOfInterest> points_of_interest;
  SynthColor sky_horizon = SynthColor(0.8f, 0.85f, 0.9f);
  SynthColor sky_zenith = SynthColor(0.3f, 0.5f, 0.85f);

  // True when the point is inside the room shrunk by `margin` and at least `margin` away from
  // every object (boxes, cylinders, spheres), i.e. a camera may be there.
  bool is_free(const Eigen::Vector3d& point, double margin) const;
};

// Builds the room, its content and lights (and shadow maps) from options.seed. Checks options.
SynthScene make_synth_scene(const SynthOptions& options);

// --- Trajectories ----------------------------------------------------------------------------

struct SynthFrame {
  Rigid3 world_from_cam;  // camera-to-world
  double gain = 1.0;      // exposure gain of this frame
  int number = -1;        // index in the frame's file name; -1: its position in the sequence
};

struct SynthSequence {
  int number = 1;     // 1-based, as in seq-01 / sequence1
  bool test = false;  // in the test split
  std::vector<SynthFrame> frames;
};

// The camera paths of all sequences (sequence k from its own random stream of options.seed).
// Every camera centre is free space (SynthScene::is_free with a 0.15 m margin).
std::vector<SynthSequence> make_synth_trajectories(const SynthScene& scene);

// --- Rendering -------------------------------------------------------------------------------

// One rendered frame: 8-bit RGB, row-major (3 bytes per pixel) and depth in millimetres.
struct SynthRender {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;
  std::vector<uint16_t> depth;  // z-depth in mm; kSynthNoDepth where no surface
};
inline constexpr uint16_t kSynthNoDepth = 65535;

// Renders the scene from world_from_cam with the scene's camera (options.camera()).
// `gain` scales the exposure; `noise_seed` picks the sensor noise pattern (frames of a dataset
// use distinct values). Single-threaded and deterministic.
SynthRender render_synth_frame(const SynthScene& scene, const Rigid3& world_from_cam,
                               double gain = 1.0, uint64_t noise_seed = 0);

// --- Writing ---------------------------------------------------------------------------------

struct SynthOutputOptions {
  std::string out_dir;        // the scene directory to create
  bool force = false;         // replace an existing non-empty <out_dir> written by rpr synth
  bool preview_only = false;  // write synth.yaml and the previews only (renders 16 frames)
  std::string config_yaml;    // text of <out_dir>/synth.yaml (the resolved configuration)
};

struct SynthSummary {
  std::string out_dir;
  int train_frames = 0;
  int test_frames = 0;
  int frames_written = 0;       // frames rendered and written (0 in preview_only)
  double scene_seconds = 0.0;   // building the scene, shadow maps and trajectories
  double render_seconds = 0.0;  // rendering and writing the frames (PNG encoding included)
  std::string contact_sheet;    // path of preview/contact_sheet.png
  std::string trajectory_plot;  // path of preview/trajectories.png
  double frames_per_second() const {
    return render_seconds > 0 ? frames_written / render_seconds : 0.0;
  }
};

// Checks that `out_dir` may be written: it does not exist, is empty, or (with force) holds an
// earlier rpr synth output (a synth.yaml). Throws InputError naming the directory otherwise.
void check_synth_output_dir(const SynthOutputOptions& output);

// Makes the scene and writes it (see the layout at the top). on_frame is called once per frame
// written (from worker threads). Throws ConfigError for bad options and InputError for an
// output directory that may not be written (check_synth_output_dir) or a failed write.
SynthSummary write_synth_scene(const SynthOptions& options, const SynthOutputOptions& output,
                               const std::function<void()>& on_frame = {});

// The previews: a contact sheet of sampled frames (a grid of up to 16 thumbnails labelled with
// sequence and frame) and a top-down plot of the room, its furniture and the camera centres of
// each sequence (one panel per split, viewing-direction ticks every 25 frames), as 8-bit BGR PNG.
// Used by write_synth_scene; exposed for tools.
struct SynthThumbnail {
  int sequence = 1;
  int frame = 0;
  SynthRender render;
};
void write_synth_contact_sheet(const std::string& path, const std::vector<SynthThumbnail>& frames);
void write_synth_trajectory_plot(const std::string& path, const SynthScene& scene,
                                 const std::vector<SynthSequence>& sequences);

// Frames sampled for the contact sheet: up to `count` (sequence index, frame index) pairs spread
// evenly over all sequences.
std::vector<std::pair<int, int>> synth_preview_samples(const std::vector<SynthSequence>& sequences,
                                                       int count = 16);

}  // namespace rpr
