#!/usr/bin/env python3
"""Export a torchvision ResNet as a TorchScript file that `model.pretrained: FILE` loads.

The core is two lines (torchvision >= 0.13):

    model = torchvision.models.resnet18(weights="IMAGENET1K_V1").eval()
    torch.jit.script(model).save("resnet18_imagenet.pt")

The scripted module's parameters and buffers carry torchvision's state_dict keys (conv1.weight,
layer1.0.bn1.running_mean, ...), which are the keys of rpr's C++ Backbone; the classifier fc.*
is reported as unused when loading. (A torch.save()d state_dict is not readable from libtorch
1.13 C++; a TorchScript module is.)

Usage:
    python3 tools/export_torchvision_backbone.py --arch resnet18 --weights IMAGENET1K_V1 \
        --out resnet18_imagenet.pt
    # --weights none: random initialisation (no download); any name torchvision accepts
    # (IMAGENET1K_V1, IMAGENET1K_V2, DEFAULT) downloads into torch's cache.
Use Debian's python (/usr/bin/python3 with python3-torchvision) or any PyTorch >= 1.13.
"""

import argparse

import sys

try:
    import torch
    import torchvision
except ImportError as error:
    sys.exit(f"export_torchvision_backbone.py needs torch and torchvision: run it with Debian's /usr/bin/python3 (python3-torch, python3-torchvision, installed by "
             f"scripts/install_deps.sh); {sys.executable} cannot import them ({error})")

ARCHS = ("resnet18", "resnet34", "resnet50")


def export_backbone(model: torch.nn.Module, path: str) -> None:
    """Writes a torchvision ResNet (eval mode) as TorchScript."""
    torch.jit.script(model.eval()).save(path)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--arch", choices=ARCHS, default="resnet18")
    parser.add_argument("--weights", default="IMAGENET1K_V1",
                        help="torchvision weights name, or 'none' for random initialisation")
    parser.add_argument("--out", required=True, help="output TorchScript file")
    args = parser.parse_args()
    weights = None if args.weights.lower() == "none" else args.weights
    model = getattr(torchvision.models, args.arch)(weights=weights)
    export_backbone(model, args.out)
    keys = list(model.state_dict())
    print(f"wrote {args.out}: {args.arch}, weights {args.weights}, {len(keys)} tensors")


if __name__ == "__main__":
    main()
