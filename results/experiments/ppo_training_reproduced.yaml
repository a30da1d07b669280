name: ppo_training_reproduced
kind: reproduction
purpose: the shipped policy's lineage trained again from its recorded commands on the same machine
command: the recorded train_ppo.py commands of ppo_dw6yaw seed 0 and ppo_ftdw12 seed 1, --out changed
overrides: {}
seeds:
  training:
  - 0
  - 1
  selection:
  - 10000
  - 10019
  evaluation: {}
selection_rule: each run's own (see ppo_dw6yaw, ppo_ftdw12)
result:
  dw6yaw_s0:
    same_tensors: true
    same_evaluations: true
    command: python studies/train_ppo.py --recipe authors --seed 0 --steps 700000 --set training.max_steps=1000
      --set training.shaping=2.0 --set training.distance_weight=6 --set training.yaw_fraction=1.0 --out runs/repro_dw6yaw_s0
      --no-tensorboard --quiet
  ftdw12_s1:
    same_tensors: true
    same_evaluations: true
    command: python studies/train_ppo.py --recipe authors --init docs/results/ppo/dw6yaw/s0/policy.pt --seed 1 --steps
      240000 --eval-every 30000 --set training.max_steps=1000 --set training.shaping=2.0 --set training.distance_weight=12
      --set training.yaw_fraction=1.0 --out runs/repro_ftdw12_s1 --no-tensorboard --quiet
  headline: 'both reruns: the same tensors and the same selection evaluations, bit for bit; the second ends in the
    shipped weights'
regenerate:
  train:
  - python studies/train_ppo.py --recipe authors --seed 0 --steps 700000 --set training.max_steps=1000 --set training.shaping=2.0
    --set training.distance_weight=6 --set training.yaw_fraction=1.0 --out runs/repro_dw6yaw_s0 --no-tensorboard
    --quiet
  - python studies/train_ppo.py --recipe authors --init docs/results/ppo/dw6yaw/s0/policy.pt --seed 1 --steps 240000
    --eval-every 30000 --set training.max_steps=1000 --set training.shaping=2.0 --set training.distance_weight=12
    --set training.yaw_fraction=1.0 --out runs/repro_ftdw12_s1 --no-tensorboard --quiet
