"""Poincare analysis of a designed walker gait (seed 002 sec. 2.4, Figs. 6-7; spec gait.md A.5).

Two views of the same limit cycle:

* the hybrid zero dynamics (:class:`fes_gym.plants.walker_zero_dynamics.ZeroDynamics`, ideal
  output control): the fixed point, its eigenvalue and the return map over the pre-impact hip
  speed ``v_H-`` in ``--range`` (default [0.5, 1.5] m/s) with where it is undefined;
* the full closed loop in the subject's env (``Walker-v0`` or ``Walker5-v0``: MuJoCo,
  ``switching_stsmc_vc`` or ``--policy``, at the env's 100 Hz or ``--dt``): the
  pre-impact state ``x-`` after one step as a function of ``x-`` (from a state on the guard: the
  impact map, then a walk to the next impact), its fixed point by Newton iteration on the
  section (from the orbit, or after ``--warmup`` steps walked from it), the eigenvalues of its
  Jacobian (central differences of step ``--eps``), the same return map, and the walk from
  ``v_H- = 1.1`` m/s (``--from-speed``; Fig. 7).

Usage: ``python scripts/walker_poincare.py [--subject ID] [--steps N] [--policy NAME] [--from-speed V]
[--range LO HI] [--eps E] [--warmup K] [--dt S]`` (RABBIT: ``--subject chevallereau2003/walker5``).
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
from fes_gym.registry import plant
from fes_gym.subjects import load_subject


class ClosedLoop:
    """One step of env + controller from a pre-impact state on the guard."""

    def __init__(self, subject_id: str, policy: str = "switching_stsmc_vc", dt: float = 0.01,
                 **policy_kwargs: Any) -> None:
        subject = load_subject(subject_id)
        env_id = plant(subject.plant).variants[0].id
        self.env = gym.make(env_id, subject=subject_id, duration=30.0, fatigue=False, dt=dt)
        self.policy = make_policy(policy, **policy_kwargs)
        self.model = walker_model(subject)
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
    parser.add_argument("--policy", default="switching_stsmc_vc")
    parser.add_argument("--from-speed", type=float, default=1.1, help="pre-impact hip speed of the walk (m/s)")
    parser.add_argument("--range", type=float, nargs=2, default=(0.5, 1.5), help="v_H- range of the return map (m/s)")
    parser.add_argument("--eps", type=float, default=1e-5,
                        help="central-difference step of the closed-loop Jacobian (the controllers' sgn terms "
                             "make the map only piecewise smooth at small steps)")
    parser.add_argument("--dt", type=float, default=0.01, help="control period of the closed loop (s)")
    parser.add_argument("--warmup", type=int, default=0,
                        help="steps walked from the zero dynamics' fixed point before the Newton iteration starts")
    args = parser.parse_args()
    subject = load_subject(args.subject)
    model = walker_model(subject)
    zd = ZeroDynamics(model, designed_gait(subject))
    v_star = zd.hip_speed(zd.fixed_point())
    lo, hi = args.range
    speeds = np.round(np.arange(lo, hi + 1e-3, 0.05), 3)
    print(f"zero dynamics: fixed point v_H- = {v_star:.4f} m/s, eigenvalue {zd.eigenvalue():.4f}")
    zmap = zd.return_map(speeds)
    defined = speeds[np.isfinite(zmap)]
    print(f"  return map defined for v_H- in [{defined.min():.2f}, {defined.max():.2f}] m/s of [{lo}, {hi}]")
    for v in (lo, 0.7, hi):
        print(f"  at {v} m/s: {zd.step_from(v)}")

    loop = ClosedLoop(args.subject, args.policy, args.dt)
    x = on_guard(zd, v_star)
    if args.warmup:
        x = loop.walk(x, args.warmup)[-1]["x"]
    for _ in range(6):  # Newton on x- = P(x-) with a finite-difference Jacobian
        px = loop.map(x)
        J = jacobian(loop, x, args.eps)
        dx = np.linalg.lstsq(np.eye(len(x)) - J, px - x, rcond=None)[0]
        x = x + dx
        if np.max(np.abs(dx)) < 1e-9:
            break
    J = jacobian(loop, x, args.eps)
    eig = np.linalg.eigvals(J)
    n = model.layout.nq
    hip = float(np.asarray(model.symbolic.site_velocity("hip")(x[:n], x[n:])).ravel()[0])
    print(f"closed loop: fixed point v_H- = {hip:.4f} m/s, |P(x*) - x*| = {np.max(np.abs(loop.map(x) - x)):.2e}")
    print("  eigenvalues of DP:", np.round(eig, 4), "max |lambda| =", round(float(np.max(np.abs(eig))), 4))
    cmap = [loop.walk(on_guard(zd, float(v)), 1) for v in speeds]
    print("  return map v_H- -> next v_H-:")
    for v, zv, out in zip(speeds, zmap, cmap):
        print(f"    {v:.2f}  zero dynamics {zv:.4f}  closed loop {out[0]['v'] if out else float('nan'):.4f}")
    walk = loop.walk(on_guard(zd, args.from_speed), args.steps)
    print(f"  from v_H- = {args.from_speed} m/s: {[round(s['v'], 4) for s in walk]}")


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
