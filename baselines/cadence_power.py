"""Cadence and power tracking on the motorized FES cycle: Controllers A, B and C of seed 001 ch. 3.

Seed 001 (Cousin 2019), ch. 3, on ``fes_gym/Cycle-v0`` (tasks ``cycle_power``, ``cycle_cadence``).
Table 3-1 assigns the objectives per crank region:

============  ======  =====================  ======================
Controller    Region  Motor                  Muscles
============  ======  =====================  ======================
A (ch. 3)     FES     cadence                instantaneous power
              KDZ     cadence                none
B ([86])      FES     instantaneous power    cadence
              KDZ     cadence                none
C ([87])      FES     cadence                discretized power
              KDZ     cadence                none
============  ======  =====================  ======================

Error systems (ch. 3.1), SI units (angles rad, torques N m)::

    e1 = q_d - q,  e2 = e1_dot + alpha e1,  z = [e1, e2]                              (3-1), (3-2)
    r(z) = (k2 + k3 ||z|| + k4 ||z||^2 + k5 |u_other|) sgn(e2) + k1 e2     robust cadence torque (3-7)
    e3 = int_{t0}^t (tau_d - tau_m_hat) dt,   tau_d = P_d / q_dot_d                 (3-9), ch. 3.3.2

``q_d`` is the env's crank-angle reference (the integral of the cadence reference); ``t0`` is the
start of stimulation (the task's ``fes_start``: the torque controller acts only once the desired
cadence is reached, ch. 3.3.2); ``P_d`` is the task's rider power target (10 W at 50 RPM, Table
3-2). Before ``fes_start`` the motor runs the cadence law alone (the motor-only ramp). The FES
region is ``sigma_m(q_stim)``, ``q_stim = q + 0.1 q_dot`` (ch. 3.3.2), read from
``info["stimulation_region"]``; muscle ``m`` gets ``pw_m = k_m sigma_m u_M`` (2-5).

Measured rider torque ``tau_m_hat`` (``torque_estimate``):

* ``"power_meter"`` (default): the power-meter torque ``info["rider_torque"]``. The power tracked is
  then the env's own objective, ``rider_power_W = tau_pm q_dot`` against ``rider_power_reference_W``.
* ``"passive_removed"``: the power-meter torque minus an eighth-order Fourier fit of the passive
  rider's power-meter torque recorded during the motor-only ramp (ch. 3.3.2, Assumption 2.2: the
  analogue of (2-13)-(2-16) with the power meter as sensor). This takes the legs' gravity and
  inertia ripple out of the torque error. The power tracked is then Cousin's ``P = tau_m_hat q_dot``
  *above* the passive rider: for the AB rider the power meter then reads about 3 W less than with
  ``"power_meter"`` (``LEARNED.md``). The task's ramp ends at ``fes_start``, so the fit uses the last revolution
  before it (``fit_revolutions``), at 96-100 % of the desired cadence.

``error_signal = "torque"`` (default) integrates the torque error of (3-9). ``"power"``
integrates ``tau_d - tau_m_hat q_dot / q_dot_d``: the power error in torque units (``P_d = tau_d
q_dot_d``, ch. 3.3.2). The two differ by the covariance of torque and cadence. That covariance is
small on the real trike but not on the simulated rider, whose legs put a ripple on the crank
(spec sec. 14).

Units of ``u_M`` and ``B_sigma``. Sec. 3.3.2 gives the gains but neither the unit of ``u_M`` nor
the value of ``B_sigma`` in (3-13). The gain condition ``k5 >= B_M_bar`` of Theorem 3.1 (a bound on
the muscle effectiveness per unit of ``u_M``) hints at a unit. Controller A's ``k5 = 0.01`` is an
effectiveness per microsecond, the order of the AB rider's crank torque per us (``LEARNED.md``). So
``u_M`` is taken as a pulse width in us, and ``B_sigma = 1`` N m/us lets the chapter's ``k6`` (us
per N m s) and ``k7`` (us) act directly. Controllers B and C follow papers ([86], [87]) that are not
in the seeds. They are built here from Table 3-1's roles in the error-system style of ch. 3, using
the sec. 3.3.2 gains where they fit; each class lists its departures.

Gains changed for the simulated rider (the measurements behind them: ``LEARNED.md``). With
Controller A's published motor gains (``k1`` in [5, 9], ``k2 = 0.09``, ``k3 = k4 = 0.035``) the
simulated legs' ripple leaves a cadence std far above the text's and the motor often saturated:
it needs a stiffer loop. A therefore uses Controller C's published motor gains (``k1 = 15``,
``k2 = 1.5``, ``k3 = 7.5``, ``k4 = 42.5``); both A and C track cadence with the motor everywhere.
B's motor uses the same gains in the KDZ. Details are in each class.

Anti-windup (not in the text): an integral error stops growing in the direction in which its
actuator is saturated: every pulse width at its limit, the motor current at its limit, or a zero
pulse width asked to go lower. A weak or over-performing rider then cannot wind it up without bound.

No controller reads ``info["activation"]`` or ``info["fatigue"]``. Every signal used is one a real
trike measures (encoder, power meter, applied inputs) or one fixed a priori (regions).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from fes_gym.envs import EnvDescription
from fes_gym.errors import ConfigError

from ._cycling import (
    N_MUSCLES,
    CycleActionMap,
    CycleMeasurement,
    PassiveTorqueFit,
    cadence_errors,
    check_number,
    measure,
    robust_cadence_torque,
)
from .base import Policy

TORQUE_ESTIMATES = ("power_meter", "passive_removed")
ERROR_SIGNALS = ("torque", "power")
DEFAULT_POWER_W = 10.0  # ch. 3: desired power 10 W at 50 RPM (Table 3-2)
C_MOTOR_GAINS = (15.0, 1.5, 7.5, 42.5)  # Controller C's k1..k4, sec. 3.3.2 (k4 mid-range of [35, 50])


def _integrate(e: float, rate: float, dt: float, saturated: int) -> float:
    """Forward-Euler step of an integral error, frozen in the direction of a saturated actuator
    (``saturated``: +1 upper limit, -1 lower limit, 0 none)."""
    if saturated * rate > 0:
        return e
    return e + rate * dt


class _CadencePower(Policy):
    """Shared configuration and signal handling of Controllers A, B and C (module docstring).

    Args:
        alpha, k1..k7: gains of (3-2), the cadence law (3-7) and the torque law (3-13); their role
            per controller is given in its docstring.
        b_sigma: ``B_sigma``, the nominal muscle effectiveness (N m/us) that scales a torque-like
            law into the muscle input ``u_M`` (us).
        muscle_gains: ``k_m`` of (2-5), six dimensionless scalings (order RQ, RH, RG, LQ, LH, LG).
        power_W: rider power target (W); ``None``: the task's, else 10 W (ch. 3).
        torque_estimate: ``"power_meter"`` or ``"passive_removed"`` (module docstring).
        error_signal: ``"torque"`` (3-9) or ``"power"`` (module docstring).
        fourier_order, fit_revolutions: the passive fit of ``"passive_removed"`` (8 harmonics,
            ch. 3.3.2; revolutions of motor-only data before ``fes_start``).
        b_e: motor constant (N m/A at the crank, (2-3)); ``None``: ``description.K_m``.

    ``stats``: ``motor_saturated_steps`` and ``pw_saturated_steps`` (steps whose command exceeded
    the actuator limits and was clipped), ``passive_fit_rms`` (N m, residual of the passive fit).
    """

    plants = ("cycle",)
    motors = (1,)
    model_based = False

    def __init__(self, alpha: float, k1: float, k2: float, k3: float, k4: float, k5: float,
                 k6: float, k7: float, b_sigma: float, muscle_gains: Sequence[float] = (1.0,) * N_MUSCLES,
                 power_W: float | None = None, torque_estimate: str = "power_meter",
                 error_signal: str = "torque", fourier_order: int = 8, fit_revolutions: float = 1.0,
                 b_e: float | None = None) -> None:
        self.alpha = check_number(alpha, "alpha", 0.0, 1e3, low_open=True)
        self.k1, self.k2, self.k3, self.k4, self.k5, self.k6, self.k7 = (
            check_number(v, f"k{i}", 0.0, 1e4) for i, v in enumerate((k1, k2, k3, k4, k5, k6, k7), 1))
        self.b_sigma = check_number(b_sigma, "b_sigma", 0.0, 1e6, low_open=True)
        try:
            km = np.asarray(muscle_gains, dtype=float)
        except (TypeError, ValueError) as exc:
            raise ConfigError(f"muscle_gains must be {N_MUSCLES} numbers >= 0, got {muscle_gains!r}") from exc
        if km.shape != (N_MUSCLES,) or not np.all(np.isfinite(km) & (km >= 0)):
            raise ConfigError(f"muscle_gains must be {N_MUSCLES} finite numbers >= 0 (k_m of (2-5), order RQ, "
                              f"RH, RG, LQ, LH, LG), got {muscle_gains!r}")
        self.muscle_gains = km
        self.power_W = None if power_W is None else check_number(power_W, "power_W", 0.0, 500.0)
        if torque_estimate not in TORQUE_ESTIMATES:
            raise ConfigError(f"torque_estimate must be one of {TORQUE_ESTIMATES}, got {torque_estimate!r}")
        self.torque_estimate = torque_estimate
        if error_signal not in ERROR_SIGNALS:
            raise ConfigError(f"error_signal must be one of {ERROR_SIGNALS}, got {error_signal!r}")
        self.error_signal = error_signal
        self._fit = PassiveTorqueFit(fourier_order, fit_revolutions)
        self.b_e_config = None if b_e is None else check_number(b_e, "b_e", 0.0, 100.0, low_open=True)

    # --- episode ------------------------------------------------------------------------------
    def reset(self, description: EnvDescription, model: Any | None = None) -> None:
        super().reset(description, model)
        self.actions = CycleActionMap(description.actuators, n_motors=1)
        self.dt = float(description.dt)
        b_e = self.b_e_config if self.b_e_config is not None else getattr(description, "K_m", None)
        if b_e is None or not b_e > 0:
            raise ConfigError("b_e: the motor constant (N m/A at the crank, (2-3)) is neither configured nor "
                              "given by description.K_m")
        self.b_e = float(b_e)
        self.fes_start = float(getattr(description.task, "fes_start", 0.0))
        self._fit.clear()
        self._fes_started = False
        self._i_low, self._i_high = (float(v[0]) for v in self.actions.current_limits)
        self._stats: dict[str, Any] = {"motor_saturated_steps": 0, "pw_saturated_steps": 0,
                                       "passive_fit_rms": math.nan}
        self._reset_controller()

    def _reset_controller(self) -> None:
        """Per-episode state of a subclass."""

    @property
    def stats(self) -> dict[str, Any]:
        return dict(self._stats)

    # --- shared signal handling ------------------------------------------------------------------
    def act(self, obs: np.ndarray, info: Mapping[str, Any]) -> np.ndarray:
        m = measure(info, self.fes_start)
        e1, _, e2 = cadence_errors(m, self.alpha)
        if not m.fes_enabled:
            # motor-only ramp: the cadence law alone (k5 = 0 outside the FES regions, Theorem 3.1);
            # the passive rider's power-meter torque is recorded for the Fourier fit
            if self.torque_estimate == "passive_removed" and not np.any(m.pulse_width > 0):
                self._fit.record(m.q, m.rider_torque)
            return self._command(np.zeros(N_MUSCLES), self._motor_cadence(e1, e2, 0.0))
        if not self._fes_started:
            self._fes_started = True
            if self.torque_estimate == "passive_removed":
                self._fit.fit()
                self._stats["passive_fit_rms"] = self._fit.rms_residual
        return self._act_fes(m, e1, e2)

    def _act_fes(self, m: CycleMeasurement, e1: float, e2: float) -> np.ndarray:
        """The controller's action once stimulation is enabled."""
        raise NotImplementedError

    def _motor_cadence(self, e1: float, e2: float, k5_u: float) -> float:
        """Motor current of the robust cadence law (3-7): ``u_e = r(z) / B_e`` (A)."""
        return robust_cadence_torque(e1, e2, self.k1, self.k2, self.k3, self.k4, k5_u) / self.b_e

    def _rider_torque(self, m: CycleMeasurement) -> float:
        """``tau_m_hat`` (N m), per ``torque_estimate`` and, for ``"power"``, scaled by ``q_dot / q_dot_d``."""
        tau_hat = m.rider_torque - self._fit(m.q)
        if self.error_signal == "power" and m.q_dot_d > 0:
            tau_hat *= m.q_dot / m.q_dot_d
        return tau_hat

    def _torque_target(self, m: CycleMeasurement) -> float:
        """``tau_d = P_d / q_dot_d`` (ch. 3.3.2): the configured power, else the task's, else 10 W."""
        if self.power_W is not None:
            p_d = self.power_W
        elif math.isfinite(m.power_reference):
            p_d = m.power_reference
        else:
            p_d = DEFAULT_POWER_W
        return p_d / m.q_dot_d if m.q_dot_d > 0 else 0.0

    def _pw_saturation(self, u_M: float, scale: float = 1.0) -> int:
        """+1 when every stimulated channel's ``k_m u_M scale`` reaches its limit, -1 when ``u_M <= 0``."""
        if u_M <= 0:
            return -1
        used = self.muscle_gains > 0
        return 1 if used.any() and np.all(self.muscle_gains[used] * u_M * scale >= self.actions.pw_max[used]) else 0

    def _command(self, pulse_widths: np.ndarray, current: float) -> np.ndarray:
        """Normalized action, saturated at the actuator limits; counts the clipped steps."""
        if not self._i_low <= current <= self._i_high:
            self._stats["motor_saturated_steps"] += 1
        if np.any(pulse_widths > self.actions.pw_max):
            self._stats["pw_saturated_steps"] += 1
        return self.actions(pulse_widths, current)


class CadencePowerA(_CadencePower):
    """Controller A (ch. 3.1): the motor tracks cadence everywhere, the muscles instantaneous torque.

    ::

        u_e = [(k2 + k3 ||z|| + k4 ||z||^2 + k5 |u_M|) sgn(e2) + k1 e2] / B_e           (3-7)
        u_M = [k6 e3 + k7 sgn(e3)] / B_sigma,   pw_m = k_m sigma_m u_M                  (3-13), (2-5)

    ``k5 |u_M|`` acts only in the FES regions (Theorem 3.1). ``u_M`` is in us (module docstring);
    a negative ``u_M`` is applied as 0 us. ``e3`` (3-9) integrates ``tau_d - tau_m_hat`` from the
    start of stimulation in both regions, as in the text: it grows in the KDZ (Theorem 3.2).

    Defaults: sec. 3.3.2 gains of Controller A, mid-range where a range is given: ``alpha = 6``,
    ``k5 = 0.01``, ``k7 = 2.375`` ([0.75, 4]), ``B_sigma = 1`` N m/us (not in the text). Changed for
    the simulated rider:

    * ``k1..k4`` are Controller C's ``15, 1.5, 7.5, 42.5`` instead of A's ``[5, 9], [0.08, 0.10],
      [0.02, 0.05], [0.02, 0.05]``, which leave the simulated rider's ripple in the cadence and
      the motor saturated (``LEARNED.md``).
    * ``k6 = 15`` is the lower end of [15, 60] (mid-range 37.5). With the raw power meter the
      muscles chase the legs' ripple harder as ``k6`` grows (``LEARNED.md``).

    Args: see :class:`_CadencePower` (here ``k6`` is in us/(N m s) and ``k7`` in us).
    """

    name = "cadence_power_a"

    def __init__(self, alpha: float = 6.0, k1: float = C_MOTOR_GAINS[0], k2: float = C_MOTOR_GAINS[1],
                 k3: float = C_MOTOR_GAINS[2], k4: float = C_MOTOR_GAINS[3], k5: float = 0.01,
                 k6: float = 15.0, k7: float = 2.375, b_sigma: float = 1.0, **kwargs: Any) -> None:
        super().__init__(alpha, k1, k2, k3, k4, k5, k6, k7, b_sigma, **kwargs)

    def _reset_controller(self) -> None:
        self.e3 = 0.0

    def _act_fes(self, m: CycleMeasurement, e1: float, e2: float) -> np.ndarray:
        u_M = (self.k6 * self.e3 + self.k7 * float(np.sign(self.e3))) / self.b_sigma
        pw = self.muscle_gains * m.region * max(u_M, 0.0)
        in_fes = bool(m.region.any())
        current = self._motor_cadence(e1, e2, self.k5 * abs(u_M) if in_fes else 0.0)
        rate = self._torque_target(m) - self._rider_torque(m)
        self.e3 = _integrate(self.e3, rate, self.dt, self._pw_saturation(u_M))
        return self._command(pw, current)


class CadencePowerB(_CadencePower):
    """Controller B (Table 3-1, [86]): the muscles track cadence and the motor power in the FES regions.

    [86] is not in the seeds. This is Table 3-1's role assignment in the error-system style of
    ch. 3.1, with the roles of Controller A swapped::

        FES region:  u_e = -[k6 e3 + k7 sgn(e3)] / B_e                                (3-13 on the motor)
                     u_M = [(k2 + k3 ||z|| + k4 ||z||^2 + k5 |u_e|) sgn(e2) + k1 e2] / B_sigma  (3-7 on the muscles)
        KDZ:         u_e = [(k2' + k3' ||z|| + k4' ||z||^2) sgn(e2) + k1' e2] / B_e    (3-7, motor_cadence_gains)

    The motor's power law reaches the rider through the cadence loop. When the rider torque is
    below the target (``e3 > 0``) the motor resists; the cadence falls behind and the muscles'
    cadence law stimulates more. ``k5 |u_e|`` lets the muscle law dominate the motor's input: the
    text's ``k5 = 1.5 >= b_e = 0.93`` N m/A is the counterpart of Theorem 3.1's ``k5 >= B_M_bar``.
    ``u_M`` is in us and ``B_sigma`` in N m/us. The motor-only ramp runs the KDZ law.

    Defaults: sec. 3.3.2 gains of Controller B: ``alpha = 6``, ``k1 = 0.75``, ``k2 = 0.1``,
    ``k3 = k4 = 0.05``, ``k5 = 1.5``, ``k6 = 0.85`` (1/s), ``k7 = 0.35`` (N m). Not in the text:

    * ``B_sigma = 0.2`` N m/us, chosen by a scan on the AB rider (``LEARNED.md``): smaller values
      saturate the pulse width, larger ones slow the mean. A muscle cadence loop delayed by the
      EMD plus activation cannot cancel the legs' ripple, whatever its gain; the text's B also
      tracked cadence worst.
    * ``motor_cadence_gains`` = Controller C's motor gains ``(15, 1.5, 7.5, 42.5)``, as for A;
      B's gain list does not separate the motor's KDZ law.

    Args: see :class:`_CadencePower`; ``motor_cadence_gains`` is ``(k1', k2', k3', k4')`` of the
    motor's KDZ cadence law.
    """

    name = "cadence_power_b"

    def __init__(self, alpha: float = 6.0, k1: float = 0.75, k2: float = 0.1, k3: float = 0.05,
                 k4: float = 0.05, k5: float = 1.5, k6: float = 0.85, k7: float = 0.35,
                 b_sigma: float = 0.2, motor_cadence_gains: Sequence[float] = C_MOTOR_GAINS,
                 **kwargs: Any) -> None:
        super().__init__(alpha, k1, k2, k3, k4, k5, k6, k7, b_sigma, **kwargs)
        try:
            gains = tuple(float(v) for v in motor_cadence_gains)
        except (TypeError, ValueError) as exc:
            raise ConfigError(f"motor_cadence_gains must be 4 numbers (k1, k2, k3, k4) >= 0, got "
                              f"{motor_cadence_gains!r}") from exc
        if len(gains) != 4:
            raise ConfigError(f"motor_cadence_gains must be 4 numbers (k1, k2, k3, k4) >= 0, got "
                              f"{motor_cadence_gains!r}")
        k1m, k2m, k3m, k4m = (check_number(v, f"motor_cadence_gains[{i}]", 0.0, 1e4)
                              for i, v in enumerate(gains))
        self.motor_cadence_gains: tuple[float, float, float, float] = (k1m, k2m, k3m, k4m)

    def _reset_controller(self) -> None:
        self.e3 = 0.0

    def _motor_cadence(self, e1: float, e2: float, k5_u: float) -> float:
        """The motor's KDZ (and ramp) cadence law (3-7) with ``motor_cadence_gains``."""
        return robust_cadence_torque(e1, e2, *self.motor_cadence_gains, k5_u) / self.b_e

    def _act_fes(self, m: CycleMeasurement, e1: float, e2: float) -> np.ndarray:
        rate = self._torque_target(m) - self._rider_torque(m)
        if not m.region.any():  # KDZ: the motor tracks cadence; e3 keeps integrating (3-9)
            self.e3 += rate * self.dt
            return self._command(np.zeros(N_MUSCLES), self._motor_cadence(e1, e2, 0.0))
        current = -(self.k6 * self.e3 + self.k7 * float(np.sign(self.e3))) / self.b_e
        r = robust_cadence_torque(e1, e2, self.k1, self.k2, self.k3, self.k4, self.k5 * abs(current))
        pw = self.muscle_gains * m.region * max(r / self.b_sigma, 0.0)
        # e3 > 0 asks for more braking: frozen while the current is at its lower limit (and vice versa)
        saturated = -1 if current >= self._i_high else (1 if current <= self._i_low else 0)
        self.e3 = _integrate(self.e3, rate, self.dt, saturated)
        return self._command(pw, current)


class CadencePowerC(_CadencePower):
    """Controller C (Table 3-1, [87]): the motor tracks cadence, the muscles the per-cycle mean torque.

    [87] is not in the seeds. This is built from Table 3-1 and the footnotes of Table 3-2
    (``e_tau(k)`` is the average torque error of crank cycle ``k``; both legs get identical
    stimulation, Fig. 3-9)::

        e_tau(k) = tau_d - mean_{cycle k} tau_m_hat,   E(k) = sum_{j <= k} e_tau(j)
        u_M(k)   = [k6 E(k) + k7 sgn(E(k))] / B_sigma,  held over cycle k + 1,  pw_m = k_m sigma_m u_M
        u_e      = [(k2 + k3 ||z|| + k4 ||z||^2 + k5 |u_M|) sgn(e2) + k1 e2] / B_e    (3-7, k5 in FES only)

    A crank cycle is one revolution counted from the crank angle at the start of stimulation, so
    the update falls at the same crank angle every cycle (ch. 3.1.2). The first cycle after
    ``fes_start`` runs with ``u_M = 0``. ``u_M`` is in us as for Controller A (``B_sigma = 1``
    N m/us), so ``k6`` is in us per N m. The loop gain per cycle is ``k6 dtau/dpw``; for the AB
    rider the error shrinks about 2.5-fold per cycle.

    Defaults: sec. 3.3.2 gains of Controller C, mid-range where a range is given: ``alpha = 3.5``
    ([1, 6]), ``k1 = 15``, ``k2 = 1.5``, ``k3 = 7.5``, ``k4 = 42.5`` ([35, 50]), ``k6 = 32.5``
    ([30, 35]), ``k7 = 0`` (none listed). Changed: the text's ``k5 = 6`` cannot be used with ``u_M``
    in us (it would add 600 N m at 100 us), so Controller A's ``k5 = 0.01`` per us is used.

    Args: see :class:`_CadencePower` (here ``k6`` is in us/(N m) and ``k7`` in us).

    ``stats`` adds ``cycle_torque_error``: ``e_tau(k)`` of each completed cycle (N m).
    """

    name = "cadence_power_c"

    def __init__(self, alpha: float = 3.5, k1: float = C_MOTOR_GAINS[0], k2: float = C_MOTOR_GAINS[1],
                 k3: float = C_MOTOR_GAINS[2], k4: float = C_MOTOR_GAINS[3], k5: float = 0.01,
                 k6: float = 32.5, k7: float = 0.0, b_sigma: float = 1.0, **kwargs: Any) -> None:
        super().__init__(alpha, k1, k2, k3, k4, k5, k6, k7, b_sigma, **kwargs)

    def _reset_controller(self) -> None:
        self.E = 0.0
        self.u_M = 0.0
        self._q0: float | None = None
        self._cycle = 0
        self._sum = self._time = 0.0
        self._stats["cycle_torque_error"] = []

    def _act_fes(self, m: CycleMeasurement, e1: float, e2: float) -> np.ndarray:
        if self._q0 is None:
            self._q0 = m.q
        cycle = math.floor((m.q - self._q0) / (2.0 * math.pi))
        if cycle > self._cycle and self._time > 0:
            e_tau = self._torque_target(m) - self._sum / self._time
            self._stats["cycle_torque_error"].append(e_tau)
            self.E = _integrate(self.E, e_tau, 1.0, self._pw_saturation(self.u_M))
            self.u_M = (self.k6 * self.E + self.k7 * float(np.sign(self.E))) / self.b_sigma
            self._cycle, self._sum, self._time = cycle, 0.0, 0.0
        self._sum += self._rider_torque(m) * self.dt
        self._time += self.dt
        pw = self.muscle_gains * m.region * max(self.u_M, 0.0)
        in_fes = bool(m.region.any())
        return self._command(pw, self._motor_cadence(e1, e2, self.k5 * abs(self.u_M) if in_fes else 0.0))
