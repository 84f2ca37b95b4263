"""Design the walker gaits by the casadi NLP and store them (fes_gym/plants/walker_data/*_gait.json).

Usage: ``python scripts/design_walker_gait.py [SUBJECT ...]`` (default: the shipped three-link
subjects). Prints the design report and the zero dynamics' fixed point and eigenvalue.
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


def main(subjects: list[str]) -> None:
    settings = DesignSettings()
    for sid in subjects:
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
    main(sys.argv[1:] or ["grizzle2001/walker3", "winter2009/walker3"])
