"""Registry record of the seated knee-extension rig (seed 000, spec knee.md)."""

from ..registry import EnvVariant, PlantRecord, register_plant

RECORD = register_plant(PlantRecord(
    name="knee",
    summary="Seated knee-extension rig: quadriceps FES, optional knee motor (seed 000 ch. 2-6).",
    env="fes_gym.envs.knee:KneeEnv",
    vector_env="fes_gym.envs.knee_vector:KneeVectorEnv",
    variants=(
        EnvVariant("fes_gym/KneeFES-v0", "Seated knee-extension rig, quadriceps FES only (seed 000 ch. 2-4).",
                   kwargs={"hybrid": False}, metric_kind="knee"),
        EnvVariant("fes_gym/KneeHybrid-v0", "Knee rig with quadriceps FES and a knee motor (seed 000 ch. 5-6).",
                   kwargs={"hybrid": True}, metric_kind="knee"),
    ),
    tasks="fes_gym.tasks.knee:KNEE_TASKS",
    make_task="fes_gym.tasks.knee:make_task",
    metric_sets={"knee": "fes_gym.evaluation.knee_metrics:KNEE_METRICS"},
    headline_metrics={"knee": "fes_gym.evaluation.knee_metrics:KNEE_HEADLINE_METRICS"},
    subject_schema="fes_gym.subjects.schema:validate_knee_parameters",
    model_factory="fes_gym.plants.knee_model:knee_model",
    allocator="agents.allocation:KNEE_ALLOCATION",
    plots="fes_gym.evaluation.knee_plots:plot_knee_group",
    subject_spread="fes_gym.plants.knee_spread:KNEE_SPREAD",
    conventions={"angle": "theta of seed 000 ch. 4-6 (rad): shank angle from the passive rest offset theta_eq, "
                          "extension positive; knee_angle phi = pi/2 - theta - theta_eq (0 = full extension)",
                 "torque": "N m", "stimulation": "normalized [0, 1] (mA in stimulation_mA)"},
))
