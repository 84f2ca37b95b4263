"""The shared planar rigid-body core: segment table, MJCF, casadi twin, MuJoCo and rendering."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fes_gym.errors import ConfigError
from fes_gym.plants.planar import BodyTree, MujocoBatch, MujocoTree, Segment, Site, SymbolicTree
from fes_gym.plants.planar.agreement import twin_errors
from fes_gym.plants.planar.render import TreeRenderer

ALPHA = math.asin(0.447 / (2 * 0.491))  # gait spec section 2


def swing_leg() -> BodyTree:
    """The gait spec's section 3 tree (91 kg, 1.80 m): stance leg, HAT, thigh, shank, foot."""
    return BodyTree((
        Segment("stance", None, "th1", 0.8838, 13.332, 0.5526, 0.8240, axis="up"),
        Segment("hat", "stance", None, 0.0, 61.698, 0.0, 1e-4),
        Segment("thigh", "stance", "hip", 0.4410, 9.1, 0.1910, 0.1846),
        Segment("shank", "thigh", "knee", 0.4428, 4.2315, 0.1917, 0.0757),
        Segment("foot", "shank", "ankle", 0.2736, 1.3195, 0.1368, 0.0223, zero_rad=math.pi / 2),
    ), (Site("heel", "foot", 0.0), Site("toe", "foot", 0.2736), Site("hip", "stance", 0.8838)))


def three_link(base: str = "pinned") -> BodyTree:
    """Grizzle-Abba-Plestan's walker (gait spec A.2), point masses as tiny inertias."""
    return BodyTree((
        Segment("stance", None, "q1", 1.0, 5.0, 0.5, 1e-9, axis="up"),
        Segment("hip_mass", "stance", None, 0.0, 15.0, 0.0, 1e-9),
        Segment("torso", "stance", "q3", 0.5, 10.0, 0.5, 1e-9, axis="up"),
        Segment("swing", "stance", "q2", 1.0, 5.0, 0.5, 1e-9),
    ), (Site("swing_foot", "swing", 1.0),), base=base, gravity_mps2=9.8)


@pytest.mark.parametrize("make", [swing_leg, three_link, lambda: three_link("floating")])
def test_mujoco_and_casadi_twins_agree(make):
    errors = twin_errors(make(), np.random.default_rng(0), n_states=25)
    assert max(errors.values()) < 1e-8, errors


def test_spec_pose_puts_the_swing_foot_flat_behind():
    # gait spec section 5: theta0 puts the heel at (-0.8046, 0), the toe forward at (-0.531, 0)
    sim = MujocoTree(swing_leg(), timestep_s=1e-3)
    sim.set_state(np.array([ALPHA, -2 * ALPHA, 0.0, ALPHA]), np.zeros(4))
    np.testing.assert_allclose(sim.site_xz("heel"), [-0.8046, 0.0], atol=1e-4)
    np.testing.assert_allclose(sim.site_xz("toe"), [-0.531, 0.0], atol=1e-3)
    np.testing.assert_allclose(swing_leg().total_mass_kg, 89.681)


def test_free_swing_conserves_energy():
    # No applied force, no damping: MuJoCo's RK4 keeps the twin's T + V to integration error.
    tree = swing_leg()
    sym = SymbolicTree(tree)
    sim = MujocoTree(tree, timestep_s=1e-4)
    q0, qd0 = np.array([0.1, -0.4, 0.2, 0.3]), np.array([0.5, -1.0, 2.0, 0.0])
    sim.set_state(q0, qd0)
    energy0 = float(sym.kinetic_energy(q0, qd0) + sym.potential_energy(q0))
    sim.step(np.zeros(4), nsteps=5000)
    q, qd = sim.data.qpos.copy(), sim.data.qvel.copy()
    energy = float(sym.kinetic_energy(q, qd) + sym.potential_energy(q))
    assert abs(q - q0).max() > 0.1  # it moved
    assert abs(energy - energy0) < 1e-6 * abs(energy0)


def test_gravity_is_the_gradient_of_a_height_and_holds_the_upright_walker():
    tree = three_link()
    sym = SymbolicTree(tree)
    upright = np.zeros(3)  # stance and torso straight up, swing leg straight down: an equilibrium
    np.testing.assert_allclose(np.array(sym.gravity(upright)).ravel(), 0.0, atol=1e-12)
    # coordinates [q1, q3, q2] (depth first); stance leg tilted by 0.1, torso and swing leg kept
    # vertical: only the hip height changes with q1, so G_1 = dV/dq1 = -g sin(q1) sum(m h)
    tilt = np.array([0.1, -0.1, -0.1])
    lever = 9.8 * (5 * 0.5 + 15 * 1.0 + 10 * 1.0 + 5 * 1.0) * math.sin(0.1)
    assert float(sym.gravity(tilt)[0]) == pytest.approx(-lever, rel=1e-12)


def test_batch_matches_single():
    tree = three_link()
    batch = MujocoBatch(tree, 3, timestep_s=1e-3)
    rng = np.random.default_rng(1)
    q, qd, f = rng.normal(size=(3, 3)), rng.normal(size=(3, 3)), rng.normal(size=(3, 3))
    batch.set_state(q, qd)
    batch.step(f, nsteps=10)
    for i in range(3):
        one = MujocoTree(tree, timestep_s=1e-3)
        one.set_state(q[i], qd[i])
        one.step(f[i], nsteps=10)
        np.testing.assert_array_equal(batch.q[i], one.data.qpos)
        np.testing.assert_array_equal(batch.site_xz("swing_foot")[i], one.site_xz("swing_foot"))
        np.testing.assert_allclose(batch.site_velocity_xz("swing_foot")[i],
                                   np.array(SymbolicTree(tree).site_velocity("swing_foot")(
                                       one.data.qpos, one.data.qvel)).ravel(), atol=1e-12)
        np.testing.assert_array_equal(batch.site_jacobian_xz("swing_foot")[i], one.site_jacobian_xz("swing_foot"))
        np.testing.assert_allclose(one.site_jacobian_xz("swing_foot"),
                                   np.array(SymbolicTree(tree).site_jacobian("swing_foot")(one.data.qpos)),
                                   atol=1e-12)


@pytest.mark.parametrize("bad, field", [
    (dict(mass_kg=0.0), "mass_kg"), (dict(inertia_kgm2=0.0), "inertia_kgm2"),
    (dict(axis="left"), "axis"), (dict(length_m=float("nan")), "length_m"),
    (dict(range_rad=(1.0, -1.0)), "range_rad"),
])
def test_bad_segment_names_the_field(bad, field):
    args = dict(name="a", parent=None, joint="j", length_m=1.0, mass_kg=1.0, com_m=0.5,
                inertia_kgm2=0.1)
    with pytest.raises(ConfigError, match=field):
        Segment(**(args | bad))


def test_bad_trees_are_refused():
    a = Segment("a", None, "ja", 1.0, 1.0, 0.5, 0.1)
    with pytest.raises(ConfigError, match="depth first"):
        BodyTree((a, Segment("b", "a", "jb", 1.0, 1.0, 0.5, 0.1),
                  Segment("c", "a", "jc", 1.0, 1.0, 0.5, 0.1),
                  Segment("d", "b", "jd", 1.0, 1.0, 0.5, 0.1)))
    with pytest.raises(ConfigError, match="parent 'x'"):
        BodyTree((a, Segment("b", "x", "jb", 1.0, 1.0, 0.5, 0.1)))
    with pytest.raises(ConfigError, match="unknown segment 'z'"):
        BodyTree((a,), (Site("s", "z", 0.0),))
    with pytest.raises(ConfigError, match="exactly one root"):
        BodyTree((a, Segment("b", None, "jb", 1.0, 1.0, 0.5, 0.1)), base="floating")


@pytest.mark.parametrize("backend", ["mujoco", "flat"])
def test_frame_shows_the_legs_where_the_state_puts_them(backend):
    tree = swing_leg()
    sim = MujocoTree(tree, timestep_s=1e-3)
    try:
        renderer = TreeRenderer(sim.model, 240, 240, backend=backend)
    except Exception as exc:  # noqa: BLE001
        pytest.fail(f"no OpenGL context for MuJoCo's offscreen renderer ({exc}); .ci/run "
                    "installs EGL (libegl1, libgl1-mesa-dri)")
    frames = {}
    for name, q in {"start": [ALPHA, -2 * ALPHA, 0.0, ALPHA],
                    "end": [-ALPHA, 2 * ALPHA, 0.0, -ALPHA]}.items():
        sim.set_state(np.array(q), np.zeros(4))
        frame = renderer.render(sim.data)
        assert frame.shape == (240, 240, 3) and frame.dtype == np.uint8
        frames[name] = frame
        knee = sim.data.xpos[3][[0, 2]]  # the shank body's origin: the swing knee
        row, col = renderer.pixel_of(sim.data, knee)
        patch = frame[row - 2:row + 3, col - 2:col + 3].reshape(-1, 3).astype(int)
        # limb colour (blue-grey, darker than the floor and sky) at the knee's projected pixel
        assert (patch[:, 2] - patch[:, 0] > 20).any(), (name, patch)
    assert np.abs(frames["start"].astype(int) - frames["end"]).sum() > 0
    renderer.close()


def test_site_jacobians_match_the_twin():
    tree = swing_leg()
    sym = SymbolicTree(tree)
    rng = np.random.default_rng(2)
    q, qd = rng.uniform(-1, 1, (2, 4)), rng.uniform(-1, 1, (2, 4))
    batch = MujocoBatch(tree, 2, timestep_s=1e-3)
    batch.set_state(q, qd)
    for name in ("heel", "toe"):
        jac = batch.site_jacobian_xz(name)
        for i in range(2):
            np.testing.assert_allclose(jac[i], np.array(sym.site_jacobian(name)(q[i])), atol=1e-12)
            np.testing.assert_allclose(jac[i] @ qd[i], batch.site_velocity_xz(name)[i], atol=1e-12)
    one = MujocoTree(tree, timestep_s=1e-3)
    one.set_state(q[1], qd[1])
    np.testing.assert_array_equal(one.site_jacobian_xz("toe"), batch.site_jacobian_xz("toe")[1])


def test_instabilities_count_mujocos_resets(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # MuJoCo writes its warning to MUJOCO_LOG.TXT here
    sim = MujocoTree(three_link(), timestep_s=1e-3)
    sim.set_state(np.zeros(3), np.zeros(3))
    assert sim.instabilities == 0
    sim.step(np.array([1e300, 0.0, 0.0]))
    assert sim.instabilities == 1


def test_split_step_steps_the_state_as_step_does_with_m_and_bias_of_the_start_state():
    tree = three_link()
    a, b = (MujocoTree(tree, timestep_s=1e-3, integrator="Euler") for _ in range(2))
    q, qd, f = np.array([0.1, -0.2, 0.3]), np.array([0.5, 0.0, -1.0]), np.array([1.0, -2.0, 0.5])
    for sim in (a, b):
        sim.set_state(q, qd)
    m0, b0 = b.mass_matrix(), b.bias()
    a.prepare_step()
    np.testing.assert_array_equal(a.mass_matrix(), m0)
    np.testing.assert_array_equal(a.bias(), b0)
    a.finish_step(f)
    b.step(f)
    np.testing.assert_array_equal(a.data.qpos, b.data.qpos)
    np.testing.assert_array_equal(a.data.qvel, b.data.qvel)


@pytest.mark.parametrize("make", [swing_leg, three_link, lambda: three_link("floating")])
def test_compiled_kernels_match_the_casadi_twin(make):
    from fes_gym.plants.planar import kernels

    tree = make()
    sym = SymbolicTree(tree)
    table, sites, ws = kernels.tree_table(tree), kernels.site_table(tree), kernels.workspace(tree)
    floating = tree.base == "floating"
    rng = np.random.default_rng(3)
    pos, vel, qdd = np.empty((len(tree.sites), 2)), np.empty((len(tree.sites), 2)), np.empty(tree.nq)
    for _ in range(20):
        q, qd = rng.uniform(-3, 3, tree.nq), rng.uniform(-5, 5, tree.nq)
        tau = rng.uniform(-50, 50, tree.nq)
        kernels.forward_dynamics(table, floating, tree.gravity_mps2, q, qd, tau, ws, qdd)
        np.testing.assert_allclose(ws[2], np.array(sym.mass_matrix(q)), rtol=1e-10, atol=1e-10)
        np.testing.assert_allclose(ws[3], np.array(sym.bias(q, qd)).ravel(), rtol=1e-10, atol=1e-9)
        np.testing.assert_allclose(qdd, np.array(sym.forward_dynamics(q, qd, tau)).ravel(),
                                   rtol=1e-9, atol=1e-8)
        kernels.sites(table, sites, floating, q, qd, ws, pos, vel)
        for k, site in enumerate(tree.sites):
            np.testing.assert_allclose(pos[k], np.array(sym.site_position(site.name)(q)).ravel(),
                                       atol=1e-12)
            np.testing.assert_allclose(
                vel[k], np.array(sym.site_velocity(site.name)(q, qd)).ravel(), atol=1e-11)


@pytest.mark.parametrize("make", [swing_leg, three_link])
def test_compiled_rk4_steps_as_mujocos_rk4(make):
    from fes_gym.plants.planar import kernels

    tree = make()
    h = 0.005
    sim = MujocoTree(tree, timestep_s=h)
    table, ws, scratch = kernels.tree_table(tree), kernels.workspace(tree), np.empty((7, tree.nq))
    rng = np.random.default_rng(5)
    q, qd = rng.uniform(-1, 1, tree.nq), rng.uniform(-2, 2, tree.nq)
    sim.set_state(q, qd)
    for _ in range(50):
        tau = rng.uniform(-20, 20, tree.nq)
        sim.step(tau)
        kernels.rk4(table, False, tree.gravity_mps2, q, qd, tau, h, ws, scratch)
        np.testing.assert_allclose(q, sim.data.qpos, rtol=0, atol=1e-11)
        np.testing.assert_allclose(qd, sim.data.qvel, rtol=0, atol=1e-9)
