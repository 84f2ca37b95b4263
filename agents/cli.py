"""``fes-gym train``: the training sub-command (hooked into :mod:`fes_gym.cli`).

``add_train_parser(subparsers)`` adds the ``train`` parser and sets ``func=train_main``;
``python -m agents.cli train --config ...`` runs it without the main CLI.
"""

from __future__ import annotations

import argparse
import shlex
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from fes_gym.errors import ConfigError


def add_train_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add ``train`` to an ``argparse`` sub-parser collection; returns the new parser."""
    p = subparsers.add_parser(
        "train", help="train a Stable-Baselines3 agent from a YAML config",
        description="Train an SB3 agent on a fes-gym env (configs/agents/*.yaml). Writes model.zip, "
                    "vecnormalize.pkl, config.yaml, progress.csv, eval.csv, training_curves.png and "
                    "train_info.json to --out.")
    p.add_argument("--config", required=True, type=Path,
                   help="training config (YAML); a relative path missing here is looked up among the configs "
                        "shipped with fes-gym (configs/agents/...)")
    p.add_argument("--out", type=Path, default=None,
                   help="output folder (default: runs/<config name>-seed<seed>)")
    p.add_argument("--seed", type=int, default=None, help="override the config's seed")
    p.add_argument("--n-timesteps", type=int, default=None, help="override the config's n_timesteps")
    p.add_argument("--resume", type=Path, default=None,
                   help="continue from an output folder or a checkpoint .zip (n_timesteps is the total)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("-v", "--verbose", action="count", default=0, help="SB3 verbosity (print the logger)")
    p.set_defaults(func=train_main)
    return p


def config_path(path: Path) -> Path:
    """``path`` if it exists here, else the shipped config of that relative path (``configs/agents/...``,
    :func:`fes_gym.evaluation.config_paths.find_shipped`) when there is one, else ``path``."""
    from fes_gym.evaluation.config_paths import find_shipped

    return find_shipped(path) or path


def train_main(args: argparse.Namespace) -> int:
    """Run ``fes-gym train`` for parsed ``args``; returns the exit status."""
    from .config import load_config
    from .train import train

    try:
        cfg = load_config(config_path(args.config))
        seed = cfg.seed if args.seed is None else args.seed
        out = args.out or Path("runs") / f"{args.config.stem}-seed{seed}"
        result = train(cfg, out, seed=args.seed, n_timesteps=args.n_timesteps, resume=args.resume,
                       progress=not args.no_progress, verbose=args.verbose, command=shlex.join(sys.argv))
    except ConfigError as exc:
        print(f"fes-gym train: error: {exc}", file=sys.stderr)
        return 2
    from .train import eval_metric_names

    ev = result.evaluation or {}
    shown = eval_metric_names(cfg.env_id)[:2]  # the env's first headline metrics (units in their names)
    tracking = ", ".join(f"{name} {ev.get(name, float('nan')):.3g}" for name in shown)
    print(f"trained {result.timesteps} steps in {result.wall_s:.1f} s ({result.steps_per_s:.0f} steps/s); "
          f"held-out reward {ev.get('mean_reward', float('nan')):.2f}, {tracking} -> {result.out_dir}")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m agents.cli")
    add_train_parser(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
