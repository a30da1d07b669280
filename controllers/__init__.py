"""The common controller interface and every built-in controller. Imports perception only."""

from controllers.base import Controller, ControllerContext, Limits, Measurement, VelocityCommand

__all__ = ["Controller", "ControllerContext", "Limits", "Measurement", "VelocityCommand"]
