"""Minimum-effort Bezier rise profiles of the sit-to-stand tasks (spec sec. 9, M20 eqs. 4.5-4.8).

M20 designs its virtual constraints offline by minimizing ``(1 / (2 L_s)) int tau^T tau + 1/2 h^T P
h dt`` over the rise. Here ``tau`` is the joint torque the lumped chain needs to follow the profile
exactly (inverse dynamics of the casadi twin, :class:`~fes_gym.plants.planar.SymbolicTree`, minus
the seat, handle and passive moments of :func:`~.sit_to_stand_forces.make_laws` with every
actuator off), at the ankle, knee and hip; on the constraint ``h = 0``, so the ``P`` term
vanishes (M20 gives neither ``P`` nor ``L_s``; ``L_s`` is the rise time [ASSUMED]). The ankle is
held at 0 (the orthosis) and its residual torque counts as effort, so the design keeps the
centre of mass over the feet.

The profile per joint is the degree-5 Bezier polynomial of the tasks
(:func:`fes_gym.tasks.sit_to_stand.bezier`) from sitting (pi/2, pi/2) to the standing target
(0.09, 0.05) rad; the first two and last two points are fixed (the rise starts and ends at rest),
the middle two of each joint are designed, with the curve kept inside the joint ranges. The design
is for one subject and rise time (:data:`DESIGN_SUBJECT`, :data:`DESIGN_RISE_S`); the tasks use
the stored result for every subject and rise time (the phase ``w`` scales with the rise).

``python -m fes_gym.plants.sit_to_stand_design`` solves it (casadi + IPOPT, a few seconds) and
writes :data:`DATA_PATH`, which the tasks read.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import casadi as ca
import numpy as np

from ..physiology import CASADI
from ..subjects import load_subject
from .planar import SymbolicTree
from .sit_to_stand import ANATOMICAL_RANGE_RAD, body_tree, body_weight_N, parameter_vector
from .sit_to_stand_forces import SIGN, make_laws

DESIGN_SUBJECT = "molazadeh2020/S1"
DESIGN_RISE_S = 7.5
"""The rise time of ``sts_c`` (s)."""
SAMPLES = 101
SIT_RAD, STAND_RAD = (math.pi / 2, math.pi / 2), (0.09, 0.05)
MARGIN_RAD = 0.05
"""The designed curves stay this far inside the joint ranges."""
POINT_RANGE_RAD = (-0.4, 2.4)
"""The control points a task accepts."""


def _bezier(points: list[Any], w: Any) -> Any:
    m = len(points) - 1
    return sum(c * math.comb(m, k) * w ** k * (1 - w) ** (m - k) for k, c in enumerate(points))


def effort(subject_id: str = DESIGN_SUBJECT, rise_s: float = DESIGN_RISE_S) -> ca.Function:
    """``effort(knee_points, hip_points) -> (cost, knee(w), hip(w))``: the design's cost of two
    6-point Bezier profiles (N^2 m^2, the mean of ``tau^T tau / 2`` over the rise) and the curves
    at :data:`SAMPLES` phases."""
    values = load_subject(subject_id).values
    twin = SymbolicTree(body_tree(values))
    laws = make_laws(CASADI)
    p = list(parameter_vector(values))
    cap = values["handle_cap_bw"] * body_weight_N(values)
    knee_pts, hip_pts, w = ca.SX.sym("knee", 6), ca.SX.sym("hip", 6), ca.SX.sym("w")
    phi = ca.vertcat(0, _bezier([knee_pts[k] for k in range(6)], w), _bezier([hip_pts[k] for k in range(6)], w))
    q = phi * ca.DM(SIGN)
    dq = ca.jacobian(q, w) / rise_s
    ddq = ca.jacobian(ca.jacobian(q, w), w) / rise_s ** 2
    passive = laws.forces(q, dq, [0.0, 0.0, 1.0, 1.0], [0.0] * 6, [0.0] * 3, p, cap)  # every actuator off
    tau = ca.mtimes(twin.mass_matrix(q), ddq) + twin.bias(q, dq) - ca.vertcat(*passive[:3])
    at_w = ca.Function("at_w", [knee_pts, hip_pts, w], [ca.sumsqr(tau), phi[1], phi[2]]).map(SAMPLES)
    squares, knee, hip = at_w(ca.repmat(knee_pts, 1, SAMPLES), ca.repmat(hip_pts, 1, SAMPLES),
                              ca.DM(np.linspace(0.0, 1.0, SAMPLES)).T)
    weights = np.full(SAMPLES, 1.0 / (SAMPLES - 1))
    weights[[0, -1]] *= 0.5  # trapezoid over w in [0, 1]: the mean over the rise
    return ca.Function("effort", [knee_pts, hip_pts], [0.5 * ca.mtimes(squares, ca.DM(weights)), knee, hip])


def design(subject_id: str = DESIGN_SUBJECT, rise_s: float = DESIGN_RISE_S,
           initial: tuple[float, float, float, float] = (math.pi / 2, 0.8, 2.4, 1.2)) -> dict[str, Any]:
    """Solve the design from ``initial`` (knee rho_2, rho_3, hip rho_2, rho_3); the control points
    per joint, the cost and the solver's status."""
    z = ca.SX.sym("z", 4)
    knee_pts = ca.vertcat(SIT_RAD[0], SIT_RAD[0], z[0], z[1], STAND_RAD[0], STAND_RAD[0])
    hip_pts = ca.vertcat(SIT_RAD[1], SIT_RAD[1], z[2], z[3], STAND_RAD[1], STAND_RAD[1])
    cost, knee, hip = effort(subject_id, rise_s)(knee_pts, hip_pts)
    (k_lo, k_hi), (h_lo, h_hi) = ANATOMICAL_RANGE_RAD["knee"], ANATOMICAL_RANGE_RAD["hip"]
    nlp = {"x": z, "f": cost, "g": ca.vertcat(knee.T, hip.T)}
    solver = ca.nlpsol("design", "ipopt", nlp, {"ipopt.print_level": 0, "print_time": 0, "ipopt.tol": 1e-10,
                                                 "ipopt.bound_relax_factor": 0.0})
    lbg = [k_lo + MARGIN_RAD] * SAMPLES + [h_lo + MARGIN_RAD] * SAMPLES
    ubg = [k_hi - MARGIN_RAD] * SAMPLES + [h_hi - MARGIN_RAD] * SAMPLES
    sol = solver(x0=list(initial), lbx=[POINT_RANGE_RAD[0]] * 4, ubx=[POINT_RANGE_RAD[1]] * 4, lbg=lbg, ubg=ubg)
    zs = [float(v) for v in np.array(sol["x"]).ravel()]
    return {
        "subject": subject_id, "rise_s": rise_s,
        "bezier_knee": [SIT_RAD[0], SIT_RAD[0], zs[0], zs[1], STAND_RAD[0], STAND_RAD[0]],
        "bezier_hip": [SIT_RAD[1], SIT_RAD[1], zs[2], zs[3], STAND_RAD[1], STAND_RAD[1]],
        "cost_N2m2": float(sol["f"]), "status": solver.stats()["return_status"],
    }


DATA_PATH = Path(__file__).resolve().parents[1] / "tasks" / "data" / "sit_to_stand_bezier.json"
"""Where the tasks read the design (:data:`fes_gym.tasks.sit_to_stand.BEZIER_DATA`)."""


def main() -> None:
    result = design()
    if result["status"] != "Solve_Succeeded":
        raise SystemExit(f"the design did not converge: {result['status']}")
    result["source"] = ("python -m fes_gym.plants.sit_to_stand_design: minimum-effort design of spec sec. 9 "
                        "(M20 eqs. 4.5-4.8); see that module")
    DATA_PATH.parent.mkdir(exist_ok=True)
    DATA_PATH.write_text(json.dumps(result, indent=1) + "\n")
    print(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()
