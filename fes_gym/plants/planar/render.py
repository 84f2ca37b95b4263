"""Offscreen frames of a planar MuJoCo model, seen from the side (the subject's right).

MuJoCo's own renderer needs an OpenGL context; on a machine without a display that is EGL or
OSMesa, which MuJoCo picks from ``MUJOCO_GL`` when it is imported (``import fes_gym`` sets
``MUJOCO_GL=egl`` when nothing is set, no display exists and MuJoCo is not imported yet). Where
no GL context can be made, :class:`TreeRenderer` draws the same capsules and spheres flat with numpy instead, so
``render()`` never fails for want of a graphics stack; ``backend`` says which one drew.
"""

from __future__ import annotations

import mujoco
import numpy as np

from ...validation import check_choice, check_int

_BACKGROUND = np.array([255, 255, 255], dtype=np.uint8)
_LIMB = np.array([70, 80, 125], dtype=np.uint8)
_GROUND = np.array([0, 0, 0], dtype=np.uint8)
_FLAT_SPAN_M = 2.4  # width of the flat drawing's view, centred on the model's centre of mass


class TreeRenderer:
    """``render(data)`` returns an ``(height, width, 3)`` uint8 frame of ``model``'s state."""

    def __init__(self, model: mujoco.MjModel, width: int = 480, height: int = 480,
                 backend: str = "auto") -> None:
        """``backend``: ``"auto"`` (MuJoCo where a GL context can be made, else flat),
        ``"mujoco"`` (raise where it cannot) or ``"flat"``."""
        check_choice(backend, "backend", ("auto", "mujoco", "flat"))
        self.width = check_int(width, "width", 16, 1280)
        self.height = check_int(height, "height", 16, 960)
        self.model = model
        self._camera = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, "side")
        if self._camera < 0:
            raise ValueError("model: TreeRenderer needs the 'side' camera that to_mjcf writes")
        self._gl: mujoco.Renderer | None = None
        self.backend = "flat"
        if backend != "flat":
            try:
                self._gl = mujoco.Renderer(model, self.height, self.width)
                self.backend = "mujoco"
            except Exception:  # noqa: BLE001 - any GL failure means: draw flat instead
                if backend == "mujoco":
                    raise

    def render(self, data: mujoco.MjData) -> np.ndarray:
        if self._gl is not None:
            self._gl.update_scene(data, camera=self._camera)
            return self._gl.render().copy()
        return self._flat(data)

    def pixel_of(self, data: mujoco.MjData, xz: np.ndarray) -> tuple[int, int]:
        """``(row, column)`` where the world point ``(x, z)`` appears in this renderer's frame."""
        if self._gl is None:
            scale = self.width / _FLAT_SPAN_M
            col = (xz[0] - float(data.subtree_com[0][0])) * scale + self.width / 2
            row = int(0.85 * self.height) - xz[1] * scale
            return int(row), int(col)
        cam = self._camera
        rel = data.cam_xmat[cam].reshape(3, 3).T @ (np.array([xz[0], 0.0, xz[1]])
                                                     - data.cam_xpos[cam])
        focal = 0.5 * self.height / np.tan(np.deg2rad(self.model.cam_fovy[cam]) / 2)
        col = self.width / 2 + focal * rel[0] / -rel[2]
        row = self.height / 2 - focal * rel[1] / -rel[2]
        return int(row), int(col)

    def close(self) -> None:
        if self._gl is not None:
            self._gl.close()
            self._gl = None

    def _flat(self, data: mujoco.MjData) -> np.ndarray:
        h, w = self.height, self.width
        scale = w / _FLAT_SPAN_M
        cx = float(data.subtree_com[0][0])
        ground_row = int(0.85 * h)
        ys, xs = np.mgrid[0:h, 0:w]
        px = (xs + 0.5 - w / 2) / scale + cx  # pixel centres in metres
        pz = (ground_row - ys - 0.5) / scale
        frame = np.broadcast_to(_BACKGROUND, (h, w, 3)).copy()
        frame[ground_row:ground_row + 2] = _GROUND
        for g in range(self.model.ngeom):
            kind = self.model.geom_type[g]
            centre = data.geom_xpos[g][[0, 2]]
            radius = float(self.model.geom_size[g][0])
            if kind == mujoco.mjtGeom.mjGEOM_CAPSULE:
                half = float(self.model.geom_size[g][1]) * data.geom_xmat[g].reshape(3, 3)[[0, 2], 2]
                a, b = centre - half, centre + half
            elif kind == mujoco.mjtGeom.mjGEOM_SPHERE:
                a = b = centre
            else:
                continue
            ab = b - a
            t = ((px - a[0]) * ab[0] + (pz - a[1]) * ab[1]) / max(float(ab @ ab), 1e-12)
            t = np.clip(t, 0.0, 1.0)
            d2 = (px - a[0] - t * ab[0]) ** 2 + (pz - a[1] - t * ab[1]) ** 2
            frame[d2 <= max(radius, 1.5 / scale) ** 2] = _LIMB
        return frame
