"""Layouts of the FES cycle's vectors: muscles, state, input and the parameter vector ``p``.

Coupled state ``x = [q, q_dot, a_1..a_6, mu_1..mu_6]``, input ``u = [pw_1..pw_6 (us), i (A)]``;
split state ``x = [q_R, q_dot_R, q_L, q_dot_L, a_1..a_6, mu_1..mu_6]``, input ``u = [pw_1..pw_6,
i_R, i_L]``, ``tau_d = [tau_d_R, tau_d_L]``. Muscle order :data:`MUSCLES`.
"""

from __future__ import annotations

import math

MUSCLES = ("RQ", "RH", "RG", "LQ", "LH", "LG")
"""Muscle groups: right/left quadriceps, hamstrings, gluteals (seed 001 eq. 2-2's set)."""
N_MUSCLES = 6

STATE_NAMES = ("q", "q_dot", *(f"activation_{m}" for m in MUSCLES), *(f"fatigue_{m}" for m in MUSCLES))
STATE_UNITS = ("rad", "rad/s", *("1",) * 12)
INPUT_NAMES = (*(f"pw_{m}" for m in MUSCLES), "motor_current")
INPUT_UNITS = (*("us",) * 6, "A")
SPLIT_STATE_NAMES = ("q_R", "q_dot_R", "q_L", "q_dot_L", *STATE_NAMES[2:])
SPLIT_STATE_UNITS = ("rad", "rad/s", "rad", "rad/s", *("1",) * 12)
SPLIT_INPUT_NAMES = (*INPUT_NAMES[:6], "motor_current_R", "motor_current_L")
SPLIT_INPUT_UNITS = (*("us",) * 6, "A", "A")
N_X, N_U = len(STATE_NAMES), len(INPUT_NAMES)
N_X_SPLIT, N_U_SPLIT = len(SPLIT_STATE_NAMES), len(SPLIT_INPUT_NAMES)
A0, MU0 = 2, 8  # first activation / fatigue index, coupled state
A0_SPLIT, MU0_SPLIT = 4, 10

# Layout of the parameter vector ``p``: module constants, so numba sees them as literals.
PARAM_NAMES = (
    "l_t", "l_s", "l_c", "x_c", "y_c", "psi",
    "m_t", "r_t", "I_t", "m_s", "r_s", "I_s", "g",
    "J_c", "b_c", "b_e",
    "b_h", "b_k", "k_P", "p_el_mean",
    "kappa_H", "c_v", "f_v_max",
    "theta_opt_Q", "width_Q", "theta_opt_H", "width_H", "theta_opt_G", "width_G",
    "T_act", "T_deact", "T_f", "T_r", "mu_min", "fatigue_on", "t_lead",
    *(f"tau_max_{m}" for m in MUSCLES), *(f"pd0_{m}" for m in MUSCLES),
    *(f"pdt_{m}" for m in MUSCLES), *(f"eps_{m}" for m in MUSCLES),
)
L_T, L_S, L_C, X_C, Y_C, PSI = range(6)
M_T, R_T, I_T, M_S, R_S, I_S, GRAV = range(6, 13)
J_C, B_C, B_E = range(13, 16)
B_H, B_K, K_P, P_EL_MEAN = range(16, 20)
KAPPA_H, C_V, F_V_MAX = range(20, 23)
Q_OPT, Q_W, H_OPT, H_W, G_OPT, G_W = range(23, 29)
T_ACT, T_DEACT, T_F, T_R, MU_MIN, FATIGUE_ON, T_LEAD = range(29, 36)
TAU_MAX, PD0, PDT, EPS = 36, 42, 48, 54  # first of six entries each, order MUSCLES
N_PARAMS = len(PARAM_NAMES)
assert N_PARAMS == EPS + 6

GRAVITY = 9.81  # m/s^2
PW_LIMIT = 500.0  # us, Rehastim hard limit (seed 001 lines 1234-1239; spec sec. 7)
DEFAULT_T_LEAD = 0.1  # s, q_stim = q + 0.1 q_dot (seed 001 line 760)
DEFAULT_REGION_FRACTION = 0.6  # eps_m = 0.6 max T_m [A] (spec sec. 8)
PI = math.pi
