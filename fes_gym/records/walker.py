"""Registry records of the N-link planar walkers with impacts (seed 002 ch. 2-4, spec gait.md A).

The three-link plant is named ``biped`` (its env ``fes_gym/Walker-v0``): the gait plant's "walker"
is the walking frame of seed 000 ch. 7. The five-link RABBIT is its own plant, ``biped5``
(``fes_gym/Walker5-v0``, the same env class with ``links=5``): its subjects have other segments
and FES groups (thighs and shanks, knee groups), and a plant's subjects and samplers must fit
every env of the plant."""

from pathlib import Path

from ..registry import EnvVariant, PlantRecord, SpeedGoals, register_plant

TASKS = "fes_gym.tasks.walker:WALKER_TASKS"
MAKE_TASK = "fes_gym.tasks.walker:make_walker_task"
METRIC_SETS = {"walker": "fes_gym.evaluation.walker_metrics:WALKER_METRICS"}
HEADLINE_METRICS = {"walker": "fes_gym.evaluation.walker_metrics:WALKER_HEADLINE_METRICS"}
CONVENTIONS = {"angles": "planar-core hinge coordinates (rad): stance_ankle = stance leg's absolute angle "
                         "(CCW, 0 = vertical), then relative joint angles; anatomical flexion = sign * hinge",
               "torque": "N m", "stimulation": "normalized [0, 1] per FES group", "motor": "current (A)",
               "impulse": "N s on the swing foot (tangential, normal)"}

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
    tasks=TASKS,
    make_task=MAKE_TASK,
    metric_sets=METRIC_SETS,
    headline_metrics=HEADLINE_METRICS,
    subject_schema="fes_gym.plants.walker_subject:validate_walker_subject",
    subject_spread="fes_gym.plants.walker_spread:WALKER_SPREAD",
    conventions=CONVENTIONS,
    # MuJoCo yardstick; the vector goal (the sync vector env's speed) dates from when the native
    # vector env stepped one MuJoCo model per sub-env in a loop (physics="mujoco" still does)
    speed_goals=SpeedGoals(baseline="Hopper-v5", single=2.0, native_envs=64, vector=1.0),
))

RECORD5 = register_plant(PlantRecord(
    name="biped5",
    summary="Five-link planar biped RABBIT with impacts: hip and knee FES groups and motors (seed 002 ch. 4.4).",
    env="fes_gym.envs.walker:Walker5Env",
    vector_env="fes_gym.envs.walker:Walker5VectorEnv",
    variants=(
        EnvVariant("fes_gym/Walker5-v0",
                   "Five-link walker RABBIT (Chevallereau et al. 2003) with hip and knee FES groups and motors "
                   "(seed 002 ch. 4.4).", kwargs={"links": 5}, metric_kind="walker"),
    ),
    tasks=TASKS,
    make_task=MAKE_TASK,
    metric_sets=METRIC_SETS,
    headline_metrics=HEADLINE_METRICS,
    subject_schema="fes_gym.plants.walker_subject:validate_walker5_subject",
    subject_spread="fes_gym.plants.walker_spread:WALKER5_SPREAD",
    subject_data=str(Path(__file__).resolve().parents[1] / "plants" / "walker_data" / "subjects"),
    conventions=CONVENTIONS,
    # no goal of its own (seed 002 asks the five-link walker for 10 steps, not for a speed)
    speed_goals=SpeedGoals(baseline="Hopper-v5", single=1.0, native_envs=64, vector=1.0),
))
