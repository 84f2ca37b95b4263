"""Registry record of the N-link planar walkers with impacts (seed 002 ch. 2-3, spec gait.md A).

The plant is named ``biped`` (its env ``fes_gym/Walker-v0``): the gait plant's "walker" is the
walking frame of seed 000 ch. 7."""

from ..registry import EnvVariant, PlantRecord, SpeedGoals, register_plant

RECORD = register_plant(PlantRecord(
    name="biped",
    summary="Planar biped with impacts: hip FES flexor/extensor groups and a motor per hip (seed 002 ch. 2-3).",
    env="fes_gym.envs.walker:WalkerEnv",
    vector_env="fes_gym.envs.walker:WalkerVectorEnv",
    variants=(
        EnvVariant("fes_gym/Walker-v0",
                   "Three-link walker (Grizzle-Abba-Plestan) with hip FES groups and hip motors (seed 002 ch. 2-3).",
                   kwargs={"links": 3}, metric_kind="walker"),
    ),
    tasks="fes_gym.tasks.walker:WALKER_TASKS",
    make_task="fes_gym.tasks.walker:make_walker_task",
    metric_sets={"walker": "fes_gym.evaluation.walker_metrics:WALKER_METRICS"},
    headline_metrics={"walker": "fes_gym.evaluation.walker_metrics:WALKER_HEADLINE_METRICS"},
    subject_schema="fes_gym.plants.walker_subject:validate_walker_subject",
    subject_spread="fes_gym.plants.walker_spread:WALKER_SPREAD",
    conventions={"angles": "planar-core hinge coordinates (rad): stance_ankle = stance leg's absolute angle "
                           "(CCW, 0 = vertical), then relative joint angles; anatomical flexion = sign * hinge",
                 "torque": "N m", "stimulation": "normalized [0, 1] per FES group", "motor": "current (A)",
                 "impulse": "N s on the swing foot (tangential, normal)"},
    # MuJoCo yardstick; the vector goal (the sync vector env's speed) dates from when the native
    # vector env stepped one MuJoCo model per sub-env in a loop (physics="mujoco" still does)
    speed_goals=SpeedGoals(baseline="Hopper-v5", single=2.0, native_envs=64, vector=1.0),
))
