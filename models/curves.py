"""Tabulated load curves: piecewise-linear, monotonic, with linear extrapolation.

A curve maps a deflection (m or rad) to a load (N or N·m). Tables start at the origin and rise; beyond the last
point the last slope continues, and below zero the first slope does (a spring that is also pulled). Evaluation is
vectorised over numpy arrays; the step loop evaluates them through models/laws.Bank, which also integrates their
stored energy for the energy guard.
"""
from __future__ import annotations

import functools
import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np


@dataclass(frozen=True)
class Curve:
    x: np.ndarray  # deflection, strictly increasing, x[0] == 0
    y: np.ndarray  # load, non-decreasing, y[0] == 0

    @classmethod
    def from_points(cls, x, y) -> "Curve":
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        return cls(x, y)

    @classmethod
    def linear(cls, k: float, x_max: float = 1.0) -> "Curve":
        return cls(np.array([0.0, x_max]), np.array([0.0, k * x_max]))

    @property
    def k0(self) -> float:
        return float((self.y[1] - self.y[0]) / (self.x[1] - self.x[0]))

    @property
    def k_end(self) -> float:
        return float((self.y[-1] - self.y[-2]) / (self.x[-1] - self.x[-2]))

    def __call__(self, d):
        d = np.asarray(d, dtype=float)
        f = np.interp(d, self.x, self.y)
        f = np.where(d > self.x[-1], self.y[-1] + self.k_end * (d - self.x[-1]), f)
        return np.where(d < 0.0, self.k0 * d, f)

    def inverse(self, f):
        """Deflection at load f (for f >= 0), on the rising table with linear extension."""
        f = np.asarray(f, dtype=float)
        d = np.interp(f, self.y, self.x)
        k = self.k_end
        return np.where(f > self.y[-1], self.x[-1] + (f - self.y[-1]) / k, d)


def engaged_after(first: Curve, second: Curve, gap: float) -> Curve:
    """Two parts in parallel, the second engaging once the deflection passes `gap`: f(x) = first(x) +
    second(x - gap) for x > gap. A seatback part: its foam, then its frame once the foam is pressed `gap` deep."""
    x = np.unique(np.concatenate([first.x, gap + second.x]))
    x = np.append(x, x[-1] + 1.0)
    y = first(x) + np.where(x > gap, second(np.maximum(x - gap, 0.0)), 0.0)
    return Curve(x, y)


def series(*curves: Curve, f_max: float | None = None, n: int = 200) -> Curve:
    """Two or more springs in series: deflections add at equal load.

    Tabulated on a load grid up to f_max (default: the largest table load), then extended linearly by the
    series combination of the end slopes.
    """
    if f_max is None:
        f_max = max(float(c.y[-1]) for c in curves)
    f = np.linspace(0.0, f_max, n)
    d = sum(c.inverse(f) for c in curves)
    # end slope: compliances add
    k_end = 1.0 / sum(1.0 / c.k_end for c in curves)
    d = np.append(d, d[-1] + 1.0)
    f = np.append(f, f[-1] + k_end * 1.0)
    keep = np.concatenate([[True], np.diff(d) > 1e-12])
    return Curve(d[keep], f[keep])


_SHARES: dict = {}  # winkler_share's laws solved in this process, by their inputs' values (the newest 64)


def winkler_share(total: Curve, gaps, step: float = 1e-3, x_end: float | None = None,
                  smooth: float = 0.2) -> Curve:
    """`_winkler_share`, solved once a process for each distinct input (the cells of a sweep share their
    headrest and head): its arrays read-only, so that no scene changes another's."""
    key = (np.asarray(total.x, float).tobytes(), np.asarray(total.y, float).tobytes(),
           tuple(float(g) for g in gaps), float(step), None if x_end is None else float(x_end), float(smooth))
    law = _SHARES.get(key)
    if law is None:
        law = _winkler_share(total, gaps, step, x_end, smooth)
        for a in (law.x, law.y):
            a.setflags(write=False)
        while len(_SHARES) >= 64:
            _SHARES.pop(next(iter(_SHARES)), None)
        _SHARES[key] = law
    return law


def _winkler_share(total: Curve, gaps, step: float = 1e-3, x_end: float | None = None,
                   smooth: float = 0.2) -> Curve:
    """The law of one of several equal contact points of a rigid body pressed into a foam layer (a Winkler
    foundation), such that pressing the body straight in gives `total`.

    `gaps`: each point's distance from the surface when the first point (gap 0) touches. At a penetration d
    the body's load is sum_i p(d - gap_i) over the points in contact. p is piecewise linear on a grid of `step`
    up to `x_end` (default: the table's last deflection plus the largest gap), rising: its increments are solved
    for by bounded least squares (scipy lsq_linear, increments >= 0) on the total load at every grid node, with
    a small penalty `smooth` on the change of increment from node to node (the grid's rows would otherwise let
    p oscillate where many points engage at once); beyond the grid p goes on with its last slope."""
    g = np.sort(np.asarray(gaps, float) - float(np.min(gaps)))
    x_end = float(total.x[-1] + g[-1]) if x_end is None else float(x_end)
    n = int(math.ceil(x_end / step))
    d = np.arange(n + 1) * step
    # value of p at x (linear between nodes) = sum_j w_j(x) p_j, p_j = sum_{k <= j} inc_k
    A = np.zeros((n, n))
    for i in range(1, n + 1):
        for xi in d[i] - g:
            if xi <= 0.0:
                continue
            j = min(int(xi / step), n - 1)
            al = (xi - d[j]) / step
            w = np.zeros(n + 1)
            w[j] += 1.0 - al
            w[j + 1] += al
            A[i - 1] += np.cumsum(w[::-1])[::-1][1:]  # p_j = sum_{k=1..j} inc_k: weight of inc_k
    target = total(d[1:])
    scale = max(float(target.max()), 1.0)
    D = smooth * (np.eye(n, k=1) - np.eye(n))[:-1]  # increments change slowly
    inc = _kept_solver()(np.vstack([A / scale, D / scale]), np.concatenate([target / scale, np.zeros(n - 1)]))
    p = np.concatenate([[0.0], np.cumsum(np.maximum(inc, 1e-9))])
    return Curve(d, p)


def _rising_increments(M: np.ndarray, b: np.ndarray) -> np.ndarray:
    """min |M x - b| for x >= 0 (scipy's lsq_linear)."""
    from scipy.optimize import lsq_linear

    return lsq_linear(M, b, bounds=(0.0, np.inf)).x


LAW_CACHE = Path(__file__).resolve().parent / "__pycache__" / "laws"


@functools.lru_cache(maxsize=1)
def _kept_solver():
    """`_rising_increments` with its results kept on disk (joblib.Memory), wrapped once a process: beside the numba
    kernels' cache, so that a process does not import scipy.optimize (about 1 s here) to solve a law that an
    earlier process has solved for the same inputs; joblib keys each entry by the arrays and by the solver
    function's code and writes it atomically. Without a writable place every law is solved."""
    try:
        LAW_CACHE.mkdir(parents=True, exist_ok=True)
    except OSError:
        return _rising_increments
    if not os.access(LAW_CACHE, os.W_OK):
        return _rising_increments
    import joblib

    return joblib.Memory(LAW_CACHE, verbose=0).cache(_rising_increments)
