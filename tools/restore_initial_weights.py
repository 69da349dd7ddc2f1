#!/usr/bin/env python3
"""Copies the tensors of an rpr model file whose names contain one of the given parts from
another rpr model file (same options), leaving every other tensor as it is.

Used once (README, "A scene-agnostic model"): models/synth_multiroom.pt was trained before the
trainer's fix for parameters the loss does not reach (stage 4 and the retrieval descriptor's head
with the correlation decoder on stage 3). Trained on two processes, those got zero gradients and
Adam's weight decay shrank them to subnormal values, so every descriptor was 0 and rpr reloc
refused the model. The fixed trainer leaves them at their initial values, which the one-step run
below writes (the same seed and options, so the same initial values). Every subnormal entry
left in the model (|x| < 1.2e-38: decoder weights of inputs that are always zero, decayed) is
set to 0, which is how rpr reads them anyway (util/float_env.h), so that other readers of the
file (PyTorch, rpr with RPR_FLUSH_SUBNORMALS=0) do not pay for them either:

  rpr train --config models/synth_multiroom.yaml --stop-after 1 --set threads=1 --out RUN
  rpr export --checkpoint RUN/checkpoints/last.pt --out RUN/model.pt
  /usr/bin/python3 tools/restore_initial_weights.py models/synth_multiroom.pt RUN/model.pt \
      OUT.pt backbone.layer4. descriptor.

usage: restore_initial_weights.py MODEL SOURCE OUT PART [PART ...]
"""
import sys

import torch


def main() -> int:
    if len(sys.argv) < 5:
        print(__doc__, file=sys.stderr)
        return 2
    model_path, source_path, out_path = sys.argv[1:4]
    parts = sys.argv[4:]
    model = torch.jit.load(model_path)
    source = torch.jit.load(source_path)
    source_tensors = dict(source.named_parameters())
    source_tensors.update(dict(source.named_buffers()))
    copied = 0
    with torch.no_grad():
        for name, tensor in list(model.named_parameters()) + list(model.named_buffers()):
            if not any(part in name for part in parts):
                continue
            if name not in source_tensors:
                print(f"error: {source_path} has no tensor {name}", file=sys.stderr)
                return 1
            other = source_tensors[name]
            if other.shape != tensor.shape:
                print(f"error: {name}: {tuple(other.shape)} in {source_path}, "
                      f"{tuple(tensor.shape)} in {model_path}", file=sys.stderr)
                return 1
            tensor.copy_(other)
            copied += 1
        tiny = torch.finfo(torch.float32).tiny
        zeroed = 0
        for _, tensor in list(model.named_parameters()) + list(model.named_buffers()):
            if tensor.dtype != torch.float32:
                continue
            subnormal = (tensor != 0) & (tensor.abs() < tiny)
            zeroed += int(subnormal.sum())
            tensor[subnormal] = 0
    if copied == 0:
        print(f"error: no tensor of {model_path} matches {parts}", file=sys.stderr)
        return 1
    torch.jit.save(model, out_path)
    print(f"{out_path}: {copied} tensors from {source_path}, the others from {model_path}; "
          f"{zeroed} subnormal entries set to 0")
    return 0


if __name__ == "__main__":
    sys.exit(main())
