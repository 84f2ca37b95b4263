"""Registry record of the motorized FES tricycle (seed 001, spec cycle.md)."""

from ..registry import EnvVariant, PlantRecord, register_plant

RECORD = register_plant(PlantRecord(
    name="cycle",
    summary="Motorized recumbent FES tricycle: six muscle groups, coupled or split crank (seed 001).",
    env="fes_gym.envs.cycle:CycleEnv",
    vector_env="fes_gym.envs.cycle_vector:CycleVectorEnv",
    variants=(
        EnvVariant("fes_gym/Cycle-v0",
                   "Motorized FES tricycle, coupled crank, 6 muscle groups and a motor (seed 001 ch. 2-4, 6).",
                   kwargs={"split": False}, metric_kind="cycle"),
        EnvVariant("fes_gym/SplitCrankCycle-v0",
                   "FES tricycle with split cranks, a motor and power meter per side (seed 001 ch. 5).",
                   kwargs={"split": True}, metric_kind="split_cycle"),
    ),
    tasks="fes_gym.tasks.cycle:CYCLE_TASKS",
    make_task="fes_gym.tasks.cycle:make_cycle_task",
    metric_sets={"cycle": "fes_gym.evaluation.cycle_metrics:CYCLE_METRICS",
                 "split_cycle": "fes_gym.evaluation.cycle_metrics:SPLIT_CYCLE_METRICS"},
    headline_metrics={"cycle": "fes_gym.evaluation.cycle_metrics:CYCLE_HEADLINE_METRICS",
                      "split_cycle": "fes_gym.evaluation.cycle_metrics:SPLIT_CYCLE_HEADLINE_METRICS"},
    subject_schema="fes_gym.subjects.schema:validate_cycle_subject",
    model_factory="fes_gym.plants.cycle_model:cycle_model",
    allocator="agents.cycle_allocation:CYCLE_ALLOCATION",
    plots="fes_gym.evaluation.cycle_plots:plot_cycle_group",
    subject_spread="fes_gym.plants.cycle_spread:CYCLE_SPREAD",
    conventions={"crank_angle": "rad, 0 = right crank vertical up", "cadence": "rad/s (cadence_rpm in RPM)",
                 "torque": "N m", "stimulation": "pulse width (us) per muscle group"},
))
