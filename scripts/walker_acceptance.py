"""Seed 002 ch. 2-3 walks on the three-link walker: switching_stsmc_vc for 90 s, switching_ilc_vc for
100 s, each with the exact model and with a 20 % mass/inertia mismatch in the controller's model.

Subject ``grizzle2001/walker3-SCI`` (the seed 000 Table 5.1 fatigue, fast enough for the 0.5 / 0.9
switching to happen within the walk). Prints per run whether it fell, the steps, the pre-impact hip
speed, the switch instants, the final fatigue and the energy by actuator; draws the ILC's output RMS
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

SUBJECT = "grizzle2001/walker3-SCI"
RUNS = (("switching_stsmc_vc", "walk_stsmc", 1.0), ("switching_stsmc_vc", "walk_stsmc", 1.2),
        ("switching_ilc_vc", "walk_ilc", 1.0), ("switching_ilc_vc", "walk_ilc", 1.2))


def run(policy_name: str, task: str, mass_scale: float) -> dict[str, Any]:
    env = gym.make("fes_gym/Walker-v0", subject=SUBJECT, task=task)
    policy = make_policy(policy_name, model_mass_scale=mass_scale)
    obs, info = env.reset(seed=0)
    policy.reset(env.unwrapped.description)
    t, fatigue, speeds = [], [], []
    terminated = False
    while True:
        obs, _, terminated, truncated, info = env.step(policy.act(obs, info))
        t.append(info["time"])
        fatigue.append(info["fatigue"])
        if info["impact"]:
            speeds.append(info["last_impact_pre_hip_speed_mps"])
        if terminated or truncated:
            break
    return {"policy": policy_name, "mass_scale": mass_scale, "fell": bool(terminated),
            "reason": info.get("termination_reason", ""), "time": info["time"], "steps": info["steps"],
            "speeds": np.array(speeds), "switches": policy.stats["switches"],
            "rms": np.array(policy.stats.get("rms_per_iteration", [])), "t": np.array(t),
            "fatigue": np.array(fatigue), "fes_energy_J": info["fes_energy_J"],
            "motor_energy_J": info["motor_energy_J"], "distance_m": info["hip_x_m"]}


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--out", default="plots/walker")
    args = parser.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    results = [run(*r) for r in RUNS]
    for r in results:
        rms = r["rms"]
        rms_text = (f", output RMS per iteration {rms[0] * 1e3:.3f} -> {rms[-1] * 1e3:.3f} mrad "
                    f"(min {rms.min() * 1e3:.3f})") if len(rms) else ""
        print(f"{r['policy']} model mass x{r['mass_scale']:g}: {'FELL ' + r['reason'] if r['fell'] else 'no fall'} "
              f"in {r['time']:.2f} s, {r['steps']} steps, {r['distance_m']:.1f} m, v_H- "
              f"{r['speeds'][-1]:.4f} m/s; switches {[(round(s[0], 2), s[1], s[2]) for s in r['switches']]}; "
              f"final fatigue {np.round(r['fatigue'][-1], 3).tolist()}; energy FES {r['fes_energy_J']:.4f} J, "
              f"motor {r['motor_energy_J']:.1f} J{rms_text}")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3.5))
    for r in results:
        if len(r["rms"]):
            ax.plot(np.arange(1, len(r["rms"]) + 1), r["rms"] * 1e3, label=f"model mass x{r['mass_scale']:g}")
    ax.set(xlabel="iteration (step)", ylabel="output RMS (mrad)", title="switching_ilc_vc (seed 002 Fig. 9)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "ilc_rms_per_iteration.png", dpi=120)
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
    fig.savefig(out / "fatigue_switching.png", dpi=120)
    print(f"figures in {out}/")


if __name__ == "__main__":
    main()
