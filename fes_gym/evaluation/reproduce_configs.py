"""The reproduce configs: the report's parts (one per dissertation), finding and loading their configs.

The report has one part per dissertation (:data:`PARTS`): the knee configs are the ``*.yaml``
files of ``configs/reproduce/`` itself, the cycling configs those of ``configs/reproduce/cousin2019/``.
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
    cfg = config_from_mapping(resolve_config_paths(data, repository_root(path)), where=f"config {path.name}")
    if cfg.name != path.stem:
        raise ConfigError(f"config {path.name}: name must equal the file stem {path.stem!r} (the results folder), "
                          f"got {cfg.name!r}")
    return cfg



__all__ = ["PARTS", "REPORT_FILE", "REPRODUCE_DIR", "ReproductionPart", "default_reproduce_dir", "load_reproduction",
           "reproduction_configs"]
