#include "model/rpr_model.h"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <vector>

#include "util/error.h"

namespace rpr {
namespace {

namespace nn = torch::nn;

// Channels of the correlation decoder's two convolutions.
constexpr int kCorrelationChannels = 64;

nn::Sequential make_mlp(int in, const std::vector<int>& hidden) {
  nn::Sequential mlp;
  for (int width : hidden) {
    mlp->push_back(nn::Linear(in, width));
    mlp->push_back(nn::ReLU());
    in = width;
  }
  return mlp;
}

// The correlation decoder's two 3 x 3 convolutions, each followed by a ReLU.
nn::Sequential make_convolutions(int in_channels) {
  nn::Sequential conv;
  conv->push_back(nn::Conv2d(nn::Conv2dOptions(in_channels, kCorrelationChannels, 3).padding(1)));
  conv->push_back(nn::ReLU());
  conv->push_back(
      nn::Conv2d(nn::Conv2dOptions(kCorrelationChannels, kCorrelationChannels, 3).padding(1)));
  conv->push_back(nn::ReLU());
  return conv;
}

int mlp_out(int in, const std::vector<int>& hidden) { return hidden.empty() ? in : hidden.back(); }

// The decoder's input is the unit descriptors scaled to unit RMS entries (see the header).
double input_scale(int descriptor_dim) { return std::sqrt(static_cast<double>(descriptor_dim)); }

// Pairs per chunk of decode_projected: the chunk's activations (4096 x 512 floats, 8 MB) are
// reused from chunk to chunk and stay cached, where [B, H] tensors per batch were mapped afresh
// by the allocator each time (page faults were ~25% of the plain decoder's profile here); smaller
// chunks make the GEMMs slower (bench/bench_eval.cpp).
constexpr int64_t kChunkRows = 4096;

// What the fused passes below apply to each output: nothing or ReLU.
enum class Fused { kNone, kRelu };

template <Fused kMode>
inline float apply(float v) {
  if (kMode == Fused::kRelu) return std::max(v, 0.0f);
  return v;
}

// Calls pass(std::integral_constant<Fused, mode>{}): the passes below are compiled once per mode,
// so their inner loops carry no branch on it.
template <typename Pass>
void with_mode(Fused mode, Pass&& pass) {
  switch (mode) {
    case Fused::kNone:
      return pass(std::integral_constant<Fused, Fused::kNone>{});
    case Fused::kRelu:
      return pass(std::integral_constant<Fused, Fused::kRelu>{});
  }
}

// Row i - begin of out [end - begin, h] = P_a[anchor_rows[i]] + P_q[query_rows[i]], through
// mode's activation, for i in [begin, end): one pass, each output row written once. Serial, as
// is linear_into's pass (below).
void gather_add(Fused mode, const float* p_anchor, const float* p_query, const int64_t* anchor_rows,
                const int64_t* query_rows, int64_t h, int64_t begin, int64_t end, float* out) {
  with_mode(mode, [&](auto mode_tag) {
    constexpr Fused kMode = decltype(mode_tag)::value;
    for (int64_t i = begin; i < end; ++i) {
      const float* __restrict__ a = p_anchor + anchor_rows[i] * h;
      const float* __restrict__ q = p_query + query_rows[i] * h;
      float* __restrict__ o = out + (i - begin) * h;
      for (int64_t j = 0; j < h; ++j) o[j] = apply<kMode>(a[j] + q[j]);
    }
  });
}

// y = x W^T + b, through mode's activation, into the contiguous y [n, out] (x [n, in]
// contiguous, W [out, in], b [out]): torch::mm_out (BLAS, writing y directly) then one serial
// pass for bias and activation. Unlike addmm or Linear, no torch elementwise kernel runs: those
// are parallel regions of torch's OpenMP pool, whose threads then spin while OpenBLAS's own
// threads run the GEMM.
void linear_into(Fused mode, torch::Tensor& y, const torch::Tensor& x, const torch::Tensor& weight,
                 const torch::Tensor& bias) {
  torch::mm_out(y, x, weight.t());
  const int64_t n = y.size(0), m = y.size(1);
  with_mode(mode, [&](auto mode_tag) {
    constexpr Fused kMode = decltype(mode_tag)::value;
    float* __restrict__ out = y.data_ptr<float>();
    const float* __restrict__ b = bias.data_ptr<float>();
    for (int64_t i = 0; i < n; ++i, out += m) {
      for (int64_t j = 0; j < m; ++j) out[j] = apply<kMode>(out[j] + b[j]);
    }
  });
}

// Throws InputError unless rows is int64 [size] with entries in [0, limit).
void check_rows(const torch::Tensor& rows, int64_t size, int64_t limit, const char* name) {
  if (rows.dim() != 1 || rows.size(0) != size || rows.scalar_type() != torch::kInt64) {
    throw InputError(str_cat("decode_projected: expected ", name, " int64 [", size, "], got ",
                             rows.scalar_type(), " ", rows.sizes()));
  }
  const int64_t* data = rows.data_ptr<int64_t>();
  for (int64_t i = 0; i < size; ++i) {
    if (data[i] < 0 || data[i] >= limit) {
      throw InputError(str_cat("decode_projected: ", name, "[", i, "] = ", data[i],
                               " is outside the ", limit, " projected rows"));
    }
  }
}

const RprModelOptions& checked(const RprModelOptions& options) {
  options.check();
  return options;
}

}  // namespace

torch::Tensor normalize_quaternion(const torch::Tensor& rotation) {
  return rotation / rotation.norm(2, {-1}, /*keepdim=*/true).clamp_min(1e-12);
}

PoseDecoderImpl::PoseDecoderImpl(int descriptor_dim, const std::vector<int>& hidden)
    : descriptor_dim_(descriptor_dim),
      mlp_(register_module("mlp", make_mlp(2 * descriptor_dim, hidden))),
      translation_(
          register_module("translation", nn::Linear(mlp_out(2 * descriptor_dim, hidden), 3))),
      rotation_(register_module("rotation", nn::Linear(mlp_out(2 * descriptor_dim, hidden), 4))) {
  torch::NoGradGuard no_grad;
  translation_->bias.zero_();
  rotation_->bias.copy_(torch::tensor({1.0f, 0.0f, 0.0f, 0.0f}));
}

PosePrediction PoseDecoderImpl::forward(const torch::Tensor& d_anchor,
                                        const torch::Tensor& d_query) {
  if (d_anchor.dim() != 2 || d_anchor.size(1) != descriptor_dim_ ||
      !d_anchor.sizes().equals(d_query.sizes())) {
    throw InputError(str_cat("decoder: expected two descriptor tensors [B, ", descriptor_dim_,
                             "], got ", d_anchor.sizes(), " and ", d_query.sizes()));
  }
  torch::Tensor x = torch::cat({d_anchor, d_query}, 1) * input_scale(descriptor_dim_);
  if (!mlp_->is_empty()) x = mlp_->forward(x);
  return {translation_(x), rotation_(x)};
}

int64_t PoseDecoderImpl::projection_dim() const {
  return mlp_->is_empty() ? 7 : mlp_->at<nn::LinearImpl>(0).options.out_features();
}

torch::Tensor PoseDecoderImpl::first_weight() const {
  if (mlp_->is_empty()) return torch::cat({translation_->weight, rotation_->weight}, 0);
  return mlp_->at<nn::LinearImpl>(0).weight;
}

torch::Tensor PoseDecoderImpl::first_bias() const {
  if (mlp_->is_empty()) return torch::cat({translation_->bias, rotation_->bias}, 0);
  return mlp_->at<nn::LinearImpl>(0).bias;
}

torch::Tensor PoseDecoderImpl::project_anchor(const torch::Tensor& d_anchor) {
  if (d_anchor.dim() != 2 || d_anchor.size(1) != descriptor_dim_) {
    throw InputError(str_cat("project_anchor: expected descriptors [N, ", descriptor_dim_,
                             "], got ", d_anchor.sizes()));
  }
  const torch::Tensor w_anchor = first_weight().narrow(1, 0, descriptor_dim_);
  return torch::mm(d_anchor, w_anchor.t()).mul_(input_scale(descriptor_dim_));
}

torch::Tensor PoseDecoderImpl::project_query(const torch::Tensor& d_query) {
  if (d_query.dim() != 2 || d_query.size(1) != descriptor_dim_) {
    throw InputError(str_cat("project_query: expected descriptors [M, ", descriptor_dim_, "], got ",
                             d_query.sizes()));
  }
  const torch::Tensor w_query = first_weight().narrow(1, descriptor_dim_, descriptor_dim_);
  return torch::addmm(first_bias(), d_query, w_query.t(), /*beta=*/1,
                      /*alpha=*/input_scale(descriptor_dim_));
}

PosePrediction PoseDecoderImpl::decode_projected(const torch::Tensor& p_anchor,
                                                 const torch::Tensor& p_query,
                                                 const torch::Tensor& anchor_rows,
                                                 const torch::Tensor& query_rows) {
  if (torch::GradMode::is_enabled()) {
    throw InputError(
        "decode_projected is inference only (no gradient reaches the projections); call it under "
        "torch::NoGradGuard");
  }
  const int64_t h = projection_dim();
  for (const torch::Tensor* p : {&p_anchor, &p_query}) {
    if (p->dim() != 2 || p->size(1) != h || p->scalar_type() != torch::kFloat32 ||
        !p->device().is_cpu()) {
      throw InputError(str_cat("decode_projected: expected float32 CPU projections [N, ", h,
                               "], got ", p->scalar_type(), " ", p->sizes()));
    }
  }
  const int64_t b = anchor_rows.dim() == 1 ? anchor_rows.size(0) : -1;
  const torch::Tensor a_rows = anchor_rows.contiguous();
  const torch::Tensor q_rows = query_rows.contiguous();
  check_rows(a_rows, b, p_anchor.size(0), "anchor_rows");
  check_rows(q_rows, b, p_query.size(0), "query_rows");
  const torch::Tensor a = p_anchor.contiguous();
  const torch::Tensor q = p_query.contiguous();
  const float* a_data = a.data_ptr<float>();
  const float* q_data = q.data_ptr<float>();
  const int64_t* a_index = a_rows.data_ptr<int64_t>();
  const int64_t* q_index = q_rows.data_ptr<int64_t>();

  PosePrediction out{torch::empty({b, 3}), torch::empty({b, 4})};
  // One activation buffer per layer, reused by every chunk of kChunkRows pairs.
  const int64_t chunk = std::min(b, kChunkRows);
  std::vector<torch::Tensor> work = {torch::empty({chunk, h})};
  for (size_t k = 2; k < mlp_->size(); k += 2) {
    work.push_back(torch::empty({chunk, mlp_->at<nn::LinearImpl>(k).options.out_features()}));
  }
  for (int64_t start = 0; start < b; start += kChunkRows) {
    const int64_t n = std::min(kChunkRows, b - start);
    torch::Tensor x = work[0].narrow(0, 0, n);
    torch::Tensor t = out.translation.narrow(0, start, n);
    torch::Tensor r = out.rotation.narrow(0, start, n);
    if (mlp_->is_empty()) {  // x is the heads' output
      gather_add(Fused::kNone, a_data, q_data, a_index, q_index, h, start, start + n,
                 x.data_ptr<float>());
      t.copy_(x.narrow(1, 0, 3));
      r.copy_(x.narrow(1, 3, 4));
      continue;
    }
    gather_add(Fused::kRelu, a_data, q_data, a_index, q_index, h, start, start + n,
               x.data_ptr<float>());
    for (size_t k = 1; k < work.size(); ++k) {
      const nn::LinearImpl& layer = mlp_->at<nn::LinearImpl>(2 * k);
      torch::Tensor y = work[k].narrow(0, 0, n);
      linear_into(Fused::kRelu, y, x, layer.weight, layer.bias);
      x = y;
    }
    linear_into(Fused::kNone, t, x, translation_->weight, translation_->bias);
    linear_into(Fused::kNone, r, x, rotation_->weight, rotation_->bias);
  }
  return out;
}

void PoseDecoderImpl::set_bias(const torch::Tensor& translation, const torch::Tensor& rotation) {
  torch::NoGradGuard no_grad;
  translation_->bias.copy_(translation.reshape({3}));
  rotation_->bias.copy_(rotation.reshape({4}));
}

CorrelationDecoderImpl::CorrelationDecoderImpl(int in_channels, int feature_dim, int context_dim,
                                               std::array<int, 2> grid,
                                               const std::vector<int>& hidden)
    : feature_dim_(feature_dim),
      context_dim_(context_dim),
      grid_(grid),
      project_(
          register_module("project", nn::Conv2d(nn::Conv2dOptions(in_channels, feature_dim, 1)))),
      conv_(register_module("conv", make_convolutions(grid[0] * grid[1] + 2 * context_dim))),
      mlp_(register_module("mlp", make_mlp(kCorrelationChannels * grid[0] * grid[1], hidden))),
      translation_(register_module(
          "translation", nn::Linear(mlp_out(kCorrelationChannels * grid[0] * grid[1], hidden), 3))),
      rotation_(register_module(
          "rotation", nn::Linear(mlp_out(kCorrelationChannels * grid[0] * grid[1], hidden), 4))) {
  if (context_dim > 0) {
    context_ =
        register_module("context", nn::Conv2d(nn::Conv2dOptions(in_channels, context_dim, 1)));
  }
  torch::NoGradGuard no_grad;
  translation_->bias.zero_();
  rotation_->bias.copy_(torch::tensor({1.0f, 0.0f, 0.0f, 0.0f}));
}

torch::Tensor CorrelationDecoderImpl::encode(const torch::Tensor& feature_map) {
  // Pooling first: the projections are linear, so they commute with averaging, on fewer cells.
  const torch::Tensor pooled = torch::adaptive_avg_pool2d(feature_map, {grid_[0], grid_[1]});
  const torch::Tensor x = torch::nn::functional::normalize(
      project_(pooled), torch::nn::functional::NormalizeFuncOptions().p(2).dim(1));
  // [N, K, rows, cols] -> cell-major [N, G * K] (see forward()).
  const torch::Tensor cells = x.flatten(2).transpose(1, 2).flatten(1);
  if (!context_) return cells.contiguous();
  return torch::cat({cells, torch::relu(context_(pooled)).flatten(2).transpose(1, 2).flatten(1)},
                    1);
}

PosePrediction CorrelationDecoderImpl::forward(const torch::Tensor& c_anchor,
                                               const torch::Tensor& c_query) {
  if (c_anchor.dim() != 2 || c_anchor.size(1) != code_dim() ||
      !c_anchor.sizes().equals(c_query.sizes())) {
    throw InputError(str_cat("correlation decoder: expected two code tensors [B, ", code_dim(),
                             "], got ", c_anchor.sizes(), " and ", c_query.sizes()));
  }
  const int64_t b = c_anchor.size(0), g = cells(), k = feature_dim_ * g;
  const torch::Tensor a = c_anchor.narrow(1, 0, k).view({b, g, feature_dim_});
  const torch::Tensor q = c_query.narrow(1, 0, k).view({b, g, feature_dim_});
  // rows[b, j, i] = <query cell j, anchor cell i>, then each query cell's context channels:
  // [B, G, G + 2X] is the channels-last memory of the volume [B, G + 2X, rows, cols] (channel i
  // at query cell j), which oneDNN's convolutions on these small maps run several times faster
  // on than on the channel-major layout; one copy in all (the concatenation).
  const torch::Tensor cosines = torch::bmm(q, a.transpose(1, 2));
  std::vector<torch::Tensor> channels_last = {cosines};
  if (context_dim_ > 0) {
    const int64_t x_dim = context_dim_ * g;
    channels_last.push_back(c_anchor.narrow(1, k, x_dim).view({b, g, context_dim_}));
    channels_last.push_back(c_query.narrow(1, k, x_dim).view({b, g, context_dim_}));
  }
  const torch::Tensor rows = channels_last.size() == 1 ? cosines : torch::cat(channels_last, 2);
  const int64_t channels = rows.size(2);
  const torch::Tensor volume = rows.view({b, grid_[0], grid_[1], channels}).permute({0, 3, 1, 2});
  torch::Tensor x = conv_->forward(volume).flatten(1);
  if (!mlp_->is_empty()) x = mlp_->forward(x);
  return {translation_(x), rotation_(x)};
}

void CorrelationDecoderImpl::set_bias(const torch::Tensor& translation,
                                      const torch::Tensor& rotation) {
  torch::NoGradGuard no_grad;
  translation_->bias.copy_(translation.reshape({3}));
  rotation_->bias.copy_(rotation.reshape({4}));
}

RprModelImpl::RprModelImpl(const RprModelOptions& options)
    : options_(checked(options)),
      backbone_(register_module("backbone", Backbone(options.backbone))),
      descriptor_(register_module(
          "descriptor",
          nn::Linear(backbone_->out_channels() * options.pool_grid[0] * options.pool_grid[1],
                     options.descriptor_dim))) {
  if (options.decoder_input == DecoderInput::kDescriptors) {
    decoder_ =
        register_module("decoder", PoseDecoder(options.descriptor_dim, options.decoder_hidden));
  } else {
    correlation_ = register_module(
        "decoder", CorrelationDecoder(backbone_->stage_channels(options.correlation_stage),
                                      options.correlation_dim, options.correlation_context,
                                      options.correlation_grid, options.decoder_hidden));
  }
}

torch::Tensor RprModelImpl::descriptor_of(const torch::Tensor& features) {
  const std::array<int, 2>& grid = options_.pool_grid;
  torch::Tensor pooled;
  if (grid[0] == 1 && grid[1] == 1) {
    pooled = features.mean({2, 3});  // global average pooling
  } else {
    // [N, C, rows, cols] flattened channel-major: entry c * rows * cols + r * cols + k.
    pooled = torch::adaptive_avg_pool2d(features, {grid[0], grid[1]}).flatten(1);
  }
  return torch::nn::functional::normalize(
      descriptor_(pooled), torch::nn::functional::NormalizeFuncOptions().p(2).dim(1));
}

torch::Tensor RprModelImpl::descriptor(const torch::Tensor& images) {
  return descriptor_of(backbone_->forward(images));
}

int64_t RprModelImpl::code_dim() const {
  return options_.descriptor_dim + (correlation_ ? correlation_->code_dim() : 0);
}

torch::Tensor RprModelImpl::correlation_codes(const torch::Tensor& images,
                                              torch::Tensor* descriptors) {
  if (options_.correlation_stage == 4) {
    const torch::Tensor features = backbone_->forward(images);
    if (descriptors) *descriptors = descriptor_of(features);
    return correlation_->encode(features);
  }
  const torch::Tensor stage3 = backbone_->through_stage3(images);
  // Training (no descriptors wanted) skips stage 4: nothing on the decoder's path needs it.
  if (descriptors) *descriptors = descriptor_of(backbone_->stage4(stage3));
  return correlation_->encode(stage3);
}

torch::Tensor RprModelImpl::encode(const torch::Tensor& images) {
  if (!correlation_) return descriptor(images);
  torch::Tensor d;
  const torch::Tensor codes = correlation_codes(images, &d);
  return torch::cat({d, codes}, 1);
}

PosePrediction RprModelImpl::forward(const torch::Tensor& pairs) {
  if (pairs.dim() != 5 || pairs.size(1) != 2 || pairs.size(2) != 3) {
    throw InputError(str_cat("model: expected image pairs [B, 2, 3, H, W], got ", pairs.sizes()));
  }
  const int64_t b = pairs.size(0);
  // [B, 2, 3, H, W] -> [2B, 3, H, W]: rows 2i and 2i+1 are pair i's anchor and query.
  const torch::Tensor images = pairs.reshape({2 * b, 3, pairs.size(3), pairs.size(4)});
  if (correlation_) {
    // The descriptor head is not on the decoder's path, so training skips it.
    const torch::Tensor c = correlation_codes(images, nullptr).view({b, 2, -1});
    return correlation_->forward(c.select(1, 0), c.select(1, 1));
  }
  const torch::Tensor d = descriptor(images).view({b, 2, -1});
  return decoder_->forward(d.select(1, 0), d.select(1, 1));
}

PosePrediction RprModelImpl::decode(const torch::Tensor& c_anchor, const torch::Tensor& c_query) {
  if (!correlation_) return decoder_->forward(c_anchor, c_query);
  const int64_t d = options_.descriptor_dim;
  for (const torch::Tensor* c : {&c_anchor, &c_query}) {
    if (c->dim() != 2 || c->size(1) != code_dim()) {
      throw InputError(str_cat("decode: expected codes [B, ", code_dim(), "], got ", c->sizes()));
    }
  }
  return correlation_->forward(c_anchor.narrow(1, d, code_dim() - d),
                               c_query.narrow(1, d, code_dim() - d));
}

void RprModelImpl::set_decoder_bias(const torch::Tensor& translation,
                                    const torch::Tensor& rotation) {
  if (correlation_) {
    correlation_->set_bias(translation, rotation);
  } else {
    decoder_->set_bias(translation, rotation);
  }
}

}  // namespace rpr
