"""The package list of the wheel (everything else is in pyproject.toml).

Discovered rather than listed: the code packages, and every folder of ``configs/`` and ``models/``,
which pyproject's ``package-dir`` maps to ``fes_gym.shipped.configs`` and ``fes_gym.shipped.models``
(a static ``packages`` list cannot combine discovery with that mapping).
"""

from setuptools import find_namespace_packages, setup

SHIPPED = {"fes_gym.shipped.configs": "configs", "fes_gym.shipped.models": "models"}

packages = find_namespace_packages(include=["fes_gym*", "baselines*", "agents*"])
for package, folder in SHIPPED.items():
    packages += [package] + [f"{package}.{sub}" for sub in find_namespace_packages(where=folder)]

setup(packages=packages)
