"""The two searches of the falsifier over [0, 1]^k, each minimising one robustness value with a
fixed budget of evaluations: CMA-ES (`cma`, bounded, ask/tell by generation, restarts with a
doubled population when it converges before the budget is spent) and uniform random search.

Both are driven from outside: `ask()` gives the points to evaluate next (fewer than asked only
at the end of the budget), `tell(points, values)` returns them in the same order. Every random
number comes from the search's own generator, so a search gives the same points and the same
best value from the same seed whatever else runs in the process and in whatever order the
evaluations come back.
"""

from __future__ import annotations

import zlib

import numpy as np

#: Initial step size of CMA-ES in the unit box.
SIGMA0 = 0.3
#: Points per batch of the random search (the budget is asked for in batches like these).
RANDOM_BATCH = 16


def stable_seed(seed: int, *names) -> int:
    """A seed for one search from the run's seed and its names (robot, family, dt, method),
    the same in every process (unlike `hash`)."""
    text = "/".join(str(n) for n in (seed, *names))
    return zlib.crc32(text.encode()) & 0x7FFFFFFF


class _Search:
    """What both searches keep: their generator, the dimension and budget, how many points
    were asked for and every value told, in evaluation order."""

    def __init__(self, dim: int, budget: int, seed: int):
        self.rng = np.random.default_rng(seed)
        self.dim, self.budget = dim, budget
        self.asked = 0
        self.values: list[float] = []

    @property
    def done(self) -> bool:
        """Whether every evaluation of the budget has been asked for."""
        return self.asked >= self.budget


class RandomSearch(_Search):
    """Uniform random points of [0, 1]^k, `budget` of them."""

    def ask(self) -> list[np.ndarray]:
        """The next batch of points (empty once the budget is asked for)."""
        n = min(RANDOM_BATCH, self.budget - self.asked)
        self.asked += n
        return list(self.rng.uniform(size=(n, self.dim)))

    def tell(self, points, values) -> None:
        """Record the values of the points of one batch, in their order."""
        self.values += [float(v) for v in values]


class CmaSearch(_Search):
    """CMA-ES in [0, 1]^k (cma's bound transformation), with IPOP restarts."""

    def __init__(self, dim: int, budget: int, seed: int):
        super().__init__(dim, budget, seed)
        self.restarts = 0
        self.popsize = 4 + int(3 * np.log(dim))
        self.es = self._start()

    def _start(self):
        import cma

        options = {
            "bounds": [0.0, 1.0],
            "popsize": self.popsize,
            "randn": lambda *shape: self.rng.standard_normal(shape),
            "seed": np.nan,
            "verbose": -9,
            "verb_log": 0,
            "verb_disp": 0,
            "tolflatfitness": 3,
        }
        x0 = self.rng.uniform(0.2, 0.8, self.dim)
        return cma.CMAEvolutionStrategy(x0, SIGMA0, options)

    def ask(self) -> list[np.ndarray]:
        """The next generation, cut to what is left of the budget."""
        if self.es.stop():
            self.restarts += 1
            self.popsize *= 2
            self.es = self._start()
        n = min(self.popsize, self.budget - self.asked)
        points = self.es.ask() if n > 0 else []
        self.asked += n
        self._pending = points
        return [np.clip(p, 0.0, 1.0) for p in points[:n]]

    def tell(self, points, values) -> None:
        """Record a generation's values; a whole generation updates the strategy."""
        self.values += [float(v) for v in values]
        if len(values) == len(self._pending):
            self.es.tell(self._pending, [float(v) for v in values])


SEARCHES = {"cma": CmaSearch, "random": RandomSearch}


def best_so_far(values) -> np.ndarray:
    """The running minimum of the values in evaluation order."""
    return np.minimum.accumulate(np.asarray(values, float)) if len(values) else np.zeros(0)
