"""Test-session setup: the example plant of docs/adding_a_plant.md registers itself, so every
generic test parametrized over the registry runs it too."""

import example_elbow.record  # noqa: F401
