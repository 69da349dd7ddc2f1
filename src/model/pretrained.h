#pragma once
// ImageNet-pretrained backbones from torchvision. tools/export_torchvision_backbone.py writes a
// torchvision ResNet as a TorchScript file (its core, in Python:
//   model = torchvision.models.resnet18(weights="IMAGENET1K_V1").eval()
//   torch.jit.script(model).save("resnet18_imagenet.pt")
// ); the parameters and buffers of that module carry torchvision's state_dict keys, which are
// our Backbone's keys (model/backbone.h). (torch.save of a state_dict is not readable from
// libtorch 1.13 C++; a TorchScript module is.)

#include <string>
#include <vector>

#include "model/backbone.h"

namespace rpr {

// What load_pretrained_backbone did, for the log.
struct PretrainedReport {
  std::string path;
  std::vector<std::string> loaded;   // backbone keys copied from the file
  std::vector<std::string> missing;  // backbone keys the file lacks (left as initialised)
  std::vector<std::string> unused;   // file keys the backbone lacks (torchvision's fc.*)
};

// Copies the file's tensors into the backbone's parameters and buffers, key by key. Throws
// InputError naming the file when it is not a TorchScript module, when a key's shape differs
// (listing every such key with both shapes: e.g. a width or stem other than torchvision's), or
// when no key at all matches (not a ResNet of this kind). Missing and unused keys are reported.
PretrainedReport load_pretrained_backbone(const std::string& path, BackboneImpl& backbone);

}  // namespace rpr
