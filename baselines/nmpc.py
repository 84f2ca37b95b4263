"""Gradient-projection NMPC of knee-extension FES (seed 000, ch. 4) and its casadi-solver twin.

Optimal control problem (4.7)-(4.8): at every control step minimize

    J = (x(T) - x_des)' P (x(T) - x_des) + int_0^T (x - x_des)' Q (x - x_des) + (u - u_des)' R (u - u_des) dt

over the horizon ``T = 0.5 s`` (50 intervals at 100 Hz) subject to the model dynamics and the box
``u in [0, 1]``, apply the first input, repeat (ch. 4.3). The problem is discretized with Heun's
method and the trapezoidal rule and solved by the gradient projection algorithm of ch. 4.2.2
(:mod:`baselines._gradient_projection`), warm-started with the shifted previous solution;
:class:`CasadiNMPC` solves the same discretized problem with a casadi NLP solver.

Prediction model. Built from the model instance's own casadi dynamics
(:meth:`fes_gym.plants.KneePlant.casadi_rhs`, never re-typed), in one of three forms:

* ``fes`` (ch. 4.1, eq. 4.6): state ``[theta, theta_dot, a]``, input ``[u]``; ch. 4 assumes a
  time-invariant plant, so the fatigue factor is held at ``mu = 1``.
* ``fes_fatigue`` (ch. 6.3, the FES-only comparison): state ``[theta, theta_dot, a, mu]`` with the
  fatigue dynamics (6.6), input ``[u]``.
* ``hybrid`` (ch. 6.1, eq. 6.7, used by :mod:`baselines.dca`): state ``[theta, theta_dot, a, mu]``,
  inputs ``[tau_m (N m), u]`` in the text's order; the motor current sent to the rig is
  ``tau_m / K_m`` with the model's ``K_m``.

The fatigue forms always integrate (6.6), whatever the ``fatigue`` flag of the model instance.
All parameters are the model's, e.g. ``T_a = 0.18 s`` for P1 (Table 2.1; the printed ch. 4
linearization 4.19 implies 0.16 s).

Discretization and solver (:mod:`baselines._gradient_projection`): inputs held over each control
period, Heun steps of one period, trapezoidal cost, exact discrete costates; GRAMPC's adaptive
line search with a no-increase safeguard; inputs scaled by their box widths in the search
direction (GRAMPC's input scaling, which the text does not mention; it matters for ``[tau_m, u]``).

Target (4.17)/(6.11). ``x_des`` follows the task's current reference ``theta_r``: ``x_des =
[theta_r, 0, a_eq(, 1)]`` and ``u_des`` the input that makes ``theta_r`` an equilibrium with a
rested muscle (``model.equilibrium_input``; ``mu_des = 1``, see spec section 6 on the printed 0).
The terminal weight ``P`` solves the Riccati equation (4.12) of the Jacobian linearization (4.13)
at ``(x_des, u_des)``; targets are cached per distinct reference value. A reference that the
actuators cannot hold (e.g. one below the passive rest angle, which the quadriceps cannot pull
down to) keeps the nearest input at its bound; ``(x_des, u_des)`` is then not an equilibrium and the
terminal cost is merely a weight.

State estimate (ch. 4.3). ``theta`` is ``info["angle"]``; ``theta_dot`` is
``info["angular_velocity"]`` (the rig differentiates its encoder); the activation ``a`` and the
fatigue ``mu`` are not measured: open-loop observers integrate the model's activation (2.6) and
fatigue (6.6) dynamics driven by the applied stimulation ``info["stimulation"]``, starting from a
rested, inactive muscle (``a = 0``, ``mu = 1``). The controllers never read ``info["activation"]``
or ``info["fatigue"]``.

Offset-free variant (``offset_free=True``; not in the text, issue 11). A controller's model is
never the person: a wrong holding torque or muscle gain becomes a steady offset, and a model that
predicts the leg will rise by itself can keep the NMPC from ever stimulating (REPRODUCTION.md,
mismatch section). The variant estimates the torque its model leaves out, ``tau_d`` (N m, the
knee dynamics' additive torque), with the augmented-state EKF of
:class:`fes_gym.estimation.DisturbanceEKF` on the very prediction model the solver uses (the
model's casadi dynamics with ``tau_d`` as a last parameter), measuring ``theta`` and
``theta_dot``; the activation (and, in the fatigue forms, the fatigue, corrected by the
measurements with process noise ``fatigue_std``) are its other states. Each step the estimate
replaces the open-loop observers' state, enters the prediction as a constant torque over the
horizon, and moves the target: ``u_des`` (and ``a_des``) hold ``theta_r`` against the estimated
torque (``KneePlant.equilibrium_input(tau_d=...)``) at the estimated fatigue, so that a
converged estimate makes the target an equilibrium of the plant and the offset vanishes. The
text's targets assume a rested muscle (``mu_des = 1``), which a fatiguing muscle cannot hold, and
the DCA's exact-model offset of several degrees on ch. 6's step is that mismatch traded against
the fatigue weight; offset-free, the DCA keeps its rested stimulation split and the motor makes up
the torque the fatigued muscle lacks, and ``mu_des`` is the current estimate
(:meth:`KneeMPC._desired`). The terminal weight ``P`` stays the one of the reference's first
target. Since that target no longer charges the fatigue already there, its cost is far smaller
than the text's, and the stopping test (step 2f, relative to ``max(J, 1)``) would become a much
stricter absolute one; the target carries the dropped cost as ``cost_offset`` so that the test keeps
the text's scale, and the shifted warm start moves with the target's ``u_des``. In the ch. 4
form, whose model holds ``mu = 1``, the torque estimate also takes up the fatigue of a fatiguing
plant. With the exact model and the plant's own integration scheme the torque estimate stays at
zero.

Gain estimate (``gain_estimate=True``, with ``offset_free``; issue 11). At a held angle a muscle
gain error and a torque offset explain the measured motion equally well, so the torque estimate
takes up both, and the DCA's rested split, computed with the model's gain, has a stronger plant
muscle carry more than its share (and fatigue more; POPULATION.md). The EKF then also estimates the
ratio ``rho`` of the plant's muscle gain to the model's, a constant (``gain_std = 0``) from 1 with
std ``GAIN_INITIAL_STD``, identified while the muscle is still rested and its activation changes
(the rise to a new reference, no added excitation); the prediction's muscle torque is ``rho``
times the model's and the targets divide the FES torque by ``rho`` times the model's gain. With the
exact model ``rho`` stays at 1. The information comes from the torque transient when the
stimulation changes, which is also the activation's: a plant whose activation time constant
differs from the model's biases ``rho`` (slower looks weaker; POPULATION.md).

Activation estimate (``activation_estimate=True``, with ``offset_free``; issue 11). The EKF also
estimates the ratio ``kappa`` of the plant's activation time constant to the model's, a constant
from 1 with std ``ACTIVATION_INITIAL_STD``, identified from the shape of the same transient; the
prediction's (and the filter's) ``T_a`` is ``kappa`` times the model's. It removes the gain
ratio's bias where the activation time constant is the only difference; where the muscle's angle
dependence differs too, ``kappa`` takes up part of that mismatch instead (POPULATION.md).
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from typing import Any, ClassVar

import casadi as ca
import numpy as np

from fes_gym.envs import EnvDescription
from fes_gym.errors import ConfigError
from fes_gym.estimation import DisturbanceEKF, MuscleObserver
from fes_gym.physiology import CASADI, make_torque_functions
from fes_gym.plants import InfeasibleTargetError, KneePlant
from fes_gym.plants.knee import (
    DEFAULT_K_M,
    FATIGUE_ON,
    HALF_PI,
    K_M,
    M0,
    MU_MIN,
    N_PARAMS,
    T_A,
    T_F,
    T_R,
    THETA_EQ,
)
from fes_gym.validation import check_bool, check_int, check_number

from ._gradient_projection import (
    GradientProjectionSolver,
    HorizonProblem,
    ShootingNLPSolver,
    Solution,
    Target,
    weight_matrix,
)
from .base import Policy

PREDICTION_FORMS = ("fes", "fes_fatigue", "hybrid")
OBSERVER_SUBSTEPS = 2  # RK4 substeps per control period for the activation/fatigue observers

# Offset-free estimator (module docstring). The rig measures the angle and (by differencing) the
# angular velocity; 0.1 deg and 1 deg/s are an encoder's resolution and its differenced noise.
DISTURBANCE_STD = 20.0  # N m per sqrt(s): the torque estimate settles within ~0.2 s
MEASUREMENT_STD = (math.radians(0.1), math.radians(1.0))  # rad, rad/s
ACCELERATION_STD = 0.1  # rad/s per sqrt(s): unmodelled angular acceleration besides the torque
INITIAL_TORQUE_STD = 10.0  # N m
MU_TARGET_FLOOR = 0.05  # lowest fatigue estimate an offset-free target is computed for
FATIGUE_STD = 0.05  # 1 per sqrt(s): lets the measured torque correct a model's fatigue constants
GAIN_INITIAL_STD = 0.3  # 1: prior spread of the plant's muscle gain over the model's
GAIN_STD = 0.0  # 1 per sqrt(s): the gain ratio is a constant, identified while it is observable
GAIN_RATIO_FLOOR = 0.1  # lowest gain ratio a target is computed for
ACTIVATION_STD = 0.0  # 1 per sqrt(s): the activation-time-constant ratio is a constant, as the gain ratio
ACTIVATION_INITIAL_STD = 2.0  # 1: prior spread of the plant's activation time constant over the model's
ACTIVATION_RATIO_FLOOR = 0.1  # lowest activation-time-constant ratio the prediction uses

# Default weights: (4.18) for ch. 4, and (6.11) ff. for ch. 6 (the FES-only NMPC of ch. 6.3 uses
# the same Q and R = 20, the stimulation weight of the DCA).
CH4_Q, CH4_R = (10.0, 5.0, 1.0), 1.0
CH6_Q, CH6_R_DCA, CH6_R_FES = (200.0, 20.0, 20.0, 50.0), (1.0, 20.0), 20.0

_PROBLEMS: dict[tuple, HorizonProblem] = {}


def prediction_dynamics(model: KneePlant, form: str, disturbance: bool = False, gain: bool = False,
                        activation: bool = False) -> ca.Function:
    """``f(x, u, p)`` of the prediction model ``form`` from the model's casadi dynamics.

    ``p`` is the knee parameter vector (``N_PARAMS``), followed with ``activation`` by the ratio
    ``kappa`` of the plant's activation time constant to the model's (``T_a`` is ``kappa`` times the
    model's, at least :data:`ACTIVATION_RATIO_FLOOR` times), with ``gain`` by the ratio ``rho`` of
    the plant's muscle gain to the model's (the muscle torque is ``rho`` times the model's) and
    with ``disturbance`` by the unmodelled torque ``tau_d`` (N m) of the offset-free variants,
    last; see the module docstring for the forms.
    """
    if (gain or activation) and not disturbance:
        raise ValueError("a gain or activation ratio parameter comes with the disturbance torque (disturbance=True)")
    n_extra = int(activation) + int(gain)
    p = ca.SX.sym("p", N_PARAMS + n_extra + int(disturbance))
    tau_d = p[N_PARAMS + n_extra] if disturbance else 0.0
    if form == "fes":
        x, u = ca.SX.sym("x", 3), ca.SX.sym("u", 1)
        x_full, u_full = ca.vertcat(x, 1.0), ca.vertcat(u, 0.0)
    elif form == "fes_fatigue":
        x, u = ca.SX.sym("x", 4), ca.SX.sym("u", 1)
        x_full, u_full = x, ca.vertcat(u, 0.0)
    elif form == "hybrid":
        x, u = ca.SX.sym("x", 4), ca.SX.sym("u", 2)  # u = [tau_m, stimulation] as in (6.7)
        x_full, u_full = x, ca.vertcat(u[1], u[0] / p[K_M])
    else:
        raise ValueError(f"prediction form must be one of {PREDICTION_FORMS}, got {form!r}")
    if gain:  # the muscle torque the model's gain leaves out, (rho - 1) psi_l psi_v a mu
        muscle_gain = make_torque_functions(model.form, CASADI).gain(
            HALF_PI - x_full[0] - p[THETA_EQ], -x_full[1], p[M0:M0 + 6])
        rho = p[N_PARAMS + int(activation)]
        tau_d = tau_d + (rho - 1.0) * muscle_gain * x_full[2] * x_full[3]
    p_knee = p[:N_PARAMS]
    if activation:
        kappa = ca.fmax(p[N_PARAMS], ACTIVATION_RATIO_FLOOR)
        p_knee = ca.vertcat(p[:T_A], kappa * p[T_A], p[T_A + 1:N_PARAMS])
    xdot = model.casadi_rhs(x_full, u_full, tau_d, p_knee)[:x.numel()]
    return ca.Function(f"knee_{form}", [x, u, p], [xdot], ["x", "u", "p"], ["x_dot"])


def horizon_problem(model: KneePlant, form: str, Q: np.ndarray, R: np.ndarray, n_steps: int,
                    h: float, disturbance: bool = False, gain: bool = False,
                    activation: bool = False) -> HorizonProblem:
    """The discretized problem for ``form``, shared by every model of the same muscle form.

    Model parameters are inputs of the problem's expressions, so the graph (built once, ~0.5 s)
    depends only on the muscle form, the prediction form, the weights, the grid and whether the
    parameters end with a disturbance torque (and a gain and an activation ratio before it).
    """
    key = (model.form, form, Q.tobytes(), R.tobytes(), n_steps, h, disturbance, gain, activation)
    if key not in _PROBLEMS:
        _PROBLEMS[key] = HorizonProblem(prediction_dynamics(model, form, disturbance, gain, activation), Q, R,
                                        n_steps, h)
    return _PROBLEMS[key]


def knee_disturbance_ekf(f: ca.Function, dt: float, disturbance_std: float,
                         fatigue_std: float = 0.0, gain_std: float | None = None,
                         activation_std: float | None = None) -> DisturbanceEKF:
    """The augmented-state EKF of the knee on the prediction model ``f`` (parameters end with ``tau_d``).

    Angle and angular velocity are measured; the activation is integrated open loop from the
    applied stimulation (zero process noise, as the observers of the text), and so is the fatigue
    (if ``f`` has it) unless ``fatigue_std`` (1 per sqrt(s)) lets the measured motion correct it:
    fatigue is observable only through the muscle torque, apart from a torque offset only while
    the activation varies. With ``gain_std`` (1 per sqrt(s); ``f`` built with ``gain=True``) the
    gain ratio ``rho`` is estimated too, from 1 with std :data:`GAIN_INITIAL_STD`: while the
    muscle is still rested (fatigue known) and its activation varies (the rise to a new
    reference), a muscle torque that scales with the activation tells ``rho`` apart from ``tau_d``.
    With ``activation_std`` (1 per sqrt(s); ``f`` built with ``activation=True``) the ratio
    ``kappa`` of the activation time constants is estimated before them, from 1 with std
    :data:`ACTIVATION_INITIAL_STD`, from the shape of the same transient.
    """
    nx = f.size1_in(0)
    process = (0.0, ACCELERATION_STD, 0.0) + ((fatigue_std,) if nx == 4 else ())
    walks: tuple[float, ...] = (disturbance_std,)
    initial: tuple[float, ...] = (INITIAL_TORQUE_STD,)
    if gain_std is not None:
        walks, initial = (gain_std,) + walks, (GAIN_INITIAL_STD,) + initial
    if activation_std is not None:
        walks, initial = (activation_std,) + walks, (ACTIVATION_INITIAL_STD,) + initial
    return DisturbanceEKF(f, measured=(0, 1), dt=dt, process_std=process,
                          disturbance_std=walks, measurement_std=MEASUREMENT_STD,
                          initial_std=MEASUREMENT_STD + (0.0,) * (nx - 2) + initial,
                          substeps=OBSERVER_SUBSTEPS)


class KneeMPC(Policy):
    """Shared NMPC machinery for the knee rig: prediction model, targets, observers, warm start.

    Args:
        horizon: prediction horizon ``T`` (s), split into ``round(T / dt)`` control periods.
        Q: state weight (diagonal or matrix); default (4.18) ``diag(10, 5, 1)``, or
            ``diag(200, 20, 20, 50)`` (6.11) for fatigue-aware and hybrid prediction.
        R: input weight; default 1 (4.18), 20 (FES-only NMPC of ch. 6.3) or ``diag(1, 20)``
            for ``[tau_m, u]`` (6.11).
        fatigue_model: predict fatigue (state ``[theta, theta_dot, a, mu]``), as the FES-only NMPC
            of ch. 6.3; ``False`` is the time-invariant model of ch. 4.
        offset_free: estimate an unmodelled torque and feed it to the prediction and the target
            (module docstring, "Offset-free variant"); ``False`` is the controller of the text.
        disturbance_std: random-walk intensity of the estimated torque (N m per sqrt(s)), the
            estimator's main tuning knob (used with ``offset_free``).
        fatigue_std: process noise of the estimated fatigue (1 per sqrt(s), used with
            ``offset_free``); only the fatigue forms have a fatigue state (``None``: 0.05 there).
        gain_estimate: with ``offset_free``, also estimate the ratio of the plant's muscle gain to
            the model's and use it in the prediction and the target (module docstring, "Gain
            estimate"); ``False`` (default) leaves the model's gain.
        gain_std: random-walk intensity of the estimated gain ratio (1 per sqrt(s)); 0 (default)
            identifies it as a constant.
        activation_estimate: with ``offset_free``, also estimate the ratio of the plant's activation
            time constant to the model's and predict with it (module docstring, "Activation
            estimate"); ``False`` (default) leaves the model's.

    Subclasses choose the solver (:meth:`_make_solver`). ``stats`` holds per-step ``solve_ms``
    (wall time of :meth:`act`: observer or estimator, target, solve), ``iterations`` and ``cost``,
    and with ``offset_free`` the estimate ``disturbance_Nm`` (and ``gain_ratio``, ``activation_ratio``); the last step's state estimate,
    target and solution are kept as ``last_state``, ``last_target`` and ``last_solution``.
    """

    name = "knee_mpc"
    model_based = True
    plants = ("knee",)
    hybrid: ClassVar[bool] = False
    """Allocate between the motor and FES (inputs ``[tau_m, u]``, ch. 6) instead of FES only."""

    fes_share: float = 0.5
    """Share of the holding torque assigned to FES in the hybrid target ``u_des`` (6.11)."""

    def __init__(self, horizon: float = 0.5, Q: Any = None, R: Any = None, fatigue_model: bool = False,
                 offset_free: bool = False, disturbance_std: float = DISTURBANCE_STD,
                 fatigue_std: float | None = None, gain_estimate: bool = False,
                 gain_std: float = GAIN_STD, activation_estimate: bool = False) -> None:
        self.horizon = check_number(horizon, "horizon", 0.0, low_open=True, unit="s")
        check_bool(fatigue_model, "fatigue_model")
        self.offset_free = check_bool(offset_free, "offset_free")
        self.disturbance_std = check_number(disturbance_std, "disturbance_std", 0.0, low_open=True,
                                            unit="N m/sqrt(s)")
        predicts_fatigue = self.hybrid or fatigue_model
        if fatigue_std is not None and not predicts_fatigue:
            raise ConfigError("fatigue_std: the ch. 4 prediction model (fatigue_model=False) has no fatigue "
                              "state to estimate; leave it unset or set fatigue_model=True")
        self.fatigue_std = (check_number(fatigue_std, "fatigue_std", 0.0, unit="1/sqrt(s)")
                            if fatigue_std is not None else (FATIGUE_STD if predicts_fatigue else 0.0))
        self.gain_estimate = check_bool(gain_estimate, "gain_estimate")
        if self.gain_estimate and not self.offset_free:
            raise ConfigError("gain_estimate: the gain ratio is a state of the offset-free estimator; "
                              "set offset_free=True or gain_estimate=False")
        self.gain_std = check_number(gain_std, "gain_std", 0.0, unit="1/sqrt(s)")
        self.activation_estimate = check_bool(activation_estimate, "activation_estimate")
        if self.activation_estimate and not self.offset_free:
            raise ConfigError("activation_estimate: the activation-time-constant ratio is a state of the "
                              "offset-free estimator; set offset_free=True or activation_estimate=False")
        self.form = "hybrid" if self.hybrid else ("fes_fatigue" if fatigue_model else "fes")
        nx, nu = (3, 1) if self.form == "fes" else ((4, 2) if self.hybrid else (4, 1))
        default_Q, default_R = {"fes": (CH4_Q, CH4_R), "fes_fatigue": (CH6_Q, CH6_R_FES),
                                "hybrid": (CH6_Q, CH6_R_DCA)}[self.form]
        self.Q = weight_matrix(default_Q if Q is None else Q, nx, "Q", definite=False)
        self.R = weight_matrix(default_R if R is None else R, nu, "R", definite=True)

    # --- solver hook -------------------------------------------------------------------------
    def _make_solver(self, problem: HorizonProblem, params: np.ndarray, u_lb: np.ndarray,
                     u_ub: np.ndarray) -> Any:
        """The solver, an object with ``solve(x0, target, U0) -> Solution`` (built at every reset)."""
        raise NotImplementedError

    # --- episode -----------------------------------------------------------------------------
    def reset(self, description: EnvDescription, model: KneePlant | None = None) -> None:
        """Build (or fetch) the horizon problem for the env and model; reset observers.

        Without a model the controller uses the exact model of the env's subject.
        """
        type(self).check_applicable(description)
        if model is None:
            model = KneePlant(description.subject, K_m=description.K_m or DEFAULT_K_M)
        super().reset(description, model)
        dt = float(description.dt)
        n_steps = max(1, int(round(self.horizon / dt)))
        self._problem = horizon_problem(model, self.form, self.Q, self.R, n_steps, dt, self.offset_free,
                                        self.gain_estimate, self.activation_estimate)
        self._params = model.p.copy()
        if self.form != "fes":
            self._params[FATIGUE_ON] = 1.0
        self._gain_ratio = 1.0
        if self.offset_free:
            # The estimated parameters, updated every step: activation and gain ratios (from 1) and
            # the disturbance torque.
            self._estimated0 = [1.0] * (int(self.activation_estimate) + int(self.gain_estimate)) + [0.0]
            self._params = np.append(self._params, self._estimated0)
            self._estimator = knee_disturbance_ekf(self._problem.f, dt, self.disturbance_std, self.fatigue_std,
                                                   self.gain_std if self.gain_estimate else None,
                                                   ACTIVATION_STD if self.activation_estimate else None)
        # The observers integrate the same activation/fatigue dynamics as the prediction; the
        # fatigue forms always integrate fatigue, whatever the model instance's flag.
        p = model.p
        fatigue_on = float(p[FATIGUE_ON]) if self.form == "fes" else 1.0
        self._observer = MuscleObserver(float(p[T_A]), float(p[T_F]), float(p[T_R]), float(p[MU_MIN]),
                                        fatigue_on=fatigue_on)
        if self.hybrid:
            self._i_max = next(a.high for a in description.actuators if a.kind == "motor")
            tau_max = model.K_m * self._i_max
            u_lb, u_ub = np.array([-tau_max, 0.0]), np.array([tau_max, 1.0])
        else:
            u_lb, u_ub = np.array([0.0]), np.array([1.0])
        self._solver = self._make_solver(self._problem, self._params, u_lb, u_ub)
        self._targets: dict[float, Target] = {}
        self.last_state: np.ndarray | None = None
        self.last_target: Target | None = None
        self.last_solution: Solution | None = None
        self._a_hat, self._mu_hat = 0.0, 1.0
        self._last_time: float | None = None
        self._log: dict[str, list] = {"solve_ms": [], "iterations": [], "cost": []}
        if self.offset_free:
            self._log["disturbance_Nm"] = []
        if self.gain_estimate:
            self._log["gain_ratio"] = []
        if self.activation_estimate:
            self._log["activation_ratio"] = []

    def act(self, obs: np.ndarray, info: Mapping[str, Any]) -> np.ndarray:
        start = time.perf_counter()
        theta, theta_dot = float(info["angle"]), float(info["angular_velocity"])
        if self.offset_free:
            x0, tau_d = self._estimate(info)
            self._log["disturbance_Nm"].append(tau_d)
            if self.gain_estimate:
                self._log["gain_ratio"].append(self._gain_ratio)
            if self.activation_estimate:
                self._log["activation_ratio"].append(float(self._params[N_PARAMS]))
            mu_hat = 1.0 if self.form == "fes" else float(x0[3])
            target = self.target(float(info["reference"]), tau_d, mu_hat)
        else:
            self._observe(info)
            x0 = np.array([theta, theta_dot, self._a_hat] + ([] if self.form == "fes" else [self._mu_hat]))
            target = self.target(float(info["reference"]))
        if self.last_solution is None:
            U0 = np.repeat(target.u_des[:, None], self._problem.N, axis=1)
        else:
            U0 = self._problem.shift(self.last_solution.U)
            if self.offset_free and self.last_target is not None:
                U0 = U0 + (target.u_des - self.last_target.u_des)[:, None]
        sol: Solution = self._solver.solve(x0, target, U0)
        self.last_state, self.last_target, self.last_solution = x0, target, sol
        if self.hybrid:
            action = self.to_action(stimulation=sol.U[1, 0], motor_current=sol.U[0, 0] / self.model.K_m)
        else:
            action = self.to_action(stimulation=sol.U[0, 0])
        self._log["solve_ms"].append(1e3 * (time.perf_counter() - start))
        self._log["iterations"].append(sol.iterations)
        self._log["cost"].append(sol.cost)
        return action

    def _observe(self, info: Mapping[str, Any]) -> None:
        """Advance the activation and fatigue estimates over the last control period."""
        t = float(info["time"])
        if self._last_time is not None and t > self._last_time:
            u_applied = float(info["stimulation"])
            self._a_hat, self._mu_hat = self._observer.advance(self._a_hat, self._mu_hat, u_applied,
                                                               t - self._last_time, OBSERVER_SUBSTEPS)
        self._last_time = t

    def _estimate(self, info: Mapping[str, Any]) -> tuple[np.ndarray, float]:
        """Advance the disturbance EKF to this measurement; hand its torque to the solver.

        Returns the state estimate and the torque estimate (N m).
        """
        t = float(info["time"])
        theta, theta_dot = float(info["angle"]), float(info["angular_velocity"])
        ekf = self._estimator
        n_est = ekf.n_estimated
        if self._last_time is None:  # rested, inactive muscle, as the open-loop observers
            ekf.reset([theta, theta_dot, 0.0] + ([] if self.form == "fes" else [1.0]), self._estimated0)
        elif t > self._last_time:
            stim = float(info["stimulation"])
            u = [self.model.K_m * float(info["motor_current"]), stim] if self.hybrid else [stim]
            ekf.update(u, (theta, theta_dot), self._params[:-n_est])
        self._last_time = t
        self._params[-n_est:] = ekf.parameters
        if self.gain_estimate:
            self._gain_ratio = max(float(self._params[-2]), GAIN_RATIO_FLOOR)
        self._solver.set_params(self._params)
        return ekf.x, ekf.d

    # --- targets -----------------------------------------------------------------------------
    def target(self, theta_ref: float, tau_d: float = 0.0, mu: float = 1.0) -> Target:
        """``(x_des, u_des, P)`` for the reference angle ``theta_ref`` (rad), cached per reference.

        Offset-free, ``(x_des, u_des)`` are recomputed at every call to hold ``theta_ref`` against
        the torque estimate ``tau_d`` (N m) at the fatigue estimate ``mu`` (see :meth:`_desired`),
        and ``P`` is the one of the reference's first target: a Riccati solve takes milliseconds,
        longer than the solve it weights.
        """
        key = round(theta_ref, 9)
        if key not in self._targets:
            x_des, u_des = self._desired(theta_ref, tau_d, mu)
            self._targets[key] = self._problem.target(x_des, u_des, self._params)
        if not self.offset_free:
            return self._targets[key]
        x_des, u_des = self._desired(theta_ref, tau_d, mu)
        P = self._targets[key].P
        # mu_des = mu drops the cost the text's rested target (mu_des = 1) charges for the fatigue
        # already there, ~(Q_mu T + P_mu) (1 - mu)^2; the stopping test keeps it in its scale, so
        # that it stops at the plain controller's absolute precision (benchmarks/README.md).
        fatigue_cost = 0.0 if self.form == "fes" else (
            (self.Q[3, 3] * self.horizon + P[3, 3]) * (1.0 - x_des[3]) ** 2)
        return Target(np.array(x_des), np.array(u_des), P, cost_offset=fatigue_cost)

    def _desired(self, theta: float, tau_d: float = 0.0, mu: float = 1.0) -> tuple[list[float], list[float]]:
        """``(x_des, u_des)`` holding ``theta`` against ``tau_d`` at fatigue ``mu`` (fatigue forms).

        The text's targets are those of a rested muscle (``mu = 1``). Offset-free, ``mu`` is the
        estimate, taken within ``[MU_TARGET_FLOOR, 1]``: the FES-only form stimulates as much more
        as the fatigue needs; the DCA keeps the stimulation of its rested split and has the motor
        make up what the fatigued muscle falls short of (:meth:`_hybrid_hold`). ``mu_des = mu``,
        so the fatigue weight of (6.11) penalizes fatiguing further, not the fatigue already there.
        With ``gain_estimate`` the muscle gain is the model's times the estimated ratio.
        """
        model, rho = self.model, self._gain_ratio
        mu = min(max(mu, MU_TARGET_FLOOR), 1.0)
        if self.hybrid:
            stim, current = self._hybrid_hold(theta, tau_d, mu)
            return [theta, 0.0, stim, mu], [model.K_m * current, stim]
        try:  # u_max = rho: the model's stimulation u needs u / rho <= 1 of the plant
            stim = model.equilibrium_input(theta, mu=mu, tau_d=tau_d, u_max=rho)[0] / rho
        except InfeasibleTargetError:
            stim = 0.0 if model.holding_torque(theta) - tau_d <= 0 else 1.0
        return [theta, 0.0, stim] + ([] if self.form == "fes" else [mu]), [stim]

    def _hybrid_hold(self, theta: float, tau_d: float = 0.0, mu: float = 1.0) -> tuple[float, float]:
        """Stimulation and current holding ``theta`` (against a torque ``tau_d`` already acting).

        ``fes_share`` of the holding torque by FES (6.11); where that needs more current than
        ``i_max``, the motor at its limit and FES the rest; where FES cannot help (a flexing
        torque, or more than full stimulation), the motor alone; else both at their limits.
        With a fatigued muscle (``mu < 1``) the motor adds the FES torque it lacks, within
        ``i_max``.
        """
        stim, current = self._rested_hold(theta, tau_d)
        if mu == 1.0:
            return stim, current
        deficit_Nm = self._gain_ratio * self.model.fes_gain(theta) * stim * (1.0 - mu)
        return stim, min(max(current + deficit_Nm / self.model.K_m, -self._i_max), self._i_max)

    def _rested_hold(self, theta: float, tau_d: float) -> tuple[float, float]:
        """:meth:`_hybrid_hold` with a rested muscle."""
        model = self.model
        tau = model.holding_torque(theta) - tau_d
        # The smallest FES share that keeps the motor within its limit (1e-9: clear of rounding).
        motor_limited = 1.0 - model.K_m * self._i_max / abs(tau) + 1e-9 if tau != 0 else 0.0
        rho = self._gain_ratio
        for share in (self.fes_share, min(max(motor_limited, 0.0), 1.0), 0.0):
            try:  # u_max = rho: see _desired
                stim, current = model.equilibrium_input(theta, fes_share=share, u_max=rho, i_max=self._i_max,
                                                        tau_d=tau_d)
                return stim / rho, current
            except InfeasibleTargetError:
                continue
        current = float(np.clip(tau / model.K_m, -self._i_max, self._i_max))
        return (1.0 if tau > 0 else 0.0), current

    @property
    def stats(self) -> dict[str, Any]:
        """Per-step ``solve_ms`` (ms), solver ``iterations`` and ``cost`` of the episode so far."""
        return {k: list(v) for k, v in getattr(self, "_log", {}).items()}


class GradientProjectionNMPC(KneeMPC):
    """NMPC of FES solved by the gradient projection algorithm (seed 000, ch. 4.2, GRAMPC-style).

    Args:
        horizon, Q, R, fatigue_model, offset_free, disturbance_std, fatigue_std, gain_estimate, gain_std,
            activation_estimate:
            see :class:`KneeMPC` (``fatigue_model=True`` with the default weights is the FES-only NMPC
            of ch. 6.3).
        max_iterations: gradient iterations per control step (the cut-off ``N`` of step 2f).
        tolerance: relative change of the cost that ends the iteration early (step 2f).
        step_init: initial centre of the adaptive line-search interval.
    """

    name = "nmpc"

    def __init__(self, horizon: float = 0.5, Q: Any = None, R: Any = None, fatigue_model: bool = False,
                 max_iterations: int = 5, tolerance: float = 1e-6, step_init: float = 0.05,
                 offset_free: bool = False, disturbance_std: float = DISTURBANCE_STD,
                 fatigue_std: float | None = None, gain_estimate: bool = False,
                 gain_std: float = GAIN_STD, activation_estimate: bool = False) -> None:
        super().__init__(horizon=horizon, Q=Q, R=R, fatigue_model=fatigue_model, offset_free=offset_free,
                         disturbance_std=disturbance_std, fatigue_std=fatigue_std, gain_estimate=gain_estimate,
                         gain_std=gain_std, activation_estimate=activation_estimate)
        check_int(max_iterations, "max_iterations", 1)
        check_number(tolerance, "tolerance", 0.0)
        check_number(step_init, "step_init", 0.0, low_open=True)
        self.max_iterations, self.tolerance, self.step_init = max_iterations, float(tolerance), float(step_init)

    def _make_solver(self, problem: HorizonProblem, params: np.ndarray, u_lb: np.ndarray,
                     u_ub: np.ndarray) -> GradientProjectionSolver:
        return GradientProjectionSolver(problem, params, u_lb, u_ub, max_iterations=self.max_iterations,
                                        tolerance=self.tolerance, step_init=self.step_init)


class CasadiNMPC(KneeMPC):
    """The same NMPC problem solved by a casadi NLP solver (single shooting, warm-started).

    Args:
        horizon, Q, R, fatigue_model, offset_free, disturbance_std, fatigue_std, gain_estimate, gain_std,
            activation_estimate:
            see :class:`KneeMPC`.
        solver: ``"sqpmethod"`` (SQP, Gauss-Newton Hessian, ``qrqp``) or ``"ipopt"``.
        tolerance: solver optimality tolerance.
        max_iterations: solver iteration limit per control step.
    """

    name = "nmpc_casadi"

    def __init__(self, horizon: float = 0.5, Q: Any = None, R: Any = None, fatigue_model: bool = False,
                 solver: str = "sqpmethod", tolerance: float = 1e-8, max_iterations: int = 100,
                 offset_free: bool = False, disturbance_std: float = DISTURBANCE_STD,
                 fatigue_std: float | None = None, gain_estimate: bool = False,
                 gain_std: float = GAIN_STD, activation_estimate: bool = False) -> None:
        super().__init__(horizon=horizon, Q=Q, R=R, fatigue_model=fatigue_model, offset_free=offset_free,
                         disturbance_std=disturbance_std, fatigue_std=fatigue_std, gain_estimate=gain_estimate,
                         gain_std=gain_std, activation_estimate=activation_estimate)
        if solver not in ShootingNLPSolver.SOLVERS:
            raise ValueError(f"solver must be one of {ShootingNLPSolver.SOLVERS}, got {solver!r}")
        check_int(max_iterations, "max_iterations", 1)
        check_number(tolerance, "tolerance", 0.0, low_open=True)
        self.solver, self.tolerance, self.max_iterations = solver, float(tolerance), max_iterations

    def _make_solver(self, problem: HorizonProblem, params: np.ndarray, u_lb: np.ndarray,
                     u_ub: np.ndarray) -> ShootingNLPSolver:
        return ShootingNLPSolver(problem, params, u_lb, u_ub, solver=self.solver, tolerance=self.tolerance,
                                 max_iterations=self.max_iterations)
