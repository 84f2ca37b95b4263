"""fes_gym/GaitSEAHO-v0: SEAHO's knee clutch (seed 000 ch. 8 sec. 8.1) in both physics paths, and the
``fsm_seaho`` state machine's transitions (fast, on hand-made measurements).

The 20-step walk is slow: ``PYTHONPATH=. python -m pytest tests/test_gait_seaho.py -m slow``.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

from baselines import make_policy
from baselines.fsm_seaho import STATES
from fes_gym.errors import ConfigError

# swing leg in the air: stance vertical, hip flexed 0.8 rad, knee flexed 0.3 rad (hinge angles, rates)
AIRBORNE = np.array([0.0, 0.8, -0.3, 0.0, 0.0, 0.0, 0.0, 0.0])
ACTIONS = 11  # walker, 3 motors, 6 stimulation channels, the clutch


def _action(stim: dict[str, float] | None = None, locked: bool = True) -> np.ndarray:
    """Zero walker moment and currents, stimulation per group, the clutch command."""
    a = np.zeros(ACTIONS)
    groups = ("hf", "he", "kf", "ke", "af", "ae")
    a[4:10] = [2.0 * (stim or {}).get(g, 0.0) - 1.0 for g in groups]
    a[10] = 1.0 if locked else -1.0
    return a


def _run(physics: str, schedule: list[tuple[int, dict[str, float], bool]]) -> list[dict]:
    env = gym.make("fes_gym/GaitSEAHO-v0", physics=physics, fatigue=False)
    env.reset(seed=0, options={"state": AIRBORNE})
    infos = []
    for n, stim, locked in schedule:
        for _ in range(n):
            _, _, terminated, _, info = env.step(_action(stim, locked))
            assert not terminated
            infos.append(info)
    env.close()
    return infos


# locked with the hamstrings pulling, released, locked with the quadriceps pushing, locked again
SCHEDULE = [(15, {"kf": 1.0}, True), (10, {"kf": 1.0}, False), (15, {"ke": 1.0}, True), (10, {"kf": 1.0}, True)]


def test_the_clutch_stops_flexion_lets_extension_and_releases():
    infos = _run("compiled", SCHEDULE)
    knee = np.array([i["joint_angle"][1] for i in infos])
    torque = np.array([i["clutch_torque"] for i in infos])
    lock = np.array([i["clutch_angle"] for i in infos])
    locked = np.array([i["knee_clutch_locked"] for i in infos])
    assert locked.tolist() == [1] * 15 + [0] * 10 + [1] * 25
    # locked against the hamstrings (and gravity): the knee stays at its starting 0.3 rad within the
    # lock's deflection, the clutch holding it with a moment against flexion
    assert np.abs(knee[:15] - 0.3).max() < 0.01
    assert torque[:15].min() < -10.0 and torque.max() <= 0.0
    # released: no clutch moment, the knee flexes
    assert np.all(torque[15:25] == 0.0) and knee[24] > knee[14] + 0.2
    assert np.abs(lock[15:25] - knee[15:25]).max() < 0.005  # the ratchet follows the free knee (one MuJoCo step behind)
    # locked again with the quadriceps: the knee extends freely, the ratchet following it
    assert knee[39] < knee[25] - 0.2 and np.all(np.diff(lock[25:40]) <= 0.0)
    # and once the quadriceps stop, the hamstrings cannot flex it back past the ratchet
    assert knee[40:].max() < lock[39] + 0.01


def test_the_orthosis_stops_knee_hyperextension():
    """The quadriceps alone extend the airborne knee to the stop at 0 (the AP knee row's passive
    moments would let it pass); without the stop it hyperextends."""
    knees = {}
    for stop in (0.0, None):
        env = gym.make("fes_gym/GaitSEAHO-v0", subject="kirsch2016/gait-APknee", fatigue=False,
                       knee_extension_stop_rad=stop)
        env.reset(seed=0, options={"state": AIRBORNE})
        infos = [env.step(_action({"ke": 1.0}, locked=False))[-1] for _ in range(40)]
        knees[stop] = min(i["joint_angle"][1] for i in infos)
        if stop is not None:
            assert max(i["extension_stop_torque"] for i in infos) > 10.0
            assert min(i["extension_stop_torque"] for i in infos) >= 0.0
    assert -0.03 < knees[0.0] and knees[None] < -0.1


def test_compiled_and_mujoco_agree_through_a_lock_and_a_release():
    compiled, mujoco = _run("compiled", SCHEDULE), _run("mujoco", SCHEDULE)
    for c, m in zip(compiled, mujoco):
        np.testing.assert_allclose(c["q"], m["q"], rtol=0, atol=1e-9)
        np.testing.assert_allclose(c["q_dot"], m["q_dot"], rtol=0, atol=1e-7)
        assert c["clutch_torque"] == pytest.approx(m["clutch_torque"], rel=1e-6, abs=1e-6)
        assert c["clutch_angle"] == pytest.approx(m["clutch_angle"], rel=0, abs=1e-9)


def test_clutch_channels_and_bad_input():
    plain, seaho = gym.make("fes_gym/Gait-v0"), gym.make("fes_gym/GaitSEAHO-v0")
    assert plain.action_space.shape == (10,) and seaho.action_space.shape == (ACTIONS,)
    assert seaho.unwrapped.observation_names[-1] == "knee_clutch_locked"
    assert seaho.observation_space.shape[0] == plain.observation_space.shape[0] + 1
    _, info = plain.reset(seed=0)
    assert "clutch_torque" not in info
    obs, info = seaho.reset(seed=0)
    assert obs[-1] == 0.0 and info["knee_clutch_locked"] == 0
    obs, _, _, _, info = seaho.step(np.zeros(ACTIONS))  # the neutral action leaves the knee free
    assert obs[-1] == 0.0 and info["knee_clutch_locked"] == 0
    obs, _, _, _, info = seaho.step(_action(locked=True))
    assert obs[-1] == 1.0 and info["knee_clutch_locked"] == 1
    for kwargs, field in (({"clutch_stiffness": 0.0}, "clutch_stiffness"), ({"clutch_damping": -1.0}, "clutch_damping"),
                          ({"clutch_max_torque": 0.0}, "clutch_max_torque"),
                          ({"knee_clutch": "yes"}, "knee_clutch")):
        with pytest.raises(ConfigError, match=field):
            gym.make("fes_gym/GaitSEAHO-v0", **kwargs)


# --- the state machine --------------------------------------------------------------------------------
def _policy():
    env = gym.make("fes_gym/GaitSEAHO-v0")
    obs, info = env.reset(seed=0)
    policy = make_policy("fsm_seaho")
    policy.reset(env.unwrapped.description)
    return env, policy, obs, info


def _measured(info: dict, *, hip: float, knee: float = 0.0, heel_N: float = 0.0, steps: int = 0) -> dict:
    out = dict(info)
    out["joint_angle"] = np.array([hip, knee, 0.0])
    out["ground_force"] = np.array([0.0, heel_N, 0.0, 0.0])
    out["steps_completed"] = steps
    return out


def test_fsm_walks_through_its_states_on_the_hip_angle_and_heel_strike():
    env, policy, obs, info = _policy()
    alpha = float(-info["joint_angle"][0])  # the step starts with the hip extended to -alpha
    desc = env.unwrapped.description
    names = [a.name for a in desc.actuators]

    def act(**measured):
        a = policy.act(obs, _measured(info, **measured))
        phys = np.array([act_.to_physical(x) for act_, x in zip(desc.actuators, a)])
        stimulated = {n.removeprefix("stimulation_") for n, p in zip(names, phys) if n.startswith("stim") and p > 0}
        return STATES[policy.state], phys[names.index("knee_clutch")] > 0.5, stimulated

    # push-off: clutch locked, plantarflexors on, until the hip extends past heel-off or starts to flex
    assert act(hip=-alpha) == ("push_off", True, {"ae"})
    assert act(hip=-alpha - 0.05) == ("push_off", True, {"ae"})
    # knee flexion: released, hamstrings
    assert act(hip=-alpha - 0.15) == ("knee_flexion", False, {"kf"})
    assert act(hip=0.0, knee=1.0) == ("knee_flexion", False, {"kf"})
    # past extension_onset of the hip's excursion: locked again, quadriceps while the knee is bent
    assert act(hip=-alpha + 0.7 * 2 * alpha, knee=1.0) == ("knee_extension", True, {"ke"})
    assert act(hip=alpha, knee=0.5, heel_N=10.0) == ("knee_extension", True, {"ke"})  # no heel strike yet
    assert act(hip=alpha, knee=0.0, heel_N=10.0) == ("knee_extension", True, set())  # straight: the clutch holds
    # heel strike: loading, the quadriceps only until the knee is extended
    assert act(hip=alpha, knee=0.5, heel_N=200.0) == ("loading", True, {"ke"})
    assert act(hip=alpha, knee=0.0, heel_N=200.0) == ("loading", True, set())
    # the env hands the step to the other leg: push-off again
    assert act(hip=-alpha, steps=1) == ("push_off", True, {"ae"})
    assert [s for _, _, s in policy.transitions] == ["knee_flexion", "knee_extension", "loading", "push_off"]


def test_fsm_applicability_and_options():
    with pytest.raises(ConfigError, match="does not run on fes_gym/Gait-v0"):
        make_policy("fsm_seaho").reset(gym.make("fes_gym/Gait-v0").unwrapped.description)
    assert type(make_policy("fsm_seaho")).supported_env_ids() == ("fes_gym/GaitSEAHO-v0",)
    with pytest.raises(ConfigError, match="extension_onset"):
        make_policy("fsm_seaho", extension_onset=1.5)


# --- the 20-step walk (slow) ----------------------------------------------------------------------
WALK = {"task": "seaho_walk"}
"""GAIT.md's "fsm_seaho" walk: GaitSEAHO-v0's 400 N m walker (K16's 200 N m cannot start a step
from rest) and seaho_walk's 1.5 s steps (0.75 s is too short for the 54 N m hip motor)."""


@pytest.mark.slow
def test_fsm_seaho_walks_20_steps_without_a_fall_or_a_joint_limit_violation():
    from fes_gym.evaluation.gait_metrics import GAIT_METRICS
    from fes_gym.evaluation.metric_common import MetricParams
    from fes_gym.evaluation.runner import run_episode

    env = gym.make("fes_gym/GaitSEAHO-v0", **WALK)
    traj, extras = run_episode(env, make_policy("fsm_seaho"), seed=0)
    env.close()
    params = MetricParams()
    assert extras["termination_reason"] is None  # truncated at the end: no fall, no missed step
    assert GAIT_METRICS["steps_completed"](traj, params) == 20.0
    assert GAIT_METRICS["joint_limit_steps"](traj, params) == 0.0
    assert np.all(np.abs(traj["q"][:, 0]) < 1.2)  # the stance leg inside safe_stance_angle all along
    # the clutch released once per step (push-off -> knee flexion) and the stimulation went where
    # the states say: plantarflexors, hamstrings, quadriceps; never the hip groups
    released = np.diff(traj["knee_clutch_locked"].astype(int)) == -1
    assert released.sum() == 20
    stim = traj["stimulation"]
    assert stim[:, [0, 1]].max() == 0.0 and stim[:, [2, 3, 5]].max(axis=0).min() > 0.0
    assert 0.0 < GAIT_METRICS["fes_share"](traj, params) < 1.0
