"""Design the walker gaits by the casadi NLP and store them (fes_gym/plants/walker_data/*_gait.json).

Usage: ``python scripts/design_walker_gait.py [SUBJECT ...]`` (default: the shipped three-link
subjects and RABBIT, ``chevallereau2003/walker5``). Prints the design report and the zero
dynamics' fixed point and eigenvalue.
"""

from __future__ import annotations

import sys
from dataclasses import asdict

import casadi as ca
import numpy as np

import fes_gym  # noqa: F401  (registers the plants)
from fes_gym.plants.walker import walker_model
from fes_gym.plants.walker_design import DesignSettings, design_gait
from fes_gym.plants.walker_gait import write_gait
from fes_gym.plants.walker_zero_dynamics import ZeroDynamics, constraint_surface
from fes_gym.subjects import load_subject

RABBIT = DesignSettings(
    # RABBIT's experimental gaits (Westervelt et al. 2007, ch. 6-7; spec gait.md A.2): steps of
    # 0.4-0.5 m, knees flexed, 0.6-0.8 m/s; the speed is asked on average, the step at least 0.4 m
    average_speed_mps=0.7, min_step_length_m=0.4, hip_speed_mps=0.9,
    initial_theta_end=0.29, initial_torso_rad=-0.1, initial_knee_rad=0.25, initial_swing_knee_mid_rad=0.7,
    knee_flexion_rad=(0.1, 1.2), min_clearance_m=0.03,
    coarse_grid=10, n_grid=40, cost_scale=100.0, max_cpu_time_s=900.0,
)
SETTINGS = {"chevallereau2003/walker5": RABBIT, "westervelt2003/walker5": RABBIT}


def main(subjects: list[str]) -> None:
    for sid in subjects:
        settings = SETTINGS.get(sid, DesignSettings())
        subject = load_subject(sid)
        gait, report = design_gait(subject, settings)
        model = walker_model(subject)
        zd = ZeroDynamics(model, gait)
        zeta = zd.fixed_point()
        thd_plus = zd.delta * float(np.sqrt(2.0 * zeta))
        _, dphi, _ = constraint_surface(model, ca.DM(gait.alpha), gait.theta_start, gait.theta_end, gait.theta_start)
        start_qd = np.asarray(ca.evalf(dphi)).ravel() * thd_plus
        report |= {"fixed_point_hip_speed_mps": zd.hip_speed(zeta), "eigenvalue": zd.eigenvalue()}
        path = write_gait(subject, gait, asdict(settings), report, zd.q_plus, start_qd)
        print(sid, path, report)


if __name__ == "__main__":
    main(sys.argv[1:] or ["grizzle2001/walker3", "winter2009/walker3", "chevallereau2003/walker5", "westervelt2003/walker5"])
