"""Stable-Baselines3 training and loading for fes-gym (``shared/design.md``, ``agents/``).

* :mod:`agents.vec_env`: SB3 ``VecEnv`` over any registered env's native vector env (same-step autoreset).
* :mod:`agents.allocation`: allocation mode (outer law + observers + FES/motor split).
* :mod:`agents.config`: YAML training configs; :mod:`agents.train`: the trainer (its held-out
  evaluation scores with the evaluation harness's metrics).
* :mod:`agents.policy`: :class:`~agents.policy.TrainedPolicy` for the evaluation harness.
* :mod:`agents.cli`: the ``fes-gym train`` sub-command.
* :mod:`agents.rl_zoo`: the RL Baselines3 Zoo files (``configs/rl_zoo/``) and their env wrapper.

Submodules import Stable-Baselines3 and torch; import them explicitly.
"""
