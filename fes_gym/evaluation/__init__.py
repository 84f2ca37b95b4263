"""The evaluation harness: run policies on envs, compute metrics, write results, plots and a report.

Python API and the ``fes-gym`` command line (:mod:`fes_gym.cli`) share one runner::

    from fes_gym.evaluation import evaluate
    result = evaluate("fes_gym/KneeFES-v0", ["pd", "nmpc"], "results/step", subjects="kirsch2016/P1",
                      tasks="ch4_step", seeds=[0, 1], model_subjects=[None, "kirsch2016/P2"])
    print(result.summary_path.read_text())

Modules: :mod:`.config` (YAML schema and validation), :mod:`.policies` (policy specs, the
pluggable prefix factory, applicability, model instances), :mod:`.runner` (planning, episodes,
resume), :mod:`.metrics` (the metric kinds of the plant registry; tables in :mod:`.metric_common`,
:mod:`.knee_metrics`, :mod:`.cycle_metrics`), :mod:`.results` (files), :mod:`.plots` (with
:mod:`.knee_plots`, :mod:`.cycle_plots`), :mod:`.report` (summary.md) and the reproduction
(:mod:`.reproduce`).
"""

from .config import ExperimentConfig, SweepConfig, config_from_mapping, load_config, single_sweep_config
from .metrics import MetricParams, compute_metrics, env_metric_kind, headline_metrics, list_metrics, metric_table
from .policies import POLICY_PREFIXES, PolicySpec, build_policy, make_model, parse_policy_spec, register_policy_prefix
from .results import load_trajectory
from .runner import (
    ExperimentResult,
    RunSpec,
    default_benchmark_config,
    evaluate,
    plan,
    run_benchmark,
    run_episode,
    run_experiment,
)

__all__ = [
    "ExperimentConfig", "SweepConfig", "config_from_mapping", "load_config", "single_sweep_config",
    "MetricParams", "compute_metrics", "env_metric_kind", "headline_metrics", "list_metrics", "metric_table",
    "make_model", "POLICY_PREFIXES", "PolicySpec", "build_policy", "parse_policy_spec",
    "register_policy_prefix", "load_trajectory",
    "ExperimentResult", "RunSpec", "default_benchmark_config", "evaluate", "plan", "run_benchmark",
    "run_episode", "run_experiment",
]
