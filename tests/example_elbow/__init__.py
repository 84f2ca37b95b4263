"""A minimal example plant (an elbow with one stimulated muscle and a motor), registered by
``tests/conftest.py`` so that the generic env tests run it; see docs/adding_a_plant.md."""
