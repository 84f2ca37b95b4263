"""Walker, motors and the electrical power of the gait's actuators (seed 000 ch. 7 sec. 7.1, 7.3;
``shared/spec/gait.md`` sec. 8.1, 10).

* Walker moment ``tau_w`` on the stance leg about the ankle, ``|tau_w| <= 200`` N m; not billed.
* Motors at the swing hip, knee and ankle (Harmonic Drive LPA-17-100-SP): ``T = K_m i`` with
  ``K_m = 6`` N m/A, ``|i| <= 9`` A; electrical power ``|K_m i phi_dot| / eta`` with ``eta = 0.8``:
  absolute mechanical power, no regenerative credit (spec sec. 8.1, assumed).
* FES per channel (eq. 7.4): ``P = (f_s w_p I)^2 R_s`` with the current from the inverse of (7.3),
  ``I = I_t + u (I_s - I_t)`` (Parastep: 24 Hz, 150 us; K16 L1955). Two conventions (spec sec. 10):
  ``"zero_at_rest"`` bills nothing for ``u = 0``; ``"threshold_floor"`` bills ``I_t`` even at
  ``u = 0`` (what K16's 6.85e-4 J/step suggests).
* Knee clutch (``GaitSEAHO-v0``; seed 000 ch. 8 sec. 8.1, Fig. 8.1): SEAHO's wrap spring clutch.
  Locked, it stops knee flexion but lets the knee extend; unlocked, the knee is free with only its
  passive moments. Modelled as a one-way ratchet at the lock angle ``phi_lock`` (the knee angle
  when the clutch locked, then the most extended angle since): the knee moment
  ``-min(max(k_c (phi_k - phi_lock) + d_c phi_k_dot, 0), T_c)``, a stiff spring-damper that only
  resists flexion and slips at its rated moment ``T_c`` as a wrap spring clutch does (K16 gives no
  clutch numbers: ``k_c``, ``d_c``, ``T_c`` are assumed; a 100 N m load flexes the locked knee by
  10 mrad; the explicit spring is stable at ``h = 1`` ms on the free leg, and the slip bounds it
  where a heel strike through the locked knee would not be: the 20 kN spikes of the spec's
  ground). The orthosis' knee joint also has an extension stop at ``knee_extension_stop_rad``
  (0: full extension; an orthotic knee joint's hyperextension stop, assumed), the same
  spring-damper and slip pushing toward flexion; ``-inf`` (``Gait-v0``) is none.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..units import A_PER_MA, S_PER_US

FES_POWER_CONVENTIONS = ("zero_at_rest", "threshold_floor")
"""Billing of an idle stimulation channel (spec sec. 10 (a), (b))."""


@dataclass(frozen=True)
class GaitDevice:
    """The orthosis and stimulator settings (device, not subject).

    Attributes:
        K_m: motor torque constant (N m/A).
        i_max: motor current bound (A).
        efficiency: motor efficiency ``eta`` (1).
        walker_max: walker moment bound (N m).
        f_s: stimulation frequency (Hz).
        w_p: pulse width (us).
        clutch_stiffness: knee clutch stiffness ``k_c`` against flexion (N m/rad).
        clutch_damping: knee clutch damping ``d_c`` against flexion (N m s/rad).
        clutch_max_torque: the clutch's slip moment ``T_c`` (N m).
        knee_extension_stop_rad: the orthosis' knee extension stop (knee flexion, rad; ``-inf``:
            none).
    """

    K_m: float = 6.0
    i_max: float = 9.0
    efficiency: float = 0.8
    walker_max: float = 200.0
    f_s: float = 24.0
    w_p: float = 150.0
    clutch_stiffness: float = 1.0e4
    clutch_damping: float = 30.0
    clutch_max_torque: float = 500.0
    knee_extension_stop_rad: float = -math.inf


def motor_power_W(K_m: float, efficiency: float, current_A: Any, joint_rate: Any) -> Any:
    """Electrical power of a motor (W): ``|K_m i phi_dot| / eta`` (no regeneration)."""
    return np.abs(K_m * current_A * joint_rate) / efficiency


def pulse_power_W(u: Any, I_t_mA: Any, I_s_mA: Any, R_s_ohm: Any, f_s: float, w_p_us: float) -> Any:
    """Eq. 7.4 at stimulation ``u`` with the current from the threshold up (the ``threshold_floor``
    convention); plain arithmetic, so compiled kernels call it too."""
    current_A = (I_t_mA + u * (I_s_mA - I_t_mA)) * A_PER_MA
    return (f_s * w_p_us * S_PER_US * current_A) ** 2 * R_s_ohm


def fes_power_W(u: Any, I_t_mA: Any, I_s_mA: Any, R_s_ohm: Any, f_s: float, w_p_us: float,
                convention: str) -> Any:
    """Electrical power of a stimulation channel (W), eq. 7.4, in one of :data:`FES_POWER_CONVENTIONS`."""
    p = pulse_power_W(u, I_t_mA, I_s_mA, R_s_ohm, f_s, w_p_us)
    if convention == "zero_at_rest":
        return np.where(np.asarray(u) > 0.0, p, 0.0)
    if convention == "threshold_floor":
        return p
    raise ValueError(f"FES power convention must be one of {FES_POWER_CONVENTIONS}, got {convention!r}")
