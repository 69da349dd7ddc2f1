#include "model/pretrained.h"

#include <torch/script.h>

#include <map>

#include "model/checkpoint.h"
#include "util/error.h"
#include "util/files.h"

namespace rpr {

PretrainedReport load_pretrained_backbone(const std::string& path, BackboneImpl& backbone) {
  if (!is_file(path)) throw InputError(str_cat(path, ": no such file (model.pretrained)"));
  torch::jit::Module file;
  try {
    file = torch::jit::load(path, torch::kCPU);
  } catch (const c10::Error& e) {
    throw InputError(str_cat(path,
                             ": not a TorchScript module (export torchvision weights with "
                             "tools/export_torchvision_backbone.py): ",
                             e.what_without_backtrace()));
  }
  std::map<std::string, torch::Tensor> stored;
  for (const auto& item : file.named_parameters(/*recurse=*/true)) stored[item.name] = item.value;
  for (const auto& item : file.named_buffers(/*recurse=*/true)) stored[item.name] = item.value;

  std::map<std::string, torch::Tensor> model;
  for (const auto& item : backbone.named_parameters(true)) model[item.key()] = item.value();
  for (const auto& item : backbone.named_buffers(true)) model[item.key()] = item.value();

  PretrainedReport report;
  report.path = path;
  StateMismatch mismatch;
  for (const auto& [key, tensor] : model) {
    const auto it = stored.find(key);
    if (it == stored.end()) {
      report.missing.push_back(key);
    } else if (!it->second.sizes().equals(tensor.sizes())) {
      mismatch.shape_differs.push_back(
          str_cat(key, ": file ", it->second.sizes(), ", backbone ", tensor.sizes()));
    } else {
      report.loaded.push_back(key);
    }
  }
  for (const auto& item : stored) {
    if (model.count(item.first) == 0) report.unused.push_back(item.first);
  }
  if (!mismatch.empty()) {
    throw InputError(str_cat(path, ": pretrained weights do not fit the backbone (resnet",
                             backbone.options().depth, ", width ", backbone.options().width,
                             ", stem ", to_string(backbone.options().stem),
                             "): ", mismatch.describe()));
  }
  if (report.loaded.empty()) {
    throw InputError(str_cat(path,
                             ": no tensor matches a backbone key (expected torchvision "
                             "ResNet names such as conv1.weight, layer1.0.bn1.running_mean)"));
  }
  torch::NoGradGuard no_grad;
  for (const std::string& key : report.loaded) model.at(key).copy_(stored.at(key));
  return report;
}

}  // namespace rpr
