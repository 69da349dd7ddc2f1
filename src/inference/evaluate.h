#pragma once
// Model evaluation on images (SPEC sections 6 and 7): descriptors of every image once, in
// batches, then only the pose decoder per pair, so that a million pairs cost about one backbone
// pass per image plus a million cheap MLP evaluations. Builds on the torch-free sweep
// (metrics/sweep.h) and relocalization maths (eval/relocalization.h).
//
// Threads: torch's intra-op pool (set_num_threads, all cores by default) runs the backbone and
// the decoder; `workers` threads decode and transform the images ahead of it.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "data/dataset.h"
#include "data/image.h"
#include "data/pair_file.h"
#include "eval/eval_options.h"
#include "eval/relocalization.h"
#include "eval/retrieval.h"
#include "metrics/sweep.h"
#include "model/model.h"

namespace rpr {

// Progress hooks of a long evaluation: begin(stage, total units), advance(units), end().
// Every hook is optional.
struct EvalCallbacks {
  std::function<void(const std::string& stage, uint64_t total)> begin;
  std::function<void(uint64_t done)> advance;
  std::function<void()> end;
};

// Image codes [frames x code_dim] of `model` (which must be the Siamese model) for the frames'
// images, computed in order with the eval transform: what decode_pairs decodes, the descriptor
// in the first D columns (RprModelImpl::encode). Throws InputError naming the frame for a
// missing or corrupt image, and for a naive model (it has no descriptors).
DescriptorMatrix compute_codes(Model& model, const std::vector<Frame>& frames,
                               const ImageTransformOptions& transform,
                               const InferenceOptions& options,
                               const EvalCallbacks& callbacks = {});

// Only the descriptors [frames x D] (retrieval, descriptor similarity), as compute_codes.
DescriptorMatrix compute_descriptors(Model& model, const std::vector<Frame>& frames,
                                     const ImageTransformOptions& transform,
                                     const InferenceOptions& options,
                                     const EvalCallbacks& callbacks = {});

// The decoder's anchor_from_query for pairs (anchor_descriptors.row(anchors[i]),
// query_descriptors.row(queries[i])) of image codes (compute_codes), in batches of
// options.decode_batch. A naive model needs no codes (the matrices may be empty). Quaternions
// are normalised (w >= 0). The descriptor decoder's first layer runs once per row
// (PoseDecoderImpl::project_anchor / project_query), then per pair only the rest of the decoder
// (decode_projected); the correlation decoder runs whole per pair.
std::vector<Rigid3> decode_pairs(Model& model, const DescriptorMatrix& anchor_descriptors,
                                 const DescriptorMatrix& query_descriptors,
                                 const std::vector<uint32_t>& anchors,
                                 const std::vector<uint32_t>& queries,
                                 const InferenceOptions& options,
                                 const EvalCallbacks& callbacks = {});

// The naive model's prediction (its buffers), in the canonical form the per-pair files use.
// Throws InputError when `naive` is not a naive model.
NaivePrediction naive_prediction(const Model& naive);

// A naive model fit to the labels (anchor_from_query of the training pairs).
Model fit_naive_model(const std::vector<Rigid3>& labels);
// The same fit on the labels of `pairs`, without a copy of them as poses.
Model fit_naive_model(const PairSet& pairs);

// Indices of the frames whose colour image is not on disk (no path, or no such file).
std::vector<size_t> frames_without_images(const std::vector<Frame>& frames);

struct RelativeEvaluation {
  std::vector<PairPrediction> predictions;  // one per evaluated pair, in pair-file order
  NaivePrediction naive;                    // the naive model's prediction (t_bar)
  SweepResult sweep;
  std::vector<std::string> missing_images;  // "anchor <name>" / "query <name>" of skipped frames
  size_t skipped_pairs = 0;                 // pairs dropped because of missing images
  size_t images = 0;                        // images through the backbone
  double descriptor_seconds = 0.0;
  double decode_seconds = 0.0;  // the decoder on every pair (both models)
};

// Evaluates `model` and the naive model on the pairs (anchor in `anchors`, query in `queries`,
// the frames of the pair set's splits). Frames without an image: an InputError listing them
// unless options.skip_missing_images. Throws InputError when no pair is left.
RelativeEvaluation evaluate_relative(Model& model, Model& naive, const PairSet& pairs,
                                     const std::vector<Frame>& anchors,
                                     const std::vector<Frame>& queries,
                                     const ImageTransformOptions& transform,
                                     const EvalOptions& options,
                                     const EvalCallbacks& callbacks = {});

// Relocalization of every query frame against the map frames: descriptors, retrieval of the k
// nearest map images, decoding, composition and fusion (eval/relocalization.h). `naive` may be
// null. Throws InputError for an empty map and ConfigError when k exceeds the map's size.
RelocResult relocalize(Model& model, Model* naive, const std::vector<Frame>& map,
                       const std::vector<Frame>& queries, const ImageTransformOptions& transform,
                       const RelocOptions& options, const InferenceOptions& inference,
                       const EvalCallbacks& callbacks = {});

// Throws InputError "<where>: ..." when the checkpoint's architecture differs from the
// configured one, naming both.
void check_model_matches(const ModelOptions& configured, const ModelOptions& checkpoint,
                         const std::string& where);

}  // namespace rpr
