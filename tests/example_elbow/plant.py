"""Plant core of the example elbow: one stimulated elbow flexor (biceps) and an elbow motor.

Not a model from the dissertations: the smallest plant that uses the shared pieces (the activation
law, seed 000 eq. 2.6, and the fatigue law, eq. 3.6, of :mod:`fes_gym.physiology`; the RK4 of
:mod:`fes_gym.plants.integrators`) so that ``docs/adding_a_plant.md`` can show a whole plant.

State ``x = [theta, omega, a, mu]``: elbow flexion (rad, 0 = arm hanging straight, flexion
positive), its rate (rad/s), muscle activation and fatigue. Input ``u`` (recruited fraction of the
flexor, [0, 1]) and ``i`` (motor current, A). Dynamics, written once over floats or numpy arrays::

    J theta'' = g_m a mu + K_m i - mgl sin(theta) - b omega - k_p (theta - theta_p) + tau_d
    a'  = (u - a) / T_a                         (fes_gym.physiology.activation_rate)
    mu' = (mu_min - mu) a / T_f + (1 - mu)(1 - a) / T_r   (fes_gym.physiology.fatigue_rate)
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from fes_gym.physiology import activation_rate, fatigue_rate
from fes_gym.plants.integrators import rk4
from fes_gym.subjects import Subject
from fes_gym.validation import check_keys, check_number

# name -> (low, high) of the physically meaningful range (low exclusive where 0)
PARAMETERS: dict[str, tuple[float, float]] = {
    "J": (0.0, 1.0),          # forearm + hand inertia about the elbow, kg m^2
    "mgl": (0.0, 20.0),       # gravity moment of the forearm at 90 deg, N m
    "b": (0.0, 5.0),          # viscous damping, N m s/rad
    "k_p": (0.0, 20.0),       # passive stiffness, N m/rad
    "theta_p": (-0.5, 2.5),   # passive rest angle of the stiffness, rad
    "g_m": (0.0, 100.0),      # flexor torque at full activation, fresh muscle, N m
    "T_a": (0.0, 1.0),        # activation time constant, s
    "T_f": (0.0, 1000.0),     # fatigue time constant, s
    "T_r": (0.0, 1000.0),     # recovery time constant, s
    "mu_min": (0.0, 1.0),     # fatigue floor
}
NAMES = tuple(PARAMETERS)
N_PARAMS = len(NAMES)


def validate_elbow_parameters(values: Mapping[str, Any], muscle_form: str, where: str) -> dict[str, float]:
    """The registry's ``subject_schema`` of the elbow: every parameter present and in range."""
    if muscle_form != "constant":
        raise ValueError(f"{where}: field 'muscle_form' must be 'constant' for plant 'elbow', got {muscle_form!r}")
    given = check_keys(values, f"{where} parameters", NAMES)
    missing = [n for n in NAMES if n not in given]
    if missing:
        raise ValueError(f"{where}: missing parameter(s) {missing}")
    lows_open = {"J", "g_m", "T_a", "T_f", "T_r"}
    return {n: check_number(given[n], f"{where}: parameter {n!r}", lo, hi, low_open=n in lows_open)
            for n, (lo, hi) in PARAMETERS.items()}


def elbow_rates(theta: Any, omega: Any, a: Any, mu: Any, u: Any, i: Any, tau_d: Any, p: Any, K_m: float,
                fatigue: bool) -> tuple[Any, Any, Any, Any]:
    """``dx/dt`` for floats or arrays; ``p`` is the parameter vector (rows of :data:`NAMES`)."""
    J, mgl, b, k_p, theta_p, g_m, T_a, T_f, T_r, mu_min = p
    torque = g_m * a * mu + K_m * i - mgl * np.sin(theta) - b * omega - k_p * (theta - theta_p) + tau_d
    mu_dot = fatigue_rate(mu, a, T_f, T_r, mu_min) if fatigue else 0.0 * mu
    return omega, torque / J, activation_rate(a, u, T_a), mu_dot


def elbow_step(x: tuple[Any, ...], u: Any, i: Any, tau_d: Any, p: Any, K_m: float, fatigue: bool,
               h: float, n: int) -> tuple[Any, ...]:
    """``n`` RK4 substeps of ``h`` with the inputs held."""
    return rk4(lambda th, om, a, mu: elbow_rates(th, om, a, mu, u, i, tau_d, p, K_m, fatigue), x, h, n)


@dataclass(frozen=True)
class ElbowPlant:
    """The elbow of one subject: its parameter vector, motor constant and fatigue switch."""

    subject: Subject
    K_m: float = 2.0
    fatigue: bool = True

    @property
    def p(self) -> np.ndarray:
        return np.array([self.subject[name] for name in NAMES])

    def rest_angle(self) -> float:
        return rest_angle(self.subject.values)

    def step(self, x: tuple[Any, ...], u: Any, i: Any, tau_d: Any, dt: float, substeps: int) -> tuple[Any, ...]:
        """Advance ``x`` by ``dt`` (RK4 over ``substeps``, inputs held)."""
        return elbow_step(x, u, i, tau_d, self.p, self.K_m, self.fatigue, dt / substeps, substeps)


def rest_angle(p: Mapping[str, float]) -> float:
    """The passive equilibrium ``mgl sin(theta) + k_p (theta - theta_p) = 0`` (Newton from theta_p)."""
    th = 0.0
    for _ in range(50):
        f = p["mgl"] * math.sin(th) + p["k_p"] * (th - p["theta_p"])
        th -= f / (p["mgl"] * math.cos(th) + p["k_p"])
    return th
