#pragma once
// The Siamese relative pose regressor (SPEC section 5): one ResNet backbone shared by both
// images of a pair, a descriptor head (average pooling of the last feature map to a grid of
// pool_grid cells, 1 x 1 being global average pooling; the cells' features flattened, linear to
// descriptor_dim, L2-normalised) and a pose decoder (an MLP on the concatenation [d_anchor,
// d_query] with a translation head (3) and a quaternion head (4, w x y z)).
//
// Tensor conventions:
//   pairs       float [B, 2, 3, H, W]; index 0 of dim 1 is the anchor, 1 the query
//   descriptors float [N, D], unit L2 norm per row
//   translation float [B, 3]: anchor_from_query translation (the query's camera centre in the
//               anchor's frame, metres)
//   rotation    float [B, 4]: anchor_from_query rotation as a Hamilton quaternion (w, x, y, z),
//               the raw head output, NOT normalised; normalise with normalize_quaternion()
//               before using it as a rotation (the loss does it itself)
//
// The decoder consumes the L2-normalised descriptors (the ones used for retrieval), scaled by
// sqrt(D) so that their entries have unit RMS. Decision: evaluation computes one descriptor per
// image and reuses it both for retrieval and for decoding millions of pairs (decode()), so the
// cache holds one tensor per image; the sqrt(D) scale keeps the decoder's input at the scale its
// default initialisation expects. The norm carries one degree of freedom out of D; nothing of
// the direction is lost.
//
// Typical use (a trainer):
//   RprModel model(options);                      // ModelOptions.siamese, see model/model.h
//   PoseLoss loss(loss_options);                  // model/loss.h
//   std::vector<torch::Tensor> params = model->parameters();
//   for (auto& p : loss->parameters()) params.push_back(p);
//   torch::optim::Adam adam(params, torch::optim::AdamOptions(1e-4));
//   PosePrediction pred = model->forward(pairs);
//   LossOutput out = loss->forward(pred, t_true, q_true);
//   adam.zero_grad(); out.total.backward(); adam.step();

#include <torch/torch.h>

#include <array>
#include <string>
#include <vector>

#include "model/backbone.h"
#include "model/model_options.h"

namespace rpr {

// The decoder's output; see the tensor conventions above.
struct PosePrediction {
  torch::Tensor translation;  // [B, 3]
  torch::Tensor rotation;     // [B, 4] (w, x, y, z), unnormalised
};

// Rows divided by their L2 norm (clamped at 1e-12): [B, 4] -> [B, 4].
torch::Tensor normalize_quaternion(const torch::Tensor& rotation);

// MLP on [d_anchor, d_query] with translation and rotation heads. Keys: mlp.0.*, mlp.2.*, ...
// (Linear layers at even indices, ReLU between), translation.*, rotation.*. The rotation bias
// starts at (1, 0, 0, 0) so the initial prediction is near the identity rotation.
//
// Factorised evaluation (for decoding many pairs of few images). The first layer is linear: with
// its weight W = [W_a, W_q] (W_a, W_q [H, D]), bias b [H] and s = sqrt(D),
//   W s [d_a; d_q] + b = s W_a d_a + (s W_q d_q + b),
// so project_anchor() and project_query() compute the two terms once per image and
// decode_projected() only gathers one row of each per pair, adds them and runs the rest of the
// decoder. H is the first layer's width: hidden[0], or, without hidden layers, 7 (the translation
// head's 3 rows then the rotation head's 4, the heads being the first layer). Every later layer
// follows a ReLU, so it is not separable and runs per pair. The result equals forward() up to
// float rounding (tests/model/decoder_test.cpp).
class PoseDecoderImpl : public torch::nn::Module {
 public:
  PoseDecoderImpl(int descriptor_dim, const std::vector<int>& hidden);

  // d_anchor, d_query [B, D] (unit norm) -> prediction for the B pairs. The training path.
  PosePrediction forward(const torch::Tensor& d_anchor, const torch::Tensor& d_query);

  // Width H of the first layer (see above).
  int64_t projection_dim() const;
  // d_anchor [N, D] -> P_a = s d_anchor W_a^T [N, H].
  torch::Tensor project_anchor(const torch::Tensor& d_anchor);
  // d_query [M, D] -> P_q = s d_query W_q^T + b [M, H].
  torch::Tensor project_query(const torch::Tensor& d_query);
  // P_a [N, H], P_q [M, H] (float32) and int64 row indices anchor_rows, query_rows [B] ->
  // prediction for the B pairs (d_anchor row anchor_rows[i], d_query row query_rows[i]), i.e.
  // forward(d_anchor.index_select(0, anchor_rows), d_query.index_select(0, query_rows)). The
  // pairs run in chunks of 4096 through activation buffers reused from chunk to chunk; per chunk
  // the gather, the addition and the ReLU are one pass, then the later layers' GEMMs. Inference
  // only (torch's autograd cannot record writes into those buffers): throws InputError in grad
  // mode, for other shapes and for rows out of range.
  PosePrediction decode_projected(const torch::Tensor& p_anchor, const torch::Tensor& p_query,
                                  const torch::Tensor& anchor_rows,
                                  const torch::Tensor& query_rows);

  // Sets the heads' biases, e.g. to the naive model's prediction so training starts from it.
  // translation [3], rotation [4] (w, x, y, z).
  void set_bias(const torch::Tensor& translation, const torch::Tensor& rotation);

 private:
  // The first layer's weight [H, 2D] and bias [H] (the two heads stacked without hidden layers).
  torch::Tensor first_weight() const;
  torch::Tensor first_bias() const;

  int descriptor_dim_;
  torch::nn::Sequential mlp_;
  torch::nn::Linear translation_;
  torch::nn::Linear rotation_;
};
TORCH_MODULE(PoseDecoder);

// The correlation decoder. An image's code is its feature map average-pooled to the
// G = rows x cols cells of correlation_grid, projected to K = correlation_dim channels by a
// 1 x 1 convolution and L2-normalised per cell, cell-major ([N, G * K], entry cell * K + k),
// followed, with correlation_context X > 0, by X context channels per cell (another 1 x 1
// projection, ReLU; [N, G * X], cell-major). A pair's correlation volume [G + 2X, rows, cols]
// holds in channel i, at query cell j, the cosine of anchor cell i and query cell j, then the
// anchor's and the query's X context channels of cell j; two 3 x 3 convolutions (64 channels,
// ReLU) turn it into 64 x G numbers, the MLP of decoder_hidden and the two heads into the pose.
// The cosines only say which cell went where (a coarse flow field), whatever the room's
// textures, so what the decoder learns is the geometry of the motion rather than the
// appearance of the training rooms.
// Keys: project.*, context.* (X > 0), conv.0.*, conv.2.*, mlp.*, translation.*, rotation.*.
class CorrelationDecoderImpl : public torch::nn::Module {
 public:
  CorrelationDecoderImpl(int in_channels, int feature_dim, int context_dim, std::array<int, 2> grid,
                         const std::vector<int>& hidden);

  // Backbone map [N, C, h, w] -> codes [N, (K + X) * G]: the unit cell features, then the
  // X = context_dim context channels (both cell-major).
  torch::Tensor encode(const torch::Tensor& feature_map);
  // codes of anchors and queries -> prediction for the B pairs.
  PosePrediction forward(const torch::Tensor& c_anchor, const torch::Tensor& c_query);
  int64_t code_dim() const { return static_cast<int64_t>(feature_dim_ + context_dim_) * cells(); }
  void set_bias(const torch::Tensor& translation, const torch::Tensor& rotation);

 private:
  int64_t cells() const { return static_cast<int64_t>(grid_[0]) * grid_[1]; }

  int feature_dim_;
  int context_dim_;
  std::array<int, 2> grid_;
  torch::nn::Conv2d project_;
  torch::nn::Conv2d context_{nullptr};
  torch::nn::Sequential conv_;
  torch::nn::Sequential mlp_;
  torch::nn::Linear translation_;
  torch::nn::Linear rotation_;
};
TORCH_MODULE(CorrelationDecoder);

// The Siamese regressor. Keys: backbone.* (torchvision names), descriptor.{weight, bias},
// decoder.* (PoseDecoder or CorrelationDecoder, as decoder_input says).
//
// An image's code is what the decoder reads of it: its descriptor with decoder_input
// descriptors; with correlation the descriptor followed by the correlation features,
// [N, D + K * G], so that evaluation computes one matrix per image set and retrieves on its
// first D columns. (With correlation the descriptor head gets no gradient from the pose loss:
// the retrieval descriptor is then a fixed random projection of the trained backbone's pooled
// features, which preserves their cosine similarities; the trainer leaves parameters without a
// gradient as they are, on any number of processes, weight decay included.) Both images of every
// pair go through the one backbone in one batched call, so BatchNorm sees anchors and queries
// together and both branches' gradients accumulate on the same parameters.
class RprModelImpl : public torch::nn::Module {
 public:
  explicit RprModelImpl(const RprModelOptions& options = {});

  // pairs [B, 2, 3, H, W] -> relative pose of each pair (anchor_from_query).
  PosePrediction forward(const torch::Tensor& pairs);
  // images [N, 3, H, W] -> L2-normalised descriptors [N, D] (for retrieval and decode()).
  torch::Tensor descriptor(const torch::Tensor& images);
  // images [N, 3, H, W] -> codes [N, code_dim()] (see above).
  torch::Tensor encode(const torch::Tensor& images);
  int64_t code_dim() const;
  // Only the decoder, on precomputed codes [B, code_dim()] of anchors and queries.
  PosePrediction decode(const torch::Tensor& c_anchor, const torch::Tensor& c_query);
  // Sets the pose heads' biases (PoseDecoderImpl::set_bias).
  void set_decoder_bias(const torch::Tensor& translation, const torch::Tensor& rotation);

  Backbone backbone() const { return backbone_; }
  // The descriptor decoder; null with decoder_input correlation.
  PoseDecoder decoder() const { return decoder_; }
  CorrelationDecoder correlation() const { return correlation_; }
  const RprModelOptions& options() const { return options_; }

 private:
  RprModelOptions options_;
  Backbone backbone_;
  // The descriptor of a backbone map [N, C, h, w].
  torch::Tensor descriptor_of(const torch::Tensor& features);
  // The correlation codes [N, K * G] and, when `descriptors` is given, the descriptors into it.
  torch::Tensor correlation_codes(const torch::Tensor& images, torch::Tensor* descriptors);

  torch::nn::Linear descriptor_;
  PoseDecoder decoder_{nullptr};
  CorrelationDecoder correlation_{nullptr};
};
TORCH_MODULE(RprModel);

}  // namespace rpr
