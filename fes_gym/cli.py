"""The ``fes-gym`` command line: ``list``, ``evaluate``, ``benchmark``, ``reproduce`` (and ``train`` from :mod:`agents`).

::

    fes-gym list [envs|subjects|tasks|policies|metrics ...]
    fes-gym evaluate --env fes_gym/KneeFES-v0 --policy pd nmpc --subject kirsch2016/P1 \\
        --task ch4_step --seeds 0 1 --model-subject same kirsch2016/P2 --out results/step
    fes-gym evaluate --config configs/examples/mismatch.yaml --out results/mismatch
    fes-gym benchmark [--out DIR] [--config configs/benchmark.yaml] [--quick]
    fes-gym reproduce [--only NAME ...] [--out DIR] [--force]
    fes-gym evaluate|benchmark|reproduce ... --workers 2          # runs in 2 local processes
    fes-gym evaluate|benchmark|reproduce ... --executor ray [--address auto]   # runs as Ray tasks

Bad arguments exit with status 2 and a message naming the problem and the allowed values; runs
that fail under ``--keep-going`` (always for ``benchmark`` and ``reproduce``) make the status 1, as
does an acceptance claim of a reproduce config that the results do not meet.
"""

from __future__ import annotations

import argparse
import inspect
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import yaml

from .errors import ConfigError

LIST_SECTIONS = ("envs", "subjects", "tasks", "policies", "metrics")


def _first_line(obj: Any) -> str:
    doc = inspect.getdoc(obj) or ""
    return doc.strip().splitlines()[0] if doc.strip() else ""


def _list_lines(section: str) -> list[str]:
    if section == "envs":
        import fes_gym

        return [f"  {env_id:24s} {fes_gym.registry.env_variant(env_id).summary}" for env_id in fes_gym.env_ids()]
    if section == "subjects":
        from .subjects import list_subjects, load_subject

        return [f"  {sid:24s} {(load_subject(sid).description.strip().splitlines() or [''])[0]}"
                for sid in list_subjects()]
    if section == "tasks":
        from .registry import PLANTS, load_entry

        # a task names its duration; its chapter and whether it needs a motor where it has them
        return [f"  {name:24s} {record.name}, {task.duration:g} s"
                f"{f', ch. {task.chapter}' if getattr(task, 'chapter', None) else ''}"
                f"{' (hybrid only)' if getattr(task, 'hybrid_only', False) else ''}"
                for record in PLANTS.values() for name, task in load_entry(record.tasks).items()]
    if section == "policies":
        from .evaluation.policies import POLICY_PREFIXES, load_prefix_providers
        from .registry import policy_library

        POLICIES, policy_class = policy_library().POLICIES, policy_library().policy_class

        lines = []
        for name in POLICIES:
            try:
                text = _first_line(policy_class(name))
            except Exception as exc:  # a controller still being written
                text = f"(not importable yet: {type(exc).__name__})"
            lines.append(f"  {name:24s} {text}")
        try:
            load_prefix_providers()
        except ConfigError as exc:
            lines.append(f"  (prefixed specs unavailable: {exc})")
        lines += [f"  {prefix + ':PATH':24s} trained agent, loaded by {getattr(loader, '__module__', '?')}"
                  for prefix, loader in sorted(POLICY_PREFIXES.items())]
        return lines
    from .evaluation.metrics import metric_kinds, metric_table

    return [f"  {name:24s} [{kind}] {_first_line(fn)}"
            for kind in metric_kinds() for name, fn in metric_table(kind).items()]


def cmd_list(args: argparse.Namespace) -> int:
    unknown = [w for w in args.what if w not in LIST_SECTIONS]
    if unknown:
        raise ConfigError(f"unknown section(s) {unknown}; allowed: {list(LIST_SECTIONS)}")
    for section in args.what or LIST_SECTIONS:
        print(f"{section}:")
        print("\n".join(_list_lines(section)))
    return 0


def _policy_arg(text: str) -> Any:
    """A policy flag: a name / prefixed spec, or an inline YAML mapping ``{name: pd, config: {...}}``."""
    return yaml.safe_load(text) if text.lstrip().startswith("{") else text


def _env_kwargs(pairs: Sequence[str]) -> dict[str, Any]:
    out = {}
    for pair in pairs:
        key, sep, value = pair.partition("=")
        if not sep or not key:
            raise ConfigError(f"--env-kwarg expects KEY=VALUE (VALUE in YAML, e.g. fatigue=false), got {pair!r}")
        out[key] = yaml.safe_load(value)
    return out


def _print_result(result: Any) -> int:
    from .evaluation.report import summary_table

    if result.records:
        print("\n".join(summary_table(result.records, result.config.summary_metrics)))
    for s in result.skipped:
        print(f"skipped {s['policy']} ({s['sweep']}): {s['reason']}")
    for f in result.failed:
        print(f"failed {f['run_id']}: {f['error']}")
    print(f"{len(result.ran)} runs simulated, {len(result.reused)} reused; results in {result.out_dir}")
    print(f"report: {result.summary_path}")
    return 1 if result.failed else 0


_SWEEP_FLAGS = ("env", "policy", "subject", "task", "seeds", "model_subject", "env_kwarg", "ss_window")


def cmd_evaluate(args: argparse.Namespace) -> int:
    from .evaluation import load_config, run_experiment, single_sweep_config

    given = [f"--{f.replace('_', '-')}" for f in _SWEEP_FLAGS if getattr(args, f) is not None]
    if args.config is not None:
        if given:
            raise ConfigError(f"--config describes the sweep itself; drop {given} or drop --config")
        cfg = load_config(args.config)
    else:
        if args.env is None or args.policy is None:
            raise ConfigError("evaluate needs --config FILE, or at least --env and --policy (see `fes-gym list`)")
        experiment: dict[str, Any] = {}
        for key in ("failure_bound_deg", "failure_hold_s", "metrics"):
            if getattr(args, key) is not None:
                experiment[key] = getattr(args, key)
        cfg = single_sweep_config(
            args.env, [_policy_arg(p) for p in args.policy], subjects=args.subject or [None],
            tasks=args.task or [None], seeds=args.seeds if args.seeds is not None else [0],
            model_subjects=[None if m.lower() in ("same", "none") else m for m in (args.model_subject or ["same"])],
            env_kwargs=_env_kwargs(args.env_kwarg or []), ss_window=args.ss_window, name=args.name, **experiment)
    out = Path(args.out) if args.out else Path("results") / cfg.name
    with _executor(args) as executor:
        result = run_experiment(cfg, out, force=args.force, keep_going=args.keep_going,
                                progress=not args.no_progress, plots=not args.no_plots, executor=executor)
    return _print_result(result)


def cmd_benchmark(args: argparse.Namespace) -> int:
    from .evaluation import run_benchmark

    with _executor(args) as executor:
        result = run_benchmark(args.out, args.config, quick=args.quick, force=args.force,
                               progress=not args.no_progress, executor=executor)
    return _print_result(result)


def cmd_reproduce(args: argparse.Namespace) -> int:
    import time

    from .evaluation.reproduce import run_reproduction

    start = time.perf_counter()
    with _executor(args) as executor:
        result = run_reproduction(args.out, configs=args.configs, only=args.only, force=args.force,
                                  progress=not args.no_progress, plots=not args.no_plots, executor=executor)
    for report in result.reports:
        status = f"{len(report.ran)} simulated, {len(report.records) - len(report.ran)} reused"
        if report.missing:
            status += f", {len(report.missing)} missing"
        if report.failed:
            status += f", {len(report.failed)} failed"
        print(f"{report.name}: {len(report.records)} runs ({status})")
    failed = result.checks(False)
    for check in failed:
        print(f"acceptance not met: {check}")
    for check in result.checks(None):
        print(f"acceptance not checked (no results yet): {check}")
    print(f"wall time {time.perf_counter() - start:.1f} s; report: {', '.join(str(p) for p in result.report_paths)}")
    return 1 if failed or any(r.failed for r in result.reports) else 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="fes-gym", description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("list", help="registered envs, subjects, tasks, policies and metrics")
    p.add_argument("what", nargs="*", metavar="SECTION",
                   help=f"sections to print (default: all of {', '.join(LIST_SECTIONS)})")
    p.set_defaults(func=cmd_list)

    p = sub.add_parser("evaluate", help="run policies x envs x subjects x tasks x seeds and write a report")
    p.add_argument("--config", help="YAML experiment file (instead of the sweep flags); a relative path missing "
                                    "here is looked up among the shipped configs (configs/...)")
    p.add_argument("--env", nargs="+", help="env ids (fes-gym list envs)")
    p.add_argument("--policy", nargs="+", help="policy names, PREFIX:PATH specs or inline YAML {name, config, label}")
    p.add_argument("--subject", nargs="+", help="plant subjects (default: the env's)")
    p.add_argument("--task", nargs="+", help="task names (default: the env's)")
    p.add_argument("--seeds", nargs="+", type=int, help="episode seeds (default: 0)")
    p.add_argument("--model-subject", nargs="+",
                   help="subjects of the model-based controllers' models ('same': the plant's; default same)")
    p.add_argument("--env-kwarg", nargs="+", metavar="KEY=VALUE", help="env keyword arguments, e.g. fatigue=false duration=20")
    p.add_argument("--ss-window", nargs=2, type=float, metavar=("START", "END"),
                   help="steady-state window in s (default: the task's)")
    p.add_argument("--failure-bound-deg", type=float, help="time_to_failure error bound (deg, default 5)")
    p.add_argument("--failure-hold-s", type=float, help="time_to_failure hold (s, default 2)")
    p.add_argument("--metrics", nargs="+", help="metrics to compute (default: all; fes-gym list metrics)")
    p.add_argument("--name", default="evaluate", help="experiment name (report title, default folder)")
    p.add_argument("--out", help="output folder (default: results/<name>)")
    p.add_argument("--keep-going", action="store_true", help="record runs that raise and continue")
    _common(p)
    p.set_defaults(func=cmd_evaluate)

    p = sub.add_parser("benchmark", help="the paper controllers on the knee tasks (configs/benchmark.yaml; cycling: --config configs/benchmark_cycle.yaml)")
    p.add_argument("--config", help="benchmark config (default: configs/benchmark.yaml; a relative path missing "
                                    "here is looked up among the shipped configs)")
    p.add_argument("--out", help="output folder (default: results/benchmark[-quick])")
    p.add_argument("--quick", action="store_true", help="shortened episodes (each sweep's quick overrides)")
    _common(p, plots=False)
    p.set_defaults(func=cmd_benchmark)

    p = sub.add_parser("reproduce", help="the dissertations' knee, cycling, walker, sit-to-stand and gait experiments beside "
                       "their numbers (REPRODUCTION.md)")
    p.add_argument("--only", nargs="+", metavar="NAME",
                   help="experiments to run (config file stems), opt-in ones included; the report still covers "
                        "all, from stored runs (default: every experiment but the opt-in ones)")
    p.add_argument("--out", help="results folder, where REPRODUCTION.md is written (default: results/reproduce "
                                 "in the working directory; run from the root of a git checkout without --out "
                                 "or --configs, also the checkout's REPRODUCTION.md)")
    p.add_argument("--configs", help="folder of reproduce configs (default: configs/reproduce, here or shipped)")
    _common(p)
    p.set_defaults(func=cmd_reproduce)
    _add_provided_subcommands(sub)
    return parser


SUBCOMMAND_PROVIDERS: list[str] = ["agents.cli:add_train_parser", "agents.sweep:add_sweep_parsers"]
"""``"module:function"`` hooks that add sub-commands: ``function(subparsers)`` adds parsers whose
``func`` default takes the parsed args and returns the exit status (``fes-gym train``,
``train-sweep``, ``search``). Missing modules are ignored."""


def _add_provided_subcommands(sub: Any) -> None:
    import importlib

    for hook in SUBCOMMAND_PROVIDERS:
        module, _, func = hook.partition(":")
        try:
            getattr(importlib.import_module(module), func)(sub)
        except ModuleNotFoundError as exc:
            if exc.name is None or not module.startswith(exc.name):
                print(f"fes-gym: warning: {hook} unavailable: {exc}", file=sys.stderr)
        except Exception as exc:  # a broken provider must not take list/evaluate down with it
            print(f"fes-gym: warning: {hook} unavailable: {type(exc).__name__}: {exc}", file=sys.stderr)


def _common(p: argparse.ArgumentParser, plots: bool = True) -> None:
    p.add_argument("--force", action="store_true", help="rerun runs that already finished")
    p.add_argument("--no-progress", action="store_true", help="no progress bars")
    if plots:
        p.add_argument("--no-plots", action="store_true", help="skip the PNG figures")
    from .evaluation.executors import add_executor_options

    add_executor_options(p)


def _executor(args: argparse.Namespace) -> Any:
    """The executor of the parsed options, as a context manager (a null one for the serial path)."""
    from .evaluation.executors import executor_from_args

    return executor_from_args(args)


SHIPPED_ARGS: dict[str, tuple[str, bool]] = {"evaluate": ("config", False), "benchmark": ("config", False),
                                             "reproduce": ("configs", True)}
"""Sub-command -> (its path option, whether a folder): a relative path missing in the working
directory is the shipped one (``fes-gym train`` does the same in :mod:`agents.cli`)."""


def _resolve_shipped(args: argparse.Namespace) -> None:
    from .evaluation.config_paths import find_shipped

    name, directory = SHIPPED_ARGS.get(args.command, ("", False))
    found = find_shipped(getattr(args, name), directory) if getattr(args, name, None) is not None else None
    if found is not None:  # else the command says that the path is missing
        setattr(args, name, str(found))


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``fes-gym`` console script; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        _resolve_shipped(args)
        return args.func(args)
    except ConfigError as exc:
        print(f"fes-gym {args.command}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
