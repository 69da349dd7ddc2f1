# Paper-like training on Cambridge Landmarks ShopFacade (issue 4): ResNet-18 from torchvision's ImageNet weights, 256-d
# descriptors, training pairs at frustum overlap >= 0.3 within the train split, 224x224 crops of
# images resized to 256 px (shorter side), colour jitter, Adam 1e-4 with a step schedule.
# Needs the dataset at dataset.root (change it to where your copy lives) and the ImageNet
# backbone exported once with:
#   /usr/bin/python3 tools/export_torchvision_backbone.py --arch resnet18 --out /data/pretrained/resnet18_imagenet.pt
# Check: rpr train --config configs/cambridge_ShopFacade.yaml --dry-run
# Run:   rpr train --config configs/cambridge_ShopFacade.yaml --out runs/cambridge_ShopFacade
#        (all cores; distributed: tools/launch_local.sh N rpr train --config ... --out ...)
seed: 1
threads: 0                  # torch threads (0: all cores)
dataset:
  format: cambridge
  root: /data/cambridge/ShopFacade
  # The default camera is 852x480; original 1920x1080 images scale it (f 744.375 -> 1677).
  scale_intrinsics: true
train:
  min_overlap: 0.3          # training (and validation) pairs: overlap in [min_overlap, max_overlap]
  max_overlap: 1.0
  epochs: 30
  steps_per_epoch: 2000     # steps per epoch (each epoch draws a new order of all pairs)
  lr: 1.0e-4
  weight_decay: 1.0e-5
  schedule: step            # constant | step | cosine
  step_epochs: 10
  step_gamma: 0.5
  warmup_steps: 500
  checkpoint_every_steps: 1000
  log_every: 50
validation:
  mode: fraction            # the train split has one sequence: 10% of the pairs validate
  fraction: 0.1
  max_pairs: 2000
images:
  train: {width: 224, height: 224, resize_mode: shorter_side, resize: 256, crop: random,
          scale_min: 0.9, scale_max: 1.0, brightness: 0.3, contrast: 0.3, saturation: 0.3,
          hue: 0.05}
  eval: {width: 224, height: 224, resize_mode: shorter_side, resize: 256, crop: center}
loader:
  batch_size: 32            # pairs per process and step
  workers: 4
  swap_probability: 0.5     # pair swap with the inverted label
model:
  type: siamese
  backbone: {depth: 18, width: 64, stem: standard}
  descriptor_dim: 256
  decoder_hidden: [512, 256]
  pretrained: /data/pretrained/resnet18_imagenet.pt
loss:
  form: squared             # alpha^2 + beta^2 + exp(-alpha^2) L_t + exp(-beta^2) L_q
  init_alpha: 1.0
  init_beta: 1.0
