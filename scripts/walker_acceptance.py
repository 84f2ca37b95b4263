"""Seed 002 ch. 2-3 walks on the three-link walker: switching_stsmc_vc for 90 s, switching_ilc_vc for
100 s, each with the exact model and with a 20 % mass/inertia mismatch in the controller's model.

Subject ``grizzle2001/walker3-SCI`` (the seed 000 Table 5.1 fatigue, fast enough for the 0.5 / 0.9
switching to happen within the walk). Each walk runs through the harness (``run_episode``) and is scored by the walker
metric set (:mod:`fes_gym.evaluation.walker_metrics`): prints per run whether it fell, the steps,
step length and time, speed, the pre-impact hip speed, impact losses, the switch instants (the
controller's and the metric's from the trajectory), the final fatigue, the energy by actuator and
the output RMS per step; draws the ILC's output RMS
per iteration (seed 002 Fig. 9) and the fatigue with the switch instants (Fig. 10) into ``--out``.

Usage: ``python scripts/walker_acceptance.py [--out plots/walker]``.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

import fes_gym  # noqa: F401  (registers the envs)
from baselines import make_policy
from fes_gym.evaluation.metrics import compute_metrics, with_kind
from fes_gym.evaluation.runner import run_episode

ENV, SUBJECT = "fes_gym/Walker-v0", "grizzle2001/walker3-SCI"
RUNS = (("switching_stsmc_vc", "walk_stsmc", 1.0), ("switching_stsmc_vc", "walk_stsmc", 1.2),
        ("switching_ilc_vc", "walk_ilc", 1.0), ("switching_ilc_vc", "walk_ilc", 1.2))


def run(policy_name: str, task: str, mass_scale: float) -> dict[str, Any]:
    """One walk through the harness, scored by the walker metric set."""
    env = gym.make(ENV, subject=SUBJECT, task=task)
    policy = make_policy(policy_name, model_mass_scale=mass_scale)
    traj, extras = run_episode(env, policy, seed=0)
    m = compute_metrics(with_kind(traj, ENV))
    impact = traj["impact"].astype(bool)
    return {"policy": policy_name, "mass_scale": mass_scale, "fell": m["terminated"],
            "reason": extras["termination_reason"] or "", "time": m["episode_time_s"], "steps": int(m["steps"]),
            "speeds": traj["last_impact_pre_hip_speed_mps"][impact], "switches": policy.stats["switches"],
            "switch_times_s": m["switch_times_s"], "rms": np.array(m["output_rms_per_step_rad"]),
            "t": traj["time"][1:], "fatigue": traj["fatigue"][1:], "fes_energy_J": m["fes_energy_J"],
            "motor_energy_J": m["motor_energy_J"], "fes_by_group": m["fes_energy_by_group_J"],
            "motor_by_joint": m["motor_energy_by_joint_J"], "distance_m": m["distance_m"],
            "step_length_m": m["step_length_m"], "step_time_s": m["step_time_s"], "speed_mps": m["speed_mps"],
            "impact_loss_J": m["impact_energy_loss_J"], "output_rms_rad": m["output_rms_rad"]}


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--out", default="plots/walker")
    args = parser.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    results = [run(*r) for r in RUNS]
    for r in results:
        rms = r["rms"]
        print(f"{r['policy']} model mass x{r['mass_scale']:g}: {'FELL ' + r['reason'] if r['fell'] else 'no fall'} "
              f"in {r['time']:.2f} s, {r['steps']} steps, {r['distance_m']:.1f} m, {r['speed_mps']:.3f} m/s, step "
              f"{r['step_length_m']:.3f} m in {r['step_time_s']:.3f} s, v_H- {r['speeds'][-1]:.4f} m/s; impact "
              f"losses {r['impact_loss_J']:.0f} J; switches {[(round(s[0], 2), s[1], s[2]) for s in r['switches']]} "
              f"(metric: {[round(t, 2) for t in r['switch_times_s']]}); final fatigue "
              f"{np.round(r['fatigue'][-1], 3).tolist()}; energy FES {r['fes_energy_J']:.4f} J "
              f"{np.round(r['fes_by_group'], 4).tolist()}, motor {r['motor_energy_J']:.1f} J "
              f"{np.round(r['motor_by_joint'], 1).tolist()}; output RMS {r['output_rms_rad'] * 1e3:.3f} mrad, "
              f"per step {rms[0] * 1e3:.3f} -> {rms[-1] * 1e3:.3f} mrad (min {rms.min() * 1e3:.3f})")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3.5))
    for r in results[2:]:
        ax.plot(np.arange(1, len(r["rms"]) + 1), r["rms"] * 1e3, label=f"model mass x{r['mass_scale']:g}")
    ax.set(xlabel="iteration (step)", ylabel="output RMS (mrad)", title="switching_ilc_vc (seed 002 Fig. 9)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "walker_ilc_rms_per_iteration.png", dpi=120)
    fig, axes = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    for ax, r in zip(axes, (results[0], results[2])):
        for g, name in enumerate(("stance hip flexor", "stance hip extensor", "swing hip flexor", "swing hip extensor")):
            ax.plot(r["t"], r["fatigue"][:, g], label=name)
        for s in r["switches"]:
            ax.axvline(s[0], color="k", lw=0.8, ls="--")
        ax.set(ylabel="fatigue mu", title=f"{r['policy']} (switch instants dashed; seed 002 Fig. 10)")
    axes[0].legend(fontsize=7)
    axes[1].set_xlabel("time (s)")
    fig.tight_layout()
    fig.savefig(out / "walker_fatigue_switching.png", dpi=120)
    print(f"figures in {out}/")


if __name__ == "__main__":
    main()
