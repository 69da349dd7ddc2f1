#pragma once
// How training computes on this CPU: the backbone's number type (train.precision) and memory
// layout (train.channels_last), resolved from the CPU's features (util/cpu_features.h).

#include <torch/torch.h>

#include "train/train_options.h"

namespace rpr {

// Whether train.channels_last puts a backbone of `backbone_width` in NHWC on this CPU: "auto"
// where it has AVX-512 (util/cpu_features.h). Widths not divisible by 8 stay NCHW whatever the
// setting: oneDNN's NHWC kernels in libtorch 1.13 write out of bounds for convolutions with fewer
// output channels than one AVX2 vector (8 floats), seen as heap corruption with the light stem at
// width 4 on one thread (AMD EPYC, AVX2).
bool use_channels_last(ChannelsLast setting, int backbone_width);
// Puts the 4-D parameters (convolution weights) of `module` into channels-last (NHWC) memory
// order, in place.
void to_channels_last(torch::nn::Module& module);

// The backbone's compute type for train.precision on this CPU (util/cpu_features.h): float for
// fp32, and for auto without bfloat16 instructions; throws ConfigError for bf16 without them.
torch::ScalarType backbone_dtype_for(TrainPrecision precision);
// Image pairs [B, 2, 3, H, W] with the channel innermost in memory, so that the model's
// [2B, 3, H, W] view of them is channels-last.
torch::Tensor pairs_channels_last(const torch::Tensor& pairs);

}  // namespace rpr
