"""Figures as files (PNG, PDF), never windows: the non-interactive Agg backend is chosen here, once.

Modules that draw import ``pyplot`` from this package (``from studies.figures import pyplot as
plt``), or import pyplot after it, so the choice is made before pyplot loads.
"""

import matplotlib

matplotlib.use("Agg")

from matplotlib import pyplot

__all__ = ["pyplot"]
