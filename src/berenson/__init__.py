"""Berenson: a museum-visitor robot built on the PerAc sensory-motor architecture.

The package follows the robot's architecture: ``vision`` (front end), ``neural`` (neural
groups), ``brain`` (what, where, appreciation), ``motor`` (neural field, behaviours),
``body`` (head, servo driver, robot interface), ``world`` (simulated museum), and
``experiments`` (the papers' evaluations).
"""

import logging

from berenson.errors import BerensonError

# A library stays quiet: its log records go nowhere unless the program configures logging
# (the ``berenson`` command line shows warnings and errors on standard error).
logging.getLogger("berenson").addHandler(logging.NullHandler())

__version__ = "0.1.0"
__all__ = ["BerensonError", "__version__"]
