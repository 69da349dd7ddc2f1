#include "train/compute_policy.h"

#include "util/cpu_features.h"
#include "util/error.h"

namespace rpr {

torch::ScalarType backbone_dtype_for(TrainPrecision precision) {
  const CpuBf16 cpu = cpu_bf16();
  switch (precision) {
    case TrainPrecision::kFloat32:
      return torch::kFloat;
    case TrainPrecision::kAuto:
      return cpu.native ? torch::kBFloat16 : torch::kFloat;
    case TrainPrecision::kBFloat16:
      if (!cpu.native) {
        throw ConfigError(
            str_cat("train.precision: bf16 needs a CPU with bfloat16 instructions "
                    "(AVX512_BF16 or AMX-BF16); this one has ",
                    cpu.detail, ". Use fp32, or auto (bf16 only where it is fast)"));
      }
      return torch::kBFloat16;
  }
  return torch::kFloat;
}

bool use_channels_last(ChannelsLast setting, int backbone_width) {
  if (backbone_width % 8 != 0) return false;
  switch (setting) {
    case ChannelsLast::kOff:
      return false;
    case ChannelsLast::kOn:
      return true;
    case ChannelsLast::kAuto:
      return cpu_avx512();
  }
  return false;
}

void to_channels_last(torch::nn::Module& module) {
  torch::NoGradGuard no_grad;
  for (torch::Tensor& p : module.parameters()) {
    if (p.dim() == 4) p.set_data(p.data().contiguous(torch::MemoryFormat::ChannelsLast));
  }
}

torch::Tensor pairs_channels_last(const torch::Tensor& pairs) {
  return pairs.permute({0, 1, 3, 4, 2}).contiguous().permute({0, 1, 4, 2, 3});
}

}  // namespace rpr
