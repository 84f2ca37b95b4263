"""Registry record of the hybrid FES + motor gait plant (seed 000 ch. 7, spec gait.md)."""

from ..registry import EnvVariant, PlantRecord, SpeedGoals, register_plant

RECORD = register_plant(PlantRecord(
    name="gait",
    summary="Four-link swing leg (MuJoCo): walker, hip/knee/ankle motors, six FES groups, heel/toe ground (seed 000 ch. 7).",
    env="fes_gym.envs.gait:GaitEnv",
    vector_env="fes_gym.envs.gait:GaitVectorEnv",
    variants=(
        EnvVariant("fes_gym/Gait-v0", "Swing-leg gait: walker with motors and/or six stimulated groups "
                   "(actuation='hybrid' | 'fes' | 'motor'; seed 000 ch. 7).", metric_kind="gait"),
        # walker_max: ch. 8 gives no walker bound; ch. 7's 200 N m cannot start a step from rest (GAIT.md)
        EnvVariant("fes_gym/GaitSEAHO-v0", "Swing-leg gait with SEAHO's knee clutch (locked: no knee flexion) "
                   "beside the walker (400 N m), motors and six stimulated groups (seed 000 ch. 8).",
                   kwargs={"knee_clutch": True, "walker_max": 400.0}, metric_kind="gait"),
    ),
    tasks="fes_gym.tasks.gait:GAIT_TASKS",
    make_task="fes_gym.tasks.gait:make_gait_task",
    metric_sets={"gait": "fes_gym.evaluation.gait_metrics:GAIT_METRICS"},
    headline_metrics={"gait": "fes_gym.evaluation.gait_metrics:GAIT_HEADLINE_METRICS"},
    subject_schema="fes_gym.plants.gait_subject:validate_gait_subject",
    subject_spread="fes_gym.plants.gait_spread:GAIT_SPREAD",
    speed_goals=SpeedGoals(baseline="Hopper-v5", single=2.0, native_envs=256, vector=10.0),
    conventions={"angle": "anatomical (rad): hip flexion, knee flexion, ankle dorsiflexion positive; q absolute "
                          "segment angles from the downward vertical, CCW (spec gait.md sec. 2)",
                 "torque": "N m", "stimulation": "normalized [0, 1] (current I = I_t + u (I_s - I_t) mA)",
                 "energy": "J per step; FES billed two ways (idle channels free / at the threshold current)"},
))
