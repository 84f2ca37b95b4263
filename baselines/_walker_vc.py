"""What the walker's virtual-constraint controllers share (seed 002 ch. 2-3): the nominal model, the
outputs, the fatigue estimate per FES group and the fatigue-switched FES/motor allocation.

* Model: a :class:`~fes_gym.plants.walker.WalkerModel` of the env's subject, or of
  ``model_subject``, with every mass and inertia scaled by ``model_mass_scale`` (the 20 % mismatch
  of the issue's acceptance); the outputs are the designed gait's (:mod:`fes_gym.plants.walker_gait`).
* Fatigue estimate: an open-loop observer of eq. 2.8 with the model's constants, driven by the
  stimulation the env reports as applied (``info["stimulation"]``) and exchanged between the
  stance and swing groups at each impact (``info["impact"]``), as the plant's groups follow the
  legs. The plant's ``info["fatigue"]`` is never read.
* Switching (eqs. 2.9-2.10): per stimulator (the flexor/extensor pair of one joint of one leg),
  FES while the estimated fatigue of its two groups stays above ``mu_off`` and motor once it falls
  below, back to FES when it recovers above ``mu_on`` (0.5 / 0.9, the hysteresis of seed 000 ch. 5,
  spec gait.md A.4). The modes are held per actuated joint and exchanged at each impact as the
  fatigue estimate is: a switched-off stimulator stays off while its leg changes role, so its
  muscles rest until they recover (seed 002 ch. 1: the muscles "recover when motors are mainly
  responsible"; ch. 3.4, Fig. 10: stimulators 1 and 2 each switch off and back on). In FES mode the
  joint torque goes to the flexor (positive) or the extensor (negative) group, ``u = T / (psi_l
  psi_v mu_hat)``; torque beyond a saturated group goes to the motor (seed 002 switches whole
  joints; without the residual a saturated group would drop the walker).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from fes_gym.envs import EnvDescription
from fes_gym.physiology import fatigue_after
from fes_gym.plants.walker import WalkerModel, walker_model
from fes_gym.plants.walker_actuation import EXTENSOR, FLEXOR, group_gain
from fes_gym.plants.walker_gait import virtual_constraint
from fes_gym.subjects import Subject, load_subject
from fes_gym.validation import check_number

from .base import Policy

FES, MOTOR = "fes", "motor"


def scaled_subject(subject: Subject, mass_scale: float) -> Subject:
    """``subject`` with every mass and inertia times ``mass_scale`` (a model mismatch)."""
    if mass_scale == 1.0:
        return subject
    changes = {k: v * mass_scale for k, v in subject.values.items() if k.endswith(("mass_kg", "inertia_kgm2"))}
    return subject.with_values(id=f"{subject.id}*mass{mass_scale:g}", **changes)


class WalkerVCPolicy(Policy):
    """Base of the virtual-constraint controllers: model, outputs, fatigue estimate, allocation."""

    plants = ("biped", "biped5")

    def __init__(self, mu_off: float = 0.5, mu_on: float = 0.9, model_mass_scale: float = 1.0,
                 model_subject: Any = None) -> None:
        self.mu_off = check_number(mu_off, "mu_off", 0.0, 1.0, low_open=True)
        self.mu_on = check_number(mu_on, "mu_on", self.mu_off, 1.0, low_open=True)
        self.model_mass_scale = check_number(model_mass_scale, "model_mass_scale", 0.2, 5.0)
        self.model_subject = model_subject

    def reset(self, description: EnvDescription, model: Any | None = None) -> None:
        super().reset(description, model)
        base = load_subject(self.model_subject) if self.model_subject is not None else description.subject
        self.walker: WalkerModel = walker_model(scaled_subject(base, self.model_mass_scale))
        self.vc = virtual_constraint(base)
        lay = self.walker.layout
        v = self.walker.subject.values
        self.coefficients = [tuple([0.0] + [v[f"{kind}_{side}_c{i}"] for i in range(1, 6)])
                             for kind in lay.joint_kind for side in ("flexor", "extensor")]
        self.signs = lay.anatomical_sign
        groups = lay.groups
        self.swap = [groups.index(g.replace("stance_", "swing_") if g.startswith("stance_")
                                  else g.replace("swing_", "stance_")) for g in groups]
        self.mu_hat = np.ones(len(groups))
        self.mode = [FES] * (lay.nq - 1)
        self.switches: list[tuple[float, str, str]] = []
        self.K_m, self.i_max = description.K_m or 6.0, description.actuators[-1].high
        self.dt = description.dt

    # --- the shared pieces --------------------------------------------------------------------------
    def observe_fatigue(self, info: Any) -> None:
        """Advance the fatigue estimate over the last step; at an impact the estimate and the
        stimulators' modes follow the legs."""
        v = self.walker.subject.values
        u = np.asarray(info["stimulation"], dtype=float)
        if info["time"] > 0.0:
            self.mu_hat = np.array([fatigue_after(self.dt, m, ui, v["T_f"], v["T_r"], v["mu_min"])
                                    for m, ui in zip(self.mu_hat, u)])
        if info["impact"]:
            self.mu_hat = self.mu_hat[self.swap]
            self.mode = [self.mode[self.swap[2 * j] // 2] for j in range(len(self.mode))]

    def update_modes(self, t: float) -> None:
        for j in range(len(self.mode)):
            mu = min(self.mu_hat[2 * j], self.mu_hat[2 * j + 1])
            new = MOTOR if self.mode[j] == FES and mu < self.mu_off else FES if self.mode[j] == MOTOR and mu > self.mu_on \
                else self.mode[j]
            if new != self.mode[j]:
                self.switches.append((t, self.walker.layout.actuated[j], new))
                self.mode[j] = new

    def linearization(self, q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(y, y', LgLf, Lf2)`` of the nominal model: ``y'' = LgLf tau + Lf2`` (eq. 2.16)."""
        sym = self.walker.symbolic
        D = np.asarray(sym.mass_matrix(q))
        b = np.asarray(sym.bias(q, qd)).ravel()
        J = self.vc.jacobian(q)
        JDinv = np.linalg.solve(D.T, J.T).T
        return (np.array(self.vc.output(q), dtype=float), J @ qd, JDinv @ self.walker.B,
                self.vc.drift(q, qd) - JDinv @ b)

    def allocate(self, tau: np.ndarray, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """Normalized action for the generalized joint forces ``tau`` (hinges 1..), by joint mode."""
        n_j = len(tau)
        stim, current = np.zeros(2 * n_j), np.zeros(n_j)
        for j in range(n_j):
            s = float(self.signs[j])
            T, th, thd = s * float(tau[j]), s * float(q[j + 1]), s * float(qd[j + 1])
            rest = T
            if self.mode[j] == FES and T != 0.0:
                g = 2 * j if T > 0.0 else 2 * j + 1
                side = FLEXOR if T > 0.0 else EXTENSOR
                gain = group_gain(th, thd, self.coefficients[g], side) * max(self.mu_hat[g], 1e-3)
                # a velocity factor that underflows to 0 (fast lengthening): full stimulation, the motor takes T
                stim[g] = min(abs(T) / gain, 1.0) if gain > 0.0 else 1.0
                rest = T - math.copysign(stim[g] * gain, T)
            current[j] = max(-self.i_max, min(self.i_max, rest / self.K_m))
        return self.action_map.normalized(np.concatenate([stim, current]))

    @property
    def stats(self) -> dict[str, Any]:
        return {"switches": list(self.switches)}
