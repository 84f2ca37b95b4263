"""MuJoCo simulation of a :class:`~.tree.BodyTree`, one model or a batch of them.

The plant computes every generalized force (muscles, motors, passive moments, contact laws) and
passes it as ``qfrc_applied``; MuJoCo integrates the rigid bodies. A batch shares one
``MjModel`` and holds one ``MjData`` per environment.
"""

from __future__ import annotations

import mujoco
import numpy as np

from ...validation import check_int
from .mjcf import to_mjcf
from .tree import BodyTree


def _site_ids(model: mujoco.MjModel, tree: BodyTree) -> dict[str, int]:
    return {s.name: mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, s.name) for s in tree.sites}


def _refresh(model: mujoco.MjModel, data: mujoco.MjData) -> None:
    """Positions and velocities of every frame at the state ``mj_step`` left (it integrates
    after computing them, so they lag one step behind without this)."""
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)
    mujoco.mj_comVel(model, data)


def _site_jacobian(model: mujoco.MjModel, data: mujoco.MjData, site_id: int) -> np.ndarray:
    jacp = np.empty((3, model.nv))
    mujoco.mj_jacSite(model, data, jacp, None, site_id)
    return jacp[[0, 2]]  # world x and z rows


def _site_velocity(model: mujoco.MjModel, data: mujoco.MjData, site_id: int) -> np.ndarray:
    out = np.empty(6)
    mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_SITE, site_id, out, 0)
    return out[[3, 5]]  # linear part, world x and z


class MujocoTree:
    """One MuJoCo model and data of ``tree``; generalized coordinates as in ``tree.joint_names``."""

    def __init__(self, tree: BodyTree, *, timestep_s: float, integrator: str = "RK4") -> None:
        self.tree = tree
        self.xml = to_mjcf(tree, timestep_s=timestep_s, integrator=integrator)
        self.model = mujoco.MjModel.from_xml_string(self.xml)
        self.data = mujoco.MjData(self.model)
        self._sites = _site_ids(self.model, tree)
        self._mass = np.zeros((self.model.nv, self.model.nv))

    def set_state(self, q: np.ndarray, qd: np.ndarray) -> None:
        self.data.qpos[:] = q
        self.data.qvel[:] = qd
        mujoco.mj_forward(self.model, self.data)

    def step(self, qfrc_applied: np.ndarray, nsteps: int = 1) -> None:
        """``nsteps`` MuJoCo steps with ``qfrc_applied`` held (then positions are current)."""
        check_int(nsteps, "nsteps", 1)
        self.data.qfrc_applied[:] = qfrc_applied
        for _ in range(nsteps):
            mujoco.mj_step(self.model, self.data)
        _refresh(self.model, self.data)

    def prepare_step(self) -> None:
        """MuJoCo's ``mj_step1`` at the current state: frames, :meth:`mass_matrix` and :meth:`bias`
        current, for a plant whose forces need them; :meth:`finish_step` then integrates (Euler and
        the implicit integrators only: MuJoCo does not split RK4)."""
        mujoco.mj_step1(self.model, self.data)

    def finish_step(self, qfrc_applied: np.ndarray) -> None:
        """MuJoCo's ``mj_step2`` after :meth:`prepare_step`: the accelerations under
        ``qfrc_applied`` and the integration (``qpos``/``qvel`` are the new state)."""
        self.data.qfrc_applied[:] = qfrc_applied
        mujoco.mj_step2(self.model, self.data)

    @property
    def instabilities(self) -> int:
        """How often MuJoCo found bad accelerations and reset the state (its ``mjWARN_BADQACC``
        count): a plant that sees it grow knows its state was replaced by the model's ``qpos0``."""
        return int(self.data.warning[mujoco.mjtWarning.mjWARN_BADQACC].number)

    def accelerations(self, q: np.ndarray, qd: np.ndarray, qfrc: np.ndarray) -> np.ndarray:
        """``qdd`` at ``(q, qd)`` under the generalized force ``qfrc``."""
        self.data.qfrc_applied[:] = qfrc
        self.set_state(q, qd)
        return self.data.qacc.copy()

    def mass_matrix(self) -> np.ndarray:
        """``M(q)`` at the current state (dense)."""
        mujoco.mj_fullM(self.model, self.data, self._mass)
        return self._mass.copy()

    def bias(self) -> np.ndarray:
        """``C(q, qd) qd + G(q)`` at the current state."""
        return self.data.qfrc_bias.copy()

    def site_xz(self, name: str) -> np.ndarray:
        return self.data.site_xpos[self._sites[name]][[0, 2]].copy()

    def site_velocity_xz(self, name: str) -> np.ndarray:
        return _site_velocity(self.model, self.data, self._sites[name])

    def site_jacobian_xz(self, name: str) -> np.ndarray:
        """``d(x, z)/dq`` (2 x nq) of a site at the current state: a force ``F`` there is the
        generalized force ``J^T F``."""
        return _site_jacobian(self.model, self.data, self._sites[name])


class MujocoBatch:
    """``n`` independent copies of ``tree`` sharing one model; arrays have a leading batch axis."""

    def __init__(self, tree: BodyTree, n: int, *, timestep_s: float,
                 integrator: str = "RK4") -> None:
        check_int(n, "n", 1)
        self.tree = tree
        self.xml = to_mjcf(tree, timestep_s=timestep_s, integrator=integrator)
        self.model = mujoco.MjModel.from_xml_string(self.xml)
        self.datas = [mujoco.MjData(self.model) for _ in range(n)]
        self._sites = _site_ids(self.model, tree)

    def set_state(self, q: np.ndarray, qd: np.ndarray, index: int | None = None) -> None:
        """All copies from ``(n, nq)`` arrays, or copy ``index`` from ``(nq,)`` arrays."""
        pairs = [(self.datas[index], q, qd)] if index is not None else zip(self.datas, q, qd)
        for data, qi, qdi in pairs:
            data.qpos[:] = qi
            data.qvel[:] = qdi
            mujoco.mj_forward(self.model, data)

    def step(self, qfrc_applied: np.ndarray, nsteps: int = 1) -> None:
        check_int(nsteps, "nsteps", 1)
        for data, f in zip(self.datas, qfrc_applied):
            data.qfrc_applied[:] = f
            for _ in range(nsteps):
                mujoco.mj_step(self.model, data)
            _refresh(self.model, data)

    @property
    def q(self) -> np.ndarray:
        return np.stack([d.qpos for d in self.datas])

    @property
    def qd(self) -> np.ndarray:
        return np.stack([d.qvel for d in self.datas])

    def site_xz(self, name: str) -> np.ndarray:
        i = self._sites[name]
        return np.stack([d.site_xpos[i][[0, 2]] for d in self.datas])

    def site_velocity_xz(self, name: str) -> np.ndarray:
        i = self._sites[name]
        return np.stack([_site_velocity(self.model, d, i) for d in self.datas])

    def site_jacobian_xz(self, name: str) -> np.ndarray:
        """``(n, 2, nq)`` site Jacobians (see :meth:`MujocoTree.site_jacobian_xz`)."""
        i = self._sites[name]
        return np.stack([_site_jacobian(self.model, d, i) for d in self.datas])
