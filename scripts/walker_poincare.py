"""Poincare analysis of the designed three-link gait (seed 002 sec. 2.4, Figs. 6-7; spec gait.md A.5).

Two views of the same limit cycle:

* the hybrid zero dynamics (:class:`fes_gym.plants.walker_zero_dynamics.ZeroDynamics`, ideal
  output control): the fixed point, its eigenvalue and the return map over the pre-impact hip
  speed ``v_H-`` in [0.5, 1.5] m/s with where it is undefined;
* the full closed loop in the env (MuJoCo, ``switching_stsmc_vc`` at the env's 100 Hz): the
  pre-impact state ``x-`` after one step as a function of ``x-`` (from a state on the guard: the
  impact map, then a walk to the next impact), its fixed point by Newton iteration on the
  section, the eigenvalues of its Jacobian (central differences), the same return map, and the
  walk from ``v_H- = 1.1`` m/s (Fig. 7).

Usage: ``python scripts/walker_poincare.py [--subject ID] [--steps N]``.
"""

from __future__ import annotations

import argparse
from typing import Any

import gymnasium as gym
import numpy as np

import fes_gym  # noqa: F401  (registers the envs)
from baselines import make_policy
from fes_gym.plants.walker import walker_model
from fes_gym.plants.walker_gait import designed_gait
from fes_gym.plants.walker_zero_dynamics import ZeroDynamics
from fes_gym.subjects import load_subject


class ClosedLoop:
    """One step of env + controller from a pre-impact state on the guard."""

    def __init__(self, subject_id: str, policy: str = "switching_stsmc_vc", **policy_kwargs: Any) -> None:
        self.env = gym.make("fes_gym/Walker-v0", subject=subject_id, duration=30.0, fatigue=False)
        self.policy = make_policy(policy, **policy_kwargs)
        self.model = walker_model(load_subject(subject_id))
        self.n = self.model.layout.nq

    def walk(self, x_minus: np.ndarray, steps: int) -> list[dict[str, Any]]:
        """The impacts of ``steps`` steps starting with the impact at ``x_minus``."""
        n = self.n
        imp = self.model.impact(x_minus[:n], x_minus[n:])
        obs, info = self.env.reset(seed=0, options={"state": np.r_[imp.q, imp.qd]})
        self.policy.reset(self.env.unwrapped.description)
        out: list[dict[str, Any]] = []
        while len(out) < steps:
            obs, _, terminated, truncated, info = self.env.step(self.policy.act(obs, info))
            if info["impact"]:
                out.append({"x": np.r_[info["last_impact_pre_q"], info["last_impact_pre_qd"]],
                            "v": info["last_impact_pre_hip_speed_mps"], "time": info["time"]})
            if terminated or truncated:
                break
        return out

    def map(self, x_minus: np.ndarray) -> np.ndarray | None:
        out = self.walk(x_minus, 1)
        return out[0]["x"] if out else None


def on_guard(zd: ZeroDynamics, v: float) -> np.ndarray:
    """The pre-impact state on the constraint surface with hip speed ``v``."""
    return np.r_[zd.q_minus, zd.dphi_end * v / zd.hip_speed_unit]


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--subject", default="grizzle2001/walker3")
    parser.add_argument("--steps", type=int, default=25)
    args = parser.parse_args()
    subject = load_subject(args.subject)
    model = walker_model(subject)
    zd = ZeroDynamics(model, designed_gait(subject))
    v_star = zd.hip_speed(zd.fixed_point())
    speeds = np.round(np.arange(0.5, 1.501, 0.05), 3)
    print(f"zero dynamics: fixed point v_H- = {v_star:.4f} m/s, eigenvalue {zd.eigenvalue():.4f}")
    zmap = zd.return_map(speeds)
    defined = speeds[np.isfinite(zmap)]
    print(f"  return map defined for v_H- in [{defined.min():.2f}, {defined.max():.2f}] m/s of [0.5, 1.5]")
    for v in (0.5, 0.7, 1.5):
        print(f"  at {v} m/s: {zd.step_from(v)}")

    loop = ClosedLoop(args.subject)
    x = on_guard(zd, v_star)
    for _ in range(6):  # Newton on x- = P(x-) with a finite-difference Jacobian
        px = loop.map(x)
        J = jacobian(loop, x)
        dx = np.linalg.lstsq(np.eye(len(x)) - J, px - x, rcond=None)[0]
        x = x + dx
        if np.max(np.abs(dx)) < 1e-9:
            break
    J = jacobian(loop, x)
    eig = np.linalg.eigvals(J)
    hip = float(np.asarray(model.symbolic.site_velocity("hip")(x[:3], x[3:])).ravel()[0])
    print(f"closed loop: fixed point v_H- = {hip:.4f} m/s, |P(x*) - x*| = {np.max(np.abs(loop.map(x) - x)):.2e}")
    print("  eigenvalues of DP:", np.round(eig, 4), "max |lambda| =", round(float(np.max(np.abs(eig))), 4))
    cmap = [loop.walk(on_guard(zd, float(v)), 1) for v in speeds]
    print("  return map v_H- -> next v_H-:")
    for v, zv, out in zip(speeds, zmap, cmap):
        print(f"    {v:.2f}  zero dynamics {zv:.4f}  closed loop {out[0]['v'] if out else float('nan'):.4f}")
    walk = loop.walk(on_guard(zd, 1.1), args.steps)
    print(f"  from v_H- = 1.1 m/s: {[round(s['v'], 4) for s in walk]}")


def jacobian(loop: ClosedLoop, x: np.ndarray, eps: float = 1e-5) -> np.ndarray:
    cols = []
    for k in range(len(x)):
        e = np.zeros(len(x))
        e[k] = eps
        plus, minus = loop.map(x + e), loop.map(x - e)
        assert plus is not None and minus is not None
        cols.append((plus - minus) / (2 * eps))
    return np.column_stack(cols)


if __name__ == "__main__":
    main()
