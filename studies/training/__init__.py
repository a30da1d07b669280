"""Training libraries: the PPO recipes, model selection and policy export; the detector's data sets,
sampler and losses. Their command lines are ``studies/train_ppo.py`` and ``studies/train_detector.py``."""
