"""The common controller interface and every built-in controller. Imports perception only.

``controllers.make("pid", k_psi=1.2)`` builds a controller by name (see ``registry``).
"""

from controllers.base import Controller, ControllerContext, Limits, Measurement, VelocityCommand
from controllers.registry import UnknownControllerError, available, make, resolve

__all__ = [
    "Controller",
    "ControllerContext",
    "Limits",
    "Measurement",
    "UnknownControllerError",
    "VelocityCommand",
    "available",
    "make",
    "resolve",
]
