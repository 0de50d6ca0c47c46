"""Identification from physical tests (`python -m pipeline.identify target=test test=PATH`): bounded parameters
fitted to maximise the ISO/TS 18571 rating of the model against one or more test sets, over a set of fit
channels; the held-out channels, and the held-out test sets (another severity), are rated at the start and at the
fitted values without the fit seeing them, as the study's identification holds out half of its matrix.

Objective: J = 1 - the weighted mean rating over the fit tests and fit channels (`weights`: channel -> weight,
default 1). Search: a scrambled Sobol design in the unit box and the start point, then Nelder-Mead from the best
(the study identification's search, pipeline/identify.py). Before it, a sensitivity check: each parameter moved by
`step` of its box (log-scaled where it is) from the start, one at a time, and the fit channels of the moved run
rated against the start run's; a parameter whose mean rating stays above 1 - `min_effect` is one the fit channels
cannot see, and it is not fitted (kept at its start value, and said). Every run goes through the result cache
(pipeline/runs/cache.py), the runs of one search step side by side on joblib's workers.
"""
from __future__ import annotations

import sys

import numpy as np
import pandas as pd

from pipeline.study import correlation as corr
from pipeline.study import iso18571
from pipeline.study.space import Space


class FitToTest:
    """Runs and ratings of test sets at parameter points. `fit`, `held`: lists of correlation.TestSet;
    `compose(overrides)`: a composed, validated config; `pulse_dir`: where the tests' pulse files go."""

    def __init__(self, space: Space, fit: list, held: list, fit_channels, held_channels, compose, pulse_dir,
                 extra=(), n_jobs=-1, weights=None):
        self.space, self.fit, self.held = space, list(fit), list(held)
        self.fit_channels, self.held_channels = list(fit_channels), list(held_channels)
        self.compose, self.extra, self.n_jobs = compose, list(extra), n_jobs
        self.weights = {c: float((weights or {}).get(c, 1.0)) for c in self.fit_channels}
        self.pulses = {t.name: corr.pulse_csv(t.pulse, pulse_dir) for t in self.fit + self.held}
        self.rows: list = []

    def configs(self, values, tests) -> list:
        ov = self.space.overrides(values)
        return [self.compose(corr.run_overrides(t, self.pulses[t.name], [*self.extra, *ov])) for t in tests]

    def runs(self, points, tests) -> list[list]:
        """The channels table of every test at every point (points x tests), side by side on joblib's workers."""
        from joblib import Parallel, delayed

        from pipeline.runs.cache import configured_run

        cfgs = [c for v in points for c in self.configs(v, tests)]
        done = Parallel(n_jobs=self.n_jobs)(delayed(configured_run)(c) for c in cfgs)
        k = len(tests)
        return [[p["channels"] for p in done[i * k:(i + 1) * k]] for i in range(len(points))]

    def rate(self, channels: list, tests, names) -> pd.DataFrame:
        return pd.concat([corr.rate_run(t, ch, names) for t, ch in zip(tests, channels)], ignore_index=True)

    def objective(self, ratings: pd.DataFrame) -> float:
        w = ratings["channel"].map(self.weights).fillna(0.0).to_numpy(float)
        return float(1.0 - np.sum(w * ratings["rating"].to_numpy(float)) / np.sum(w))

    def evaluate(self, units: list, phase: str) -> list[float]:
        vals = [self.space.values(u) for u in units]
        js = []
        for v, chans in zip(vals, self.runs(vals, self.fit)):
            j = self.objective(self.rate(chans, self.fit, self.fit_channels))
            js.append(j)
            self.rows.append({"evaluation": len(self.rows), "phase": phase, "objective": j,
                              **{n: float(x) for n, x in zip(self.space.names, v)}})
            print(f"identify: {len(self.rows):3d} {phase:7s} J = {j:.4f}  "
                  + " ".join(f"{n}={x:.4g}" for n, x in zip(self.space.names, v)), file=sys.stderr, flush=True)
        return js

    def sensitivity(self, x0: np.ndarray, step: float) -> pd.DataFrame:
        """Each parameter moved by `step` of its box from x0 (down where it would leave the box): the mean rating
        of the moved run's fit channels against the start run's, and its complement, the effect."""
        moved = []
        for i in range(len(x0)):
            u = x0.copy()
            u[i] = u[i] + step if u[i] + step <= 1.0 else u[i] - step
            moved.append(u)
        runs = self.runs([self.space.values(u) for u in [x0, *moved]], self.fit)
        start, rows = runs[0], []
        for name, u, chans in zip(self.space.names, moved, runs[1:]):
            r = []
            for t, c0, c1 in zip(self.fit, start, chans):
                for ch in self.fit_channels:
                    m = t.channels[ch]
                    ta, ya = corr.model_signal(c0, m)
                    tb, yb = corr.model_signal(c1, m)
                    r.append(iso18571.rate(ta, ya, tb, yb, *m.window)["rating"])
            mean = float(np.mean(r))
            rows.append({"parameter": name, "moved_to": float(self.space.values(u)[self.space.names.index(name)]),
                         "rating_against_start": mean, "effect": 1.0 - mean})
        return pd.DataFrame(rows)

    def table(self, values) -> tuple[pd.DataFrame, list]:
        """Every channel of every test (fit and held out) rated at `values`, with its role; the runs' channels."""
        tests = self.fit + self.held
        chans = self.runs([values], tests)[0]
        names = self.fit_channels + [c for c in self.held_channels if c not in self.fit_channels]
        df = self.rate(chans, tests, names)
        fit_names = {t.name for t in self.fit}
        df["test_role"] = ["fit" if t in fit_names else "held-out" for t in df["test"]]
        df["channel_role"] = ["fit" if c in self.fit_channels else "held-out" for c in df["channel"]]
        return df, chans


def search(fit: FitToTest, x0: np.ndarray, initial: int, local: int, seed: int) -> tuple[np.ndarray, float, float]:
    """Sobol points and x0 as one step, then Nelder-Mead from the best (in the unit box): (best point, its J, J at
    x0)."""
    from scipy.optimize import minimize
    from scipy.stats import qmc

    d = len(x0)
    pts = [x0]
    if initial:
        pts += list(qmc.Sobol(d, scramble=True, seed=int(seed)).random(int(initial)))
    js = fit.evaluate(pts, "initial")
    j_start = js[0]
    best, j_best = pts[int(np.argmin(js))], float(min(js))
    if local:
        def f(u):
            return fit.evaluate([np.clip(u, 0.0, 1.0)], "local")[0]

        simplex = [best] + [np.clip(best + 0.15 * np.eye(d)[i] * (1 if best[i] < 0.85 else -1), 0, 1)
                            for i in range(d)]
        res = minimize(f, best, method="Nelder-Mead", bounds=[(0.0, 1.0)] * d,
                       options={"maxfev": int(local), "initial_simplex": np.array(simplex), "xatol": 0.005,
                                "fatol": 1e-4})
        if res.fun < j_best:
            best, j_best = np.clip(res.x, 0.0, 1.0), float(res.fun)
    return best, j_best, j_start


def summary(table: pd.DataFrame) -> dict:
    """Mean rating of each (test role, channel role) group of a rated table."""
    out = {}
    for (tr, cr), g in table.groupby(["test_role", "channel_role"]):
        out[f"{tr} test, {cr} channels"] = float(g["rating"].mean())
    return out


# ----------------------------------------------------------------------------- the identify stage's target=test
def test_paths(cfg) -> tuple[list, list]:
    """The fit and held-out test sets of identify's config, each a list of paths."""
    return [[str(p) for p in ([v] if isinstance(v, str) else list(v or []))] for v in (cfg.test, cfg.held_out_test)]


def _correlate_cfg(ccfg, test):
    from omegaconf import OmegaConf, open_dict

    c = OmegaConf.create(OmegaConf.to_container(ccfg))
    with open_dict(c):
        c.test = str(test)
    return c


def _check_lists(cfg) -> None:
    from pipeline.frame.checks import check_n_jobs, check_search
    from pipeline.frame.messages import Refusal

    fit_tests, _ = test_paths(cfg)
    if not fit_tests:
        raise Refusal("test: empty; give test=PATH (an ISO-MME test set; a list for several severities)")
    names = list(cfg.test_parameters or [])
    if not names or any(n not in cfg.parameters for n in names):
        raise Refusal(f"test_parameters = {names}: accepted: names of `parameters` ({', '.join(cfg.parameters)})")
    fit, held = list(cfg.fit_channels or []), list(cfg.held_out_channels or [])
    if not fit:
        raise Refusal("fit_channels: empty; give the channels the fit sees")
    if set(fit) & set(held):
        raise Refusal(f"held_out_channels: {', '.join(sorted(set(fit) & set(held)))} also in fit_channels; a "
                      "held-out channel is one the fit never sees")
    for k, v in (cfg.channel_weights or {}).items():
        if k not in fit or isinstance(v, bool) or not isinstance(v, (int, float)) or not v > 0:
            raise Refusal(f"channel_weights.{k} = {v}: accepted: a positive weight of a fit channel")
    check_search("test_search", cfg.test_search)
    check_n_jobs(cfg.n_jobs)


def check(cfg, ctx) -> None:
    """identify target=test's precheck: at least one test set; every test set reads and maps (pipeline.correlate's
    reading, its config `correlate`); fit and held-out channels among the mapped ones and disjoint; the test
    parameters among `parameters`, with keys the seat's config knows and not the study's stated values; a search of
    at least one evaluation."""
    from pipeline.frame.checks import check_overrides
    from pipeline.frame.messages import Refusal
    from pipeline.study.design import stated
    from pipeline.study.space import check_parameters

    _check_lists(cfg)
    check_overrides("extra", cfg.extra, ctx)
    ccfg = ctx.compose(cfg.correlate, [], where="correlate: ")
    mapped = set(ccfg.channels)
    for key in ("fit_channels", "held_out_channels"):
        for c in cfg[key] or []:
            if c not in mapped:
                raise Refusal(f"{key}: {c} is not mapped by the correlate config's channels; accepted: "
                              + ", ".join(mapped))
    filters = corr.filters_of(ctx.compose("config", list(cfg.extra), where="extra: "))
    fit_tests, held_tests = test_paths(cfg)
    for p in fit_tests + held_tests:
        t = corr.load(p, _correlate_cfg(ccfg, p), filters)
        where = f"test {t.name} (seat {t.seat_file}): "
        base = ctx.compose("config", [*t.seat, *cfg.extra], where=where)
        check_parameters({n: cfg.parameters[n] for n in cfg.test_parameters}, base, stated(),
                         "is the study's stated value or the occupant's and neck's own; accepted: seat, headrest "
                         "and K-lower curve inputs")


def _screened(cfg, probe: FitToTest, x0, names) -> tuple[list, list, pd.DataFrame]:
    """The sensitivity check: (parameters the fit channels see, those they do not, the table)."""
    from pipeline.frame.messages import Refusal

    sens = probe.sensitivity(x0, float(cfg.sensitivity.step))
    seen = [n for n, e in zip(sens["parameter"], sens["effect"]) if e >= float(cfg.sensitivity.min_effect)]
    unseen = [n for n in names if n not in seen]
    if unseen:
        print(f"identify: not fitted, the fit channels cannot see them (effect below {cfg.sensitivity.min_effect}): "
              + ", ".join(unseen), file=sys.stderr)
    if not seen:
        raise Refusal(f"test_parameters: the fit channels ({', '.join(cfg.fit_channels)}) see none of "
                      f"{', '.join(names)} (sensitivity.csv: every effect below {cfg.sensitivity.min_effect})",
                      "identify")
    return seen, unseen, sens


def _record(cfg, fit: FitToTest, best, x0, j_best, j_start, start, end, unseen, t_fit, t_held) -> dict:
    space = fit.space
    best_vals, start_vals = space.values(best), space.values(x0)
    fitted = {n: {"value": float(v), "start": float(s0), "bounds": [float(a), float(b)], "unit": u, "keys": k,
                  "position": float(x)}
              for n, v, s0, a, b, u, k, x in zip(space.names, best_vals, start_vals, space.lo, space.hi, space.units,
                                                 space.keys, best)}
    return {"target": "test", "tests": [t.name for t in t_fit], "held_out_tests": [t.name for t in t_held],
            "fit_channels": list(cfg.fit_channels), "held_out_channels": list(cfg.held_out_channels),
            "objective_start": j_start, "objective": j_best, "improved": bool(j_best < j_start),
            "evaluations": len(fit.rows), "parameters": fitted, "not_fitted": unseen,
            "rating_start": summary(start), "rating": summary(end), "written": False}


def identify(cfg) -> None:
    """The seat's parameters fitted to test sets; outputs in output_dir: evaluations.csv, ratings.csv (every
    channel of every test at the start and at the fitted values, with its role), sensitivity.csv, details.json,
    metrics.json, fit_<test>.png; with write=true (and an improved rating) identified.yaml beside the first test
    set, never conf/identified/."""
    import json
    import time
    from pathlib import Path

    from hydra import compose
    from omegaconf import OmegaConf

    from models.schema import validate
    from pipeline.frame.output import atomic_output

    t0 = time.time()
    extra = list(cfg.extra)
    ccfg = compose(cfg.correlate)
    filters = corr.filters_of(compose("config", overrides=extra))
    fit_paths, held_paths = test_paths(cfg)
    t_fit = [corr.load(p, _correlate_cfg(ccfg, p), filters) for p in fit_paths]
    t_held = [corr.load(p, _correlate_cfg(ccfg, p), filters) for p in held_paths]

    def composed(overrides):
        c = compose("config", overrides=list(overrides))
        validate(c)
        return c

    params = OmegaConf.to_container(cfg.parameters)
    base = compose("config", overrides=[*t_fit[0].seat, *extra])
    pulse_dir = Path(base.cache.dir) / "pulses"

    def fitter(names):
        space = Space({n: params[n] for n in names})
        return FitToTest(space, t_fit, t_held, cfg.fit_channels, cfg.held_out_channels, composed, pulse_dir,
                         extra=extra, n_jobs=cfg.n_jobs, weights=cfg.channel_weights)

    names = list(cfg.test_parameters)
    probe = fitter(names)
    seen, unseen, sens = _screened(cfg, probe, probe.space.unit(probe.space.held(base)), names)
    fit = fitter(seen)
    x0 = fit.space.unit(fit.space.held(base))
    best, j_best, j_start = search(fit, x0, int(cfg.test_search.initial), int(cfg.test_search.local),
                                   int(cfg.test_search.seed))
    end, end_runs = fit.table(fit.space.values(best))
    start, start_runs = fit.table(fit.space.values(x0))
    metrics = _record(cfg, fit, best, x0, j_best, j_start, start, end, unseen, t_fit, t_held)
    target = Path(t_fit[0].seat_file).parent / "identified.yaml"
    out = Path(cfg.output_dir)
    with atomic_output(out) as tmp:
        pd.DataFrame(fit.rows).to_csv(tmp / "evaluations.csv", index=False, float_format="%.6g")
        pd.concat([start.assign(at="start"), end.assign(at="fitted")], ignore_index=True).to_csv(
            tmp / "ratings.csv", index=False, float_format="%.6g")
        sens.to_csv(tmp / "sensitivity.csv", index=False, float_format="%.6g")
        for t, ce, cs in zip(t_fit + t_held, end_runs, start_runs):
            corr.overlay(t, ce, end[end["test"] == t.name], tmp / f"fit_{t.name}.png", start=cs)
        if cfg.write and metrics["improved"]:
            metrics["written"] = str(target)
            write_seat(t_fit[0], fit.space, fit.space.values(best), metrics, target)
        (tmp / "details.json").write_text(json.dumps({**metrics, "sensitivity": sens.to_dict("records")}, indent=1))
        (tmp / "metrics.json").write_text(json.dumps(
            {k: metrics[k] for k in ("objective_start", "objective", "evaluations")}
            | {f"value_{k}": v["value"] for k, v in metrics["parameters"].items()}
            | {f"rating_{k}": v for k, v in metrics["rating"].items()}, indent=1))
    _print(metrics, t_fit[0].name, target, out, time.time() - t0)


def _print(metrics, name, target, out, seconds) -> None:
    print(f"identify: 1 - mean rating {metrics['objective_start']:.4f} -> {metrics['objective']:.4f} after "
          f"{metrics['evaluations']} evaluations")
    for k, v in metrics["rating"].items():
        print(f"  {k:38s} {metrics['rating_start'][k]:.3f} -> {v:.3f}")
    for n, v in metrics["parameters"].items():
        print(f"  {n:20s} {v['start']:.5g} -> {v['value']:.5g} {v['unit']}")
    if metrics["written"]:
        print(f"identify: the seat fitted to {name} written to {target}")
    print(f"-> {out / 'metrics.json'} ({seconds:.0f} s)")


def write_seat(test, space: Space, vals, metrics: dict, target) -> None:
    """identified.yaml beside the test set: the seat's overrides, then the fitted values (a seat file itself:
    pipeline.correlate seat=identified.yaml rates it)."""
    import yaml

    ov = [o for o in test.seat if o.split("=", 1)[0] not in {k for keys in space.keys for k in keys}]
    ov += space.overrides(vals)
    head = ["# GENERATED by `python -m pipeline.identify target=test` (pipeline/study/seat_fit.py): the seat of",
            f"# {test.seat_file} with the values fitted to the test sets {', '.join(metrics['tests'])}",
            f"# (1 - mean ISO/TS 18571 rating of the fit channels {metrics['objective_start']:.4f} -> "
            f"{metrics['objective']:.4f}); a seat file: python -m pipeline.correlate test=... seat={target.name}"]
    target.write_text("\n".join(head) + "\n" + yaml.safe_dump({"overrides": ov}, sort_keys=False))
