"""Neural-network fatigue-compensation backstepping controller of seed 000 (Kirsch 2016), ch. 3.

The controller of sections 3.2-3.4 treats the leg as unknown and uses only estimates of the muscle
activation and fatigue constants. In the ch. 3 coordinates ``q`` is the shank angle from vertical,
``q = theta + theta_eq`` (``theta_eq`` of the model subject), so ``e = q_d - q = reference - theta``.

Continuous laws (chapter equation numbers)::

    e = q_d - q,   r = e_dot + alpha e                                            (3.12, 3.13)
    y = [1, q, q_dot, q_d_ddot, x_hat, e, r]                                       (3.33)
    S_hat = W^T sigma(U^T y),  sigma = [1, logistic(U^T y)]                         (3.37)
    W_dot = proj(Gamma_1 sigma r),  U_dot = proj(Gamma_2 y (sigma'^T W r)^T)       (3.38)
    x_d = (S_hat + k_s r) / mu_hat,   e_x = x_hat - x_d                              (3.36, 3.40)
    v = (v_max - v_min) (2 / w) (x_d_dot + (w / 2) x_hat + mu_hat r - k e_x) + v_min  (3.45)
    2 x_hat_dot = -w x_hat + w sat[v]                                              (3.28)
    mu_hat_dot = (mu_min - mu_hat) x_hat / T_f + (1 - mu_hat)(1 - x_hat) / T_r      (3.27)

Discrete implementation at the env period ``dt`` (our choices where the text is silent):

* ``x_d_dot`` is the backward difference of ``x_d`` (zero at the first step); the text does not
  say how the Simulink implementation formed it.
* The activation observer (3.28) is integrated exactly for the stimulation held over the step
  (zero-order hold, as the stimulator applies it); the fatigue observer (3.27) exactly for the mean
  of ``x_hat`` over the step. Both depend only on the commanded stimulation, never on the plant's
  hidden states.
* The weight laws (3.38) take one forward-Euler step each ``dt``; ``proj`` is the projection of
  the result onto the Frobenius balls ``||W||_F <= w_bound``, ``||U||_F <= u_bound`` (Property 2,
  eq. 3.20). ``Gamma_1 = gamma_w I``, ``Gamma_2 = gamma_u I``.
* ``sigma`` is the logistic sigmoid with a leading 1 (the bias row of ``W``, section 3.2.1);
  ``N_2 = hidden`` neurons, ``U_hat(0)`` uniform in ``[-init_scale, init_scale]`` from ``seed``,
  ``W_hat(0) = 0`` (no feedforward until the network has learned). The text gives neither the
  hidden-layer size nor the learning gains nor the initial weights.
* Signals are in SI units (rad, rad/s); Table 3.1 prints ``k_s`` and ``alpha`` without units, and
  with ``e`` in rad they give a feedback ``k_s r`` of about 0.1 activation per rad/s, comparable to
  the Table 3.1 PD gains.
* Table 3.1 lists ``w`` in Hz, but its ``k = w / 2`` pairs and ch. 4's ``T_a = 0.16 s = 2 / 12.5``
  for Subject 1 show that ``w`` enters (3.28) in 1/s: ``T_a = 2 / w``.

The output is the current ``v`` (mA). The observers use the controller's recruitment model (3.5)
``sat[v] = clip((v - v_min) / (v_max - v_min), 0, 1)``; the current reaches the plant through the
env's stimulation interface (:func:`baselines.pid.stimulator_map`, the person's true recruitment
curve). By default ``v_min, v_max`` are the model subject's ``I_t, I_s`` and ``w, T_f, T_r,
mu_min`` the model subject's ``2 / T_a, T_f, T_r, mu_min``; ``leg`` takes them from Table 3.1
instead, and each can be set explicitly.

The Table 2.1 P1 muscle cannot shorten faster than ``1 / c3 = 0.78`` rad/s while the ch. 3
sinusoid (0-45 deg, 2 s) peaks at 1.23 rad/s, so no controller tracks it closely on P1; on P3
(``c3 = 0.04``) it can be followed. Results against Tables 3.2-3.5: ``REPRODUCTION.md``, "Ch. 3.5".
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from fes_gym.envs import EnvDescription
from fes_gym.errors import ConfigError
from fes_gym.physiology import fatigue_after, recruitment
from fes_gym.validation import check_int, check_number

from .base import Policy
from .pid import check_current_range, stimulator_map

# Table 3.1 (seed 000): estimated parameters and gains per subject and leg. ``w_hat`` in 1/s (see
# the module docstring), ``v_min``/``v_max`` in mA; ``kp``/``kd`` are the PD gains of the same trials.
TABLE_3_1: dict[str, dict[str, float]] = {
    "S1-RL": dict(w_hat=12.5, T_f_hat=43.3, T_r_hat=72.0, mu_min_hat=0.188, v_min=30, v_max=80,
                  k_s=0.1, alpha=10, k=6.25, kp=1.9, kd=0.5),
    "S1-LL": dict(w_hat=10.5, T_f_hat=26.6, T_r_hat=110, mu_min_hat=0.383, v_min=23, v_max=74,
                  k_s=0.1, alpha=10, k=5.3, kp=1.8, kd=0.5),
    "S2-RL": dict(w_hat=6.67, T_f_hat=19.7, T_r_hat=126, mu_min_hat=0.138, v_min=25, v_max=70,
                  k_s=0.07, alpha=4, k=3.33, kp=1.8, kd=0.4),
    "S2-LL": dict(w_hat=7.69, T_f_hat=20.0, T_r_hat=183, mu_min_hat=0.125, v_min=26, v_max=70,
                  k_s=0.09, alpha=5, k=3.85, kp=2.05, kd=0.8),
    "S3-RL": dict(w_hat=8.33, T_f_hat=101.7, T_r_hat=119, mu_min_hat=4.17e-10, v_min=23, v_max=80,
                  k_s=0.1, alpha=6, k=4.17, kp=1.6, kd=0.2),
    "S3-LL": dict(w_hat=10.53, T_f_hat=26.0, T_r_hat=124, mu_min_hat=0.144, v_min=26, v_max=77,
                  k_s=0.09, alpha=6, k=5.26, kp=3.0, kd=0.9),
}

N_INPUTS = 7  # y of eq. (3.33), bias included


def _positive(name: str, value: Any, allow_zero: bool = False) -> float:
    return check_number(value, name, 0.0, low_open=not allow_zero)


class FatigueCompensationNN(Policy):
    """NN feedforward + backstepping stimulation control with activation/fatigue observers (ch. 3).

    Args:
        k_s: filtered-error feedback gain of the virtual control (3.36) (activation per rad/s).
        alpha: filtered-error gain of (3.13) (1/s).
        k: backstepping gain of (3.45) (1/s).
        hidden: number of hidden neurons ``N_2``.
        gamma_w, gamma_u: learning gains ``Gamma_1 = gamma_w I``, ``Gamma_2 = gamma_u I`` of (3.38).
        w_bound, u_bound: Frobenius-norm bounds of the weight projection (3.20).
        init_scale: half-width of the uniform initial input-layer weights.
        seed: seed of the initial input-layer weights.
        leg: a :data:`TABLE_3_1` key ("S1-RL" ... "S3-LL") to take ``w_hat, T_f_hat, T_r_hat,
            mu_min_hat`` and ``(v_min, v_max)`` from Table 3.1 instead of the model subject.
        w_hat: calcium natural frequency estimate (1/s); default ``2 / T_a`` of the model.
        T_f_hat, T_r_hat: fatigue and recovery time constant estimates (s).
        mu_min_hat: minimum fatigue estimate, in [0, 1) (the text asks for > 0; 0 keeps
            ``mu_hat`` positive for any finite time).
        current_range: ``(v_min, v_max)`` in mA; default the model subject's ``(I_t, I_s)``.
        mu_hat0: initial fatigue estimate, in (0, 1] (1: rested, as in section 3.4.1).

    Defaults for ``k_s, alpha, k`` are Table 3.1 Subject 1 right leg. The text gives no hidden
    size, learning gains, bounds or initial weights; the defaults are ours, picked from a sweep on
    the ch. 3 sinusoids (30 s and 120 s) for P1-P3 to which the tracking error proved insensitive
    (``LEARNED.md``).
    """

    name = "fatigue_compensation_nn"
    plants = ("knee",)
    model_based = True

    def __init__(self, k_s: float = 0.1, alpha: float = 10.0, k: float = 6.25, hidden: int = 10,
                 gamma_w: float = 0.2, gamma_u: float = 2.0, w_bound: float = 2.0, u_bound: float = 20.0,
                 init_scale: float = 1.0, seed: int = 0, leg: str | None = None,
                 w_hat: float | None = None, T_f_hat: float | None = None,
                 T_r_hat: float | None = None, mu_min_hat: float | None = None,
                 current_range: Sequence[float] | None = None, mu_hat0: float = 1.0) -> None:
        self.k_s = _positive("k_s", k_s)
        self.alpha = _positive("alpha", alpha)
        self.k = _positive("k", k)
        self.hidden = check_int(hidden, "hidden", 1, 1000)
        self.gamma_w = _positive("gamma_w", gamma_w, allow_zero=True)
        self.gamma_u = _positive("gamma_u", gamma_u, allow_zero=True)
        self.w_bound = _positive("w_bound", w_bound)
        self.u_bound = _positive("u_bound", u_bound)
        self.init_scale = _positive("init_scale", init_scale, allow_zero=True)
        self.seed = check_int(seed, "seed", 0)
        if leg is not None and leg not in TABLE_3_1:
            raise ConfigError(f"leg must be None or one of {sorted(TABLE_3_1)}, got {leg!r}")
        self.leg = leg
        table = TABLE_3_1[leg] if leg is not None else {}
        # explicit value > Table 3.1 column (``leg``) > model subject (resolved at reset)
        self._estimates = {
            name: None if value is None else _positive(name, value)
            for name, value in (("w_hat", table.get("w_hat") if w_hat is None else w_hat),
                                ("T_f_hat", table.get("T_f_hat") if T_f_hat is None else T_f_hat),
                                ("T_r_hat", table.get("T_r_hat") if T_r_hat is None else T_r_hat))
        }
        mu_min = table.get("mu_min_hat") if mu_min_hat is None else mu_min_hat
        self._estimates["mu_min_hat"] = None if mu_min is None else check_number(mu_min, "mu_min_hat", 0.0, 1.0,
                                                                                  high_open=True)
        if current_range is None and leg is not None:
            current_range = (table["v_min"], table["v_max"])
        self.current_range = check_current_range(current_range)
        self.mu_hat0 = check_number(mu_hat0, "mu_hat0", 0.0, 1.0, low_open=True)

    # --- episode ---------------------------------------------------------------------------
    def reset(self, description: EnvDescription, model: Any | None = None) -> None:
        if model is None:
            raise ConfigError(f"{type(self).__name__} is model-based: pass a model (KneePlant) to reset")
        super().reset(description, model)
        subj = model.subject
        from_model = {"w_hat": 2.0 / float(subj["T_a"]), "T_f_hat": float(subj["T_f"]),
                      "T_r_hat": float(subj["T_r"]), "mu_min_hat": float(subj["mu_min"])}
        est = {name: from_model[name] if value is None else value for name, value in self._estimates.items()}
        self.w_hat, self.T_f_hat, self.T_r_hat, self.mu_min_hat = (
            est["w_hat"], est["T_f_hat"], est["T_r_hat"], est["mu_min_hat"])
        self.v_min, self.v_max = self.current_range or (float(subj["I_t"]), float(subj["I_s"]))
        self._theta_eq = float(subj["theta_eq"])
        self._plant_I_t, self._plant_I_s = stimulator_map(description)
        self._dt = float(description.dt)
        self._half_w = 0.5 * self.w_hat
        self._x_decay = math.exp(-self._half_w * self._dt)
        rng = np.random.default_rng(self.seed)
        self.U = rng.uniform(-self.init_scale, self.init_scale, (N_INPUTS, self.hidden))
        self.W = np.zeros(self.hidden + 1)
        self.x_hat = 0.0
        self.mu_hat = self.mu_hat0
        self._x_d_prev: float | None = None
        self._y = np.empty(N_INPUTS)
        self._y[0] = 1.0
        self._sigma = np.empty(self.hidden + 1)
        self._sigma[0] = 1.0
        self.last_current_mA = 0.0

    # --- control ---------------------------------------------------------------------------
    def act(self, obs: np.ndarray, info: Mapping[str, Any]) -> np.ndarray:
        theta, q_dot = float(info["angle"]), float(info["angular_velocity"])
        e = float(info["reference"]) - theta
        e_dot = float(info["reference_dot"]) - q_dot
        r = e_dot + self.alpha * e  # (3.13)
        y = self._y
        y[1], y[2], y[3], y[4], y[5], y[6] = (theta + self._theta_eq, q_dot, float(info["reference_ddot"]),
                                              self.x_hat, e, r)  # (3.33)
        hidden = 1.0 / (1.0 + np.exp(-(y @ self.U)))
        sigma = self._sigma
        sigma[1:] = hidden
        S_hat = float(self.W @ sigma)  # (3.37)
        mu_hat = self.mu_hat
        x_d = (S_hat + self.k_s * r) / mu_hat  # (3.36)
        x_d_dot = 0.0 if self._x_d_prev is None else (x_d - self._x_d_prev) / self._dt
        self._x_d_prev = x_d
        e_x = self.x_hat - x_d  # (3.40)
        drive = (x_d_dot + self._half_w * self.x_hat + mu_hat * r - self.k * e_x) / self._half_w
        v = (self.v_max - self.v_min) * drive + self.v_min  # (3.45), mA
        self._update(min(max(drive, 0.0), 1.0), r, sigma, hidden)  # sat[v] (3.5) of the model
        # the stimulator delivers [0, v_max]: beyond the saturation estimate recruits nothing more
        self.last_current_mA = min(max(v, 0.0), self.v_max)
        return self.to_action(recruitment(self.last_current_mA, self._plant_I_t, self._plant_I_s), 0.0)

    def _update(self, u: float, r: float, sigma: np.ndarray, hidden: np.ndarray) -> None:
        """Advance observers (3.27)-(3.28) and weights (3.38) over one period with ``u`` held."""
        dt = self._dt
        x0 = self.x_hat
        x1 = u + (x0 - u) * self._x_decay
        # mean of the exponential x_hat(t) over the step, for the fatigue observer
        x_mean = u + (x0 - u) * (1.0 - self._x_decay) / (self._half_w * dt)
        self.mu_hat = fatigue_after(dt, self.mu_hat, x_mean, self.T_f_hat, self.T_r_hat, self.mu_min_hat)
        self.x_hat = x1
        if r != 0.0:
            back = self.W[1:] * hidden * (1.0 - hidden) * r  # sigma'^T W r
            W = self.W + (dt * self.gamma_w * r) * sigma
            U = self.U + (dt * self.gamma_u) * np.outer(self._y, back)
            self.W = _project(W, self.w_bound)
            self.U = _project(U, self.u_bound)

    @property
    def stats(self) -> dict[str, Any]:
        """Current observer states and weight norms (for logging)."""
        return {"x_hat": self.x_hat, "mu_hat": self.mu_hat, "current_mA": self.last_current_mA,
                "W_norm": float(np.linalg.norm(self.W)), "U_norm": float(np.linalg.norm(self.U))}


def _project(M: np.ndarray, bound: float) -> np.ndarray:
    """Projection onto ``{||M||_F <= bound}`` (radial rescaling)."""
    norm = float(np.sqrt(np.sum(M * M)))
    return M if norm <= bound else M * (bound / norm)


__all__ = ["FatigueCompensationNN", "TABLE_3_1"]
