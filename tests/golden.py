"""Golden trajectories: fingerprints of every registered env's behaviour, recorded before refactors.

``python tests/golden.py`` (re)writes ``tests/data/golden.json`` (``--new``: records only the cases
the file lacks, e.g. a new env's, and keeps every recorded one as it is); ``tests/test_golden.py``
replays every case and asserts the same fingerprint bit for bit. A case is a short run of one env
id with one subject and one seed: random actions through the single env, random actions through
the native vector env (three sub-envs, crossing NEXT_STEP autoresets), one paper controller
through the harness, and each shipped model through the harness. The fingerprint of a run is the
SHA-256 of every recorded array (observations, rewards, flags, each info key, actions), so any
change of behaviour, down to the last bit, shows up with the key that changed. Recording again is
only right when a change of behaviour is intended and explained in its commit.
"""

from __future__ import annotations

import hashlib
import json
import sys
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
GOLDEN_FILE = ROOT / "tests" / "data" / "golden.json"
SEEDS = (0, 1, 2)
SUBJECTS = {
    "fes_gym/KneeFES-v0": ("kirsch2016/P1", "kirsch2016/SCI"),
    "fes_gym/KneeHybrid-v0": ("kirsch2016/P2", "kirsch2016/SCI"),
    "fes_gym/Cycle-v0": ("cousin2019/AB", "cousin2019/SCI"),
    "fes_gym/SplitCrankCycle-v0": ("cousin2019/AB", "cousin2019/SCI"),
    "fes_gym/SitToStand-v0": ("molazadeh2020/S1", "molazadeh2020/S3"),
    "fes_gym/SitToStandFES-v0": ("molazadeh2020/S2",),
    "fes_gym/SitToStandMotor-v0": ("molazadeh2020/P4",),
    "fes_gym/Gait-v0": ("kirsch2016/gait", "kirsch2016/gait-APknee"),
    "fes_gym/GaitSEAHO-v0": ("kirsch2016/gait",),
    "fes_gym/Walker-v0": ("grizzle2001/walker3", "winter2009/walker3"),
    "fes_gym/Walker5-v0": ("chevallereau2003/walker5", "westervelt2003/walker5"),
}
# One paper controller per env: (policy, task, duration s).
CONTROLLERS = {
    "fes_gym/KneeFES-v0": ("nmpc", "ch4_step", 3.0),
    "fes_gym/KneeHybrid-v0": ("dca", "ch6_step", 3.0),
    "fes_gym/Cycle-v0": ("cadence_power_c", "cycle_power", 1.0),
    "fes_gym/SplitCrankCycle-v0": ("adaptive_admittance", "split_admittance", 1.0),
    "fes_gym/SitToStand-v0": ("rnnilsc", "sts_rise", 1.0),
    "fes_gym/SitToStandFES-v0": ("rnnilsc", "sts_rise", 1.0),
    "fes_gym/SitToStandMotor-v0": ("rnnilsc", "sts_rise", 1.0),
    "fes_gym/Walker-v0": ("switching_stsmc_vc", "walk", 2.0),
    "fes_gym/Walker5-v0": ("switching_ilc_vc", "walk", 2.0),
    "fes_gym/GaitSEAHO-v0": ("fsm_seaho", "seaho_walk", 3.0),  # two steps, every state of the machine
}
# Further harness policies (a second paper controller of an env, oracles, baselines):
# name -> (policy spec, env, task, duration s, seeds), on the env's golden subjects.
EXTRA_POLICIES = {
    "switching_ilc_vc": ("switching_ilc_vc", "fes_gym/Walker-v0", "walk", 2.0, SEEDS),
    "optimal_allocation": ({"name": "optimal_allocation", "config": {"bound_deg": 2.0, "rise_s": 2.9}},
                           "fes_gym/KneeHybrid-v0", "ch6_step", 3.0, (0,)),
    "share:0.2": ("share:0.2", "fes_gym/KneeHybrid-v0", "ch6_step", 3.0, (0,)),
}
# Short episodes (s) so that random runs and vector runs cross truncations and autoresets.
RANDOM_DURATION = {"knee": 0.5, "cycle": 0.1, "gait": 0.5, "sit_to_stand": 0.5, "biped": 0.5,
                   "biped5": 0.5}  # 50 steps each
RANDOM_STEPS, VECTOR_STEPS = 200, 125
SHIPPED_MODELS = {
    "models/ppo_knee_hybrid_allocation": ("fes_gym/KneeHybrid-v0", "ch6_step", 2.5),
    "models/sac_knee_hybrid_allocation": ("fes_gym/KneeHybrid-v0", "ch6_step", 2.5),
    "models/ppo_cycle_allocation": ("fes_gym/Cycle-v0", "cycle_power", 0.6),
    "models/sac_cycle_allocation": ("fes_gym/Cycle-v0", "cycle_power", 0.6),
    "models/ppo_sts_allocation": ("fes_gym/SitToStand-v0", "sts_rise", 1.0),
}
TIMING_KEYS = ("act_ms", "solve_ms")  # wall-clock measurements, not behaviour


def _kind(env_id: str) -> str:
    from fes_gym import plant_of_env

    return plant_of_env(env_id).name


def _update(h: Any, value: Any) -> None:
    arr = np.asarray(value)
    h.update(f"{arr.dtype.kind}{arr.itemsize}{arr.shape}".encode())
    if arr.dtype.kind in "OUS":
        h.update(repr(arr.tolist()).encode())
    else:
        h.update(np.ascontiguousarray(arr).tobytes())


def fingerprint(value: Any) -> str:
    """SHA-256 of an array's dtype, shape and bytes (object arrays by their items' repr)."""
    h = hashlib.sha256()
    _update(h, value)
    return h.hexdigest()[:16]


def _stack(records: list[dict[str, Any]]) -> dict[str, str]:
    """One fingerprint per key over the records that hold it, in order."""
    out = {}
    for key in sorted(set().union(*records)):
        h = hashlib.sha256()
        for r in records:
            if key in r:
                _update(h, r[key])
        out[key] = h.hexdigest()[:16]
    return out


def run_random_single(env_id: str, subject: str, seed: int) -> dict[str, str]:
    env = gym.make(env_id, subject=subject, duration=RANDOM_DURATION[_kind(env_id)])
    rng = np.random.default_rng(seed)
    obs, info = env.reset(seed=seed)
    records = [dict(info, obs=obs, reward=0.0, terminated=False, truncated=False)]
    for _ in range(RANDOM_STEPS):
        action = rng.uniform(-1.0, 1.0, env.action_space.shape)
        obs, reward, terminated, truncated, info = env.step(action)
        info.pop("termination_reason", None)
        records.append(dict(info, obs=obs, reward=reward, terminated=terminated, truncated=truncated,
                            action=action))
        if terminated or truncated:
            break
    env.close()
    return _stack(records)


def run_random_vector(env_id: str, subject: str, seed: int) -> dict[str, str]:
    venv = gym.make_vec(env_id, num_envs=3, vectorization_mode="vector_entry_point", subject=subject,
                        duration=RANDOM_DURATION[_kind(env_id)])
    rng = np.random.default_rng(seed)
    obs, info = venv.reset(seed=seed)
    records = [dict(info, obs=obs)]
    for _ in range(VECTOR_STEPS):
        actions = rng.uniform(-1.0, 1.0, venv.action_space.shape)
        obs, reward, terminated, truncated, info = venv.step(actions)
        records.append(dict(info, obs=obs, reward=reward, terminated=terminated, truncated=truncated,
                            action=actions))
    venv.close()
    return _stack(records)


def _harness_run(env_id: str, policy_spec: Any, subject: str, task: str, duration: float,
                 seed: int) -> dict[str, str]:
    from fes_gym.evaluation.policies import build_policy, make_model, parse_policy_spec
    from fes_gym.evaluation.runner import run_episode

    env = gym.make(env_id, subject=subject, task=task, duration=duration)
    policy = build_policy(parse_policy_spec(policy_spec))

    def factory(description: Any) -> Any:
        return make_model(env_id, subject, description, {}, {})

    try:
        traj, extras = run_episode(env, policy, seed=seed,
                                   model_factory=factory if getattr(policy, "model_based", False) else None)
    finally:
        env.close()
    out = {k: fingerprint(v) for k, v in sorted(traj.items()) if k not in TIMING_KEYS}
    out["termination_reason"] = fingerprint(np.array(str(extras["termination_reason"])))
    return out


def run_controller(env_id: str, subject: str, seed: int) -> dict[str, str]:
    name, task, duration = CONTROLLERS[env_id]
    return _harness_run(env_id, name, subject, task, duration, seed)


def run_shipped(model_dir: str, subject: str, seed: int) -> dict[str, str]:
    env_id, task, duration = SHIPPED_MODELS[model_dir]
    algo = Path(model_dir).name.split("_")[0]
    return _harness_run(env_id, f"{algo}:{ROOT / model_dir}", subject, task, duration, seed)


def run_extra(name: str, subject: str, seed: int) -> dict[str, str]:
    spec, env_id, task, duration, _ = EXTRA_POLICIES[name]
    return _harness_run(env_id, spec, subject, task, duration, seed)


def cases() -> Iterator[tuple[str, Callable[[], dict[str, str]]]]:
    """``(case name, run)`` for every golden case."""
    for env_id, subjects in SUBJECTS.items():
        for subject in subjects:
            for seed in SEEDS:
                tag = f"{env_id}|{subject}|{seed}"
                yield f"random|{tag}", lambda e=env_id, s=subject, n=seed: run_random_single(e, s, n)
                yield f"vector|{tag}", lambda e=env_id, s=subject, n=seed: run_random_vector(e, s, n)
                if env_id in CONTROLLERS:  # a plant without a paper controller yet has none
                    yield f"controller|{tag}", lambda e=env_id, s=subject, n=seed: run_controller(e, s, n)
    for model_dir, (env_id, _, _) in SHIPPED_MODELS.items():
        for subject in SUBJECTS[env_id]:
            yield f"shipped|{model_dir}|{subject}|0", lambda m=model_dir, s=subject: run_shipped(m, s, 0)
    for name, (_, env_id, _, _, seeds) in EXTRA_POLICIES.items():
        for subject in SUBJECTS[env_id]:
            for seed in seeds:
                yield (f"policy|{name}|{subject}|{seed}",
                       lambda n=name, s=subject, k=seed: run_extra(n, s, k))


def main() -> None:
    import fes_gym  # noqa: F401  (registers the envs)

    only_new = sys.argv[1:] == ["--new"]
    if sys.argv[1:] and not only_new:
        raise SystemExit(f"usage: {sys.argv[0]} [--new]")
    table = json.loads(GOLDEN_FILE.read_text()) if only_new else {}
    for name, run in cases():
        if name in table:
            continue
        table[name] = run()
        print(name, file=sys.stderr)
    GOLDEN_FILE.parent.mkdir(parents=True, exist_ok=True)
    GOLDEN_FILE.write_text(json.dumps(table, indent=1, sort_keys=True) + "\n")
    print(f"wrote {len(table)} cases to {GOLDEN_FILE}")


if __name__ == "__main__":
    main()
