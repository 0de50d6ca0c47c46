"""Global sensitivity analysis, response surfaces and the surface optimum, for any evaluator of parameter points.

The stage pipeline/sensitivity.py runs sled runs through this module; a test runs a function with known
indices (SALib's Ishigami) through the same code: the sampling, the indices with their bootstrap confidence
intervals, the surface and its cross-validated error, the design maps and the optimum do not know what
evaluates a point. An evaluator is any object with `evaluate(values) -> (DataFrame of outputs, one row per
point (NaN where a point failed), list of failures)`.

- The parameters are a box (pipeline/study/space.py `Space`: names, bounds, units); the samples are drawn in it and rounded to six
  significant digits (`round6`), the values a run's overrides carry, so that a rerun composes identical configs
  and is served by the result cache.
- sample(): SALib's Morris trajectories (`morris`, N trajectories of d + 1 points on a `levels` grid) or Saltelli's
  extension of a scrambled Sobol sequence (`sobol`, N (2d + 2) points with second order, N (d + 2) without).
  Both are deterministic for a seed and nest: the samples of N are the first rows of the samples of a larger N
  with the same seed (tested), so a larger N reuses every run it already has.
- indices(): Morris mu, mu* and sigma with mu*'s bootstrap confidence interval, or Sobol S1, ST and S2 with
  theirs, for every output (SALib's analyzers; `conf` is the half-width of the interval at `confidence`).
- Surface: a Gaussian process (scikit-learn; anisotropic RBF plus a noise term, inputs in the unit box, outputs
  normalised) or a polynomial (least squares) per output, with its k-fold cross-validated error: RMSE, Q2 (1 -
  PRESS / total sum of squares) and err95 (the 95th percentile of the absolute cross-validated residuals, the
  error the optimum's check is judged by).
- Limits: the rating limits of conf/ratings (models.ratings.load_limits) as margins m = (limit - sign * value) /
  scale >= 0 per criterion; a capping group is met when any one of its members is under its limit (the
  rating caps only when all are over).
- optimum(): the point of the box that minimises an output (or maximises the rating's points) on the surface
  subject to the limits: the best of a scrambled Sobol set of candidates, then SLSQP from the best few.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd

from pipeline.study.space import Space

METHODS = ("morris", "sobol")


def round6(v) -> np.ndarray:
    """Values as their overrides write them (f"{v:.6g}"), so that the analysis uses what was run."""
    return np.vectorize(lambda x: float(f"{float(x):.6g}"))(np.asarray(v, float))


# ----------------------------------------------------------------------------- sampling
def sample(space: Space, method: str, n: int, seed: int, levels: int = 4, second_order: bool = True) -> np.ndarray:
    """The sample points (rows) in the parameters' values, rounded as the runs' overrides write them."""
    import warnings

    if method == "morris":
        from SALib.sample import morris

        x = morris.sample(space.problem(), int(n), num_levels=int(levels), seed=int(seed))
    elif method == "sobol":
        from SALib.sample import sobol

        with warnings.catch_warnings():  # a base sample not a power of 2 is allowed (balance is lost): said
            warnings.simplefilter("ignore")  # by the stage's precheck as one warning line
            x = sobol.sample(space.problem(), int(n), calc_second_order=bool(second_order), scramble=True,
                             seed=int(seed))
    else:
        raise ValueError(f"method {method!r}: accepted {', '.join(METHODS)}")
    return round6(x)


def n_points(method: str, n: int, d: int, second_order: bool = True) -> int:
    """How many points (runs) a sample has."""
    if method == "morris":
        return int(n) * (d + 1)
    return int(n) * (2 * d + 2 if second_order else d + 2)


# ----------------------------------------------------------------------------- indices
def indices(space: Space, method: str, x: np.ndarray, y: pd.DataFrame, *, levels=4, second_order=True,
            resamples=1000, confidence=0.95, seed=0) -> tuple[pd.DataFrame, dict]:
    """Long table (output, parameter, index, value, conf) of every output's indices, and the outputs whose
    indices could not be computed, with why (a failed point, or an output that does not vary)."""
    import warnings

    rows, skipped = [], {}
    prob = space.problem()
    for out in y.columns:
        v = y[out].to_numpy(float)
        if not np.isfinite(v).all():
            skipped[out] = f"{int((~np.isfinite(v)).sum())} points without a value"
            continue
        if np.ptp(v) <= 1e-12 * max(1.0, float(np.abs(v).max())):
            skipped[out] = f"does not vary over the samples (all {v[0]:.4g})"
            continue
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            if method == "morris":
                from SALib.analyze import morris

                r = morris.analyze(prob, x, v, num_resamples=int(resamples), conf_level=float(confidence),
                                   num_levels=int(levels), seed=int(seed))
                for i, p in enumerate(space.names):
                    rows += [(out, p, "mu", float(r["mu"][i]), math.nan),
                             (out, p, "mu_star", float(r["mu_star"][i]), float(r["mu_star_conf"][i])),
                             (out, p, "sigma", float(r["sigma"][i]), math.nan)]
            else:
                from SALib.analyze import sobol

                r = sobol.analyze(prob, v, calc_second_order=bool(second_order), num_resamples=int(resamples),
                                  conf_level=float(confidence), seed=int(seed))
                for i, p in enumerate(space.names):
                    rows += [(out, p, "S1", float(r["S1"][i]), float(r["S1_conf"][i])),
                             (out, p, "ST", float(r["ST"][i]), float(r["ST_conf"][i]))]
                if second_order:
                    for i in range(space.d):
                        for j in range(i + 1, space.d):
                            rows.append((out, f"{space.names[i]}:{space.names[j]}", "S2", float(r["S2"][i, j]),
                                         float(r["S2_conf"][i, j])))
    return pd.DataFrame(rows, columns=["output", "parameter", "index", "value", "conf"]), skipped


def ranking_index(method: str) -> str:
    """The index parameters are ranked by: Morris mu*, Sobol ST."""
    return "mu_star" if method == "morris" else "ST"


def rankings(idx: pd.DataFrame, method: str, names) -> pd.DataFrame:
    """output, rank (1 = most influential), parameter, value, conf of the ranking index."""
    key = ranking_index(method)
    rows = []
    for out, g in idx[idx["index"] == key].groupby("output", sort=False):
        g = g[g["parameter"].isin(names)].sort_values("value", ascending=False)
        rows += [{"output": out, "rank": k + 1, "parameter": r.parameter, key: r.value, f"{key}_conf": r.conf}
                 for k, r in enumerate(g.itertuples())]
    return pd.DataFrame(rows)


# ----------------------------------------------------------------------------- response surface
class Surface:
    """One fitted model per output on the unit box; `predict(unit) -> DataFrame`, `cv` its error table."""

    def __init__(self, kind: str = "gp", degree: int = 2, folds: int = 5, max_samples: int = 300, seed: int = 0,
                 n_jobs: int = 2):
        self.kind, self.degree, self.folds, self.max_samples, self.seed = kind, int(degree), int(folds), \
            int(max_samples), int(seed)
        self.n_jobs = int(n_jobs)
        self.nonneg: set = set()
        self.models: dict = {}
        self.cv = pd.DataFrame()
        self.cv_points: dict = {}

    def _model(self, d: int):
        if self.kind == "gp":
            from sklearn.gaussian_process import GaussianProcessRegressor
            from sklearn.gaussian_process.kernels import RBF, ConstantKernel, WhiteKernel

            kernel = ConstantKernel(1.0, (1e-2, 1e4)) * RBF(np.full(d, 0.5), (0.1, 1e3)) + \
                WhiteKernel(1e-3, (1e-8, 1e0))
            return GaussianProcessRegressor(kernel, normalize_y=True, n_restarts_optimizer=0,
                                            random_state=self.seed)
        from sklearn.linear_model import LinearRegression
        from sklearn.pipeline import make_pipeline
        from sklearn.preprocessing import PolynomialFeatures

        return make_pipeline(PolynomialFeatures(self.degree), LinearRegression())

    def fit(self, unit: np.ndarray, y: pd.DataFrame) -> "Surface":
        from joblib import Parallel, delayed

        rng = np.random.default_rng(self.seed)
        jobs = []
        for out in y.columns:
            v = y[out].to_numpy(float)
            ok = np.isfinite(v)
            u, v = unit[ok], v[ok]
            # repeated points (Morris trajectories share their corners): one row each, the mean value
            df = pd.DataFrame(u).assign(_y=v).groupby(list(range(unit.shape[1])), as_index=False)["_y"].mean()
            u, v = df[list(range(unit.shape[1]))].to_numpy(float), df["_y"].to_numpy(float)
            if len(v) > self.max_samples:
                keep = np.sort(rng.choice(len(v), self.max_samples, replace=False))
                u, v = u[keep], v[keep]
            jobs.append((out, u, v))
        n_jobs = self.n_jobs if sum(len(v) for _, _, v in jobs) > 200 else 1
        done = Parallel(n_jobs=n_jobs)(delayed(self._fit_one)(u, v) for _, u, v in jobs)
        rows = []
        for (out, _, v), (model, row, pts) in zip(jobs, done):
            self.models[out] = model
            if pts is not None:
                if float(np.min(v)) >= 0.0:  # a magnitude (every sample >= 0): predicted >= 0 too, and the
                    self.nonneg.add(out)  # cross-validated error is that of the clipped predictor
                    pts = (pts[0], np.maximum(pts[1], 0.0))
                    row = _cv_row(*pts)
                self.cv_points[out] = pts
            rows.append({"output": out, **row})
        self.cv = pd.DataFrame(rows)
        return self

    def _fit_one(self, u: np.ndarray, v: np.ndarray):
        """(fitted model, its cross-validation row, (values, cross-validated predictions)) of one output. A
        Gaussian process is fitted on all points first; each fold then refits its hyperparameters from the
        full fit's (no restarts), so that the folds do not see the held-out points but start near the optimum."""
        import warnings

        from sklearn.base import clone
        from sklearn.exceptions import ConvergenceWarning
        from sklearn.model_selection import KFold

        if len(v) < max(4, self.folds) or np.ptp(v) <= 1e-12 * max(1.0, float(np.abs(v).max())):
            c = float(np.mean(v)) if len(v) else math.nan
            return _Constant(c), {"points": len(v), "rmse": 0.0 if len(v) else math.nan, "q2": math.nan,
                                  "err95": 0.0 if len(v) else math.nan, "std": float(np.std(v)) if len(v)
                                  else math.nan, "mean": c}, None
        model = self._model(u.shape[1])
        pred = np.empty_like(v)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ConvergenceWarning)
            warnings.simplefilter("ignore", UserWarning)
            model.fit(u, v)
            for train, test in KFold(min(self.folds, len(v)), shuffle=True, random_state=self.seed).split(u):
                fold = clone(model)
                if self.kind == "gp":
                    fold.set_params(kernel=model.kernel_, n_restarts_optimizer=0)
                fold.fit(u[train], v[train])
                pred[test] = fold.predict(u[test])
        return model, _cv_row(v, pred), (v, pred)

    def predict(self, unit: np.ndarray, outputs=None) -> pd.DataFrame:
        unit = np.atleast_2d(np.asarray(unit, float))
        out = {}
        for o in (outputs or self.models):
            p = np.asarray(self.models[o].predict(unit), float).ravel()
            out[o] = np.maximum(p, 0.0) if o in self.nonneg else p
        return pd.DataFrame(out)

    def derived_cv(self, keys: list, fn):
        """(values, cross-validated predictions, error row) of a function of several outputs (the rating's points
        of the criteria surfaces): fn(DataFrame of keys) on the folds' predictions against fn on the simulated
        values; None unless the keys were cross-validated on the same points (no output missing where another
        is present)."""
        if not keys or any(k not in self.cv_points for k in keys) or \
                len({len(self.cv_points[k][0]) for k in keys}) != 1:
            return None
        truth = fn(pd.DataFrame({k: self.cv_points[k][0] for k in keys}))
        pred = fn(pd.DataFrame({k: self.cv_points[k][1] for k in keys}))
        return truth, pred, _cv_row(truth, pred)

    def derived(self, name: str, keys: list, fn) -> None:
        """derived_cv's error of a function of several outputs, kept as the error of output `name`."""
        cv = self.derived_cv(keys, fn)
        if cv is None:
            return
        self.cv_points[name] = cv[:2]
        row = {"output": name, **cv[2]}
        self.cv = pd.concat([self.cv[self.cv["output"] != name], pd.DataFrame([row])], ignore_index=True)

    def error(self, out: str) -> float:
        return float(self.cv.set_index("output").loc[out, "err95"])


def _cv_row(v: np.ndarray, pred: np.ndarray) -> dict:
    """The cross-validated error of predictions `pred` of values `v`: RMSE, Q2, err95 (95th percentile of the
    absolute errors)."""
    res = pred - v
    sst = float(np.sum((v - v.mean()) ** 2))
    return {"points": len(v), "rmse": float(np.sqrt(np.mean(res ** 2))),
            "q2": float(1.0 - np.sum(res ** 2) / sst) if sst > 0 else math.nan,
            "err95": float(np.quantile(np.abs(res), 0.95)), "std": float(np.std(v)), "mean": float(np.mean(v))}


class _Constant:
    def __init__(self, value: float):
        self.value = value

    def predict(self, u):
        return np.full(len(np.atleast_2d(u)), self.value)


# ----------------------------------------------------------------------------- rating limits
@dataclass
class Limit:
    name: str  # the rating's criterion name (conf/ratings)
    key: str  # the output it reads
    sign: int
    factor: float  # output unit -> the limit's unit
    limit: float  # in the limit's unit
    kind: str  # capping, lpl or hpl
    unit: str


def limits(rating: dict, kind: str = "capping", names=None) -> tuple[list[Limit], list[list[str]]]:
    """The limits of a rating (models.ratings.load_limits) that the design region must meet: `kind` capping (every
    criterion's capping limit), lpl or hpl (the sliding scale's, where a criterion has one; its capping limit
    otherwise); `names` the rating's criteria to use (None: all)."""
    from models.criteria import UNITS
    from models.ratings import unit_factor

    out = []
    for name, c in rating["criteria"].items():
        if names is not None and name not in names:
            continue
        lim = c.get(kind) if kind in ("lpl", "hpl") and c.get(kind) is not None else c["capping"]
        used = kind if kind in ("lpl", "hpl") and c.get(kind) is not None else "capping"
        if lim is None:
            continue
        f = unit_factor(UNITS[c["key"]], c["unit"]) if c["key"] in UNITS else 1.0
        out.append(Limit(name, c["key"], int(c["sign"]), float(f), float(lim), used, c["unit"]))
    present = {lm.name for lm in out}
    groups = [g for g in rating.get("capping_groups", []) if all(n in present for n in g) and kind == "capping"]
    return out, groups


def margins(values: pd.DataFrame, lims: list[Limit]) -> pd.DataFrame:
    """(limit - sign * value) / |limit| per criterion: >= 0 where the criterion meets its limit."""
    return pd.DataFrame({lm.name: (lm.limit - lm.sign * values[lm.key].to_numpy(float) * lm.factor)
                         / max(abs(lm.limit), 1e-12) for lm in lims}, index=range(len(values)))


def feasible(m: pd.DataFrame, groups) -> np.ndarray:
    """Every limit met; a capping group is met when any of its members is (the rating caps when all are over)."""
    ok = m.to_numpy() >= 0
    if not len(m.columns):
        return np.ones(len(m), bool)
    cols = list(m.columns)
    grouped = {n for g in groups for n in g}
    res = np.all(ok[:, [cols.index(n) for n in cols if n not in grouped]], axis=1) if len(cols) > len(grouped) \
        else np.ones(len(m), bool)
    for g in groups:
        res &= np.any(ok[:, [cols.index(n) for n in g]], axis=1)
    return res


def violation(m: pd.DataFrame, groups) -> np.ndarray:
    """How far a point is from meeting every limit (0: it meets them), in relative units."""
    neg = np.maximum(-m.to_numpy(), 0.0)
    cols = list(m.columns)
    grouped = {n for g in groups for n in g}
    total = neg[:, [cols.index(n) for n in cols if n not in grouped]].sum(axis=1) if len(cols) > len(grouped) \
        else np.zeros(len(m))
    for g in groups:
        total += neg[:, [cols.index(n) for n in g]].min(axis=1)
    return total


def rating_points(values: pd.DataFrame, rating: dict) -> np.ndarray:
    """The rating's points (models.ratings.rate, before capping) of each row of criterion values."""
    from models.ratings import rate

    keys = {c["key"] for c in rating["criteria"].values()}
    pts = []
    for _, r in values.iterrows():
        crit = {k: (float(r[k]) if k in r and np.isfinite(r[k]) else None) for k in keys}
        pts.append(rate(crit, rating)["points"])
    return np.array(pts, float)


def indicator_sum(values: pd.DataFrame, means: dict) -> np.ndarray:
    """The study's indicators as one number to minimise: the sum over `means`' outputs of each output over its
    mean (each indicator counts by its size relative to its mean, so that no unit weighs more than another)."""
    return sum(values[k].to_numpy(float) / float(m) for k, m in means.items())


def breakdown(values: dict, rating: dict) -> list[dict]:
    """The rating of one run by criterion (models.ratings.rate): each criterion's value in its limit's unit, its
    sliding-scale limits, its points, whether its capping applies (capped: the rating's total is 0) and its margin
    to the capping limit ((capping - value) / capping, < 0: over)."""
    from models.ratings import rate

    keys = {c["key"] for c in rating["criteria"].values()}
    crit = {k: (float(values[k]) if k in values and np.isfinite(values[k]) else None) for k in keys}
    rows = []
    for name, r in rate(crit, rating)["criteria"].items():
        cap = r["capping"]
        rows.append({"criterion": name, "key": r["key"], "value": r["value"], "unit": r["unit"], "hpl": r["hpl"],
                     "lpl": r["lpl"], "capping": cap, "points": r["points"], "max_points": r["max_points"],
                     "capped": bool(r["capped"]),
                     "capping_margin": (cap - r["value"]) / abs(cap) if cap and r["value"] is not None
                     else math.nan})
    return rows


def points_fast(values: pd.DataFrame, rating: dict) -> np.ndarray:
    """rating_points, vectorised over rows (the sliding scale of the scored criteria)."""
    from models.criteria import UNITS
    from models.ratings import unit_factor

    total = np.zeros(len(values))
    for c in rating["criteria"].values():
        if c["hpl"] is None:
            continue
        f = unit_factor(UNITS[c["key"]], c["unit"]) if c["key"] in UNITS else 1.0
        v = c["sign"] * values[c["key"]].to_numpy(float) * f
        total += c["max_points"] * np.clip((c["lpl"] - v) / (c["lpl"] - c["hpl"]), 0.0, 1.0)
    return total


# ----------------------------------------------------------------------------- optimum
def _slsqp_problem(at, columns, groups, spread: float, region: bool):
    """SLSQP's (objective, constraints) on `at(z) -> (objective values, margins)`: with candidates in the region
    meeting the limits (`region`), the objective over its spread across the candidates, subject to each ungrouped
    limit's margin and each capping group's largest margin >= 0; else the limits' violation, unconstrained."""
    if not region:
        return (lambda zz: float(violation(at(zz)[1], groups)[0])), []
    grouped = {n for g in groups for n in g}
    cons = [{"type": "ineq", "fun": lambda zz, c=c: float(at(zz)[1][c].iloc[0])} for c in columns if c not in grouped]
    cons += [{"type": "ineq", "fun": lambda zz, g=g: float(at(zz)[1][g].max(axis=1).iloc[0])} for g in groups]
    return (lambda zz: float(at(zz)[0][0]) / spread), cons


def optimum(surface: Surface, d: int, objective: str, lims: list[Limit], groups, rating: dict | None = None,
            candidates: int = 4096, starts: int = 5, seed: int = 0, fixed: dict | None = None,
            derived: dict | None = None) -> dict:
    """The point of the unit box minimising `objective` (an output, "rating": minus the rating's points, or a
    name of `derived`: {name: (keys, fn(DataFrame of the keys' predictions) -> values to minimise)}) on the
    surface, subject to the limits; where no candidate meets them, the point of least violation. `fixed`:
    {parameter index: unit value} held. Returns {unit, predicted (outputs), objective, feasible, violation}."""
    from scipy.optimize import minimize
    from scipy.stats import qmc

    fixed = fixed or {}
    derived = dict(derived or {})
    if objective == "rating":
        derived["rating"] = ([c["key"] for c in rating["criteria"].values() if c["hpl"] is not None],
                             lambda p: -points_fast(p, rating))
    free = [i for i in range(d) if i not in fixed]
    need = sorted({lm.key for lm in lims} | (set(derived[objective][0]) if objective in derived else {objective}))

    def score(pred):
        return derived[objective][1](pred) if objective in derived else pred[objective].to_numpy(float)

    def full(z):
        z = np.atleast_2d(z)
        u = np.empty((len(z), d))
        u[:, free] = z
        for i, v in fixed.items():
            u[:, i] = v
        return u

    def evaluate(z):
        pred = surface.predict(full(z), need)
        f = score(pred)
        m = margins(pred, lims)
        return f, m

    seen: dict = {}

    def at(zz):
        """evaluate at one point, once: SLSQP asks the objective and every constraint (and their finite
        differences) at the same points, and each ask would predict every surface again."""
        key = np.asarray(zz, float).tobytes()
        if key not in seen:
            seen[key] = evaluate(zz)
        return seen[key]

    z = qmc.Sobol(len(free), scramble=True, seed=seed).random(candidates) if free else np.zeros((1, 0))
    f, m = evaluate(z)
    ok = feasible(m, groups)
    viol = violation(m, groups)
    if ok.any():
        order = np.argsort(np.where(ok, f, np.inf))[: min(starts, int(ok.sum()))]
    else:
        order = np.argsort(viol)[:starts]
    fun, cons = _slsqp_problem(at, m.columns, groups, max(float(np.ptp(f)), 1e-9), bool(ok.any()))
    best = None
    for k in order:
        x0 = z[k]
        if free:
            r = minimize(fun, x0, method="SLSQP", bounds=[(0.0, 1.0)] * len(free), constraints=cons,
                         options={"maxiter": 200, "ftol": 1e-9})
            zz = np.clip(r.x, 0.0, 1.0)
        else:
            zz = x0
        fz, mz = evaluate(zz)
        okz, vz = bool(feasible(mz, groups)[0]), float(violation(mz, groups)[0])
        if ok.any() and not okz:  # SLSQP left the region: keep the candidate
            zz, fz, mz, okz, vz = x0, f[k:k + 1], m.iloc[[k]], True, 0.0
        key = (0 if okz else 1, float(fz[0]) if okz else vz)
        if best is None or key < best[0]:
            best = (key, zz, okz, vz)
    _, zz, okz, vz = best
    u = full(zz)[0]
    pred = surface.predict(u[None, :])
    obj = float(score(pred)[0])
    return {"unit": u, "predicted": pred.iloc[0].to_dict(), "objective": obj, "feasible": okz, "violation": vz,
            "candidates_feasible": float(ok.mean())}


