"""The config kit's float rule, kept in the lowest layer so that perception's configs follow it too.

Every config dataclass calls ``check_floats`` first in its ``__post_init__``: a NaN or an infinity in
a field is refused however the config was built (``from_dict``, a direct call, ``dataclasses.replace``),
before the class's own range checks, which a NaN would slip past (every comparison with it is false).
``controllers.typed_config.check_floats`` raises its ``ConfigError``; perception's configs raise
``ValueError``, as their other checks do.
"""

from __future__ import annotations

import dataclasses
import math
import numbers
from typing import Any


def invalid_float(where: str, number: float) -> str:
    """The message refusing ``number`` at ``where``."""
    return f"{where}={number!r} is invalid: allowed a finite number"


def first_non_finite(value: Any, where: str) -> tuple[str, float] | None:
    """(where, number) of the first NaN or infinity in a number or a (nested) list or tuple of them."""
    if isinstance(value, numbers.Real) and not isinstance(value, numbers.Integral):
        number = float(value)
        return None if math.isfinite(number) else (where, number)
    if isinstance(value, tuple | list):
        for i, item in enumerate(value):
            found = first_non_finite(item, f"{where}[{i}]")
            if found is not None:
                return found
    return None


def check_floats(config: Any, error: type[ValueError] = ValueError) -> None:
    """Raise ``error`` naming ``Class.field`` at a NaN or an infinity in any field of dataclass
    ``config``; a nested config checked itself when it was built."""
    for f in dataclasses.fields(config):
        found = first_non_finite(getattr(config, f.name), f"{type(config).__name__}.{f.name}")
        if found is not None:
            raise error(invalid_float(*found))
