#pragma once
// Options of the evaluation drivers (inference/evaluate.h), torch-free so that the configuration
// layer reads them without the torch headers.

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "eval/relocalization.h"
#include "metrics/sweep.h"

namespace rpr {

struct InferenceOptions {
  int image_batch = 32;      // images per backbone batch, >= 1
  int workers = 2;           // image decoding threads, >= 1
  int decode_batch = 65536;  // pairs per decoder batch, >= 1
  int threads = 0;           // torch intra-op threads; 0: all cores

  void check() const;  // throws ConfigError naming the field
};

struct EvalOptions {
  SweepOptions sweep;                // thresholds, metric options, MASE reference
  InferenceOptions inference;        // batching and threads
  bool skip_missing_images = false;  // drop pairs whose images are missing (listed) instead
                                     // of failing

  void check() const;  // throws ConfigError naming the field
};

// `rpr eval`: the evaluation and where its inputs come from.
struct EvalRunOptions {
  EvalOptions eval;
  std::string pairs;              // a test x train pair file to evaluate; empty: mine the pairs
                                  // (score >= the lowest threshold) with the overlap settings
  std::string naive;              // naive-model checkpoint; empty: naive.pt of the checkpoint's
                                  // run directory, else fit on the training pairs
  size_t csv_max_pairs = 250000;  // predictions.csv only up to this many pairs (the .npy always)
  bool plots = true;              // draw the report's figures (gnuplot)

  void check() const;  // throws ConfigError naming the field
};

// `rpr reloc`.
struct RelocRunOptions {
  RelocOptions reloc;                // retrieval, fusion, thresholds, overlap
  InferenceOptions inference;        // batching and threads
  bool skip_missing_images = false;  // leave out frames without images (listed) instead of failing
  std::string naive;                 // as EvalRunOptions::naive; "none": no naive baseline
  bool plots = true;

  void check() const;
};

// `rpr generalize`: models trained on some scenes, evaluated on every scene.
struct GeneralizeOptions {
  std::vector<std::string> scene_roots;   // 7-Scenes-layout scene directories with images (the
                                          // config's dataset section, when set, is a scene too)
  int synthetic_scenes = -1;              // synthetic scenes to make (rpr synth); -1: 3 when no
                                          // real scene is configured, else 0
  std::vector<int> synth_seeds;           // their seeds; empty: 1, 2, ... (the synth section's
                                          // other settings apply to all)
  std::string scene_dir;                  // where synthetic scenes are written (and reused when
                                          // already there); empty: <out>/scenes
  std::string mode = "one_scene";         // one_scene: a model per scene of train_scenes (rows);
                                          // leave_one_out: per scene, a model trained on all the
                                          // others (row "all_but_<scene>"); train_on_all_but: one
                                          // model trained on every scene not in held_out
  std::vector<std::string> held_out;      // train_on_all_but: the scenes left out of training
  std::vector<std::string> train_scenes;  // one_scene: scenes with a model (rows); empty: the
                                          // first scene
  std::map<std::string, std::string> checkpoints;  // row name -> checkpoint (no training)
  std::map<std::string, std::string> models;       // extra rows: name -> the checkpoint of a model
                                                   // trained elsewhere, on none of the scenes (any
                                                   // architecture; e.g. models/synth_multiroom.pt)
  bool train = true;            // train the rows without a checkpoint (rpr train's
                                // settings); false: a missing checkpoint is an error
  double threshold = 0.3;       // threshold of the scene x scene tables (one of
                                // eval.thresholds)
  int similarity_samples = 64;  // images sampled per scene for the similarity matrix, >= 2

  void check() const;
};

}  // namespace rpr
