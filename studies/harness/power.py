"""How many paired episodes a kept-to-end difference needs: the power of the exact McNemar test.

Simulated, not from an approximation: each simulated study draws, for n paired episodes, how many
only one controller kept (a multinomial with the given discordance), runs the same exact test the
studies run (a two-sided binomial test at 1/2 on the discordant pairs, its p-value from
``scipy.stats.binom``), and the power is the fraction of studies that reject. A difference is
``b_only - a_only`` as a fraction of the episodes; ``discordant`` is the fraction of episodes that
only one of the two kept, which a larger difference needs at least as much of.
"""

from __future__ import annotations

import numpy as np
from scipy import stats

SIMULATIONS = 4000


def mcnemar_power(episodes: int, difference: float, discordant: float, alpha: float = 0.05, seed: int = 0) -> float:
    """Probability that the exact McNemar test rejects at ``alpha`` on ``episodes`` paired episodes."""
    if not 0 < difference <= discordant <= 1:
        raise ValueError(f"need 0 < difference <= discordant <= 1, got difference={difference}, "
                         f"discordant={discordant}")
    b_only, a_only = (discordant + difference) / 2, (discordant - difference) / 2
    rng = np.random.default_rng(seed)
    draws = rng.multinomial(episodes, [b_only, a_only, 1 - discordant], size=SIMULATIONS)
    m = draws[:, 0] + draws[:, 1]
    k = np.minimum(draws[:, 0], draws[:, 1])
    p = np.where(m > 0, np.minimum(1.0, 2 * stats.binom.cdf(k, np.maximum(m, 1), 0.5)), 1.0)
    return float(np.mean(p < alpha))


def episodes_needed(difference: float, discordant: float, alpha: float = 0.05, power: float = 0.8,
                    seed: int = 0, limit: int = 5000) -> int:
    """The fewest paired episodes (searched in steps of 5) whose simulated power reaches ``power``."""
    for n in range(5, limit + 1, 5):
        if mcnemar_power(n, difference, discordant, alpha, seed) >= power:
            return n
    raise ValueError(f"more than {limit} episodes: difference {difference} at discordance {discordant}")


def smallest_detectable(episodes: int, discordant: float, alpha: float = 0.05, power: float = 0.8,
                        seed: int = 0) -> float:
    """The smallest difference (in steps of 0.01) ``episodes`` paired episodes detect with ``power``."""
    for d in np.arange(0.01, discordant + 1e-9, 0.01):
        if mcnemar_power(episodes, float(d), discordant, alpha, seed) >= power:
            return float(round(d, 2))
    return float("nan")
