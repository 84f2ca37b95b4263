"""Registry record of the sit-to-stand plant (seed 002 ch. 4-5, spec sit_to_stand.md)."""

from ..registry import EnvVariant, PlantRecord, SpeedGoals, register_plant

RECORD = register_plant(PlantRecord(
    name="sit_to_stand",
    summary="Sit-to-stand in a hybrid exoskeleton: three-link chain, seat, walker handles, quadriceps FES and "
            "knee/hip motors per leg (seed 002 ch. 4-5).",
    env="fes_gym.envs.sit_to_stand:SitToStandEnv",
    vector_env="fes_gym.envs.sit_to_stand:SitToStandVectorEnv",
    variants=(
        EnvVariant("fes_gym/SitToStand-v0", "Sit-to-stand, hybrid: quadriceps FES and knee and hip motors per leg.",
                   kwargs={"actuation": "hybrid"}, metric_kind="sit_to_stand"),
        EnvVariant("fes_gym/SitToStandFES-v0", "Sit-to-stand, FES-only knee (quadriceps per leg) and hip motors.",
                   kwargs={"actuation": "fes_knee"}, metric_kind="sit_to_stand"),
        EnvVariant("fes_gym/SitToStandMotor-v0", "Sit-to-stand, knee and hip motors only (no FES).",
                   kwargs={"actuation": "motor"}, metric_kind="sit_to_stand"),
    ),
    tasks="fes_gym.tasks.sit_to_stand:STS_TASKS",
    make_task="fes_gym.tasks.sit_to_stand:make_task",
    metric_sets={"sit_to_stand": "fes_gym.evaluation.sit_to_stand_metrics:STS_METRICS"},
    headline_metrics={"sit_to_stand": "fes_gym.evaluation.sit_to_stand_metrics:STS_HEADLINE_METRICS"},
    subject_schema="fes_gym.plants.sit_to_stand_params:validate_sit_to_stand_parameters",
    subject_spread="fes_gym.plants.sit_to_stand_spread:STS_SPREAD",
    allocator="agents.sit_to_stand_allocation:STS_ALLOCATION",
    model_factory="fes_gym.plants.sit_to_stand:sit_to_stand_model",
    conventions={"angle": "anatomical flexion (rad): ankle dorsiflexion, knee flexion, hip flexion; 0 standing "
                          "straight, sitting about (0, pi/2, pi/2)",
                 "torque": "N m per leg, positive in the joint's flexion direction",
                 "stimulation": "normalized [0, 1] per leg", "force": "N (seat, handle, ankle reaction)"},
    speed_goals=SpeedGoals(baseline="Hopper-v5", single=2.0, native_envs=64, vector=1.0),
))
