"""NNILC with MPC allocation: seed 002 ch. 5 (the top level of :mod:`baselines.rnnilsc`, the
fatigue-weighted predictive allocation of eqs. 5.20-5.22 at the bottom).

Each leg's knee torque demand from the top level (the extension part ``U``, N m; a flexion demand
goes to the motor alone) is shared between the quadriceps and the knee motor by minimizing, over
the horizon ``T_p``,

    J = int tau_M^2 + w / (mu_bar + eps) tau_F^2 dt,   tau_M + tau_F = U,   u_F in [0, 1]     (5.20-5.22)

with ``tau_F = psi a mu_bar``: the quadriceps gain ``psi`` of the policy's own model of the subject
at the current knee angle and rate, the activation ``a`` driven by ``u_F`` (eq. 2.6) and the
estimated fatigue ``mu_bar`` held over the horizon (the weight's own ``mu_bar``). Substituting
``tau_M = U - tau_F`` the stage cost is ``c (a - a_des)^2 + const`` with ``c = (psi mu_bar)^2 (1 +
w / (mu_bar + eps))`` and ``a_des = U / (psi mu_bar (1 + w / (mu_bar + eps)))``, so the problem is
the quadratic tracking problem that the knee's gradient-projection solver
(:mod:`baselines._gradient_projection`, GRAMPC's algorithm, M20 Tables 3-4) solves, on the muscle
states ``x = (a, mu)`` with input ``u_F``; the constant ``c`` only scales the cost. Without the
input bound the optimum is the FES share ``iota = tau_F / U = (mu_bar + eps) / (mu_bar + eps + w)``,
which falls as the estimated fatigue falls. The motor takes ``tau_M = U - tau_F`` with the FES
torque of the current activation estimate, so ``iota + varsigma = 1`` at every step (eq. 5.19).

The fatigue estimate is the policy's own open-loop observer (eqs. 2.6, 5.25 on its commands, the
rest between trials applied as the env does); ``T_p``, ``w`` and ``eps`` are not given in M20
(spec sec. 9: 0.5 s, 1, 0.05). Solve time per control step is reported as ``solve_ms``.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from typing import Any

import casadi as ca
import numpy as np

from fes_gym.envs.actuators import EnvDescription
from fes_gym.physiology import activation_rate, fatigue_after, fatigue_rate, make_torque_functions
from fes_gym.validation import check_int, check_number

from ._gradient_projection import GradientProjectionSolver, HorizonProblem, Target
from .rnnilsc import RNNILSC

_QUAD = make_torque_functions("quadratic_capped")


def _muscle_dynamics() -> ca.Function:
    """``x = (a, mu)``, ``u = (u_F,)``, ``p = (T_a, T_f, T_r, mu_min)``: eqs. 2.6 and 5.25."""
    x, u, p = ca.SX.sym("x", 2), ca.SX.sym("u", 1), ca.SX.sym("p", 4)
    rates = ca.vertcat(activation_rate(x[0], u[0], p[0]), fatigue_rate(x[1], x[0], p[1], p[2], p[3]))
    return ca.Function("muscle", [x, u, p], [rates])


class NNILCMPC(RNNILSC):
    """Seed 002 ch. 5: NN iterative learning control with the MPC allocation of eqs. 5.20-5.22.

    Args (beyond :class:`~baselines.rnnilsc.RNNILSC`'s, whose ``iota`` is unused here):
        horizon_s: prediction horizon ``T_p`` (s).
        w, eps: the fatigue weight and its guard in eq. 5.20.
        max_iterations: gradient-projection iterations per control step (real-time, suboptimal).
        input_weight: the small weight on ``(u_F - a_des)^2`` the solver's positive-definite ``R``
            needs (relative to the activation error).

    The top level's robust iteration update (``forgetting``, ``q_cutoff_hz``) is off unless given:
    ch. 5's law as measured in docs/sit_to_stand.md. Its sliding surface is the top level's
    (``lambda1 = 30``: the standing knee's stiffness, see :mod:`baselines.rnnilsc`).
    """

    name = "nnilc_mpc"

    def __init__(self, horizon_s: float = 0.5, w: float = 1.0, eps: float = 0.05, max_iterations: int = 3,
                 input_weight: float = 1e-3, iota: float | Sequence[float] = 0.0, **top_level: Any) -> None:
        top_level.setdefault("forgetting", 0.0)
        top_level.setdefault("q_cutoff_hz", 0.0)
        super().__init__(iota=iota, **top_level)
        self.horizon_s = check_number(horizon_s, "horizon_s", 0.0, 5.0, low_open=True, unit="s")
        self.w = check_number(w, "w", 0.0, low_open=True)
        self.eps = check_number(eps, "eps", 0.0, low_open=True)
        self.max_iterations = check_int(max_iterations, "max_iterations", 1, 100)
        self.input_weight = check_number(input_weight, "input_weight", 0.0, low_open=True)

    def reset(self, description: EnvDescription, model: Any | None = None) -> None:
        super().reset(description, model)
        v = description.subject.values
        n = max(int(round(self.horizon_s / self.dt)), 1)
        problem = HorizonProblem(_muscle_dynamics(), np.diag([1.0, 0.0]), self.input_weight, n, self.dt)
        self._c = (v["c0"], v["c1"], v["c2"], v["c3"], v["c4"])
        self._T_a, self._mu_min, self._rest_s = v["T_a"], v["mu_min"], float(description.task.rest_s)
        self._fatigue_p = [(v["T_f_L"], v["T_r_L"]), (v["T_f_R"], v["T_r_R"])]
        self._solvers = [GradientProjectionSolver(problem, [v["T_a"], tf, tr, v["mu_min"]], [0.0], [1.0],
                                                  max_iterations=self.max_iterations)
                         for tf, tr in self._fatigue_p]
        self._problem = problem
        self._U0 = [np.zeros((1, n)) for _ in range(2)]
        self._a_hat, self._mu_hat = np.zeros(2), np.ones(2)
        self._solve_ms: list[float] = []
        self._mu_trace: list[list[float]] = []
        self._estimated_trial = 0

    def _rest(self) -> None:
        """The env's rest between trials on the observer: activations 0, fatigue recovered."""
        self._a_hat[:] = 0.0
        for leg, (tf, tr) in enumerate(self._fatigue_p):
            self._mu_hat[leg] = fatigue_after(self._rest_s, float(self._mu_hat[leg]), 0.0, tf, tr, self._mu_min)

    def _knee(self, leg: int, side: str, knee: float, iota: float, X: np.ndarray, s: float, phi: np.ndarray,
              dphi: np.ndarray, action: np.ndarray) -> None:
        if leg == 0:
            if self.trial != self._estimated_trial:
                self._rest()
                self._estimated_trial = self.trial
            self._mu_trace.append(self._mu_hat.tolist())
        mu, a = float(self._mu_hat[leg]), float(self._a_hat[leg])
        psi = float(_QUAD.gain(float(phi[1]), float(dphi[1]), self._c))  # N m per unit a mu
        demand = max(-knee, 0.0)  # extension the quadriceps could give
        u_f, tau_f = 0.0, psi * a * mu
        if self.has_fes and demand > 0.0 and psi * mu > 1e-6:
            a_des = demand / (psi * mu * (1.0 + self.w / (mu + self.eps)))
            target = Target(np.array([a_des, mu]), np.array([min(a_des, 1.0)]), np.zeros((2, 2)))
            t0 = time.perf_counter()
            sol = self._solvers[leg].solve(np.array([a, mu]), target, self._U0[leg])
            self._solve_ms.append(1e3 * (time.perf_counter() - t0))
            self._U0[leg] = HorizonProblem.shift(sol.U)
            u_f = float(sol.U[0, 0])
        if not self.has_fes:
            tau_f = 0.0
        if leg == 0:  # the left leg's FES share of this step (the top level logged a placeholder)
            self._iota_trace[-1] = tau_f / demand if demand > 0.0 else 0.0
        if self.has_fes:
            action[self._index[f"stimulation_{side}"]] = 2.0 * u_f - 1.0
        if self.has_knee_motor:
            tau_max = self.action_map.high[self._index[f"knee_motor_{side}"]]
            action[self._index[f"knee_motor_{side}"]] = np.clip((knee + tau_f) / tau_max, -1.0, 1.0)
        # the observer: this step's stimulation over dt (exact activation, fatigue at its mean)
        tf, tr = self._fatigue_p[leg]
        a_next = u_f + (a - u_f) * math.exp(-self.dt / self._T_a)
        self._a_hat[leg] = a_next
        self._mu_hat[leg] = fatigue_after(self.dt, mu, 0.5 * (a + a_next), tf, tr, self._mu_min)

    def _iota(self) -> float:
        return 0.0  # the MPC allocates; the fixed-ratio share is not used

    @property
    def stats(self) -> dict[str, Any]:
        return {"iota": np.array(self._iota_trace), "solve_ms": np.array(self._solve_ms),
                "fatigue_estimate": np.array(self._mu_trace)}
