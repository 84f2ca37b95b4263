"""Fatigue-switched FES/motor control: feedback linearization + variable-gain super-twisting.

Seed 000 (Kirsch 2016), ch. 5. The knee dynamics (5.1)-(5.8) are feedback linearized (5.14) with
the switched actuation gain ``B_sigma`` of (5.9): the quadriceps (``psi_l psi_v mu kappa_k``) while
the muscle is fresh, the motor (``K_m kappa_m``) while it is fatigued. The linearized error system
(5.15)-(5.18) is driven onto the sliding surface ``s = e2 + alpha e1`` by the variable-gain
super-twisting algorithm (VGSTA, 5.19) with constant gains, as in ch. 5.4::

    e1 = q_d - q,   e2 = e1_dot,   s = e2 + alpha e1
    u2 = -alpha e2 + u3                                                         (5.17)
    u3 = -k1 phi1(s) - z,  z_dot = k2 phi2(s)                                   (5.19)
    phi1 = |s|^(1/2) sign(s) + k3 s,   phi2 = sign(s)/2 + 3/2 k3 |s|^(1/2) sign(s) + k3^2 s
    tau  = J (q_d_ddot - u2) + G(q) - tau_p(q, q_dot)                           (5.14)
    u1   = tau / B_sigma,   stimulation = kappa_k sigma_k u1,   current = kappa_m sigma_m u1

``G = m g l_c sin(q + q_eq)`` and ``tau_p`` (5.2) come from the model instance given at reset
(``-KneePlant.gravity_torque`` and ``KneePlant.passive_torque``), whose subject may differ from
the plant's. ``J``, ``G`` and ``tau_p`` enter exactly as in (5.1); the muscle gain is the model's
own form (the smooth ``gaussian`` one of ch. 5 for ``kirsch2016/SCI-ch5``; for the ``quadratic``
form ``psi_l psi_v`` can reach 0 and is floored at 1e-3 N m, so the command saturates there).
Because the applied inputs are ``kappa u1`` and ``u1`` is divided by ``B_sigma``, which contains
``kappa``, the Table 5.2 scalings ``kappa_k = kappa_m = 1`` cancel in the closed loop; they are kept
so that the law reads as (5.8)-(5.10).

Switching (5.10) uses a logic-based domain ``F`` with hysteresis (ch. 5.4): FES -> motor when the
*estimated* fatigue drops below ``mu_off`` (0.5), motor -> FES when it recovers above ``mu_on``
(0.9). The estimate comes from an open-loop observer that integrates the model's activation law
(2.6) and fatigue law (3.6 / 5.7, with the model's ``T_a``, ``T_f``, ``T_r``, ``mu_min``) from the
stimulation actually applied (``info["stimulation"]``); the plant's true ``info["fatigue"]`` and
``info["activation"]`` are never read.

Two departures from ch. 5, both needed on this simulator:

* **Activation dynamics.** Ch. 5 assumes stimulation acts on the muscle directly (below 5.5); the
  plant keeps ``a_dot = (u - a)/T_a``. With ``activation_compensation`` the controller picks the
  stimulation whose *mean* activation over the coming zero-order-hold interval (from the observed
  activation) delivers the linearizing torque, and in motor mode subtracts the decaying FES torque
  of the residual activation from the motor demand. The exact mean inversion makes the end-of-period
  activation alternate (factor -0.85 per period for T_a = 0.02 s, dt = 0.01 s), which after a step
  in demand (the switch back to FES) rings against ``u >= 0``; the stimulation is therefore capped
  so that zero stimulation in the next period could still bring the mean back. Without compensation the
  stimulation is set as if ``a = u`` (ch. 5's assumption).
* **Discretization.** The text's result is a continuous-time simulation. The linear part of (5.19)
  gives ``s_ddot + k1 k3 s_dot + k2 k3^2 s = 0``: with Table 5.2 gains a 589 rad/s oscillation
  damped at 17 rad/s (``zeta = 0.03``). Sampled at 100 Hz with a forward-Euler integral
  (``discretization="euler"``) the loop is unstable (the discrete characteristic polynomial has
  constant term ``1 - h k1 k3 + h^2 k2 k3^2 = 35``). ``discretization="predictive"`` (default)
  keeps the paper gains: at each sample it integrates (5.18)-(5.19) of the nominal linearized
  system, ``s_dot = u3(s, z)``, from the measured ``s`` over the control period with
  ``internal_substeps`` RK4 steps, and applies the constant ``u2`` that moves the real ``s`` to the
  same end value (the exact zero-order-hold solution of ``s_dot = u2 + alpha e2``). At the sampling
  instants ``(s, z)`` then follow the continuous VGSTA flow, whose stability is Theorem 2's.
  When a command saturates, the integral state keeps its value (conditional integration), since
  the predicted end point will not be reached.

Offset-free variant (``offset_free=True``; not in the text, issue 11). With a model of another
person the residual of the linearization (5.14) is a large disturbance for the super-twisting loop,
and an open-loop fatigue observer on the wrong constants switches too late. The variant runs the
augmented-state EKF of :class:`fes_gym.estimation.DisturbanceEKF` on the model's hybrid dynamics
(the DCA's prediction model, :func:`baselines.nmpc.prediction_dynamics`) in place of the
observer: from the measured angle and angular velocity it estimates the activation, the fatigue
(process noise ``fatigue_std``: the measured motion corrects the model's fatigue constants while
the muscle works) and the unmodelled torque ``tau_d``, which is subtracted from the linearizing
torque ``tau``. Switching uses the EKF's fatigue estimate.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from fes_gym.envs import EnvDescription
from fes_gym.errors import ConfigError
from fes_gym.estimation import MuscleObserver, rk4
from fes_gym.plants.knee import FATIGUE_ON
from fes_gym.validation import check_bool, check_choice, check_int, check_number

from .base import Policy
from .nmpc import DISTURBANCE_STD, FATIGUE_STD, knee_disturbance_ekf, prediction_dynamics

DISCRETIZATIONS = ("predictive", "euler")
_MIN_FES_GAIN = 1e-3  # N m: floor of psi_l psi_v (the quadratic form reaches 0; (5.14) divides by it)


def _phi1(s: float, k3: float) -> float:
    """``phi1(s) = |s|^(1/2) sign(s) + k3 s`` of (5.19)."""
    return math.copysign(math.sqrt(abs(s)), s) + k3 * s


def _phi2(s: float, k3: float) -> float:
    """``phi2(s) = sign(s)/2 + 3/2 k3 |s|^(1/2) sign(s) + k3^2 s`` of (5.19) (``phi1 phi1'``, 5.20)."""
    if s == 0.0:
        return 0.0
    r = math.sqrt(abs(s))
    return math.copysign(0.5 + 1.5 * k3 * r, s) + k3 * k3 * s


def vgsta_flow(s: float, z: float, k1: float, k2: float, k3: float, h: float, n: int) -> tuple[float, float]:
    """Integrate the nominal closed loop ``s_dot = -k1 phi1(s) - z``, ``z_dot = k2 phi2(s)``.

    (5.18) with (5.19) and constant gains; RK4 over ``n`` steps of ``h / n``. Returns ``(s, z)``.
    """
    def flow(s_: float, z_: float) -> tuple[float, float]:
        return -k1 * _phi1(s_, k3) - z_, k2 * _phi2(s_, k3)

    s, z = rk4(flow, (s, z), h / n, n)
    return s, z


OBSERVER_MAX_STEP = 0.005
"""Longest RK4 step (s) of the muscle observer: the env's default scheme."""


def mean_activation_weight(T_a: float, h: float) -> float:
    """``c`` with ``mean(a) = u + (a0 - u) c`` over a hold of ``h`` s: ``(T_a/h)(1 - e^(-h/T_a))``."""
    return T_a / h * (1.0 - math.exp(-h / T_a))


class SwitchingSTSMC(Policy):
    """Ch. 5 fatigue-switched feedback-linearizing VGSTA controller for ``fes_gym/KneeHybrid-v0``.

    Args:
        alpha: sliding-surface slope (1/s), Table 5.2: 16.4.
        k1, k2, k3: VGSTA gains of (5.19), Table 5.2: 0.58, 97.6, 59.6 (``k3 = 0``: plain
            super-twisting).
        kappa_k, kappa_m: control scalings of (5.9), Table 5.2: 1 (they cancel, see module doc).
        mu_off: estimated fatigue below which FES hands over to the motor (ch. 5.4: 0.5).
        mu_on: estimated fatigue above which control returns to FES (ch. 5.4: 0.9).
        initial_fatigue: the observer's fatigue at reset (1 = rested).
        discretization: ``"predictive"`` (default) or ``"euler"`` (see module doc).
        internal_substeps: RK4 steps per control period of the predictive VGSTA.
        activation_compensation: account for the activation lag and residual activation.
        offset_free: estimate the torque the model leaves out and the fatigue with the
            augmented-state EKF (module docstring, "Offset-free variant"); ``False`` is ch. 5's law
            with its open-loop observer.
        disturbance_std: random-walk intensity of the torque estimate (N m per sqrt(s)).
        fatigue_std: process noise of the fatigue estimate (1 per sqrt(s)); 0 integrates the
            fatigue open loop as ch. 5 does.

    ``stats``: ``switch_times`` (s), ``modes`` (the mode entered at each switch), ``mode_trace``
    and ``fatigue_estimate`` (one entry per :meth:`act`), ``saturated_steps``, and with
    ``offset_free`` the torque estimate ``disturbance_Nm`` (one entry per :meth:`act`).
    """

    name = "switching_stsmc"
    plants = ("knee",)
    motors = (1,)
    model_based = True

    def __init__(self, alpha: float = 16.4, k1: float = 0.58, k2: float = 97.6, k3: float = 59.6,
                 kappa_k: float = 1.0, kappa_m: float = 1.0, mu_off: float = 0.5, mu_on: float = 0.9,
                 initial_fatigue: float = 1.0, discretization: str = "predictive",
                 internal_substeps: int = 20, activation_compensation: bool = True,
                 offset_free: bool = False, disturbance_std: float = DISTURBANCE_STD,
                 fatigue_std: float = FATIGUE_STD) -> None:
        for field, value in (("alpha", alpha), ("k1", k1), ("k2", k2), ("kappa_k", kappa_k),
                             ("kappa_m", kappa_m)):
            check_number(value, field, 0.0, low_open=True)
        check_number(k3, "k3", 0.0)
        check_number(mu_off, "mu_off", 0.0, 1.0, low_open=True)
        check_number(mu_on, "mu_on", 0.0, 1.0, low_open=True)
        if not mu_off < mu_on:
            raise ConfigError(f"mu_off and mu_on must satisfy 0 < mu_off < mu_on <= 1, got "
                              f"mu_off={mu_off!r}, mu_on={mu_on!r}")
        check_number(initial_fatigue, "initial_fatigue", 0.0, 1.0, low_open=True)
        check_choice(discretization, "discretization", DISCRETIZATIONS)
        check_int(internal_substeps, "internal_substeps", 1, 1000)
        self.offset_free = check_bool(offset_free, "offset_free")
        self.disturbance_std = check_number(disturbance_std, "disturbance_std", 0.0, low_open=True,
                                            unit="N m/sqrt(s)")
        self.fatigue_std = check_number(fatigue_std, "fatigue_std", 0.0, unit="1/sqrt(s)")
        self.alpha, self.k1, self.k2, self.k3 = float(alpha), float(k1), float(k2), float(k3)
        self.kappa_k, self.kappa_m = float(kappa_k), float(kappa_m)
        self.mu_off, self.mu_on = float(mu_off), float(mu_on)
        self.initial_fatigue = float(initial_fatigue)
        self.discretization = discretization
        self.internal_substeps = internal_substeps
        self.activation_compensation = bool(activation_compensation)

    def reset(self, description: EnvDescription, model: Any | None = None) -> None:
        if model is None:
            raise ConfigError("model: SwitchingSTSMC is model-based; pass a KneePlant (its subject may "
                             "differ from the plant's)")
        super().reset(description, model)
        self.dt = float(description.dt)
        v = model.subject.values
        self.J = 1.0 / v["alpha"]
        # Open-loop activation/fatigue estimate from the applied stimulation, with the model's
        # parameters (a mismatched model gives a mismatched estimate).
        self.observer = MuscleObserver(float(v["T_a"]), float(v["T_f"]), float(v["T_r"]), float(v["mu_min"]))
        self.a_hat, self.mu_hat = 0.0, self.initial_fatigue
        T_a = self.observer.T_act
        self._c_mean = mean_activation_weight(T_a, self.dt) if self.activation_compensation else 0.0
        self._decay = math.exp(-self.dt / T_a)
        stim_act, motor_act = description.actuators
        self._u_lim, self._i_lim = (stim_act.low, stim_act.high), (motor_act.low, motor_act.high)
        self.mode = "fes"
        self.z = 0.0
        self._t_prev: float | None = None
        self._switch_times: list[float] = []
        self._modes: list[str] = []
        self._mode_trace: list[str] = []
        self._mu_trace: list[float] = []
        self._saturated = 0
        self.tau_d = 0.0
        if self.offset_free:
            # On the DCA's prediction model (inputs [tau_m, stimulation]); replaces the observer.
            f = prediction_dynamics(model, "hybrid", disturbance=True)
            self._ekf = knee_disturbance_ekf(f, self.dt, self.disturbance_std, self.fatigue_std)
            self._ekf_params = model.p.copy()
            self._ekf_params[FATIGUE_ON] = 1.0
            self._d_trace: list[float] = []

    def _update_observer(self, info: Mapping[str, Any]) -> float:
        t = float(info["time"])
        if self.offset_free:
            self._update_estimator(info, t)
        elif self._t_prev is not None:
            duration = t - self._t_prev
            if duration > 0.0:
                n = max(1, math.ceil(duration / OBSERVER_MAX_STEP - 1e-9))
                self.a_hat, self.mu_hat = self.observer.advance(self.a_hat, self.mu_hat,
                                                                float(info["stimulation"]), duration, n)
        self._t_prev = t
        return t

    def _update_estimator(self, info: Mapping[str, Any], t: float) -> None:
        """Advance the EKF to this measurement: activation, fatigue and torque estimates."""
        ekf, y = self._ekf, (float(info["angle"]), float(info["angular_velocity"]))
        if self._t_prev is None:
            ekf.reset([y[0], y[1], self.a_hat, self.mu_hat])
        elif t > self._t_prev:
            u = (self.model.K_m * float(info["motor_current"]), float(info["stimulation"]))
            ekf.update(u, y, self._ekf_params)
        self.a_hat, self.mu_hat = float(ekf.z[2]), float(ekf.z[3])
        self.tau_d = ekf.d
        self._d_trace.append(self.tau_d)

    def _update_mode(self, t: float) -> None:
        mu = self.mu_hat
        new = "motor" if self.mode == "fes" and mu < self.mu_off else \
              "fes" if self.mode == "motor" and mu > self.mu_on else self.mode
        if new != self.mode:
            self.mode = new
            self._switch_times.append(t)
            self._modes.append(new)

    def _sliding_input(self, s: float, e2: float) -> tuple[float, float]:
        """``u2`` for the coming period and the VGSTA integral state after it."""
        h, k1, k2, k3 = self.dt, self.k1, self.k2, self.k3
        if self.discretization == "euler":
            u3 = -k1 * _phi1(s, k3) - self.z
            return -self.alpha * e2 + u3, self.z + h * k2 * _phi2(s, k3)
        s_end, z_end = vgsta_flow(s, self.z, k1, k2, k3, h, self.internal_substeps)
        # Constant u2 with s(h) = s_end for s_dot = u2 + alpha e2(t), e2(t) = e2 + t u2 (5.15-5.17).
        u2 = ((s_end - s) / h - self.alpha * e2) / (1.0 + 0.5 * self.alpha * h)
        return u2, z_end

    def _actuator_commands(self, tau: float, q: float, qd: float) -> tuple[float, float]:
        """Stimulation and motor current that deliver ``tau`` in the current mode (5.9)-(5.10)."""
        m, c, a_hat, mu_hat = self.model, self._c_mean, self.a_hat, self.mu_hat
        fes_gain = max(m.fes_gain(q, qd), _MIN_FES_GAIN)
        if self.mode == "motor":
            b_sigma = m.K_m * self.kappa_m                                        # sigma_m = 1
            tau_residual = fes_gain * mu_hat * c * a_hat                          # decaying FES torque
            return 0.0, self.kappa_m * ((tau - tau_residual) / b_sigma)
        b_sigma = fes_gain * mu_hat * self.kappa_k                                # sigma_k = 1
        a_mean = self.kappa_k * (tau / b_sigma)              # mean activation over the coming hold
        stim = (a_mean - c * a_hat) / (1.0 - c)
        if c > 0.0:
            # Do not raise the activation beyond what zero stimulation over the next period could
            # bring back to this mean, or the mean inversion rings against u >= 0 (after a switch).
            stim = min(stim, (a_mean / c - self._decay * a_hat) / (1.0 - self._decay))
        return stim, 0.0

    def act(self, obs: np.ndarray, info: Mapping[str, Any]) -> np.ndarray:
        t = self._update_observer(info)
        self._update_mode(t)
        q, qd = float(info["angle"]), float(info["angular_velocity"])
        e1 = float(info["reference"]) - q
        e2 = float(info["reference_dot"]) - qd
        s = e2 + self.alpha * e1
        u2, z_next = self._sliding_input(s, e2)
        m = self.model
        tau = self.J * (float(info["reference_ddot"]) - u2) - m.gravity_torque(q) - m.passive_torque(q, qd)
        if self.offset_free:
            tau -= self.tau_d
        stim, current = self._actuator_commands(tau, q, qd)
        applied = (min(max(stim, self._u_lim[0]), self._u_lim[1]),
                   min(max(current, self._i_lim[0]), self._i_lim[1]))
        if applied != (stim, current):
            self._saturated += 1
        else:  # conditional integration: the VGSTA state advances only when its input is applied
            self.z = z_next
        self._mode_trace.append(self.mode)
        self._mu_trace.append(self.mu_hat)
        return self.to_action(*applied)

    @property
    def stats(self) -> dict[str, Any]:
        out = {"switch_times": list(self._switch_times), "modes": list(self._modes),
               "mode_trace": list(self._mode_trace), "fatigue_estimate": list(self._mu_trace),
               "saturated_steps": self._saturated}
        if self.offset_free:
            out["disturbance_Nm"] = list(self._d_trace)
        return out
