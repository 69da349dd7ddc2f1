#!/usr/bin/env python3
"""The PyTorch (Python) peer of rpr's training benchmark (bench/bench_train.cpp).

Trains the same Siamese relative pose regressor as `rpr train` -- a torchvision ResNet-18
backbone (optionally narrowed, with the light stem), global pooling, a linear descriptor,
L2-normalised and scaled by sqrt(D), an MLP decoder on [d_anchor, d_query] with translation
and quaternion heads, the learned-weight loss and Adam -- on the same pair file and images, with
the same batch size and threads, written the way a PyTorch user would write it (PIL decoding and
torchvision transforms in a DataLoader with worker processes). Prints CSV lines

    preset,mode,pairs_per_s

with mode "python_e2e" (DataLoader + forward + backward + step) and "python_compute"
(forward + backward + step on in-memory tensors).

Run with Debian's interpreter (/usr/bin/python3: python3-torch, python3-torchvision):
    /usr/bin/python3 tools/bench_peer_pytorch.py --scene DIR --pairs pairs.npy --threads 2
"""
import argparse
import gc
import json
import math
import os
import time

import sys

try:
    import numpy as np
    import torch
    import torch.nn as nn
    import torch.nn.functional as F
    import torchvision
    from PIL import Image
    from torchvision import transforms
    from torchvision.models.resnet import BasicBlock
except ImportError as error:
    sys.exit(f"bench_peer_pytorch.py needs numpy, torch, torchvision and PIL: run it with Debian's /usr/bin/python3 (python3-numpy, python3-torch, python3-torchvision, installed by "
             f"scripts/install_deps.sh); {sys.executable} cannot import them ({error})")

# name: (backbone width, light stem, output width, output height, resize (shorter side), batch)
PRESETS = {
    "resnet18_224": (64, False, 224, 224, 256, 8),
    "quick": (16, True, 96, 72, 72, 32),
}


def make_backbone(width, light):
    net = torchvision.models.resnet18(weights=None)
    if width != 64 or light:
        net.inplanes = width
        if light:
            net.conv1 = nn.Conv2d(3, width, 3, 2, 1, bias=False)
            net.maxpool = nn.Identity()
        else:
            net.conv1 = nn.Conv2d(3, width, 7, 2, 3, bias=False)
        net.bn1 = nn.BatchNorm2d(width)
        net.layer1 = net._make_layer(BasicBlock, width, 2)
        net.layer2 = net._make_layer(BasicBlock, 2 * width, 2, stride=2)
        net.layer3 = net._make_layer(BasicBlock, 4 * width, 2, stride=2)
        net.layer4 = net._make_layer(BasicBlock, 8 * width, 2, stride=2)
    net.fc = nn.Identity()
    net.avgpool = nn.AdaptiveAvgPool2d(1)
    return net, 8 * width


class Siamese(nn.Module):
    def __init__(self, width, light, dim=256, hidden=(512, 256)):
        super().__init__()
        self.backbone, channels = make_backbone(width, light)
        self.descriptor = nn.Linear(channels, dim)
        layers, n = [], 2 * dim
        for h in hidden:
            layers += [nn.Linear(n, h), nn.ReLU(inplace=True)]
            n = h
        self.mlp = nn.Sequential(*layers)
        self.translation = nn.Linear(n, 3)
        self.rotation = nn.Linear(n, 4)
        self.scale = math.sqrt(dim)

    def forward(self, pairs):  # [B, 2, 3, H, W]
        b = pairs.shape[0]
        images = pairs.reshape(2 * b, *pairs.shape[2:])
        d = F.normalize(self.descriptor(self.backbone(images)), dim=1) * self.scale
        h = self.mlp(d.view(b, -1))
        return self.translation(h), self.rotation(h)


class PoseLoss(nn.Module):
    def __init__(self):
        super().__init__()
        self.alpha = nn.Parameter(torch.tensor(1.0))
        self.beta = nn.Parameter(torch.tensor(1.0))

    def forward(self, t_hat, q_hat, t, q):
        q_hat = F.normalize(q_hat, dim=1)
        lt = (t - t_hat).norm(dim=1).mean()
        lq = torch.minimum((q - q_hat).norm(dim=1), (q + q_hat).norm(dim=1)).mean()
        return (self.alpha ** 2 + self.beta ** 2 + torch.exp(-self.alpha ** 2) * lt
                + torch.exp(-self.beta ** 2) * lq)


class Pairs(torch.utils.data.Dataset):
    def __init__(self, scene, records, names, size, resize):
        self.scene, self.records, self.names = scene, records, names
        self.transform = transforms.Compose([
            transforms.Resize(resize),
            transforms.CenterCrop((size[1], size[0])),
            transforms.ColorJitter(0.3, 0.3, 0.3, 0.05),
            transforms.ToTensor(),
            transforms.Normalize([0.485, 0.456, 0.406], [0.229, 0.224, 0.225]),
        ])

    def __len__(self):
        return len(self.records)

    def image(self, index):
        path = os.path.join(self.scene, self.names[index] + ".color.png")
        return self.transform(Image.open(path).convert("RGB"))

    def __getitem__(self, i):
        r = self.records[i]
        images = torch.stack([self.image(int(r["anchor"])), self.image(int(r["query"]))])
        t = torch.tensor([r["tx"], r["ty"], r["tz"]], dtype=torch.float32)
        q = torch.tensor([r["qw"], r["qx"], r["qy"], r["qz"]], dtype=torch.float32)
        return images, t, q


CHANNELS_LAST = False


def step(model, loss_fn, adam, images, t, q):
    if CHANNELS_LAST:  # [B, 2, 3, H, W] with the channel innermost in memory
        images = images.permute(0, 1, 3, 4, 2).contiguous().permute(0, 1, 4, 2, 3)
    adam.zero_grad()
    t_hat, q_hat = model(images)
    loss = loss_fn(t_hat, q_hat, t, q)
    loss.backward()
    adam.step()
    return loss.item()


def rate(fn, batch, warmup, steps):
    for _ in range(warmup):
        fn()
    start = time.perf_counter()
    for _ in range(steps):
        fn()
    return steps * batch / (time.perf_counter() - start)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--scene", required=True, help="7-Scenes layout scene (rpr synth output)")
    parser.add_argument("--pairs", required=True, help="pair file (.npy) of the train split")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--workers", type=int, default=2, help="DataLoader worker processes")
    parser.add_argument("--steps", type=int, default=10)
    parser.add_argument("--warmup", type=int, default=2)
    parser.add_argument("--presets", default="resnet18_224,quick")
    parser.add_argument("--channels-last", action="store_true",
                        help="NHWC weights and batches (as rpr's train.channels_last)")
    args = parser.parse_args()

    global CHANNELS_LAST
    CHANNELS_LAST = args.channels_last
    torch.set_num_threads(args.threads)
    torch.manual_seed(0)
    records = np.load(args.pairs)
    with open(os.path.splitext(args.pairs)[0] + ".json") as f:
        names = json.load(f)["anchor_frames"]
    for preset in args.presets.split(","):
        width, light, w, h, resize, batch = PRESETS[preset]
        model = Siamese(width, light)
        loss_fn = PoseLoss()
        adam = torch.optim.Adam(list(model.parameters()) + list(loss_fn.parameters()), lr=1e-4)
        model.train()
        if args.channels_last:
            model = model.to(memory_format=torch.channels_last)
        parameters = sum(p.numel() for p in model.parameters())

        data = Pairs(args.scene, records, names, (w, h), resize)
        loader = torch.utils.data.DataLoader(data, batch_size=batch, shuffle=True,
                                             num_workers=args.workers, drop_last=True,
                                             persistent_workers=False, prefetch_factor=4)
        batches = iter(loader)

        def e2e():
            nonlocal batches
            try:
                images, t, q = next(batches)
            except StopIteration:
                batches = iter(loader)
                images, t, q = next(batches)
            step(model, loss_fn, adam, images, t, q)

        e2e_rate = rate(e2e, batch, args.warmup, args.steps)
        batches = None  # stops the worker processes before the compute measurement
        gc.collect()
        images = torch.randn(batch, 2, 3, h, w)
        t = torch.randn(batch, 3)
        q = F.normalize(torch.randn(batch, 4), dim=1)
        compute_rate = rate(lambda: step(model, loss_fn, adam, images, t, q), batch, args.warmup,
                            args.steps)
        print(f"{preset},python{'_cl' if args.channels_last else ''}_e2e,{e2e_rate:.2f},{parameters}", flush=True)
        print(f"{preset},python{'_cl' if args.channels_last else ''}_compute,{compute_rate:.2f},{parameters}", flush=True)


if __name__ == "__main__":
    main()
