"""Berenson: a museum-visitor robot built on the PerAc sensory-motor architecture.

The package follows the robot's architecture: ``vision`` (front end), ``neural`` (neural
groups), ``brain`` (what, where, appreciation), ``motor`` (neural field, behaviours),
``body`` (head, servo driver, robot interface), ``world`` (simulated museum), and
``experiments`` (the papers' evaluations).
"""

from berenson.errors import BerensonError

__version__ = "0.1.0"
__all__ = ["BerensonError", "__version__"]
