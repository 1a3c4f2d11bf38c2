"""Learning the one-action jump policy: target sampling, reward, PPO, per-target CMA-ES search,
distillation into the network, the training loop and its presets."""
