"""Global sensitivity (pipeline/sensitivity.py, pipeline/study/gsa.py): a function with known Sobol indices (SALib's
Ishigami) through the stage's own code path, confidence intervals that shrink with N, samples that nest, the
k_lower blend whose ends are the two curves, the fast composition equal to Hydra's, a rerun that computes
nothing and a larger N that runs only its new points, bad input refused in one line; slow: the Morris ranking
of the study's four factors against the variance analysis of the model's own 2^4 matrix, and the sled's
intervals shrinking with N. No test asserts a sled number: the physics changes on main."""
import json
import math
import os
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest
import yaml
from conftest import CONF, ROOT
from omegaconf import OmegaConf

from pipeline.frame import runlog
from pipeline.study import gsa
from pipeline.study.evaluators import FunctionEvaluator
from pipeline.study.space import Space

ISHIGAMI_S1 = {"x1": 0.3139, "x2": 0.4424, "x3": 0.0}  # A = 7, B = 0.1 (Ishigami and Homma 1990; SALib's docs)
ISHIGAMI_ST = {"x1": 0.5576, "x2": 0.4424, "x3": 0.2437}
PI = f"{math.pi:.6g}"


def _env():
    return dict(os.environ, PYTHONPATH=str(ROOT))


def _cli(args, cwd=ROOT, expect=0, timeout=900):
    p = subprocess.run([sys.executable, "-m", "pipeline.sensitivity", *args], cwd=cwd, env=_env(),
                       capture_output=True, text=True, timeout=timeout)
    assert p.returncode == expect, p.stderr[-3000:]
    return p


def _space(tmp, name, params) -> list[str]:
    """A parameter set of the test as an option of the config group `space` (a config dir searched first)."""
    d = tmp / "conf" / "space"
    d.mkdir(parents=True, exist_ok=True)
    (d / f"{name}.yaml").write_text("# @package parameters\n" + yaml.safe_dump(params))
    return ["--config-dir", str(tmp / "conf"), f"space={name}"]


def _ishigami_args(out, n, extra=()):
    space = _space(out.parent, "ishigami", {k: {"bounds": [-math.pi, math.pi]} for k in ("x1", "x2", "x3")})
    return [*space, "evaluator=function", "function=SALib.test_functions.Ishigami:evaluate",
            "method.name=sobol", f"method.n={n}", "surface.max_samples=200", "maps.grid=10", f"output_dir={out}",
            f"hydra.run.dir={out.parent / 'hydra'}", *extra]


# ----------------------------------------------------------------------------- known indices, same code path
@pytest.fixture(scope="module")
def ishigami(tmp_path_factory):
    out = tmp_path_factory.mktemp("ishigami") / "ishigami"
    return out, _cli(_ishigami_args(out, 1024, ["optimise=true"]))


def test_ishigami_indices_through_the_stage(ishigami):
    """The stage with evaluator=function: SALib's Ishigami function gets the sampling, indices, surface and
    outputs the sled gets; its analytic S1 and ST are reproduced within their intervals (and 0.05)."""
    out, p = ishigami
    idx = pd.read_csv(out / "indices.csv")
    for key, truth in (("S1", ISHIGAMI_S1), ("ST", ISHIGAMI_ST)):
        got = idx[idx["index"] == key].set_index("parameter")
        for name, v in truth.items():
            est, conf = got.loc[name, "value"], got.loc[name, "conf"]
            assert abs(est - v) < max(0.05, 1.5 * conf), (key, name, est, conf, v)
    assert set(idx.loc[idx["index"] == "S2", "parameter"]) == {"x1:x2", "x1:x3", "x2:x3"}
    rank = pd.read_csv(out / "rankings.csv")
    assert list(rank.sort_values("rank")["parameter"]) == ["x1", "x2", "x3"]  # by ST
    m = json.loads((out / "details.json").read_text())
    log = runlog.read("sensitivity", out)  # the counts go to the run log: the tracked outputs hold no counts
    assert m["points"] == 1024 * 8 and log["runs_computed"] == 1024 * 8 + 1  # the optimum's check is one more
    assert "runs_computed" not in m and "seconds" not in m and log["seconds"] > 0
    cv = pd.read_csv(out / "surface.csv").set_index("output")
    assert cv.loc["y", "q2"] > 0.5 and cv.loc["y", "err95"] > 0  # the surface's error is reported
    for fig in ("indices", "surface", "interactions"):  # interactions: the S2 of a Sobol study
        assert (out / f"{fig}.png").stat().st_size, fig
    assert len(list((out / "maps").glob("*.png"))) == 3  # the pairs of the three parameters
    opt = pd.read_csv(out / "optimum.csv").set_index("output")
    assert opt.loc["y", "predicted"] < -5  # the function's minimum, about -10.7, found on the surface
    assert np.isclose(opt.loc["y", "simulated"], float(
        __import__("SALib.test_functions.Ishigami", fromlist=["evaluate"]).evaluate(
            np.array([[m["optimum"]["values"][k] for k in ("x1", "x2", "x3")]]))[0]))
    assert "optimum" in p.stdout


def test_report_section(ishigami, tmp_path):
    """The report's sensitivity section: rendered from the stage's outputs (rankings, surface error, maps, the
    optimum beside its check), and "not run" without them."""
    from hydra import compose, initialize_config_dir
    from test_report import _inputs, _study_table, pdf_violations

    from pipeline.report import make

    def _make(inputs, dest):
        with initialize_config_dir(config_dir=CONF, version_base="1.3"):
            return make(compose("report", overrides=[f"inputs.{k}={v}" for k, v in inputs.items()]
                                + [f"output_dir={dest}"]), dest)

    out, _ = ishigami
    inputs = _inputs(tmp_path / "in", _study_table(), anova=False, validation=False)
    inputs["sensitivity"] = tmp_path / "none"
    doc = _make({**inputs, "sensitivity": out}, tmp_path / "a")
    s = next(s for s in doc.sections if s.id == "sensitivity")
    assert not s.not_run, s.not_run
    html = (tmp_path / "a" / "report.html").read_text()
    assert "Cross-validated error of the response surface" in html and "Design map over x1 and x2" in html
    assert "per output (RMSE and err95 in the output" in html  # the table with its unit column
    assert "its sled run" in html or "Sled run" in html
    assert pdf_violations(tmp_path / "a" / "report.pdf") == []
    doc = _make(inputs, tmp_path / "b")
    assert "details.json is absent" in next(s for s in doc.sections if s.id == "sensitivity").not_run


def _function_cfg(n, method="sobol"):
    cfg = OmegaConf.load(ROOT / "conf" / "sensitivity.yaml")
    cfg.pop("defaults")
    cfg.parameters = {k: {"bounds": [-math.pi, math.pi]} for k in ("x1", "x2", "x3")}
    cfg.method.name, cfg.method.n, cfg.method.bootstrap = method, n, 200
    cfg.surface.kind = "poly"
    cfg.surface.degree = 3
    return cfg


def test_confidence_intervals_shrink_as_n_grows():
    """The same run() the stage calls: the bootstrap intervals of S1 and ST narrow as N grows (about as
    1/sqrt(N))."""
    from SALib.test_functions import Ishigami

    from pipeline import sensitivity

    width = []
    for n in (64, 256, 1024):
        cfg = _function_cfg(n)
        space = Space(OmegaConf.to_container(cfg.parameters))
        res = sensitivity.run(cfg, FunctionEvaluator(Ishigami.evaluate), space, ["y"], None)
        idx = res["indices"]
        width.append(float(idx[idx["index"].isin(["S1", "ST"])]["conf"].mean()))
    assert width[0] > width[1] > width[2], width
    assert width[2] < 0.6 * width[0]


def test_samples_nest_so_a_larger_n_reuses_the_runs():
    """SALib's samples of one seed: those of N are the first rows of those of 2N (Morris and Saltelli)."""
    space = Space.box(["a", "b", "c"], [0.0, 10.0, -1.0], [1.0, 20.0, 1.0])
    for method in ("morris", "sobol"):
        small = gsa.sample(space, method, 8, seed=3)
        big = gsa.sample(space, method, 16, seed=3)
        assert len(small) == gsa.n_points(method, 8, 3) and len(big) == gsa.n_points(method, 16, 3)
        assert np.array_equal(small, big[: len(small)])
        assert np.array_equal(small, gsa.round6(small))  # the values the overrides write


def test_limits_and_capping_groups():
    """A point meets the rating limits when every criterion is under its limit; the criteria of a capping group
    fail only together (the rating caps only when all of them are over)."""
    from models.ratings import load_limits

    rating = load_limits("medium")
    lims, groups = gsa.limits(rating, "capping")
    assert groups == [["t1_x_acceleration", "t_hrc_start"]]
    ok = {lm.key: (lm.limit * 0.5 / lm.factor) * lm.sign for lm in lims}
    rows = pd.DataFrame([ok, dict(ok, nic=30.0), dict(ok, t1_ax_max=20 * 9.81),
                         dict(ok, t1_ax_max=20 * 9.81, headrest_contact_start=0.1)])
    assert list(gsa.feasible(gsa.margins(rows, lims), groups)) == [True, False, True, False]
    assert gsa.violation(gsa.margins(rows, lims), groups)[0] == 0
    lpl, _ = gsa.limits(rating, "lpl", ["nic", "nkm"])
    assert {(lm.name, lm.kind, lm.limit) for lm in lpl} == {("nic", "lpl", 24.0), ("nkm", "capping", 0.69)}
    pts = gsa.points_fast(rows, rating)
    assert np.allclose(pts, gsa.rating_points(rows, rating))


# ----------------------------------------------------------------------------- the sled's path, no run
@pytest.fixture
def hydra_ctx():
    from hydra import initialize_config_dir

    with initialize_config_dir(config_dir=CONF, version_base="1.3"):
        yield


def test_blend_ends_are_the_two_curves(hydra_ctx):
    """The k_lower blend weight: 0 and 1 give the soft and stiff curves themselves (as functions, their linear
    extensions too), 0.5 their mean."""
    from hydra import compose

    from models.curves import Curve
    from pipeline.study.evaluators import Parameters

    soft, stiff = (compose("config", overrides=[f"k_lower={o}"]).design.k_lower.curve for o in ("soft", "stiff"))
    a = {"deflection_m": list(soft.deflection_m), "load_N": list(soft.load_N)}
    b = {"deflection_m": list(stiff.deflection_m), "load_N": list(stiff.load_N)}
    xs = np.linspace(-0.01, 0.15, 400)
    ca, cb = Curve.from_points(a["deflection_m"], a["load_N"]), Curve.from_points(b["deflection_m"], b["load_N"])
    for w, want in ((0.0, ca(xs)), (1.0, cb(xs)), (0.5, 0.5 * (ca(xs) + cb(xs)))):
        x, y = Parameters.blend(a, b, w)
        assert np.allclose(Curve.from_points(x, y)(xs), want, rtol=1e-5, atol=1e-3)


def test_fast_composition_is_hydras(hydra_ctx, tmp_path):
    """A point's config set from the base config equals Hydra's composition of the same overrides (a blend, a
    key, a pulse value), so its cache key is the one the sweep's job computes."""
    from hydra import compose

    from pipeline.runs.cache import sim_config
    from pipeline.study.evaluators import Parameters, SledEvaluator

    cfg = compose("sensitivity", overrides=["space=study", "+parameters.dv={keys:[pulse.delta_v_kmh],bounds:[10,24]}"])
    common = list(compose("matrix").fixed) + list(cfg.base)
    params = OmegaConf.to_container(cfg.parameters)
    ends = {"k_lower": tuple({"deflection_m": list(c.deflection_m), "load_N": list(c.load_N)} for c in
                             (compose("config", overrides=common + [f"k_lower={e}"]).design.k_lower.curve
                              for e in ("soft", "stiff")))}
    pp = Parameters(params, ends)
    ev = SledEvaluator(pp, common, "joblib", 1, tmp_path)
    for v in ([1234.5, 0.0731, 0.37, 20000.0, 17.5], [700, 0.05, 0.0, 8750, 10]):
        ov = pp.overrides(np.array(v, float))
        assert ev._sim(ov) == sim_config(compose("config", overrides=ov + common))


BAD = [  # (arguments, what the one line must name)
    (["method.name=sobl"], "did you mean sobol"),
    (["method.n=1"], "method.n"),
    (["method.levels=3"], "method.levels"),
    (["parameters.recliner_yield.bounds=[2500,500]"], "parameters.recliner_yield.bounds"),
    (["+parameters.x={keys:[design.k_joint.yield_momnet],bounds:[1,2]}"], "yield_momnet"),
    (["+parameters.x={keys:[pulse.kind],bounds:[1,2]}"], "not a number"),
    (["+parameters.x={blend:{key:design.k_lower.curve,group:k_lower,ends:[soft,hard]},bounds:[0,1]}"], "hard"),
    (["+parameters.x={blend:{key:design.k_lower.curve,group:k_lower,ends:[soft,stiff]},bounds:[0,2]}"],
     "blend weight"),
    (["parameters.headrest_distance.bounds=[0.0,0.12]"], "design.d_x.distance"),
    (["outputs=[my_inff]"], "did you mean my_inf"),
    (["objective=nicc"], "did you mean nic"),
    (["ratings.severity=extreme"], "extreme"),
    (["ratings.limit=cap"], "ratings.limit"),
    (["maps.pairs=[[recliner_yield,delta_vv]]"], "delta_vv"),
    (["hold.delta_v=30"], "hold.delta_v"),
    (["+maps.at.upper_frme=1e4"], "did you mean upper_frame"),
    (["+maps.at.upper_frame=1e6"], "maps.at.upper_frame"),
    (["surface.kind=kriging"], "surface.kind"),
    (["launcher=jobib"], "did you mean joblib"),
    (["n_jobs=1.5"], "n_jobs"),
    (["evaluator=function", "function=no_such_module:f"], "function"),
    (["+foo=1"], "foo"),
]


@pytest.mark.parametrize("args,names", BAD, ids=[a[0] for a, _ in BAD])
def test_bad_input_is_one_line_and_exit_2(args, names, capsys, tmp_path, monkeypatch):
    from pipeline import sensitivity
    from pipeline.frame import precheck as cli

    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as e:
        cli.precheck("sensitivity", sensitivity.check, open_keys=sensitivity.OPEN_KEYS,
                     argv=args + [f"output_dir={tmp_path / 'out'}"])
    assert e.value.code == 2
    err = [ln for ln in capsys.readouterr().err.splitlines() if ln.strip() and not ln.startswith("warning:")]
    assert len(err) == 1 and names in err[0], err
    assert not (tmp_path / "out").exists() and not (tmp_path / "outputs").exists()


# ----------------------------------------------------------------------------- sled runs
SMALL_SPACE = {"d": {"keys": ["design.d_x.distance"], "bounds": [0.03, 0.11]},  # the settling is shared by
               "dv": {"keys": ["pulse.delta_v_kmh"], "bounds": [12.0, 18.0]}}  # these runs
# the small space's runs end at 120 ms, past the pulse and the head's contact: what these tests check is the
# sampling and the cache, not the rebound
SHORT = "'solver.duration=0.12'"
SMALL = [
         "outputs=[my_inf,nic]", "ratings.criteria=[nic,nkm]", "surface.kind=poly", "maps.grid=5",
         "method.bootstrap=50", "n_jobs=2"]


def test_rerun_computes_nothing_and_a_larger_n_runs_only_its_new_points(tmp_path):
    out, cache = tmp_path / "sens", tmp_path / "cache"
    args = _space(tmp_path, "small", SMALL_SPACE) + SMALL + [
        f"output_dir={out}", f"extra=[{SHORT},'cache.dir={cache}']", f"hydra.run.dir={tmp_path / 'h'}"]
    p = _cli(args + ["method.n=2"])
    m1 = json.loads((out / "details.json").read_text())
    m1.update(runlog.read("sensitivity", out))  # what the run computed and found cached: its run log
    first = pd.read_csv(out / "samples.csv")
    assert m1["points"] == 6 and m1["runs_computed"] == len(set(map(tuple, first[["d", "dv"]].to_numpy())))
    assert m1["failed"] == 0
    assert f"sensitivity: {m1['runs_computed']}/{m1['runs_computed']} cells done" in p.stderr
    assert {"my_inf", "nic", "nkm", "rebound_velocity", "t1_ax_max", "headrest_contact_start", "fx_sup",
            "head_angle"} <= set(first.columns)  # every indicator and criterion of the runs
    details = (out / "details.json").read_bytes()
    _cli(args + ["method.n=2"])
    assert (out / "details.json").read_bytes() == details  # a rerun from the cache writes the same bytes
    m2 = runlog.read("sensitivity", out)
    assert m2["runs_computed"] == 0 and m2["from_cache"] == m1["runs_computed"]
    pd.testing.assert_frame_equal(first, pd.read_csv(out / "samples.csv"))
    # Morris trajectories nest: n = 5 holds the first two, and runs only its points the cache does not hold
    # (on a 4-level grid of two parameters some of its new trajectories' points are old ones)
    space = Space(SMALL_SPACE)
    old, new = (set(map(tuple, gsa.sample(space, "morris", n, 1))) for n in (2, 5))
    assert old <= new and len(new - old) > 0
    _cli(args + ["method.n=5"])
    m3 = {**json.loads((out / "details.json").read_text()), **runlog.read("sensitivity", out)}
    assert m3["points"] == 15 and m3["runs_computed"] == len(new - old) and m3["from_cache"] == len(old)
    assert not (tmp_path / ".sens.runs").exists()  # the sweep's job directories are removed


@pytest.mark.slow
def test_sled_confidence_intervals_shrink_as_n_grows(tmp_path):
    """Sobol indices of the sled: the intervals at N = 8 are narrower than at N = 4 (whose runs the larger
    sample reuses)."""
    out, cache = tmp_path / "sens", tmp_path / "cache"
    args = _space(tmp_path, "small", SMALL_SPACE) + SMALL + [
        "method.name=sobol", f"output_dir={out}", f"extra=[{SHORT},'cache.dir={cache}']",
        "outputs=[head_angle,my_inf,fx_inf,my_sup,fx_sup,nic]", f"hydra.run.dir={tmp_path / 'h'}"]
    width = {}
    for n in (4, 8):
        _cli(args + [f"method.n={n}"])
        idx = pd.read_csv(out / "indices.csv")
        width[n] = float(idx[idx["index"].isin(["S1", "ST"])]["conf"].mean())
        m = runlog.read("sensitivity", out)
    space = Space(SMALL_SPACE)  # (with two parameters, Saltelli's AB_1 and BA_2 are one point)
    small, big = (set(map(tuple, gsa.sample(space, "sobol", n, 1))) for n in (4, 8))
    assert small <= big and m["from_cache"] == len(small) and m["runs_computed"] == len(big - small)
    assert width[8] < width[4], width


@pytest.mark.slow
def test_morris_ranking_agrees_with_the_variance_analysis(tmp_path):
    """The study's four factors as continuous parameters over their two levels (conf/space/study.yaml, the
    k_lower blend between its curves): for each of the five indicators, Morris mu* ranks the factors as the
    variance analysis (pipeline.anova) of this model's own 2^4 matrix ranks their main effects (F). Both see the
    same runs ended at 150 ms, past the pulse, the head's contact and the peaks of the study's criteria: the two
    methods are compared on one model, not the model with the study."""
    cache = tmp_path / "cache"
    extra = f"extra=['cache.dir={cache}','solver.duration=0.15']"
    r = subprocess.run([sys.executable, "-m", "pipeline.matrix", f"output_dir={tmp_path / 'matrix'}", extra,
                        f"hydra.run.dir={tmp_path / 'hm'}"], cwd=ROOT, env=_env(), capture_output=True, text=True,
                       timeout=900)
    assert r.returncode == 0, r.stderr[-2000:]
    r = subprocess.run([sys.executable, "-m", "pipeline.anova", f"matrix={tmp_path / 'matrix' / 'table1.csv'}",
                        f"output_dir={tmp_path / 'anova'}", f"hydra.run.dir={tmp_path / 'ha'}"], cwd=ROOT,
                       env=_env(), capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    _cli(["space=study", f"method.n={MORRIS_N}", f"output_dir={tmp_path / 'sens'}", extra, "maps.grid=5",
          "surface.kind=poly", f"hydra.run.dir={tmp_path / 'hs'}"])
    tables = pd.read_csv(tmp_path / "anova" / "anova_tables.csv")
    idx = pd.read_csv(tmp_path / "sens" / "indices.csv")
    for c in ("head_angle", "my_inf", "fx_inf", "my_sup", "fx_sup"):
        f = tables[(tables["criterion"] == c) & tables["term"].isin(["k_joint", "d_x", "k_lower", "k_upper"])]
        F = f.set_index("term")["F"]
        anova = list(F.sort_values(ascending=False).index)
        g = idx[idx["output"] == c].pivot(index="parameter", columns="index", values="value")
        by_mu_star = list(g["mu_star"].sort_values(ascending=False).index)
        by_mu = list(g["mu"].abs().sort_values(ascending=False).index)
        assert by_mu_star[0] == anova[0] or F[by_mu_star[0]] * 2 > F[anova[0]], (c, anova, by_mu_star)
        assert ranking_agrees(anova, by_mu, F, g, signed=True), (c, anova, by_mu, F.to_dict())
        assert ranking_agrees(anova, by_mu_star, F, g), (c, anova, by_mu_star, F.to_dict(), g.to_dict())


MORRIS_N = 6


def ranking_agrees(anova, morris, F, g, signed=False) -> bool:
    """The two rankings are the same except for pairs the variance analysis does not separate: factors a
    (ranked higher by the ANOVA) and b (higher by Morris) may swap only if their F differ by less than a factor
    2; and, for the mu* ranking, if b's elementary effects change sign over the other factors (|mu| < 0.8 mu*):
    mu* counts the magnitude of an effect that the two-level main effect averages away (into its
    interactions). The Morris analogue of the main effect is the signed mean mu (`signed`). Two factors that are
    both not significant (F below the 5 % point of F(1, 5), the study's error pool) are not ranked: the variance
    analysis does not tell either from zero."""
    from scipy.stats import f as f_dist

    f_crit = float(f_dist.ppf(0.95, 1, 5))
    pos = {p: i for i, p in enumerate(morris)}
    for i, a in enumerate(anova):
        for b in anova[i + 1:]:
            if pos[a] < pos[b]:
                continue
            close = F[a] < 2.0 * F[b] or F[a] < f_crit
            sign_changes = not signed and abs(g.loc[b, "mu"]) < 0.8 * g.loc[b, "mu_star"]
            if not (close or sign_changes):
                return False
    return True
