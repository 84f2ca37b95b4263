"""What a model-based controller needs from a plant model, whatever the plant.

A controller builds its *own* model (possibly of another subject than the env's) and reads only
this interface, so a method written against it (the gradient-projection NMPC's horizon problem,
the muscle observer, the allocators' models) works for any plant that provides it:

* ``subject``, ``p``: the subject and the numeric parameter vector of the model;
* ``state_names``, ``input_names``: the state ``x`` and input ``u`` entries, in order (their
  lengths are the dimensions);
* ``casadi_rhs(x, u, tau_d, p)``: the dynamics ``x_dot = f(x, u, tau_d; p)`` on casadi symbols,
  ``p`` defaulting to the model's own parameters (pass a symbol to make the parameters an input);
* ``step(x, u, dt, substeps, tau_d)``: the numeric state after ``dt`` with the inputs held.

:class:`EquilibriumModel` adds ``equilibrium_input(target)``, the inputs that hold a set point
(the knee's angle), for controllers whose targets are equilibria (NMPC/DCA targets, feedforward).
"""

from __future__ import annotations

from typing import Any, Protocol, runtime_checkable

import casadi as ca
import numpy as np


@runtime_checkable
class PlantModel(Protocol):
    """A plant model with casadi dynamics, named states/inputs and a numeric step."""

    subject: Any
    p: np.ndarray
    state_names: tuple[str, ...]
    input_names: tuple[str, ...]

    def casadi_rhs(self, x: Any, u: Any, tau_d: Any = 0.0, p: Any = None) -> Any:
        """``x_dot`` as a casadi column for symbolic (or numeric) ``x`` and ``u``."""
        ...

    def step(self, x: Any, u: Any, dt: float, substeps: int = 1, tau_d: Any = 0.0) -> np.ndarray:
        """The state after ``dt`` (s) with ``u`` held, RK4 over ``substeps``."""
        ...


@runtime_checkable
class EquilibriumModel(PlantModel, Protocol):
    """A plant model that also knows the inputs holding a set point."""

    def equilibrium_input(self, target: float, *args: Any, **kwargs: Any) -> tuple[float, ...]:
        """Inputs (in ``input_names`` order) that make ``target`` an equilibrium."""
        ...


def casadi_dynamics(model: PlantModel, name: str = "plant") -> ca.Function:
    """``f(x, u, p) -> x_dot`` of ``model`` as a casadi SX ``Function`` (disturbance ``tau_d = 0``).

    ``p`` is an input of the length of ``model.p``, so one function serves every subject of the
    plant (a horizon problem built on it is shared by all of them).
    """
    x = ca.SX.sym("x", len(model.state_names))
    u = ca.SX.sym("u", len(model.input_names))
    p = ca.SX.sym("p", len(model.p))
    return ca.Function(name, [x, u, p], [model.casadi_rhs(x, u, 0.0, p)], ["x", "u", "p"], ["x_dot"])
