#include "inference/evaluate.h"

#include <chrono>
#include <unordered_map>

#include "data/pair_loader.h"
#include "data/pose_codec.h"
#include "eval/predictions.h"
#include "geometry/rotation.h"
#include "util/blas_threads.h"
#include "util/error.h"
#include "util/files.h"
#include "util/parallel.h"

namespace rpr {

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void begin(const EvalCallbacks& callbacks, const std::string& stage, uint64_t total) {
  if (callbacks.begin) callbacks.begin(stage, total);
}
void advance(const EvalCallbacks& callbacks, uint64_t done) {
  if (callbacks.advance) callbacks.advance(done);
}
void end(const EvalCallbacks& callbacks) {
  if (callbacks.end) callbacks.end();
}

// The canonical pose of row i of a prediction's translation [B, 3] and rotation [B, 4] tensors.
// A zero or non-finite quaternion has no rotation: InputError (data/pose_codec.h), as training's
// validation refuses it, never a made-up pose with garbage errors.
Rigid3 pose_of(const float* translation, const float* rotation, int64_t i) {
  return canonical_pose(decode_pose(translation + 3 * i, rotation + 4 * i));
}

// Pairs per correlation-decoder call (decode_pairs).
constexpr size_t kCorrelationChunk = 512;

torch::Tensor as_tensor(const DescriptorMatrix& matrix) {
  return torch::from_blob(const_cast<float*>(matrix.data()), {matrix.rows(), matrix.cols()},
                          torch::kFloat32);
}

torch::Tensor index_tensor(const std::vector<uint32_t>& indices, size_t begin, size_t end) {
  torch::Tensor out = torch::empty({static_cast<int64_t>(end - begin)}, torch::kInt64);
  int64_t* data = out.data_ptr<int64_t>();
  for (size_t i = begin; i < end; ++i) data[i - begin] = indices[i];
  return out;
}

}  // namespace

DescriptorMatrix compute_codes(Model& model, const std::vector<Frame>& frames,
                               const ImageTransformOptions& transform,
                               const InferenceOptions& options, const EvalCallbacks& callbacks) {
  options.check();
  if (!model.siamese) {
    throw InputError("descriptors need the Siamese model; a naive model has no image descriptors");
  }
  const int64_t dim = model.siamese->code_dim();
  DescriptorMatrix out(static_cast<Eigen::Index>(frames.size()), dim);
  if (frames.empty()) return out;
  torch::set_num_threads(resolve_threads(options.threads));
  torch::NoGradGuard no_grad;
  model.siamese->eval();
  ImageLoader loader(frames, transform, options.image_batch, options.workers);
  begin(callbacks, "descriptors", frames.size());
  while (std::optional<Batch> batch = loader.next()) {
    const torch::Tensor images =
        torch::from_blob(batch->images.data(), batch->image_shape, torch::kFloat32);
    const torch::Tensor d = model.siamese->encode(images).contiguous();
    const float* data = d.data_ptr<float>();
    for (size_t i = 0; i < batch->size(); ++i) {
      std::copy(data + i * dim, data + (i + 1) * dim, out.row(batch->indices[i]).data());
    }
    advance(callbacks, batch->size());
  }
  end(callbacks);
  return out;
}

DescriptorMatrix compute_descriptors(Model& model, const std::vector<Frame>& frames,
                                     const ImageTransformOptions& transform,
                                     const InferenceOptions& options,
                                     const EvalCallbacks& callbacks) {
  DescriptorMatrix codes = compute_codes(model, frames, transform, options, callbacks);
  const Eigen::Index d = model.siamese->options().descriptor_dim;
  if (codes.cols() == d) return codes;
  return codes.leftCols(d);
}

namespace {

// decode_pairs in the pairs' own order (anchor first).
std::vector<Rigid3> decode_one_way(Model& model, const DescriptorMatrix& anchor_descriptors,
                                   const DescriptorMatrix& query_descriptors,
                                   const std::vector<uint32_t>& anchors,
                                   const std::vector<uint32_t>& queries,
                                   const InferenceOptions& options,
                                   const EvalCallbacks& callbacks) {
  if (anchors.size() != queries.size()) {
    throw InputError(
        str_cat("decode_pairs: ", anchors.size(), " anchors but ", queries.size(), " queries"));
  }
  const size_t n = anchors.size();
  std::vector<Rigid3> out(n);
  if (!model.siamese) {
    const PosePrediction p = model.naive->predict(1);
    const Rigid3 constant = pose_of(p.translation.contiguous().data_ptr<float>(),
                                    p.rotation.contiguous().data_ptr<float>(), 0);
    std::fill(out.begin(), out.end(), constant);
    return out;
  }
  const int64_t dim = model.siamese->code_dim();
  if (anchor_descriptors.cols() != dim || query_descriptors.cols() != dim) {
    throw InputError(str_cat("decode_pairs: image codes of ", anchor_descriptors.cols(), " / ",
                             query_descriptors.cols(), " dimensions, the model's are ", dim));
  }
  for (size_t i = 0; i < n; ++i) {
    if (anchors[i] >= anchor_descriptors.rows() || queries[i] >= query_descriptors.rows()) {
      throw InputError(str_cat("decode_pairs: pair ", i, " (", anchors[i], ", ", queries[i],
                               ") indexes beyond the ", anchor_descriptors.rows(), " / ",
                               query_descriptors.rows(), " descriptors"));
    }
  }
  torch::set_num_threads(resolve_threads(options.threads));
  torch::NoGradGuard no_grad;
  model.siamese->eval();
  const auto store = [&](size_t start, const PosePrediction& p) {
    const torch::Tensor t = p.translation.contiguous();
    const torch::Tensor q = p.rotation.contiguous();
    const float* t_data = t.data_ptr<float>();
    const float* q_data = q.data_ptr<float>();
    parallel_for(static_cast<size_t>(t.size(0)), options.threads, 4096,
                 [&](size_t b, size_t e, int) {
                   for (size_t i = b; i < e; ++i) try {
                       out[start + i] = pose_of(t_data, q_data, static_cast<int64_t>(i));
                     } catch (const InputError& e) {
                       throw InputError(str_cat("pair ", start + i, " (anchor ", anchors[start + i],
                                                ", query ", queries[start + i],
                                                "): the model's prediction: ", e.what()));
                     }
                 });
  };
  if (model.siamese->correlation()) {
    // The correlation volume is per pair: gather both codes of each pair and decode them, in
    // chunks of at most kCorrelationChunk pairs (a chunk's volumes and activations, ~40 MB at
    // configs/multiroom.yaml's sizes, stay in cache-friendly, reused allocations; 4096-pair
    // chunks spent a third of their time in page faults). The volume is one small GEMM per pair
    // (torch's bmm loops over the batch): with OpenBLAS's own threads woken for each of them it
    // ran at ~700 pairs/s, so its pool is narrowed to one thread while torch's threads run the
    // convolutions (bench/bench_eval.cpp).
    const ScopedBlasThreads blas(1);
    const size_t chunk = std::min<size_t>(options.decode_batch, kCorrelationChunk);
    const torch::Tensor a_codes = as_tensor(anchor_descriptors);
    const torch::Tensor q_codes = as_tensor(query_descriptors);
    begin(callbacks, "decoding pairs", n);
    for (size_t start = 0; start < n; start += chunk) {
      const size_t stop = std::min(n, start + chunk);
      store(start,
            model.siamese->decode(a_codes.index_select(0, index_tensor(anchors, start, stop)),
                                  q_codes.index_select(0, index_tensor(queries, start, stop))));
      advance(callbacks, stop - start);
    }
    end(callbacks);
    return out;
  }
  // The decoder's first layer once per image (PoseDecoderImpl's factorisation), then per pair
  // only a gather, an addition and the later layers.
  PoseDecoder decoder = model.siamese->decoder();
  const torch::Tensor p_anchor = decoder->project_anchor(as_tensor(anchor_descriptors));
  const torch::Tensor p_query = decoder->project_query(as_tensor(query_descriptors));
  begin(callbacks, "decoding pairs", n);
  for (size_t start = 0; start < n; start += options.decode_batch) {
    const size_t stop = std::min(n, start + static_cast<size_t>(options.decode_batch));
    store(start, decoder->decode_projected(p_anchor, p_query, index_tensor(anchors, start, stop),
                                           index_tensor(queries, start, stop)));
    advance(callbacks, stop - start);
  }
  end(callbacks);
  return out;
}

// The pairs to evaluate: those whose frames have images (every pair for a model that needs
// none). Used frames without an image are listed in result->missing_images and their pairs
// counted in result->skipped_pairs when `skip_missing`; otherwise an InputError lists them.
// Throws InputError when no pair is left.
std::vector<PairRecord> pairs_with_images(const PairSet& pairs, const std::vector<Frame>& anchors,
                                          const std::vector<Frame>& queries, bool needs_images,
                                          bool skip_missing, RelativeEvaluation* result) {
  std::vector<bool> anchor_used(anchors.size(), false), query_used(queries.size(), false);
  std::vector<bool> anchor_missing(anchors.size(), false), query_missing(queries.size(), false);
  for (const PairRecord& p : pairs.pairs) {
    anchor_used[p.anchor] = true;
    query_used[p.query] = true;
  }
  if (needs_images) {
    for (size_t i : frames_without_images(anchors)) {
      if (!anchor_used[i]) continue;
      anchor_missing[i] = true;
      result->missing_images.push_back("anchor " + anchors[i].name);
    }
    for (size_t i : frames_without_images(queries)) {
      if (!query_used[i]) continue;
      query_missing[i] = true;
      result->missing_images.push_back("query " + queries[i].name);
    }
  }
  if (!result->missing_images.empty() && !skip_missing) {
    std::string list;
    constexpr size_t kShown = 10;
    for (size_t i = 0; i < result->missing_images.size() && i < kShown; ++i) {
      list += (i ? ", " : "") + result->missing_images[i];
    }
    if (result->missing_images.size() > kShown) {
      list += str_cat(" and ", result->missing_images.size() - kShown, " more");
    }
    throw InputError(str_cat(result->missing_images.size(),
                             " frames of the evaluation pairs have no colour image on disk: ", list,
                             "; set eval.skip_missing_images: true to skip their pairs"));
  }
  std::vector<PairRecord> kept;
  kept.reserve(pairs.pairs.size());
  for (const PairRecord& p : pairs.pairs) {
    if (anchor_missing[p.anchor] || query_missing[p.query]) {
      ++result->skipped_pairs;
      continue;
    }
    kept.push_back(p);
  }
  if (kept.empty()) {
    throw InputError(str_cat("no evaluation pair is left (", pairs.pairs.size(), " pairs, ",
                             result->skipped_pairs, " skipped for missing images)"));
  }

  return kept;
}

}  // namespace

std::vector<Rigid3> decode_pairs(Model& model, const DescriptorMatrix& anchor_descriptors,
                                 const DescriptorMatrix& query_descriptors,
                                 const std::vector<uint32_t>& anchors,
                                 const std::vector<uint32_t>& queries,
                                 const InferenceOptions& options, const EvalCallbacks& callbacks) {
  options.check();
  return decode_one_way(model, anchor_descriptors, query_descriptors, anchors, queries, options,
                        callbacks);
}

NaivePrediction naive_prediction(const Model& naive) {
  if (!naive.naive) throw InputError("expected a naive model, got the Siamese model");
  const torch::Tensor t = naive.naive->translation().to(torch::kFloat32).contiguous();
  const torch::Tensor q = naive.naive->rotation().to(torch::kFloat32).contiguous();
  const Rigid3 pose = pose_of(t.data_ptr<float>(), q.data_ptr<float>(), 0);
  NaivePrediction prediction;
  prediction.translation = pose.translation;
  prediction.rotation = pose.rotation;
  return prediction;
}

namespace {

Model fit_naive_on(const torch::Tensor& translation, const torch::Tensor& rotation) {
  ModelOptions options;
  options.type = ModelType::kNaive;
  Model model = build_model(options);
  model.naive->fit(translation, rotation);
  return model;
}

}  // namespace

Model fit_naive_model(const std::vector<Rigid3>& labels) {
  const PoseTensors tensors = pose_tensors(labels);
  return fit_naive_on(tensors.translation, tensors.rotation);
}

Model fit_naive_model(const PairSet& pairs) {
  // pose_tensors(pair_labels(pairs)) without the vector of poses between them (56 bytes a pair:
  // 670 MB for the 12M training pairs of a 7-Scenes scene): the same values, the same bits.
  const int64_t n = static_cast<int64_t>(pairs.pairs.size());
  torch::Tensor rows = torch::empty({n, kPoseValues}, torch::kFloat32);
  float* data = rows.data_ptr<float>();
  for (size_t i = 0; i < pairs.pairs.size(); ++i) {
    encode_pose(pairs.pairs[i].anchor_from_query(), data + i * kPoseValues);
  }
  return fit_naive_on(rows.narrow(1, kTranslationOffset, 3).contiguous(),
                      rows.narrow(1, kRotationOffset, 4).contiguous());
}

std::vector<size_t> frames_without_images(const std::vector<Frame>& frames) {
  std::vector<size_t> missing;
  for (size_t i = 0; i < frames.size(); ++i) {
    if (frames[i].image_path.empty() || !is_file(frames[i].image_path)) missing.push_back(i);
  }
  return missing;
}

namespace {

// The frames a pair set uses, compacted: rows[i] is frame i's descriptor row or -1.
struct UsedFrames {
  std::vector<Frame> frames;
  std::vector<int64_t> rows;
};

UsedFrames used_frames(const std::vector<Frame>& all, const std::vector<bool>& used) {
  UsedFrames u;
  u.rows.assign(all.size(), -1);
  for (size_t i = 0; i < all.size(); ++i) {
    if (!used[i]) continue;
    u.rows[i] = static_cast<int64_t>(u.frames.size());
    u.frames.push_back(all[i]);
  }
  return u;
}

}  // namespace

RelativeEvaluation evaluate_relative(Model& model, Model& naive, const PairSet& pairs,
                                     const std::vector<Frame>& anchors,
                                     const std::vector<Frame>& queries,
                                     const ImageTransformOptions& transform,
                                     const EvalOptions& options, const EvalCallbacks& callbacks) {
  options.check();
  if (!naive.naive) {
    throw InputError(
        "the naive model given is a Siamese checkpoint; expected a naive model "
        "(model type 'naive')");
  }
  for (const PairRecord& p : pairs.pairs) {
    if (p.anchor >= anchors.size() || p.query >= queries.size()) {
      throw InputError(str_cat("pair (", p.anchor, ", ", p.query, ") indexes beyond the ",
                               anchors.size(), " anchor / ", queries.size(), " query frames"));
    }
  }
  RelativeEvaluation result;
  const bool needs_images = static_cast<bool>(model.siamese);
  const std::vector<PairRecord> kept = pairs_with_images(pairs, anchors, queries, needs_images,
                                                         options.skip_missing_images, &result);
  std::vector<bool> anchor_used(anchors.size(), false), query_used(queries.size(), false);
  for (const PairRecord& p : kept) {
    anchor_used[p.anchor] = true;
    query_used[p.query] = true;
  }

  const UsedFrames used_anchors = used_frames(anchors, anchor_used);
  const UsedFrames used_queries = used_frames(queries, query_used);
  DescriptorMatrix anchor_descriptors, query_descriptors;
  const auto start = std::chrono::steady_clock::now();
  if (needs_images) {
    anchor_descriptors =
        compute_codes(model, used_anchors.frames, transform, options.inference, callbacks);
    query_descriptors =
        compute_codes(model, used_queries.frames, transform, options.inference, callbacks);
    result.images = used_anchors.frames.size() + used_queries.frames.size();
  }
  result.descriptor_seconds = seconds_since(start);

  std::vector<uint32_t> anchor_rows(kept.size()), query_rows(kept.size());
  for (size_t i = 0; i < kept.size(); ++i) {
    anchor_rows[i] = static_cast<uint32_t>(used_anchors.rows[kept[i].anchor]);
    query_rows[i] = static_cast<uint32_t>(used_queries.rows[kept[i].query]);
  }
  const auto decode_start = std::chrono::steady_clock::now();
  const std::vector<Rigid3> model_poses =
      decode_pairs(model, anchor_descriptors, query_descriptors, anchor_rows, query_rows,
                   options.inference, callbacks);
  const std::vector<Rigid3> naive_poses = decode_pairs(naive, anchor_descriptors, query_descriptors,
                                                       anchor_rows, query_rows, options.inference);
  result.decode_seconds = seconds_since(decode_start);

  result.predictions.resize(kept.size());
  for (size_t i = 0; i < kept.size(); ++i) {
    PairPrediction& p = result.predictions[i];
    p.anchor = kept[i].anchor;
    p.query = kept[i].query;
    p.score = kept[i].score;
    p.truth = canonical_pose(kept[i].anchor_from_query());
    p.model = model_poses[i];
    p.naive = naive_poses[i];
  }
  result.naive = naive_prediction(naive);
  result.sweep = sweep_thresholds(result.predictions, result.naive, options.sweep);
  return result;
}

RelocResult relocalize(Model& model, Model* naive, const std::vector<Frame>& map,
                       const std::vector<Frame>& queries, const ImageTransformOptions& transform,
                       const RelocOptions& options, const InferenceOptions& inference,
                       const EvalCallbacks& callbacks) {
  options.check();
  inference.check();
  if (map.empty()) {
    throw InputError(
        "relocalization: the map (train split) has no images, so the descriptor "
        "database would be empty");
  }
  if (static_cast<size_t>(options.retrieval.k) > map.size()) {
    throw ConfigError(str_cat("reloc.k = ", options.retrieval.k, " exceeds the ", map.size(),
                              " images of the map (train split); choose k <= ", map.size()));
  }
  if (queries.empty()) throw InputError("relocalization: no query images (test split)");
  if (naive && !naive->naive) {
    throw InputError("the naive model given is a Siamese checkpoint; expected a naive model");
  }
  const DescriptorMatrix map_descriptors =
      compute_codes(model, map, transform, inference, callbacks);
  const DescriptorMatrix query_descriptors =
      compute_codes(model, queries, transform, inference, callbacks);
  RetrievalOptions retrieval = options.retrieval;
  if (retrieval.threads == 0) retrieval.threads = inference.threads;
  // Retrieval on the descriptors, the codes' first columns (RprModelImpl::encode).
  const Eigen::Index d = model.siamese->options().descriptor_dim;
  const DescriptorDatabase database(map_descriptors.leftCols(d), retrieval);
  const Neighbours neighbours = database.search(query_descriptors.leftCols(d), retrieval.k);
  const RelativePosePredictor model_predictor = [&](const std::vector<uint32_t>& a,
                                                    const std::vector<uint32_t>& q) {
    return decode_pairs(model, map_descriptors, query_descriptors, a, q, inference, callbacks);
  };
  RelativePosePredictor naive_predictor;
  if (naive) {
    naive_predictor = [&](const std::vector<uint32_t>& a, const std::vector<uint32_t>& q) {
      return decode_pairs(*naive, map_descriptors, query_descriptors, a, q, inference);
    };
  }
  return relocalize_queries(map, queries, neighbours, model_predictor, naive_predictor, options);
}

void check_model_matches(const ModelOptions& configured, const ModelOptions& checkpoint,
                         const std::string& where) {
  const std::string a = model_options_json(configured);
  const std::string b = model_options_json(checkpoint);
  if (a != b) {
    throw InputError(str_cat(where, ": the checkpoint's model ", b,
                             " does not match the config's model section ", a,
                             " (evaluate with the config the checkpoint was trained with)"));
  }
}

}  // namespace rpr
