"""How far MuJoCo and the casadi twin of one tree are apart, at random states.

Each plant's tests call :func:`twin_errors` on its own tree and assert every entry small
(about 1e-8 relative): the mass matrix, the bias forces ``C qd + G``, the accelerations under a
random generalized force with contacts off, and every site's position and velocity.
"""

from __future__ import annotations

import numpy as np

from .simulator import MujocoTree
from .symbolic import SymbolicTree
from .tree import BodyTree


def _relative(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(a - b)) / max(1.0, float(np.max(np.abs(b)))))


def twin_errors(tree: BodyTree, rng: np.random.Generator, n_states: int = 20, *,
                angle_rad: float = np.pi, speed_radps: float = 5.0,
                force: float = 50.0) -> dict[str, float]:
    """Largest relative error per quantity over ``n_states`` random states.

    Angles are drawn in +-``angle_rad``, speeds in +-``speed_radps`` and generalized forces in
    +-``force`` (N m, or N on a floating base's slides); relative to ``max(1, |casadi value|)``.
    """
    sim = MujocoTree(tree, timestep_s=1e-3)
    sym = SymbolicTree(tree)
    sites = {s.name: (sym.site_position(s.name), sym.site_velocity(s.name)) for s in tree.sites}
    worst = dict.fromkeys(("mass_matrix", "bias", "accelerations", "site_position",
                           "site_velocity"), 0.0)
    for _ in range(n_states):
        q = rng.uniform(-angle_rad, angle_rad, tree.nq)
        qd = rng.uniform(-speed_radps, speed_radps, tree.nq)
        tau = rng.uniform(-force, force, tree.nq)
        qdd = sim.accelerations(q, qd, tau)
        pairs = {
            "mass_matrix": (sim.mass_matrix(), np.array(sym.mass_matrix(q))),
            "bias": (sim.bias(), np.array(sym.bias(q, qd)).ravel()),
            "accelerations": (qdd, np.array(sym.forward_dynamics(q, qd, tau)).ravel()),
        }
        for key, (got, want) in pairs.items():
            worst[key] = max(worst[key], _relative(got, want))
        for name, (pos, vel) in sites.items():
            worst["site_position"] = max(worst["site_position"],
                                         _relative(sim.site_xz(name), np.array(pos(q)).ravel()))
            worst["site_velocity"] = max(
                worst["site_velocity"],
                _relative(sim.site_velocity_xz(name), np.array(vel(q, qd)).ravel()))
    return worst
