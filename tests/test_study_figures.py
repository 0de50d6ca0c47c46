"""The report's new figures (pipeline/document/study_figures.py) and the poses they draw (pipeline/runs/poses.py):
vector files with their text as text, every text at least 7 pt at the printed size, no internal name on a figure,
the report's units and the names given, and the side view's geometry that of the run's poses."""
import json
import re
import xml.etree.ElementTree as ET

import numpy as np
import pandas as pd
import pytest

from conftest import make_cfg, sled
from pipeline.document import study_figures as sf

SHORT = ("solver.duration=0.02",)
LEVELS = {"k_joint": ("soft", "stiff"), "d_x": ("near", "far"), "k_lower": ("soft", "stiff"),
          "k_upper": ("soft", "stiff")}


def test_the_cells_of_conclusion_3_are_the_study_s_tests_2_10_6_14():
    assert sf.conclusion_3_tests() == (2, 10, 6, 14)  # as the issue numbers them (pipeline/study/design.py)


def _run_poses(*overrides, duration=SHORT):
    from models.scene import Scene
    from models.schema import validate

    cfg = make_cfg(*duration, *overrides)
    validate(cfg)
    r = sled(*duration, *overrides)
    payload = {"channels": r.channels, "indicators": r.indicators, "q_occ": r.q_occ, "q_seat": r.q_seat}
    from pipeline.runs.poses import run_poses

    return cfg, r, run_poses(Scene(cfg), payload)


@pytest.fixture(scope="module")
def cells():
    """Four cells' poses, as poses.json holds them: the joint soft / stiff, the headrest near / far (the study's
    tests 2, 10, 6, 14: stiff upper, soft lower seatback), run to 130 ms: past the head's peak extension."""
    out = []
    for test, (kj, dx) in zip((2, 10, 6, 14), (("soft", "near"), ("stiff", "near"), ("soft", "far"),
                                               ("stiff", "far"))):
        _, _, p = _run_poses(f"k_joint={kj}", f"d_x={dx}", "k_lower=soft", "k_upper=stiff", "seatback=advanced",
                             "neck=biofidelic", duration=("solver.duration=0.13",))
        out.append({"test": test, "k_joint": kj, "d_x": dx, "k_lower": "soft", "k_upper": "stiff", **p})
    return out


# ------------------------------------------------------------------------------------------------ what is drawn
def _internal_names() -> set:
    from models.channels import CATALOGUE
    from models.criteria import NAMES
    from models.indicators import UNITS

    names = {c.name for c in CATALOGUE} | set(NAMES) | set(UNITS) | set(LEVELS) | {"delta_v"}
    return names - {"t"}  # "t = 0 ms" is the reader's too


def _svg_texts(path):
    """(text, font size in pt) of every text element of an SVG that matplotlib wrote at its printed size."""
    root = ET.parse(path).getroot()
    ns = "{http://www.w3.org/2000/svg}"
    width, view = root.get("width"), root.get("viewBox").split()
    assert width.endswith("pt") and float(width[:-2]) == pytest.approx(float(view[2]))  # user units are pt
    out = []
    for t in root.iter(f"{ns}text"):
        size = re.search(r"font-size:\s*([\d.]+)px", t.get("style", ""))
        assert size, t.get("style")
        out.append(("".join(t.itertext()), float(size.group(1))))
    return out, float(width[:-2]) / 72.0


def _boxes(svg):
    """(text, (x0, y0, x1, y1)) of every text the SVG draws, in pt from its top left, the extent estimated from
    its anchor, rotation, size and length (DejaVu Sans averages about 0.55 em a character)."""
    root = ET.parse(svg).getroot()
    out = []
    for t in root.iter("{http://www.w3.org/2000/svg}text"):
        text = "".join(t.itertext())
        size = float(re.search(r"font-size:\s*([\d.]+)px", t.get("style")).group(1))
        anchor = re.search(r"text-anchor:\s*(\w+)", t.get("style") or "")
        share = {"start": 0.0, "middle": 0.5, "end": 1.0}[anchor.group(1) if anchor else "start"]
        x, y = float(t.get("x", 0)), float(t.get("y", 0))
        moved = re.search(r"translate\((-?[\d.]+)[ ,]+(-?[\d.]+)\)", t.get("transform") or "")
        if moved and t.get("x") is None:  # a line of a multi-line text: placed by its transform
            x, y = float(moved.group(1)), float(moved.group(2))
        rot = re.search(r"rotate\((-?[\d.]+)", t.get("transform") or "")
        length = 0.55 * size * len(text)
        if rot and abs(float(rot.group(1))) == 90:  # a y label: along the page's height, centred on y
            out.append((text, (x - 0.75 * size, y - (1 - share) * length, x, y + share * length)))
        else:
            out.append((text, (x - share * length, y - 0.75 * size, x + (1 - share) * length, y)))
    return out, [float(v) for v in root.get("viewBox").split()[2:]]


def _inside(svg):
    """Every text the SVG draws lies within its page (none cut at the edge), and no two texts overlap."""
    boxes, (W, H) = _boxes(svg)
    for text, (x0, y0, x1, y1) in boxes:
        assert x0 >= -1 and y0 >= -1 and x1 <= W + 1 and y1 <= H + 1, f"{text!r} cut at the page's edge"
    for i, (a, ba) in enumerate(boxes):
        for b, bb in boxes[i + 1:]:
            over_x = min(ba[2], bb[2]) - max(ba[0], bb[0])
            over_y = min(ba[3], bb[3]) - max(ba[1], bb[1])
            assert over_x <= 1 or over_y <= 1, f"{a!r} and {b!r} overlap"


def _check_printable(svg, pdf, expect_words=()):
    import pymupdf

    assert "<image" not in svg.read_text()  # no raster inside the SVG
    _inside(svg)
    texts, width_in = _svg_texts(svg)
    assert width_in == pytest.approx(sf.WIDTH_IN)
    assert texts and min(s for _, s in texts) >= sf.MIN_PT, sorted(texts, key=lambda x: x[1])[:3]
    doc = pymupdf.open(pdf)
    page = doc[0]
    assert page.rect.width == pytest.approx(sf.WIDTH_IN * 72, abs=0.5)
    assert page.get_images() == []  # no raster in the PDF
    assert {f[1] for f in page.get_fonts()} == {"ttf"}  # TrueType text (fonttype 42), no Type 3 glyph drawings
    spans = [s for b in page.get_text("dict")["blocks"] for line in b.get("lines", []) for s in line["spans"]]
    assert spans, "the PDF's text is not text"
    assert min(s["size"] for s in spans if s["text"].strip()) >= sf.MIN_PT - 0.01
    words = " ".join(t for t, _ in texts)
    found = {w for w in re.findall(r"[A-Za-z0-9_]+", words) if w in _internal_names() or "_" in w}
    assert not found, f"internal names on the figure: {found}"
    for w in expect_words:
        assert w in words, (w, words[:400])
    return words


def test_the_side_view_is_printable_and_its_geometry_is_the_poses(cells, tmp_path):
    fig = sf.side_view(cells)
    ax = fig.axes[0]
    for cell, ax in zip(cells, fig.axes):
        t0 = cell["instants"][0]
        # the backset drawn is the horizontal gap from the headrest face to the rearmost point of the head
        head = [c for c in t0["circles"] if c["name"].startswith("head")]
        back = min(c["x"] - c["r"] for c in head)
        arrow = next(a for a in ax.texts if a.get_gid() == "backset")
        xs = sorted([arrow.xy[0], arrow.xyann[0]])
        assert xs[1] - xs[0] == pytest.approx(cell["backset"], abs=1e-6)
        assert xs[1] == pytest.approx(back, abs=1e-6)
        faces = [ln for ln in ax.lines if ln.get_gid() == "surface:head_headrest"]
        assert len(faces) == len(cell["instants"])
        fx, fz = faces[0].get_data()  # the face at t = 0 passes through the face point
        assert min(fx) - 1e-9 <= xs[0] <= max(fx) + 1e-9
        assert f"backset {cell['backset'] * 100:.0f} cm" in [t.get_text() for t in ax.texts]
        # the pivot drawn where the poses put it, at each instant
        piv = [ln.get_data() for ln in ax.lines if ln.get_gid() == "pivot"]
        assert [(x[0], z[0]) for x, z in piv] == [(i["pivot"]["x"], i["pivot"]["z"]) for i in cell["instants"]]
    svg, pdf = sf.save(fig, tmp_path / "side_view")
    _check_printable(svg, pdf, ["Test 2", "K-joint soft", "D-x near", "backset 5 cm", "backset 10 cm",
                                "recliner pivot", "headrest", "(m)"])


def test_the_poses_put_the_headrest_the_cell_s_distance_behind_the_settled_head():
    for dx, dist in (("near", 0.05), ("far", 0.10)):
        cfg, r, p = _run_poses(f"d_x={dx}")
        assert p["backset"] == pytest.approx(dist) == pytest.approx(float(cfg.design.d_x.distance))
        t0 = p["instants"][0]
        assert t0["instant"] == "t0" and t0["t"] == 0.0
        assert t0["headrest"]["gap"] == pytest.approx(dist, abs=1e-6)
        assert t0["headrest"]["face_z"] == pytest.approx(t0["headrest"]["head_back_z"], abs=1e-6)
        peak = p["instants"][-1]
        assert peak["instant"] == "peak_head_extension"
        assert peak["t"] == pytest.approx(r.indicators["head_angle_time"], abs=1e-9)
        names = {b["name"] for b in t0["bodies"]}
        assert {"pelvis", "upper_torso", "head", "seatback", "headrest"} <= names
        assert {"thorax_upper_plane", "pelvis_lower_plane", "head_headrest", "cushion"} <= \
            {s["name"] for s in t0["surfaces"]}


def test_the_poses_move_with_the_run(cells):
    """A later pose is the run's later state: the seatback turned rearward and the headrest face with it."""
    for cell in cells:
        t0, contact, peak = cell["instants"]
        assert [i["instant"] for i in cell["instants"]] == ["t0", "first_head_contact", "peak_head_extension"]
        assert 0 < contact["t"] <= peak["t"]
        assert peak["pivot"]["angle"] > t0["pivot"]["angle"]  # the seatback turned rearward
        assert peak["headrest"]["face_x"] < t0["headrest"]["face_x"]  # and carried the headrest back
        assert abs(contact["headrest"]["gap"]) < 0.005  # the head at the face when it first meets it
        assert peak["head_torso_angle"] > contact["head_torso_angle"]


def test_the_pulse_is_in_g_km_h_and_ms(tmp_path):
    from models.pulse import make
    from models.units import G

    cfg = make_cfg()
    p = make(cfg.pulse)
    fig = sf.pulse(p.t, p.a)
    a_line, v_line = fig.axes[0].lines[0], fig.axes[1].lines[0]
    assert max(a_line.get_ydata()) == pytest.approx(p.a.max() / G)
    assert v_line.get_ydata()[-1] == pytest.approx(float(cfg.pulse.delta_v_kmh), rel=1e-3)
    assert max(a_line.get_xdata()) == pytest.approx(p.t[-1] * 1e3)
    svg, pdf = sf.save(fig, tmp_path / "pulse")
    _check_printable(svg, pdf, ["(g)", "(km/h)", "(ms)", "15.0 km/h"])
    again = sf.save(sf.pulse(p.t, p.a), tmp_path / "again")  # the same bytes: a DVC output that does not churn
    assert again[0].read_bytes() == svg.read_bytes() and again[1].read_bytes() == pdf.read_bytes()


def _history(tests):
    rows = []
    for test in tests:
        t = np.arange(0, 0.201, 1e-3)
        rows.append(pd.DataFrame({"test": test, "t": t, "head_torso_angle": test * np.sin(20 * t),
                                  "oc_my_cfc600": -test * t, "c7t1_my_cfc600": -2 * test * t}))
    return pd.concat(rows, ignore_index=True)


def test_the_histories_show_the_indicators_extension_positive_under_the_names_given(cells, tmp_path):
    hist = _history([c["test"] for c in cells])
    names = {"head_angle": "HEAD-ANGLE", "my_sup": "UPPER-MOMENT", "my_inf": "LOWER-MOMENT"}
    fig = sf.histories(hist, cells, names={**sf.NAMES, **names})
    for ax, (col, sign) in zip(fig.axes, (("head_torso_angle", 1), ("oc_my_cfc600", -1), ("c7t1_my_cfc600", -1))):
        for cell in cells:
            line = next(ln for ln in ax.lines if ln.get_gid() == f"test:{cell['test']}")
            h = hist[hist["test"] == cell["test"]]
            assert np.allclose(line.get_ydata(), sign * h[col]) and np.allclose(line.get_xdata(), h["t"] * 1e3)
    style = {int(ln.get_gid()[5:]): (ln.get_color(), ln.get_linestyle()) for ln in fig.axes[0].lines
             if (ln.get_gid() or "").startswith("test:")}
    assert style[2][1] == style[10][1] != style[6][1] == style[14][1]  # a pair (the joint soft / stiff): one style
    assert style[2][0] == style[6][0] != style[10][0] == style[14][0]  # the joint's level: one colour
    svg, pdf = sf.save(fig, tmp_path / "histories")
    _check_printable(svg, pdf, [*names.values(), "(deg)", "(N m)", "(ms)", "Test 14"])


def _table():
    from pipeline.runs.cells import cells

    rows = []
    for i, c in enumerate(cells(LEVELS), start=1):
        rows.append({"test": i, **dict(c), "head_angle": i * 1.0, "my_sup": i * 2.0,
                     "my_inf": 3.0 + (c["d_x"] == "far"), "fx_sup": 1.0, "fx_inf": 1.0})
    return pd.DataFrame(rows)


def test_the_interaction_plots_the_means_of_the_four_level_pairs(tmp_path):
    table = _table()
    fig = sf.interaction(table, study=table.assign(head_angle=table["head_angle"] * 2))
    for ax, c in zip(fig.axes, ("head_angle", "my_sup", "my_inf")):
        for lv in ("soft", "stiff"):
            line = next(ln for ln in ax.lines if ln.get_gid() == f"model:k_upper={lv}")
            want = [table[(table["k_upper"] == lv) & (table["d_x"] == d)][c].mean() for d in ("near", "far")]
            assert np.allclose(line.get_ydata(), want)
        study = next(ln for ln in ax.lines if ln.get_gid() == "study:k_upper=soft")
        assert study.get_linestyle() == "--"
    svg, pdf = sf.save(fig, tmp_path / "interaction")
    _check_printable(svg, pdf, ["near (5 cm)", "far (10 cm)", "K-upper soft (87.5 N/cm)", "K-upper stiff (350 N/cm)",
                                "(deg)", "(N m)", "study (Table 1)"])
    # today's criteria in the report's units: T-HRC start (s) in ms, T1 acceleration (m/s^2) in g
    from models.units import G

    more = table.assign(headrest_contact_start=table["test"] * 1e-3, t1_ax_max=table["test"] * G)
    fig = sf.interaction(more, criteria=("headrest_contact_start", "t1_ax_max"))
    for ax in fig.axes:  # both made to be the test number in the unit shown
        line = next(ln for ln in ax.lines if ln.get_gid() == "model:k_upper=soft")
        want = [more[(more["k_upper"] == "soft") & (more["d_x"] == d)]["test"].mean() for d in ("near", "far")]
        assert np.allclose(line.get_ydata(), want)
    assert [ax.get_ylabel() for ax in fig.axes] == ["T-HRC start (ms)", "T1 x acceleration (g)"]
    with pytest.raises(ValueError, match="at most 4"):
        sf.interaction(table, criteria=("head_angle", "my_sup", "my_inf", "fx_sup", "fx_inf"))


def test_an_internal_name_on_a_figure_is_caught(tmp_path):
    """The check the tests above make can fail: a figure labelled with a channel's internal name."""
    hist = _history([2])
    fig = sf.histories(hist, [{"test": 2, "k_joint": "soft", "d_x": "near"}], names={**sf.NAMES, "my_sup": "oc_my"})
    svg, pdf = sf.save(fig, tmp_path / "bad")
    with pytest.raises(AssertionError, match="internal names"):
        _check_printable(svg, pdf)


def test_the_matrix_writes_the_poses_and_neck_histories_of_its_cells(tmp_path):
    """poses.json and neck_histories.csv of a two-cell matrix: one entry per cell, its backset the cell's; the
    neck histories its cached run's filtered channels; a rerun keeps poses.json, unless it is of other runs;
    without the cache both are empty, not stale."""
    import subprocess
    import sys

    from conftest import ROOT
    from test_matrix import _matrix

    cache = tmp_path / "cache"
    _matrix(tmp_path, "m", {"d_x": ["near", "far"]}, [*SHORT, f"cache.dir={cache}"])
    out = tmp_path / "m"
    poses = json.loads((out / "poses.json").read_text())
    assert [c["test"] for c in poses["cells"]] == [1, 2]
    assert [c["backset"] for c in poses["cells"]] == [0.05, 0.1]
    assert all(c["instants"][0]["headrest"]["gap"] == pytest.approx(c["backset"], abs=1e-6) for c in poses["cells"])
    neck = pd.read_csv(out / "neck_histories.csv")
    assert sorted(neck["test"].unique()) == [1, 2]
    assert {"head_torso_angle", "oc_my_cfc600", "c7t1_my_cfc600"} <= set(neck.columns)
    t1 = pd.read_csv(out / "table1.csv")
    for test, block in neck.groupby("test"):
        row = t1[t1["test"] == test].iloc[0]
        assert (-block["oc_my_cfc600"]).max() <= row["my_sup"] + 1e-6  # the indicator is the run's peak
    # a rerun of the same cells keeps the file (the scenes are not built again); one drawn from other runs is not
    before = (out / "poses.json").stat().st_mtime_ns
    _matrix(tmp_path, "m", {"d_x": ["near", "far"]}, [*SHORT, f"cache.dir={cache}"])
    assert (out / "poses.json").stat().st_mtime_ns == before
    (out / "poses.json").write_text(json.dumps({"cells": []}))
    (out / ".poses_of").write_text("of other runs")
    _matrix(tmp_path, "m", {"d_x": ["near", "far"]}, [*SHORT, f"cache.dir={cache}"])
    assert json.loads((out / "poses.json").read_text()) == poses
    demo = subprocess.run([sys.executable, "-m", "pipeline.document.study_figures", str(tmp_path / "f"), str(out)],
                          cwd=ROOT, capture_output=True, text=True)
    assert demo.returncode != 0 and "no poses of test(s)" in demo.stderr  # the study's cells are not in it
    (out / "poses.json").write_text("stale")
    _matrix(tmp_path, "m", {"d_x": ["near"]}, [*SHORT, "cache.enabled=false"])
    assert json.loads((out / "poses.json").read_text())["cells"] == []
    assert pd.read_csv(out / "neck_histories.csv").empty


def test_a_text_cut_at_the_edge_or_on_another_is_caught(tmp_path):
    """The page checks above can fail: a label past the page's edge, two labels on each other."""
    import matplotlib.pyplot as plt

    for where in ([(-0.02, 0.5)], [(0.4, 0.5), (0.42, 0.5)]):
        fig = plt.figure(figsize=(sf.WIDTH_IN, 1.0))
        for x, y in where:
            fig.text(x, y, "a reader's label", fontsize=8)
        svg, _ = sf.save(fig, tmp_path / "bad")
        with pytest.raises(AssertionError, match="cut at the page's edge|overlap"):
            _inside(svg)


def test_the_sensitivity_indices_are_one_printable_panel_signed_by_the_mean_effect(tmp_path):
    """The sensitivity's indices drawn for print: one panel, the reader's names, each cell mu* over the output's
    largest with the sign of mu (a parameter that lowers the output on average shows a minus)."""
    from pipeline.document import glossary

    params = ["recliner_yield", "upper_frame", "delta_v"]
    outs = ["head_angle", "my_inf", "nic"]
    rows = []
    for o in outs:
        for k, p in enumerate(params):
            rows += [(o, p, "mu_star", float(k + 1), 0.1), (o, p, "mu", -1.0 if p == "upper_frame" else 1.0,
                                                           np.nan), (o, p, "sigma", 0.5, np.nan)]
    idx = pd.DataFrame(rows, columns=["output", "parameter", "index", "value", "conf"])
    names = {**{o: glossary.output(o) for o in outs}, **{p: glossary.parameter(p) for p in params}}
    fig = sf.sensitivity_indices(idx, "morris", params, outs, names)
    assert len(fig.axes) == 1
    svg, pdf = sf.save(fig, tmp_path / "indices")
    words = _check_printable(svg, pdf, ["upper frame stiffness", "pulse delta-v", "NIC", "head angle"])
    assert "−0.67" in words and "+1.00" in words and "+0.33" in words  # upper frame: 2/3 of the largest, lowering


def test_the_sensitivity_design_map_is_printed_with_the_criteria_closest_to_their_limits(tmp_path):
    """The sensitivity stage's design map for print (pipeline/document/gsa_figures.py print_map): four panels at most,
    the reader's names, text as text at 7 pt or more; its criteria the three that come closest to their limits."""
    from models.ratings import load_limits
    from pipeline.study import gsa
    from pipeline.document.gsa_figures import design_map
    from pipeline.study.space import Space

    space = Space({"headrest_distance": {"bounds": [0.005, 0.12], "unit": "m"},
                   "upper_frame": {"bounds": [5000.0, 50000.0], "unit": "N/m"}})
    x = np.array([[a, b] for a in np.linspace(0.005, 0.12, 5) for b in np.linspace(5000, 50000, 5)])
    u = space.unit(x)
    base = {"nic": 5.0, "oc_fx_max": 60.0, "oc_fz_max": 40.0, "nkm": 0.2, "rebound_velocity": 2.0, "t1_ax_max": 90.0,
            "headrest_contact_start": 0.05, "oc_fx_min": -80.0, "c7t1_fx_max": 100.0, "c7t1_fx_min": -90.0,
            "c7t1_my_min": -5.0, "c7t1_my_max": 5.0}
    y = pd.DataFrame({k: np.full(len(x), v) + 0.01 * v * u[:, 0] for k, v in base.items()})
    y["c7t1_my_max"] = 10.0 + 30.0 * (1 - u[:, 1])   # over its 30 N m capping where the frame is soft
    y["nkm"] = 0.3 + 0.5 * u[:, 0]                    # over 0.69 far from the headrest
    y["oc_fx_max"] = 100.0 + 150.0 * u[:, 0]          # near its 290 N
    lims, groups = gsa.limits(load_limits("medium"))
    surface = gsa.Surface("poly", degree=2, folds=3).fit(u, y)
    samples = pd.DataFrame(x, columns=space.names).assign(meets_limits=gsa.feasible(gsa.margins(y, lims), groups))
    res = {"limits": lims, "groups": groups, "surface": surface, "fitted": list(y.columns), "x": x,
           "samples": samples}
    design_map(res, space, "headrest_distance", "upper_frame", np.full(2, 0.5), 20, tmp_path / "map.png")
    words = _check_printable(tmp_path / "map.svg", tmp_path / "map.pdf",
                             ["head-to-headrest distance (cm)", "upper frame stiffness (N/cm)", "All limits met"])
    assert "lower neck My flexion" in words and "Nkm" in words and "upper neck Fx+" in words
    assert "NIC" not in words  # far from its limit: not drawn


def test_the_stages_rig_and_sled_figures_are_printable(tmp_path):
    """The sled stage's figures drawn for print (pipeline/validate_sled.py): at most four panels, the reader's
    names, the report's units (mm, deg), text as text at 7 pt or more."""
    from pipeline import validate_sled as vs

    phase = ["load"] * 5 + ["unload"] * 4  # a rig's table: out and back
    d = pd.DataFrame({"x": np.linspace(0, 0.04, 9), "y": np.linspace(0, 3600, 9), "phase": phase}
                     ).assign(expected=lambda f: f["y"])
    r = pd.DataFrame({"a": np.linspace(0, 0.2, 9), "m": np.linspace(0, 700, 9), "phase": phase}
                     ).assign(expected=lambda f: f["m"])
    curves = {"global": {"upper_seatback": (d, "x", "y", "m", "N"), "recliner": (r, "a", "m", "rad", "N m")},
              "advanced": {"upper_seatback": (d, "x", "y", "m", "N"), "lower_seatback": (d, "x", "y", "m", "N")}}
    vs._components_print(curves, tmp_path / "components")
    _check_printable(tmp_path / "components.svg", tmp_path / "components.pdf",
                     ["upper seatback", "lower seatback", "(mm)", "(deg)"])
    t = np.linspace(0, 0.25, 50)
    run = pd.DataFrame({"t": t, **{ch: np.sin(t * 20) for ch in vs.PRINT_CHANNELS},
                        **{f"{ch}_cfc600": np.sin(t * 20) for ch in vs.PRINT_CHANNELS}})
    vs._sled_print({"global": run, "advanced": run}, 15.0, tmp_path / "sled")
    words = _check_printable(tmp_path / "sled.svg", tmp_path / "sled.pdf", ["time from pulse start (ms)"])
    assert "global seatback model" in words


def test_the_trends_and_the_surface_figures_are_printable(tmp_path):
    """The appendix's trends figure (pipeline/trends.py) and the response surface's cross-validation figure
    (pipeline/document/gsa_figures.py) drawn for print: vector, text as text at 7 pt or more, the reader's names and
    the report's units (ms, g), no internal name; the surface's values scaled with their unit."""
    from types import SimpleNamespace

    from models.indicators import STUDY_KEYS
    from pipeline import trends
    from pipeline.document import gsa_figures
    from pipeline.study.design import FACTORS

    rows = [{"criterion": c, "factor": f, "p05": -1.0, "p95": 2.0, "median": 0.5, "model": 0.7, "study": 1.0}
            for c in STUDY_KEYS for f in FACTORS]
    trends._figure(pd.DataFrame(rows), tmp_path / "trends.png")
    _check_printable(tmp_path / "trends.svg", tmp_path / "trends.pdf", ["My-inf (N m)", "K-joint", "median"])
    outs = ["head_angle", "nic", "t1_ax_max", "headrest_contact_start"]
    pts = {o: (np.array([0.01, 0.02, 0.03]), np.array([0.011, 0.02, 0.028])) for o in outs}
    pts["t1_ax_max"] = (np.array([9.80665, 19.6133]), np.array([9.80665, 19.6133]))
    surface = SimpleNamespace(cv_points=pts, cv=pd.DataFrame({"output": outs, "q2": 0.9, "err95": 0.1}))
    gsa_figures.fig_surface(surface, outs, tmp_path / "surface.png")
    words = _check_printable(tmp_path / "surface.svg", tmp_path / "surface.pdf", ["Q2 0.90, g", "Q2 0.90, ms",
                                                                                 "NIC", "sled run"])
    assert "m/s^2" not in words
