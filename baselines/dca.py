"""Dynamic control allocation between FES and a knee motor by NMPC (seed 000, ch. 6.2-6.3).

The NMPC of ch. 4 (:mod:`baselines.nmpc`) with the fatigue state in the prediction model and both
actuators as inputs, (6.7)-(6.9): state ``[theta, theta_dot, a, mu]``, inputs ``[tau_m, u]`` (motor
torque in N m, normalized stimulation), box ``tau_m in [-K_m i_max, K_m i_max]`` (``i_max`` of the
env's motor actuator, ``K_m`` of the model) and ``u in [0, 1]``. Weights ``Q = diag(200, 20, 20,
50)``, ``R = diag(1, 20)`` (after 6.11). The target splits the holding torque of the reference angle
between the actuators, 50/50 in the text (6.11: ``tau_m,des`` is +10 N m for extension, the
printed -10 N m has the wrong sign), with ``a_des = u_des`` and ``mu_des = 1`` (the printed 0 would
reward fatiguing the muscle; the printed linearization uses 1). The terminal weight solves the
Riccati equation (6.10) at that 50/50 point (the printed 6.12-6.13 are evaluated elsewhere, spec
section 6). The optimizer then trades motor effort against stimulation and fatigue over the
horizon: that trade is the allocation.

The FES-only NMPC that ch. 6.3 compares against is ``GradientProjectionNMPC(fatigue_model=True)``
(same Q, ``R = 20``).
"""

from __future__ import annotations

from typing import Any

from fes_gym.validation import check_number

from .nmpc import DISTURBANCE_STD, GAIN_STD, CasadiNMPC, GradientProjectionNMPC


class GradientProjectionDCA(GradientProjectionNMPC):
    """Gradient-projection DCA of a hybrid FES/motor knee (ch. 6.2; solver of ch. 4.2.2).

    Args:
        horizon: prediction horizon (s), 0.5 in the text.
        Q, R: weights on ``[theta, theta_dot, a, mu]`` and ``[tau_m, u]``; defaults (6.11) ff.
        fes_share: FES share of the holding torque in the target inputs (0.5 in 6.11).
        max_iterations, tolerance, step_init: see :class:`~baselines.nmpc.GradientProjectionNMPC`.
        offset_free, disturbance_std, fatigue_std, gain_estimate, gain_std, activation_estimate: the
            offset-free variant and its muscle-gain and activation-time-constant estimates, see
            :class:`~baselines.nmpc.KneeMPC`.
    """

    name = "dca"
    motors = (1,)
    hybrid = True

    def __init__(self, horizon: float = 0.5, Q: Any = None, R: Any = None, fes_share: float = 0.5,
                 max_iterations: int = 5, tolerance: float = 1e-6, step_init: float = 0.05,
                 offset_free: bool = False, disturbance_std: float = DISTURBANCE_STD,
                 fatigue_std: float | None = None, gain_estimate: bool = False,
                 gain_std: float = GAIN_STD, activation_estimate: bool = False) -> None:
        super().__init__(horizon=horizon, Q=Q, R=R, fatigue_model=True, max_iterations=max_iterations,
                         tolerance=tolerance, step_init=step_init, offset_free=offset_free,
                         disturbance_std=disturbance_std, fatigue_std=fatigue_std, gain_estimate=gain_estimate,
                         gain_std=gain_std, activation_estimate=activation_estimate)
        self.fes_share = check_number(fes_share, "fes_share", 0.0, 1.0)


class CasadiDCA(CasadiNMPC):
    """The DCA problem of :class:`GradientProjectionDCA` solved by a casadi NLP solver.

    Args:
        horizon, Q, R, fes_share: see :class:`GradientProjectionDCA`.
        solver, tolerance, max_iterations: see :class:`~baselines.nmpc.CasadiNMPC`.
        offset_free, disturbance_std, fatigue_std, gain_estimate, gain_std, activation_estimate: see
            :class:`~baselines.nmpc.KneeMPC`.
    """

    name = "dca_casadi"
    motors = (1,)
    hybrid = True

    def __init__(self, horizon: float = 0.5, Q: Any = None, R: Any = None, fes_share: float = 0.5,
                 solver: str = "sqpmethod", tolerance: float = 1e-8, max_iterations: int = 100,
                 offset_free: bool = False, disturbance_std: float = DISTURBANCE_STD,
                 fatigue_std: float | None = None, gain_estimate: bool = False,
                 gain_std: float = GAIN_STD, activation_estimate: bool = False) -> None:
        super().__init__(horizon=horizon, Q=Q, R=R, fatigue_model=True, solver=solver,
                         tolerance=tolerance, max_iterations=max_iterations, offset_free=offset_free,
                         disturbance_std=disturbance_std, fatigue_std=fatigue_std, gain_estimate=gain_estimate,
                         gain_std=gain_std, activation_estimate=activation_estimate)
        self.fes_share = check_number(fes_share, "fes_share", 0.0, 1.0)
