"""Exceptions raised for bad user input."""


class ConfigError(ValueError, TypeError):
    """A configuration value (env kwarg, task, policy, metric ...) is unknown or out of range.

    Subclasses both ``ValueError`` and ``TypeError`` so that code expecting either (Python raises
    ``TypeError`` for unexpected keyword arguments) catches it.
    """
