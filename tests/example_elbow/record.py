"""Registry record of the example elbow: the one place the rest of fes-gym learns about it."""

from pathlib import Path

from fes_gym.registry import EnvVariant, PlantRecord, register_plant

RECORD = register_plant(PlantRecord(
    name="elbow",
    summary="Example elbow: one stimulated flexor and a motor (an illustration of the scaffold).",
    env="example_elbow.env:ElbowEnv",
    vector_env="example_elbow.env:ElbowVectorEnv",
    variants=(EnvVariant("fes_gym/ExampleElbow-v0", "Example elbow, FES flexor and motor (tests only).",
                         metric_kind="elbow"),),
    tasks="example_elbow.tasks:ELBOW_TASKS",
    make_task="example_elbow.tasks:make_task",
    metric_sets={"elbow": "example_elbow.metrics:ELBOW_METRICS"},
    headline_metrics={"elbow": "example_elbow.metrics:ELBOW_HEADLINE_METRICS"},
    subject_schema="example_elbow.plant:validate_elbow_parameters",
    subject_spread="example_elbow.spread:ELBOW_SPREAD",
    subject_data=str(Path(__file__).parent / "subjects"),
    conventions={"angle": "elbow flexion (rad), 0 = arm hanging straight", "torque": "N m"},
))
