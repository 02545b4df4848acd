"""Baselines of the paper: CPG-RBF + PI^BB (here), DNN + PPO and DNN + DroQ."""
