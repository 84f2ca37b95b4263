"""The minimum-effort Bezier design of the sit-to-stand rise (spec sec. 9) and the task that uses it.

The design itself (casadi + IPOPT, ~5 s) is slow: ``pytest -m slow tests/test_sit_to_stand_design.py``.
"""

from __future__ import annotations

import numpy as np
import pytest

from fes_gym.plants.sit_to_stand import ANATOMICAL_RANGE_RAD
from fes_gym.tasks.sit_to_stand import BEZIER_HIP, BEZIER_KNEE, MIN_EFFORT, STS_TASKS, bezier


def test_the_min_effort_task_rises_on_the_stored_design_inside_the_joint_ranges():
    task = STS_TASKS["sts_c_min_effort"]
    assert task.bezier_knee == tuple(MIN_EFFORT["bezier_knee"]) and task.bezier_hip == tuple(MIN_EFFORT["bezier_hip"])
    assert MIN_EFFORT["status"] == "Solve_Succeeded"
    w = np.linspace(0.0, 1.0, 401)
    for points, joint, sit, stand in ((task.bezier_knee, "knee", np.pi / 2, 0.09), (task.bezier_hip, "hip", np.pi / 2, 0.05)):
        curve = bezier(points, w)
        lo, hi = ANATOMICAL_RANGE_RAD[joint]
        assert lo < curve.min() and curve.max() < hi
        assert curve[0] == pytest.approx(sit) and curve[-1] == pytest.approx(stand)
        assert points[0] == points[1] and points[-2] == points[-1]  # starts and ends at rest
    ref = task.reference(np.array([0.0, task.start_s + task.rise_s + 1.0]))
    np.testing.assert_allclose(ref[:, 1], [0.09, 0.05])


@pytest.mark.slow
def test_the_design_reproduces_the_stored_points_and_costs_no_more_than_the_hand_set_profile():
    from fes_gym.plants.sit_to_stand_design import design, effort

    result = design(MIN_EFFORT["subject"], MIN_EFFORT["rise_s"])
    assert result["status"] == "Solve_Succeeded"
    np.testing.assert_allclose(result["bezier_knee"], MIN_EFFORT["bezier_knee"], atol=1e-6)
    np.testing.assert_allclose(result["bezier_hip"], MIN_EFFORT["bezier_hip"], atol=1e-6)
    cost = effort(MIN_EFFORT["subject"], MIN_EFFORT["rise_s"])
    designed = float(cost(MIN_EFFORT["bezier_knee"], MIN_EFFORT["bezier_hip"])[0])
    assert designed == pytest.approx(MIN_EFFORT["cost_N2m2"], rel=1e-9)
    assert designed <= float(cost(BEZIER_KNEE, BEZIER_HIP)[0])
    upright = (np.pi / 2, np.pi / 2, 0.5, 0.2, 0.09, 0.09), (np.pi / 2, np.pi / 2, 1.0, 0.3, 0.05, 0.05)
    assert designed < 0.8 * float(cost(*upright)[0])  # a rise without the lean costs clearly more
