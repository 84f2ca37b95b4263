"""The reproduce configs: the report's parts (one per dissertation), finding and loading their configs.

The report has one part per dissertation and plant (:data:`PARTS`): the knee configs are the
``*.yaml`` files of ``configs/reproduce/`` itself, the cycling configs those of
``configs/reproduce/cousin2019/``, the walker and sit-to-stand configs (seed 002) those of
``configs/reproduce/molazadeh2020/`` and the gait configs (seed 000 ch. 7) those of
``configs/reproduce/kirsch2016_gait/``.
Experiment names (file stems) are unique across parts: each names its results folder. Relative
subject-file paths in a reproduce config (a controller model built for the loaded ch. 4.3 task,
for example) are resolved against the working directory, else the repository root.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import yaml

from ..errors import ConfigError
from .config import ExperimentConfig, config_from_mapping
from .config_paths import repository_root, resolve_config_paths, shipped_path

REPRODUCE_DIR = "configs/reproduce"
REPORT_FILE = "REPRODUCTION.md"

@dataclass(frozen=True)
class ReproductionPart:
    """One dissertation's part of ``REPRODUCTION.md``.

    Attributes:
        key: short name (``kirsch2016``).
        folder: its configs' folder inside the reproduce folder (``""``: the folder itself).
        heading: the part's top-level heading.
        intro: paragraphs after the heading, before the overview table.
    """

    key: str
    folder: str
    heading: str
    intro: tuple[str, ...]


PARTS: tuple[ReproductionPart, ...] = (
    ReproductionPart(
        key="kirsch2016", folder="", heading="Reproduction of Kirsch (2016), ch. 3-6, on the fes-gym knee rig",
        intro=("Reading the tables: *dissertation* is the number printed in the seed text, marked *experiment* "
               "(measured on people) or *simulation*, with its table or figure; *ours* is our simulation, the mean "
               "over seeds per subject and, in the first line of a row, the mean over subjects; the difference is "
               "ours minus the dissertation's. `~` marks a number read off a figure or the prose; `–` means none "
               "is printed or none applies. Every run is a simulation; unless a row names another model subject, "
               "each controller's model is the plant's own subject (exact model knowledge).",)),
    ReproductionPart(
        key="cousin2019", folder="cousin2019",
        heading="Cousin (2019), ch. 3-6, on the fes-gym FES cycle",
        intro=("Seed 001 (Cousin 2019) reports experiments on people only: able-bodied riders and riders with "
               "neurological conditions on a motorized recumbent tricycle (coupled crank, ch. 3, 4, 6; split crank, "
               "ch. 5). Ours are simulations of the rider model of `shared/spec/cycle.md`, whose geometry, "
               "passive-leg, muscle, recruitment and fatigue parameters are marked there as stated [S], derived "
               "[D] or assumed [A]; two riders stand in for the participants: `cousin2019/AB` (sensate, "
               "comfort-limited) for the able-bodied means and `cousin2019/SCI` (atrophied) for the participant "
               "with a spinal cord injury where the text has one. No rider in the simulation is volitional, "
               "spastic or hemiparetic, and the controllers' gains are picked from the text's ranges, not tuned "
               "per rider as in the experiments.",
               "Reading the tables: as in the first part. *ours* is the mean over seeds of a statistic over the "
               "steady-state window of each run (the task's window after the motor-only ramp, stated per "
               "experiment); the text's *mean ± std* columns are split into a mean row and a std row. "
               "Cousin's std is over the samples of one trial; ours is the same statistic of one simulated trial, "
               "and the `±` in *ours* is the spread over seeds.")),
    ReproductionPart(
        key="molazadeh2020", folder="molazadeh2020",
        heading="Molazadeh (2020), ch. 2-5, on the fes-gym walker and sit-to-stand plants",
        intro=("Seed 002 (Molazadeh 2020) simulates the walkers (ch. 2-3) and reports sit-to-stand experiments "
               "on four people in a hybrid exoskeleton (ch. 4-5: three able-bodied participants and participant 4 "
               "with a complete SCI). Ours are simulations: the three-link walker of `shared/spec/gait.md` "
               "Appendix A (`fes_gym/Walker-v0`, WALKER.md) and the sagittal sit-to-stand chain of "
               "`shared/spec/sit_to_stand.md` (`fes_gym/SitToStand-v0`, docs/sit_to_stand.md) with subjects "
               "`molazadeh2020/S1`-`S3` (Table 5's fatigue constants on a standard 75 kg, 1.75 m body) and `P4` "
               "(the SCI participant's stand-in, with seed 000's SCI quadriceps: the person's did not respond).",
               "Reading the tables: as in the first part. Our sit-to-stand chain lumps both legs (one knee and one "
               "hip angle, a quadriceps per leg), so a printed per-leg pair (RK/LK, RH/LH) is compared as the "
               "mean of the two legs, which the notes say is our averaging, not a printed number. Rows of an "
               "*analysis* (a computation that is not an env episode, such as a Poincare map) name it in the "
               "policy column.")),
    ReproductionPart(
        key="kirsch2016_gait", folder="kirsch2016_gait",
        heading="Kirsch (2016), ch. 7, on the fes-gym gait plant",
        intro=("Seed 000 ch. 7 optimizes each step of a hybrid gait (FES of six muscle groups, hip, knee and "
               "ankle motors, a walker moment on the stance leg) with the fatigue carried from step to step, and "
               "prints the electrical energy of the first and last of 100 steps (Table 7.1, simulation). Ours: "
               "`baselines/gait_dynamic_optimization.py` (casadi + IPOPT, trapezoidal collocation) on the "
               "four-link swing-leg plant of `shared/spec/gait.md`, run as analyses (no env episodes); GAIT.md "
               "(hand-written) has the formulation and why the walker bound is raised.",
               "Reading the tables: as in the first part.")),
)
"""The report's parts, in order (each experiment config belongs to the part of its folder)."""

def default_reproduce_dir() -> Path:
    """``configs/reproduce`` in the working directory, else in the fes-gym source tree."""
    return shipped_path(REPRODUCE_DIR, directory=True, flag="--configs DIR")


def reproduction_configs(directory: str | Path | None = None) -> dict[str, tuple[str, Path]]:
    """Experiment name -> ``(part key, config file)`` over every part of :data:`PARTS`.

    A part's folder may be missing or empty; no config at all, or a name used by two parts,
    raises :class:`ConfigError`.
    """
    directory = Path(directory) if directory is not None else default_reproduce_dir()
    out: dict[str, tuple[str, Path]] = {}
    for part in PARTS:
        for f in sorted((directory / part.folder).glob("*.yaml")):
            if f.stem in out:
                raise ConfigError(f"experiment name {f.stem!r} is used by {out[f.stem][1]} and {f}; "
                                  "names must be unique across parts (they name the results folders)")
            out[f.stem] = (part.key, f)
    if not out:
        raise ConfigError(f"no *.yaml experiment configs in {directory} or its part folders "
                          f"{[p.folder for p in PARTS if p.folder]}")
    return out


def load_reproduction(path: str | Path) -> ExperimentConfig:
    """Read a reproduce config (an experiment config that must have a ``paper`` section)."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as exc:
        raise ConfigError(f"config file {path}: {exc}") from exc
    if not isinstance(data, Mapping) or "paper" not in data:
        raise ConfigError(f"config {path.name}: a reproduce config needs a 'paper' section (see "
                          "fes_gym.evaluation.paper)")
    cfg = config_from_mapping(resolve_config_paths(data, repository_root(path)), where=f"config {path.name}",
                              require_sweeps=False)  # a row without sweeps must read an analysis
    if cfg.name != path.stem:
        raise ConfigError(f"config {path.name}: name must equal the file stem {path.stem!r} (the results folder), "
                          f"got {cfg.name!r}")
    return cfg



__all__ = ["PARTS", "REPORT_FILE", "REPRODUCE_DIR", "ReproductionPart", "default_reproduce_dir", "load_reproduction",
           "reproduction_configs"]
