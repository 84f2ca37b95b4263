"""Both plant cores satisfy the controller layer's plant-model protocol, and the gradient-
projection horizon problem runs on any of them."""

import casadi as ca
import numpy as np
import pytest

from baselines._gradient_projection import GradientProjectionSolver, HorizonProblem, Target
from fes_gym.plants import KneePlant
from fes_gym.plants.cycle import CyclePlant
from fes_gym.plants.protocol import EquilibriumModel, PlantModel, casadi_dynamics

MODELS = {
    "knee": lambda: KneePlant("kirsch2016/P1"),
    "cycle": lambda: CyclePlant("cousin2019/AB"),
    "split_cycle": lambda: CyclePlant("cousin2019/AB", split=True),
}


def _state_input(model):
    if isinstance(model, KneePlant):
        return np.array([0.4, 0.1, 0.3, 0.9]), np.array([0.5, 1.0])
    x = model.initial_state(0.3, 5.0)
    return x, np.r_[np.full(6, 200.0), np.full(len(model.input_names) - 6, 2.0)]


@pytest.mark.parametrize("name", list(MODELS))
def test_plants_are_plant_models_whose_casadi_dynamics_match_their_numeric_ones(name):
    model = MODELS[name]()
    assert isinstance(model, PlantModel)
    x, u = _state_input(model)
    f = casadi_dynamics(model)
    assert (f.size1_in(0), f.size1_in(1), f.size1_in(2)) == (len(model.state_names), len(model.input_names),
                                                              len(model.p))
    np.testing.assert_allclose(np.array(f(x, u, model.p)).ravel(), model.rhs(x, u), rtol=1e-12, atol=1e-12)
    x_next = model.step(x, u, 0.01, 2)
    assert x_next.shape == (len(model.state_names),) and not np.allclose(x_next, x)


def test_only_the_knee_offers_equilibrium_inputs():
    assert isinstance(MODELS["knee"](), EquilibriumModel)
    assert not isinstance(MODELS["cycle"](), EquilibriumModel)


def test_gradient_projection_lowers_the_horizon_cost_of_the_cycle():
    model = MODELS["cycle"]()
    nx, nu = len(model.state_names), len(model.input_names)
    Q = np.zeros(nx)
    Q[1] = 1.0  # cadence
    R = np.r_[np.full(6, 1e-6), 1e-2]
    problem = HorizonProblem(casadi_dynamics(model, "cycle"), Q, R, 10, 0.01)
    x0 = model.initial_state(0.3, 4.0)
    x_des = x0.copy()
    x_des[1] = 5.0
    target = Target(x_des, np.zeros(nu), np.zeros((nx, nx)))
    u_lb, u_ub = np.r_[np.zeros(6), -10.0], np.r_[np.full(6, 500.0), 10.0]
    solver = GradientProjectionSolver(problem, model.p, u_lb, u_ub, max_iterations=20)
    U0 = np.zeros((nu, problem.N))
    start = problem.cost(U0, x0, target, model.p)
    sol = solver.solve(x0, target, U0)
    assert sol.cost < 0.8 * start
    assert np.all(sol.U >= u_lb[:, None]) and np.all(sol.U <= u_ub[:, None])
    assert np.mean(sol.U[-1]) > 0  # the motor pushes the cadence up
    assert isinstance(problem.f, ca.Function)
