"""The report as an engineering document: fed the study's own Table 1 it must find the study's four conclusions
reproduced, and say so on its first page; every PDF page is rendered (PyMuPDF) and nothing on it may leave the
page's margins or overlap; the HTML numbers and captions every figure and table as the PDF does and references
nothing outside itself; other matrices (five factors, a user's two) render without the study's comparison and
say so; sections whose inputs are absent render as not run; bad input gives one line and exit code 2."""
import html
import json
import os
import re
import shutil
import subprocess
import sys
from html.parser import HTMLParser
from pathlib import Path

import pandas as pd
import pytest
from hydra import compose, initialize_config_dir

from conftest import CONF, ROOT

REF = ROOT / "reference"
pymupdf = pytest.importorskip("pymupdf")


def _run(*args, **kw):
    return subprocess.run([sys.executable, "-m", *args], cwd=ROOT, env=dict(os.environ, PYTHONPATH=str(ROOT)),
                          capture_output=True, text=True, timeout=600, **kw)


# one run's criteria (models.criteria.assess keys), the same in every cell of the test tables below
CRITERIA = dict(nic=17.5, oc_fx_max=110.0, oc_fz_max=555.0, nkm=0.3, nkm_mode="nea", rebound_velocity=2.0,
                t1_ax_max=9.81 * 10, headrest_contact_start=0.06, headrest_contact_end=0.15, oc_fx_min=-50.0,
                c7t1_fx_max=200.0, c7t1_fx_min=-50.0, c7t1_my_min=-10.0, c7t1_my_max=5.0, nic_time=0.07,
                nkm_time=0.08, rebound_velocity_time=0.2, t1_ax_max_time=0.05, oc_fx_max_time=0.09,
                oc_fz_max_time=0.1, recliner_rotation_max=12.0, recliner_elastic_max=4.0, recliner_plastic_final=8.0)


_FIGURES: dict = {}  # figure name -> the first file drawn for it, per suffix (the same drawing every time)


def _stage_figures(folder: Path, names, svg=False):
    """Figures as the stages draw them: wide (wider than the page at their size), PNG at 80 dpi, SVG too. A
    figure this file's tests drew before is copied."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    for n in names:
        done = [_FIGURES.get((n, s)) for s in ([".png", ".svg"] if svg else [".png"])]
        if all(f is not None and f.is_file() for f in done):
            for f in done:
                shutil.copyfile(f, folder / f"{n}{f.suffix}")
            continue
        fig, axes = plt.subplots(1, 4, figsize=(18, 4))
        for a in axes:
            a.plot([0, 1, 2], [0, 3, 1], label="a curve")
            a.set_title(n)
            a.legend()
        fig.savefig(folder / f"{n}.png", dpi=80)
        _FIGURES[n, ".png"] = folder / f"{n}.png"
        if svg:
            fig.savefig(folder / f"{n}.svg")
            _FIGURES[n, ".svg"] = folder / f"{n}.svg"
        plt.close(fig)


_ANOVA: dict = {}  # the table's bytes -> the first ANOVA folder written for them (the tests of this file share it)


def _anova(table: Path, out: Path) -> None:
    """The ANOVA stage's outputs for a table (pipeline.anova.write_outputs), copied when an earlier test of this
    file wrote them for the same table: its figures take some seconds, and most tests feed the study's Table 1."""
    from pipeline.study.design import load_matrix
    from pipeline.anova import write_outputs

    key = table.read_bytes()
    if key in _ANOVA and _ANOVA[key].is_dir():
        shutil.copytree(_ANOVA[key], out)
        return
    write_outputs(load_matrix(table), out)
    _ANOVA[key] = out


def _inputs(tmp: Path, table: pd.DataFrame, anova=True, validation=True) -> dict:
    """The stage outputs of a report: the matrix table, its ANOVA, a neck and a sled validation."""
    (tmp / "matrix").mkdir(parents=True)
    table.to_csv(tmp / "matrix" / "table1.csv", index=False)
    inputs = {"matrix": tmp / "matrix", "anova": tmp / "anova", "neck": tmp / "neck", "sled": tmp / "sled",
              "correlate": tmp / "correlate"}  # no test correlated (a folder that does not exist)
    if anova:
        _anova(tmp / "matrix" / "table1.csv", tmp / "anova")
    if validation:
        neck, sled = tmp / "neck", tmp / "sled"
        neck.mkdir()
        sled.mkdir()
        rows = [("biofidelic", "tarriere", "peak head-to-torso extension", 41.12, 26.0, 49.0, 7.88, "deg", True),
                ("biofidelic", "pendulum_flexion", "moment_time_s", 0.0755, 0.047, 0.058, -0.0175, "s", False),
                ("hybrid3", "tarriere", "peak head-to-torso extension", 37.8, 26.0, 49.0, 11.2, "deg", True)]
        pd.DataFrame(rows, columns=["variant", "test", "quantity", "value", "lower", "upper", "margin", "unit",
                                    "pass"]).to_csv(neck / "table.csv", index=False)
        (neck / "details.json").write_text(json.dumps({"summary": {
            "biofidelic": {"checks": 2, "passed": 1, "failed": ["pendulum_flexion:moment_time_s"]},
            "hybrid3": {"checks": 1, "passed": 1, "failed": []}}}))
        _stage_figures(neck, ["mertz", "tarriere"], svg=True)
        (sled / "components.csv").write_text("rig,model,max_abs_error,unit,rel_error,peak\n"
                                             "upper_seatback,global,4.0,N,0.001,3978\n"
                                             "headrest_support,global,0.0003,m,0.0097,0.0301\n")
        (sled / "sled_comparison.csv").write_text(
            "severity_kmh,channel,peak_global,time_global,peak_advanced,time_advanced,peak_difference,"
            "relative_difference,time_difference\n"
            "15.0,head_ax,104.35,0.1339,208.32,0.1306,103.97,0.9963,-0.0033\n"
            "15.0,c7t1_my_cfc600,-69.21,0.1323,-63.42,0.1302,5.79,0.0837,-0.0021\n")
        _stage_figures(sled, ["components", "sled_15kmh"])
    return inputs


def _overrides(inputs: dict, out: Path) -> list[str]:
    known = ("matrix", "anova", "neck", "sled", "trends", "correlate", "identify")  # conf/report.yaml inputs; others: +
    return [f"{'' if k in known else '+'}inputs.{k}={v}" for k, v in inputs.items()] + [f"output_dir={out}"]


def _make(inputs: dict, out: Path):
    """The report built in this process (as `python -m pipeline.report` builds it)."""
    from pipeline.report import make

    with initialize_config_dir(config_dir=CONF, version_base="1.3"):
        return make(compose("report", overrides=_overrides(inputs, out)), out)


def _study_table():
    return pd.read_csv(REF / "paper_table1.csv", dtype={"k_joint": str}).assign(**CRITERIA)


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    """The report of the study's own Table 1, built by the stage's command line."""
    tmp = tmp_path_factory.mktemp("study")
    inputs = _inputs(tmp, _study_table())
    p = _run("pipeline.report", *_overrides(inputs, tmp / "out"), f"hydra.run.dir={tmp / 'h'}")
    assert p.returncode == 0, p.stderr[-3000:]
    return tmp / "out"


@pytest.fixture(scope="module")
def five_factor(tmp_path_factory):
    """A five-factor design (the study's four and the pulse scale), without ANOVA or validation outputs."""
    tmp = tmp_path_factory.mktemp("five")
    t = _study_table()
    table = pd.concat([t.assign(**{"pulse.scale": s}) for s in ("0.8", "1.0")], ignore_index=True)
    table["test"] = range(1, len(table) + 1)
    cols = ["test", "k_joint", "d_x", "k_lower", "k_upper", "pulse.scale"]
    table = table[cols + [c for c in table.columns if c not in cols]]
    table["my_inf"] = table["my_inf"].astype(float).where(table["pulse.scale"] == "1.0", table["my_inf"] * 0.8)
    inputs = _inputs(tmp, table, anova=False, validation=False)
    doc = _make(inputs, tmp / "out")
    return tmp / "out", doc


# ----------------------------------------------------------------------------- the PDF, page by page
def pdf_violations(path: Path) -> list[str]:
    """What a reader at 100 % would find wrong on each page: an image, a drawing (figure, table rule or cell)
    or a line of text outside the text frame (the running header and page number in their bands), text lines
    overlapping (a cell's text running into its neighbour), monospace text (no code blocks in the report)."""
    from pipeline.document.pdf import MARGIN_B, MARGIN_T, content_box

    x0, y0, x1, y1 = content_box()
    tol = 0.8
    out = []
    for page in pymupdf.open(path):
        n, h = page.number + 1, page.rect.height

        def inside(r, what):
            band = r.y1 <= MARGIN_T - 2 or r.y0 >= h - MARGIN_B + 2  # the running header / the page number
            ok_x = r.x0 >= x0 - tol and r.x1 <= x1 + tol
            ok_y = (r.y0 >= y0 - tol and r.y1 <= y1 + tol) or (band and what in ("text", "rule"))
            if not (ok_x and ok_y):
                out.append(f"page {n}: {what} at {tuple(round(v) for v in r)} outside the text frame "
                           f"{tuple(round(v) for v in (x0, y0, x1, y1))}")
        for img in page.get_image_info():
            inside(pymupdf.Rect(img["bbox"]), "image")
        for d in page.get_drawings():
            r = d["rect"]
            if r.is_empty and r.width == 0 and r.height == 0:
                continue
            inside(r, "rule" if min(r.width, r.height) < 1.5 else "drawing")
        lines = []
        for block in page.get_text("dict")["blocks"]:
            for line in block.get("lines", []):
                text = "".join(s["text"] for s in line["spans"]).strip()
                if not text:
                    continue
                r = pymupdf.Rect(line["bbox"])
                inside(r, "text")
                lines.append((r, text))
                for s in line["spans"]:
                    if "mono" in s["font"].lower() or "courier" in s["font"].lower():
                        out.append(f"page {n}: monospace text {s['text'][:30]!r}")
        lines.sort(key=lambda x: x[0].y0)
        for i, (a, ta) in enumerate(lines):
            for b, tb in lines[i + 1:]:
                if b.y0 >= a.y1:
                    break
                c = a & b
                if not c.is_empty and c.width > 1.5 and c.height > 0.45 * min(a.height, b.height):
                    out.append(f"page {n}: text {ta[:25]!r} overlaps {tb[:25]!r}")
    return out


def test_the_margin_check_finds_what_overflows(tmp_path):
    """The check itself: a line of text, an image and a rule past the right margin are all found."""
    from reportlab.pdfgen import canvas

    from pipeline.document.pdf import MARGIN_L, PAGE_H, PAGE_W

    png = tmp_path / "x.png"
    _stage_figures(tmp_path, ["x"])
    c = canvas.Canvas(str(tmp_path / "bad.pdf"), pagesize=(PAGE_W, PAGE_H))
    c.drawString(MARGIN_L, PAGE_H / 2, "a line of text that runs well past the right margin " * 3)
    c.drawImage(str(png), MARGIN_L, 100, width=PAGE_W, height=100)
    c.drawString(MARGIN_L, PAGE_H / 3, "overlapping")
    c.drawString(MARGIN_L + 10, PAGE_H / 3 + 1, "overlapping")
    c.save()
    found = " | ".join(pdf_violations(tmp_path / "bad.pdf"))
    assert "text at" in found and "image at" in found and "overlaps" in found


def test_every_pdf_page_stays_inside_its_margins(study, five_factor):
    for path in (study / "report.pdf", five_factor[0] / "report.pdf"):
        assert pdf_violations(path) == [], path


def test_the_first_page_gives_the_answer(study):
    doc = pymupdf.open(study / "report.pdf")
    first = doc[0].get_text()
    flat = re.sub(r"\s+", " ", first)
    assert "Table 2. The study's four conclusions against this model" in flat
    for text in ("Softening the upper seatback reduces all neck injury risk indicators",
                 "Softening the lower seatback increases", "Only the C7/T1 moment is significantly affected"):
        assert text in flat
    assert flat.count("✓ reproduced") == 4 and "not reproduced" not in flat
    assert "Table 1. The design levers, largest first" in flat and "How sure" in flat
    summary = re.sub(r"\s+", " ", " ".join(doc[i].get_text() for i in range(_contents_page(doc))))
    for text in ("What it means for a seat", "Limits", "A planar (sagittal) model",
                 "One pulse: 15 km/h", "not verified against the primary texts"):
        assert text in summary, text
    # an assumption whose value the runs replace by an identified one says so, with the value the runs use
    fitted = json.loads((ROOT / "conf" / "identified" / "study.json").read_text())
    depth = fitted["parameters"]["frame_depth"]["value"]
    assert f"the runs use {depth * 1000:.1f} mm instead, identified on half of the study's matrix" in summary
    assert "frame_depth" not in summary  # the value rounded, with its unit, not the config key
    assert _contents_page(doc) <= 2  # the summary fits on pages 1 and 2


def _contents_page(doc) -> int:
    """The index of the contents page (the page after the summary)."""
    return next(p.number for p in doc if p.get_text().lstrip().startswith("Contents"))


def _font_sizes(page) -> list[float]:
    """Every character's font size on a PDF page (figure text included: the report's figures keep text as text)."""
    return [s["size"] for b in page.get_text("dict")["blocks"] for line in b.get("lines", []) for s in line["spans"]
            for _ in s["text"].strip()]


def test_the_summary_and_the_body_are_printed_large_enough_to_read_on_paper(study):
    import numpy as np

    doc = pymupdf.open(study / "report.pdf")
    assert np.percentile(_font_sizes(doc[0]), 5) >= 8.5
    first_appendix = next(page for _, title, page in doc.get_toc() if title.startswith("Appendix"))
    body = [s for i in range(first_appendix - 1) for s in _font_sizes(doc[i])]
    assert np.percentile(body, 5) >= 7.5  # the body's text, its tables' and the report's own figures' too


def test_the_summary_s_numbers_come_from_the_stage_outputs(tmp_path):
    """The levers' robustness from the trends' outputs, the held-out half's scores and the magnitude bias from the
    identification's record: change one of them and the summary's sentence changes with it."""
    table = _study_table()
    inputs = _inputs(tmp_path, table)
    _trends(tmp_path / "trends", table)
    inputs["trends"] = tmp_path / "trends"
    record = json.loads((ROOT / "conf" / "identified" / "study.json").read_text())
    (tmp_path / "identify").mkdir()
    (tmp_path / "identify" / "study.json").write_text(json.dumps(record))
    inputs["identify"] = tmp_path / "identify"

    def front(out):
        doc = _make(inputs, tmp_path / out)
        return re.sub(r"\s+", " ", " ".join(getattr(b, "text", "") for b in doc.front.blocks)
                      + " ".join(" ".join(b.items) for b in doc.front.blocks if hasattr(b, "items")))

    held = record["scores"]["held_out"]
    text = front("a")
    assert f"{held['main_effect_signs_agree']} of the 20 main-effect signs are the study's" in text
    assert f"head angle {held['spearman']['head_angle']:.2f} (" in text
    held["main_effect_signs_agree"] = 11
    held["mean_ratio"].update(head_angle=2.2, my_inf=2.0)
    (tmp_path / "identify" / "study.json").write_text(json.dumps(record))
    text = front("b")
    assert "11 of the 20 main-effect signs are the study's" in text
    assert "mean head angle and My-inf about 2.1 times the study's" in text
    # the trends' points: the K-joint's head-angle sign holds at 75 % of the 20 points (4a - 3 < 0 below a = 3/4),
    # under the 90 % a robust sign needs, so the recliner is not a lever whose signs all hold
    assert "The recliner yield is a weak or uncertain lever here" in text
    assert "4 of its 5 signs hold at 90% of the points of the unpublished inputs (the least at 25%)" in text


def test_the_pdf_has_contents_bookmarks_page_numbers_and_a_running_header(study):
    doc = pymupdf.open(study / "report.pdf")
    toc = doc.get_toc()
    assert len(toc) >= 8 and "Appendix A. Assumptions" in [title for _, title, _ in toc]
    pages = [page for _, _, page in toc]
    assert pages == sorted(pages) and pages[0] >= 2 and pages[-1] <= len(doc)
    contents = doc[_contents_page(doc)]
    links = [(pymupdf.Rect(link["from"]), link["page"] + 1) for link in contents.get_links()]
    for _, title, page in toc:  # the contents page links every section to the page its bookmark opens
        where = contents.search_for(" ".join(title.split()[:3]))
        assert where and any(r.intersects(where[0]) and to == page for r, to in links), title
        assert " ".join(title.split()) in " ".join(doc[page - 1].get_text().split()), title
    for page in doc[1:]:
        text = page.get_text()
        assert f"page {page.number + 1} of {len(doc)}" in text and "Rear-impact seat study" in text


def test_the_study_s_own_table_reproduces_its_four_conclusions(study):
    page = (study / "report.html").read_text()
    table = page[page.index('id="tab-conclusions"'):]
    table = table[: table.index("</table>")]
    assert table.count("✓ reproduced") == 4 and "not reproduced" not in table


class _Tags(HTMLParser):
    def __init__(self):
        super().__init__()
        self.tags, self.text, self.stack = [], [], []

    def handle_starttag(self, tag, attrs):
        self.tags.append((tag, dict(attrs)))
        self.stack.append([tag, ""])

    def handle_endtag(self, tag):
        while self.stack:
            t, text = self.stack.pop()
            self.text.append((t, text))
            if self.stack:
                self.stack[-1][1] += text
            if t == tag:
                break

    def handle_data(self, data):
        if self.stack:
            self.stack[-1][1] += data


def _parse(path):
    p = _Tags()
    p.feed(path.read_text())
    return p


def test_html_figures_and_tables_are_numbered_and_captioned_as_in_the_pdf(study):
    p = _parse(study / "report.html")
    figures = [t for t, a in p.tags if t == "figure"]
    captions = [re.sub(r"\s+", " ", text).strip() for t, text in p.text if t == "figcaption"]
    assert len(figures) == len(captions) >= 4
    assert [int(re.match(r"Figure (\d+)\. \S", c).group(1)) for c in captions] == list(range(1, len(captions) + 1))
    tables = [re.sub(r"\s+", " ", text).strip() for t, text in p.text if t == "caption"]
    assert [int(re.match(r"Table (\d+)\. \S", c).group(1)) for c in tables] == list(range(1, len(tables) + 1))
    pdf = re.sub(r"\s+", " ", " ".join(page.get_text() for page in pymupdf.open(study / "report.pdf")))
    for c in captions + tables:
        assert html.unescape(c)[:60] in pdf, c
    assert not re.search(r"\{(fig|tab|sec):", pdf)
    # every figure and table is referred to by its number in the text (outside its own caption)
    text = re.sub(r"<(caption|figcaption)>.*?</\1>|alt=\"[^\"]*\"", "", (study / "report.html").read_text(), flags=re.S)
    text = re.sub(r"\s+", " ", html.unescape(re.sub(r"<[^>]+>", " ", text)))
    for kind, n in (("Figure", len(captions)), ("Table", len(tables))):
        cited = {int(x) for x in re.findall(kind + r" (\d+)", text)}
        assert set(range(1, n + 1)) <= cited, (kind, sorted(set(range(1, n + 1)) - cited))


def test_html_references_nothing_outside_itself(study, five_factor):
    for path in (study / "report.html", five_factor[0] / "report.html"):
        text = path.read_text()
        p = _parse(path)
        for tag, attrs in p.tags:
            assert tag not in ("link", "script", "iframe", "object", "embed"), tag
            for k, v in attrs.items():
                if k in ("src", "href", "xlink:href", "data", "srcset", "poster", "action"):
                    assert v.startswith(("#", "data:")), (tag, k, v[:80])
        assert "@import" not in text and not re.search(r"url\((?!['\"]?(data:|#))", text)
        assert not re.search(r"(src|href)=['\"]?(https?:|//|file:)", text)


def test_numbers_are_rounded_as_an_engineer_reads_them(study):
    from pipeline.document.model import fmt, quantity

    assert fmt(12.345, "deg") == ("12.3", "") and fmt(-4.26, "Nm", True) == ("−4.3", "")
    assert fmt(222.6, "N") == ("223", "") and fmt(0.04686, "p") == ("0.047", "")
    assert fmt(5.916e-05, "p")[0] == "5.9·10⁻⁵" and fmt(0.0755, "ms")[0] == "75.5"
    assert [fmt(v, "sig3")[0] for v in (181692.987, 15162.0, 1.947, 0.0110581, 0.5, 0.0)] == \
        ["182000", "15200", "1.95", "0.0111", "0.500", "0"]
    assert fmt(True, "pass") == ("✓ pass", "good") and fmt("False", "verdict") == ("✗ not reproduced", "bad")
    assert quantity(0.0301, "m") == ("30.1", "mm") and quantity(104.35, "m/s^2") == ("10.6", "g")
    page = (study / "report.html").read_text()
    cells = re.findall(r"<td[^>]*>([^<]*)</td>", page)
    assert cells and not {"True", "False", "nan", "None"} & set(cells)
    for table in ("matrix", "effects", "deciding", "criteria_cells", "sled_compare"):  # results: 0 to 2 decimals
        part = page[page.index(f'id="tab-{table}"'):]
        values = re.findall(r"<td class=\"right[^>]*>([^<]*)</td>", part[: part.index("</table>")])
        assert values and all(re.fullmatch(r"[+−]?\d+(\.\d{1,2})?|–", v) for v in values), (table, values[:20])


def test_sections_open_with_what_they_show_and_absent_inputs_render_as_not_run(five_factor):
    _, doc = five_factor
    for s in doc.sections:
        assert s.blocks[0].style == "lead" and s.blocks[0].text.startswith("This section shows"), s.id
    by_id = {s.id: s for s in doc.sections}
    assert "details.json is absent" in by_id["neck"].not_run
    assert "components.csv is absent" in by_id["sled"].not_run
    page = (five_factor[0] / "report.html").read_text()
    assert "Not run:" in page and "python -m pipeline.validate_neck" in page


def test_a_five_factor_matrix_renders_without_the_comparison_and_says_so(five_factor):
    out, doc = five_factor
    page = html.unescape((out / "report.html").read_text())
    assert 'id="tab-conclusions"' not in page and "reproduced" not in page
    assert "No comparison with the study" in page and "pulse.scale" in page
    by_id = {s.id: s for s in doc.sections}
    assert "not its design" in by_id["conclusions"].not_run
    effects = next(b for b in by_id["effects"].blocks if getattr(b, "id", "") == "effects")
    assert "pulse.scale: 0.8 → 1.0" in effects.headers()  # this matrix's own main effects
    assert "it adds pulse.scale to the study's four factors" in page
    first = re.sub(r"\s+", " ", pymupdf.open(out / "report.pdf")[0].get_text())
    assert "No comparison with the study" in first


def test_a_user_matrix_of_two_factors_renders(tmp_path):
    t = _study_table()
    t = t[(t["k_joint"] == "soft") & (t["k_lower"] == "stiff")][["d_x", "k_upper", "head_angle", "my_inf", "fx_inf",
                                                                   "my_sup", "fx_sup"]]
    t.insert(0, "test", range(1, len(t) + 1))
    doc = _make(_inputs(tmp_path, t, anova=False, validation=False), tmp_path / "out")
    factors = next(b for s in doc.sections if s.id == "model" for b in s.blocks if getattr(b, "id", "") == "factors")
    assert list(factors.data["level"]) == ["near", "far", "soft", "stiff"]
    criteria = next(s for s in doc.sections if s.id == "criteria")
    assert "carries no criteria columns" in criteria.not_run
    assert pdf_violations(tmp_path / "out" / "report.pdf") == []


EXAMPLE_SECTION = '''"""Section: the parameters an example stage fitted."""
import pandas as pd

from pipeline.document.model import Col, Paragraph, Table
from pipeline.sections import section


@section("example", "An example stage", about="the parameters an example stage fitted", stage="pipeline.example")
def example(ctx):
    m = ctx.json("example", "metrics.json")
    return [Paragraph("{tab:fitted} lists them."),
            Table("fitted", "Fitted parameters.", pd.DataFrame(m["fitted"]),
                  {"name": Col("Parameter"), "value": Col("Value", "2")})]
'''


@pytest.fixture
def example_section(tmp_path, monkeypatch):
    """A new section as a maintainer adds it: one module in pipeline/sections/ (here in a folder the package
    also reads, so that the tree is not touched) and its id in ORDER, after the criteria."""
    import pipeline.sections as S

    folder = tmp_path / "new_section"
    folder.mkdir()
    (folder / "example.py").write_text(EXAMPLE_SECTION)
    monkeypatch.setattr(S, "__path__", [*S.__path__, str(folder)])
    order = list(S.ORDER)
    at = order.index("criteria") + 1
    monkeypatch.setattr(S, "ORDER", order[:at] + ["example"] + order[at:])
    yield S
    S.SECTIONS.pop("example", None)
    sys.modules.pop("pipeline.sections.example", None)


def test_a_new_section_is_one_module_and_one_order_entry(tmp_path, example_section):
    """A stage adds its section with one module and one ORDER entry; absent input: not run."""
    inputs = _inputs(tmp_path / "a", _study_table(), anova=False, validation=False)
    doc = _make(inputs, tmp_path / "a" / "out")
    assert "inputs.example is not set" in next(s for s in doc.sections if s.id == "example").not_run
    (tmp_path / "example").mkdir()
    (tmp_path / "example" / "metrics.json").write_text(json.dumps({"fitted": [{"name": "k", "value": 2.345}]}))
    doc = _make({**inputs, "example": tmp_path / "example"}, tmp_path / "b")
    ids = [s.id for s in doc.sections]
    assert ids[ids.index("criteria") + 1] == "example"  # where ORDER puts it
    s = doc.sections[ids.index("example")]
    assert not s.not_run and s.blocks[1].text.startswith("Table\xa0")
    page = html.unescape((tmp_path / "b" / "report.html").read_text())
    assert "An example stage" in page and "2.35" in page


def test_a_section_outside_order_or_an_order_entry_without_module_is_refused(example_section, monkeypatch):
    from pipeline.sections.assemble import specs

    monkeypatch.setattr(example_section, "ORDER", [k for k in example_section.ORDER if k != "example"])
    with pytest.raises(ValueError, match="section example is not in pipeline.sections.ORDER"):
        specs()
    monkeypatch.setattr(example_section, "ORDER", [*example_section.ORDER, "example", "nowhere"])
    with pytest.raises(ValueError, match="ORDER names nowhere, which no module registers"):
        specs()


def test_section_7_states_each_criterion_with_its_formula_and_source(study):
    from models.criteria import DEFINITIONS

    page = html.unescape((study / "report.html").read_text()).replace("\xa0", " ")
    for key, (formula, source) in DEFINITIONS.items():
        assert formula in page and source in page, key
    assert "Rating of every cell against the 'medium' limits" in page and "NIC (points)" in page


def test_the_assumptions_appendix_is_generated_from_the_yaml(study):
    from pipeline.document.assumptions import collect

    rows, records = collect(ROOT / "conf")
    page = html.unescape((study / "report.html").read_text()).replace("\xa0", " ")
    appendix = page[page.index('id="sec-assumptions"'):page.index('id="sec-provenance"')]
    for a in rows:
        assert a.reasoning in appendix, (a.file, a.key)
    assert "conf/k_lower/soft.yaml" in appendix and "calibration record" not in appendix
    provenance = page[page.index('id="sec-provenance"'):]
    assert all(r.value in provenance for r in records) and "Code and config" in provenance and "Uncommitted" not in provenance


@pytest.mark.parametrize("case", ["missing matrix", "incomplete matrix", "unwritable output_dir", "broken json"])
def test_bad_input_gives_one_line_and_exit_2_and_no_output(tmp_path, case):
    lines = (REF / "paper_table1.csv").read_text().splitlines()
    (tmp_path / "matrix").mkdir()
    out = tmp_path / "out"
    if case == "incomplete matrix":
        (tmp_path / "matrix" / "table1.csv").write_text("\n".join(lines[:-1]) + "\n")
    elif case == "unwritable output_dir":
        (tmp_path / "matrix" / "table1.csv").write_text("\n".join(lines) + "\n")
        (tmp_path / "file").write_text("")
        out = tmp_path / "file" / "out"
    elif case == "broken json":  # an optional input that is there but unreadable is bad input too
        (tmp_path / "matrix" / "table1.csv").write_text("\n".join(lines) + "\n")
        (tmp_path / "neck").mkdir()
        (tmp_path / "neck" / "details.json").write_text("{not json")
        (tmp_path / "neck" / "table.csv").write_text("variant,test\n")
    p = _run("pipeline.report", f"inputs.matrix={tmp_path / 'matrix'}", f"inputs.anova={tmp_path / 'no'}",
             f"inputs.sled={tmp_path / 'no'}", f"inputs.neck={tmp_path / 'neck'}", f"output_dir={out}",
             f"hydra.run.dir={tmp_path / 'h'}")
    err = [line for line in p.stderr.splitlines() if line.strip()]
    kind = "output error:" if case == "unwritable output_dir" else "report error:"
    assert p.returncode == 2 and len(err) == 1 and err[0].startswith(kind), p.stderr[-2000:]
    assert {"missing matrix": "table1.csv is missing", "incomplete matrix": "missing cell",
            "unwritable output_dir": "output_dir", "broken json": "inputs.neck: cannot read"}[case] in err[0]
    assert not (tmp_path / "out").exists() and not list(tmp_path.glob(".out.partial*"))


def test_todays_criteria_are_rated_cell_by_cell_on_the_sliding_scale():
    import math

    from pipeline.sections.criteria import todays_criteria

    base = CRITERIA
    capped = dict(base, c7t1_my_min=-31.0)  # over the 30 N m lower-neck extension capping
    crit, rating = todays_criteria(pd.DataFrame([dict(test=1, **base), dict(test=2, **capped)]), "medium")
    assert list(crit["test"]) == [1, 2] and crit.loc[0, "T1 ax (g)"] == 10.0 and crit.loc[0, "T-HRC end (ms)"] == 150.0
    assert crit.loc[0, "NIC time (ms)"] == 70.0 and crit.loc[0, "Fz time (ms)"] == 100.0
    assert crit.loc[0, "plastic set (deg)"] == 8.0
    r1, r2 = rating.iloc[0], rating.iloc[1]
    # medium limits: NIC 11 / 24, upper Fx 30 / 190, upper Fz 360 / 750: each value halfway, half a point
    assert r1["nic pts"] == 0.5 and r1["upper_neck_fx pts"] == 0.5 and r1["upper_neck_fz pts"] == 0.5
    assert r1["total"] == 1.5 and r1["of"] == 3.0 and r1["capped by"] == "-"
    assert r2["total"] == 0.0 and r2["capped by"] == "lower_neck_my_extension"
    assert not math.isnan(r2["nic pts"])


def _browser() -> str:
    """The headless browser, or a skip; under CI (CI=true, as .ci/run sets it) a missing browser is a failure, so
    that a skip cannot pass for a pass."""
    browser = shutil.which("chromium") or shutil.which("chromium-browser")
    if not browser:
        if os.environ.get("CI", "").lower() in ("1", "true", "yes"):
            pytest.fail("CI=true and no chromium: .ci/run installs Debian's chromium; a skip must not pass for a pass")
        pytest.skip("no chromium here (.ci/run installs it)")
    return browser


def test_without_a_browser_the_browser_test_fails_under_ci_and_skips_elsewhere(monkeypatch):
    monkeypatch.setattr(shutil, "which", lambda name: None)
    monkeypatch.setenv("CI", "true")
    with pytest.raises(pytest.fail.Exception, match="CI=true and no chromium"):
        _browser()
    monkeypatch.delenv("CI")
    with pytest.raises(pytest.skip.Exception):
        _browser()


def test_html_opens_in_a_headless_browser(study, tmp_path):
    """Headless Chromium opens the report, screenshots its first screen (not blank: the page's text and tables
    make a good share of its pixels non-white) and prints it to PDF (the body's pages and more)."""
    import numpy as np
    from PIL import Image

    browser = _browser()
    shot, printed = tmp_path / "report.png", tmp_path / "printed.pdf"
    common = [browser, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
              "--disable-background-networking", "--disable-component-update", "--disable-sync",
              f"--user-data-dir={tmp_path / 'profile'}"]
    p = subprocess.run([*common, "--window-size=1200,1600", f"--screenshot={shot}", (study / "report.html").as_uri()],
                       capture_output=True, text=True, timeout=120)
    assert shot.is_file(), p.stderr[-1000:]
    pixels = np.asarray(Image.open(shot).convert("L"))
    assert (pixels < 200).mean() > 0.01, "the first screen is blank"
    p = subprocess.run([*common, "--no-pdf-header-footer", f"--print-to-pdf={printed}",
                        (study / "report.html").as_uri()], capture_output=True, text=True, timeout=180)
    assert printed.is_file(), p.stderr[-1000:]
    assert len(pymupdf.open(printed)) >= 5


def _histories(table: pd.DataFrame) -> pd.DataFrame:
    """Made-up time histories of every cell (the matrix's histories.csv columns): the soft joint at its 700 N m
    yield from 40 ms, the stiff one up to 1400 N m; the head on the headrest from 60 (soft) and 55 ms (stiff);
    the extension peaks at 100 ms, 20 and 14 deg; the seatback turns 80 and 50 deg/s, the headrest moves rearward
    at 0.5 and 0.3 m/s."""
    import numpy as np

    from pipeline.matrix import HISTORY

    t = np.round(np.arange(0, 0.2001, 1e-3), 6)
    parts = []
    for r in table.itertuples():
        soft = r.k_joint == "soft"
        cols = {c: np.zeros_like(t) for c in HISTORY}
        cols.update(recliner_moment=np.minimum(700.0 if soft else 1400.0, 17500.0 * t),
                    f_head_headrest=np.where(t >= (0.06 if soft else 0.055), 300.0, 0.0),
                    head_torso_angle=(20.0 if soft else 14.0) * np.sin(np.pi * t / 0.2),
                    recliner_rot=(80.0 if soft else 50.0) * t, headrest_x=-0.35 - (0.5 if soft else 0.3) * t)
        parts.append(pd.DataFrame({"test": r.test, "k_joint": r.k_joint, "d_x": r.d_x, "k_lower": r.k_lower,
                                   "k_upper": r.k_upper, "t": t, **cols}))
    return pd.concat(parts, ignore_index=True)


def test_the_joint_mechanism_is_told_with_the_numbers_of_the_cells_histories(tmp_path):
    table = _study_table()
    inputs = _inputs(tmp_path, table)
    _histories(table).to_csv(tmp_path / "matrix" / "histories.csv", index=False)
    out = tmp_path / "out"
    doc = _make(inputs, out)
    by_id = {s.id: s for s in doc.sections}
    assert by_id["joint_mechanism"].appendix  # the account and its figure in an appendix, its gist in the body
    assert any(getattr(b, "id", "") == "joint_mechanism" for b in by_id["joint_mechanism"].blocks)
    page = re.sub(r"\s+", " ", html.unescape((out / "report.html").read_text()).replace("\xa0", " "))
    assert ("with a stiff upper seatback and the headrest near (tests 2 and 10), the soft joint reaches its 700 N m "
            "yield at 40 ms (the head meets the headrest at 60 ms); a joint at its yield moment turns on under what "
            "the head adds on the headrest, so the seatback carries the headrest away instead of stopping the head: "
            "5.0 cm rearward at the peak extension against 3.0 cm on the stiff joint, and 20.0 deg of extension "
            "against 14.0 deg.") in page
    assert ("Headrest near (tests 2 and 10): the soft joint reaches its 700 N m yield at 40 ms, before the head "
            "meets the headrest (60 ms; on the stiff joint 55 ms), while the stiff joint stays below its 1700 N m "
            "yield (at most 1400 N m). At the peak extension the seatback has turned 8.0 deg on the soft joint "
            "against 5.0 deg and carried the headrest 5.0 cm rearward against 3.0 cm; the head-torso extension "
            "peaks at 20.0 deg against 14.0 deg.") in page
    assert "Headrest far (tests 6 and 14)" in page
    assert pdf_violations(out / "report.pdf") == []


def _effect(df, crit, upper=None):
    d = df if upper is None else df[df["k_upper"] == upper]
    return d.loc[d["k_joint"] == "stiff", crit].mean() - d.loc[d["k_joint"] == "soft", crit].mean()


def test_the_joint_is_taken_apart_with_the_cells_out_of_the_head_s_reach(tmp_path):
    """The matrix's out_of_reach.csv (the same cells, the head never meeting the headrest) gives the joint's
    effect without the headrest beside its effect with it: a table in the joint's appendix, its numbers in the
    conclusions; a file in which the head still met the headrest is not used, and the report says why."""
    table = _study_table()
    inputs = _inputs(tmp_path, table)
    _histories(table).to_csv(tmp_path / "matrix" / "histories.csv", index=False)
    free = table.copy()
    free.loc[free["k_joint"] == "stiff", "head_angle"] += 10.0
    free.loc[free["k_joint"] == "stiff", "my_inf"] -= 12.0
    free = free.assign(headrest_contact_time=float("nan"), headrest_distance=0.3)
    free.to_csv(tmp_path / "matrix" / "out_of_reach.csv", index=False)
    out = tmp_path / "out"
    doc = _make(inputs, out)
    page = re.sub(r"\s+", " ", html.unescape((out / "report.html").read_text()).replace("\xa0", " "))
    f = {c: f"{_effect(free, c):+.1f}" for c in ("head_angle", "my_inf", "my_sup")}
    assert f["my_inf"].startswith("-")  # shown with a minus sign
    f["my_inf"] = "\u2212" + f["my_inf"][1:]
    assert ("With the headrest out of the head's reach (the same cells, the headrest 30 cm behind the head; "
            "Table ") in page
    assert (f"stiffening the joint changes the head angle by {f['head_angle']} deg, My-inf by {f['my_inf']} N m and "
            f"My-sup by {f['my_sup']} N m (the head angle {_effect(free, 'head_angle', 'soft'):+.1f} deg behind a "
            f"soft upper seatback, {_effect(free, 'head_angle', 'stiff'):+.1f} deg behind a stiff one); with it in "
            f"reach {_effect(table, 'head_angle'):+.1f} deg") in page
    assert "have the study's sign on average" not in page  # My-inf has the other sign out of reach
    reach = [b for b in {s.id: s for s in doc.sections}["joint_mechanism"].blocks
             if getattr(b, "id", "") == "joint_reach"]
    assert len(reach) == 1 and len(reach[0].data) == 9  # three criteria: all cells, soft and stiff upper seatback
    assert pdf_violations(out / "report.pdf") == []
    free.loc[free["test"] == 3, "headrest_contact_time"] = 0.09
    free.to_csv(tmp_path / "matrix" / "out_of_reach.csv", index=False)
    out2 = tmp_path / "out2"
    doc = _make(inputs, out2)
    page = re.sub(r"\s+", " ", html.unescape((out2 / "report.html").read_text()).replace("\xa0", " "))
    assert "With the headrest out of the head's reach" not in page
    assert "the head still reached the headrest in test(s) 3, so it is not the matrix without the headrest" in page
    assert not [b for b in {s.id: s for s in doc.sections}["joint_mechanism"].blocks
                if getattr(b, "id", "") == "joint_reach"]


def test_the_first_page_says_how_conclusion_3_fares_without_the_headrest(tmp_path):
    """Conclusion 3 not reproduced, and with the headrest out of the head's reach its effects (stiff upper
    seatback) have the study's signs: one line under the first page's conclusions says so, with those numbers."""
    from pipeline.document.model import fmt

    study = _study_table()
    table = study.copy()
    stiff = table["k_joint"] == "stiff"
    table.loc[stiff, ["head_angle", "my_inf", "my_sup"]] -= 20.0  # the joint's effects turned
    inputs = _inputs(tmp_path, table)
    study.assign(headrest_contact_time=float("nan"), headrest_distance=0.3).to_csv(
        tmp_path / "matrix" / "out_of_reach.csv", index=False)
    out = tmp_path / "out"
    doc = _make(inputs, out)
    shown = {c: fmt(_effect(study, c, "stiff"), "Nm" if c != "head_angle" else "deg", True)[0]
             for c in ("my_sup", "my_inf", "head_angle")}
    line = (f"Conclusion 3 with the headrest out of the head's reach (the same cells): My-sup {shown['my_sup']} N m, "
            f"My-inf {shown['my_inf']} N m, head angle {shown['head_angle']} deg, the study's signs; the headrest, "
            "riding on the yielding seatback, turns them")
    front = " ".join(getattr(b, "text", "") for b in doc.front.blocks)
    assert line in re.sub(r"\s+", " ", front)
    pdf = pymupdf.open(out / "report.pdf")
    assert "Conclusion 3 with the headrest out of the head" in pdf[0].get_text()
    assert _contents_page(pdf) <= 2  # the summary still fits on pages 1 and 2
    # out of reach with the other sign on one of them: no such line
    study.assign(headrest_contact_time=float("nan"), headrest_distance=0.3, my_sup=0.0).to_csv(
        tmp_path / "matrix" / "out_of_reach.csv", index=False)
    doc = _make(inputs, tmp_path / "out2")
    assert "out of the head's reach" not in " ".join(getattr(b, "text", "") for b in doc.front.blocks)
    # only My-sup turned with the headrest in reach: the line says which
    one = study.copy()
    one.loc[one["k_joint"] == "stiff", "my_sup"] -= 20.0
    inputs = _inputs(tmp_path / "one", one)
    study.assign(headrest_contact_time=float("nan"), headrest_distance=0.3).to_csv(
        tmp_path / "one" / "matrix" / "out_of_reach.csv", index=False)
    doc = _make(inputs, tmp_path / "out3")
    assert "riding on the yielding seatback, turns My-sup's (" in " ".join(
        getattr(b, "text", "") for b in doc.front.blocks)


def test_without_histories_the_joint_mechanism_says_why_it_is_not_drawn(study):
    page = re.sub(r"\s+", " ", html.unescape((study / "report.html").read_text()))
    assert "the matrix ran without its result cache" in page and 'id="fig-joint_mechanism"' not in page
    assert "histories.csv is absent (the matrix writes it from its result cache)" in page


def test_histories_without_rows_say_the_matrix_ran_without_its_cache(tmp_path):
    from pipeline.matrix import HISTORY

    table = _study_table()
    inputs = _inputs(tmp_path, table)
    pd.DataFrame(columns=["test", "k_joint", "d_x", "k_lower", "k_upper", "t", *HISTORY]).to_csv(
        tmp_path / "matrix" / "histories.csv", index=False)
    doc = _make(inputs, tmp_path / "out")
    assert "holds no time histories: the matrix ran without its result cache" in \
        {s.id: s for s in doc.sections}["joint_mechanism"].not_run


def test_the_mini_sled_on_another_seat_is_reported_beside_the_assumed_one(tmp_path):
    inputs = _inputs(tmp_path, _study_table())
    d = json.loads((tmp_path / "neck" / "details.json").read_text())
    d["minisled"] = {"setup": {"necks": ["hybrid3", "rid3"], "modes": ["production", "locked", "rigid"]},
                     "separation": {"hybrid3": {"mean": 1.25}, "rid3": {"mean": 0.73}}, "finding_reproduced": False,
                     "alternatives": {"rigid_seat": {"overrides": ["seatback.recliner_stiffness=1.0e6"],
                                                     "separation": {"hybrid3": {"mean": 0.31}, "rid3": {"mean": 0.36}},
                                                     "finding_reproduced": True}}}
    (tmp_path / "neck" / "details.json").write_text(json.dumps(d))
    _make(inputs, tmp_path / "out")
    page = re.sub(r"\s+", " ", html.unescape((tmp_path / "out" / "report.html").read_text()).replace("\xa0", " "))
    assert "is 1.25 for the Hybrid III neck, 0.73 for the RID3 replica: the study's finding that the RID neck " \
           "separates them better is not reproduced" in page
    assert "seatback.recliner_stiffness" not in page[: page.index("Appendix A")]  # the override: provenance only
    assert "on a rigid seat whose seatback does not turn under the headrest " \
           "separate the headrests by 0.31 for the Hybrid III neck, 0.36 for the RID3 replica, so the finding is " \
           "reproduced there" in page


def _trends(folder: Path, table: pd.DataFrame, shift: float = 0.0):
    """pipeline.trends' outputs for a matrix table (its effects as the model's, `shift` added to them all), the
    points made up: every effect at the model's value times a factor from 0.5 to 1.5, and for the K-joint's
    effect on the head angle a spread across zero that `a` decides."""
    import numpy as np

    from pipeline import study as st
    from pipeline.trends import _figure, analyse, effects_of, headline

    folder.mkdir(parents=True)
    model = {k: v + shift for k, v in effects_of(table).items()}
    ref = effects_of(pd.read_csv(REF / "paper_table1.csv"))
    a = np.linspace(0.0, 1.0, 20)
    rows = {"point": range(20), "a": a, "failed": [False] * 20}
    rows.update({k: v * (0.5 + a) for k, v in model.items()})
    rows["head_angle:k_joint"] = 4.0 * a - 3.0  # the study's sign (+) at a > 3/4
    samples = pd.DataFrame(rows)
    eff, _ = analyse(samples, ["a"], ref, model, 0.9)
    eff.to_csv(folder / "effects.csv", index=False)
    d = {"inputs": {"a": {"keys": ["x.a"], "bounds": [1.0, 20000.0], "log": True, "unit": "N/m",
                          "reason": "a made-up input"}}, **headline(eff, 20, 0, 0.9)}
    (folder / "details.json").write_text(json.dumps(d))
    _figure(eff, folder / "trends.png")
    return st


def test_the_trends_robustness_is_reported_with_its_shares(tmp_path):
    table = _study_table()
    inputs = _inputs(tmp_path, table)
    _trends(tmp_path / "trends", table)
    inputs["trends"] = tmp_path / "trends"
    doc = _make(inputs, tmp_path / "out")
    sec = {s.id: s for s in doc.sections}["trends"]
    assert sec.appendix and not sec.not_run
    page = re.sub(r"\s+", " ", html.unescape((tmp_path / "out" / "report.html").read_text()).replace("\xa0", " "))
    assert "20 points of a Latin hypercube over 1 of those inputs" in page and "1 to 20 000 N/m (log scale)" in page  # (its thin space made a space)
    # the K-joint's effect on the head angle: 4a - 3 > 0 at 5 of the 20 points
    assert "The recliner's (K-joint) effect has the study's sign on the head angle at 25% of them (-2.8 to +0.8 deg, " \
           "the study +0.9)" in page
    assert "joint's effect has the study's sign on the head angle at 25% of them" in page  # the conclusions' gist
    assert pdf_violations(tmp_path / "out" / "report.pdf") == []


def test_trends_of_another_matrix_are_not_reported(tmp_path):
    table = _study_table()
    inputs = _inputs(tmp_path, table)
    _trends(tmp_path / "trends", table, shift=1.0)  # its model effects are not this matrix's
    inputs["trends"] = tmp_path / "trends"
    doc = _make(inputs, tmp_path / "out")
    assert "rerun pipeline.trends after the matrix" in {s.id: s for s in doc.sections}["trends"].not_run


def test_the_extension_split_at_headrest_contact_is_summed_up_and_tabled(tmp_path):
    table = _study_table().astype({"head_angle": float})
    table["head_angle_at_contact"] = (0.5 * table["head_angle"]).where(table["head_angle"] > 0, -1.0)
    table["head_angle_after_contact"] = table["head_angle"] - table["head_angle_at_contact"].clip(lower=0.0)
    table["head_angle_time"] = 0.1  # every peak while the head is on the headrest (contact ends at 0.15 s)
    table.loc[table["test"] == 16, ["head_angle_at_contact", "head_angle_after_contact", "headrest_contact_start"]] \
        = None  # a cell whose head never meets the headrest
    out = tmp_path / "out"
    doc = _make(_inputs(tmp_path, table), out)
    page = re.sub(r"\s+", " ", html.unescape((out / "report.html").read_text()).replace("\xa0", " "))
    share = round(100 * table["head_angle_after_contact"].sum() / table["head_angle"][table["test"] != 16].sum())
    assert (f"Of the extension, the head gains 0.0 to 22.5 deg after it meets the headrest ({share} % of the peaks "
            "summed over the 15 cells with contact;") in page
    assert ("Where the study's peak is 0 deg (tests 1, 3, 4, 9 and 11), the head meets the headrest here "
            "with -1.0 deg and gains 0.0 deg after it: it arrives without extension and peaks on the headrest") in page
    details = {s.id: s for s in doc.sections}["details"]
    split = next(b for b in details.blocks if getattr(b, "id", "") == "extension_split")
    assert len(split.data) == 16 and "head_angle_study" in split.data.columns
    assert pdf_violations(out / "report.pdf") == []


def test_a_matrix_without_the_split_reports_none(study):
    page = (study / "report.html").read_text()
    assert "Of the extension, the head gains" not in page and "split at the head's first contact" not in page


def test_a_peak_after_the_head_has_left_the_headrest_is_not_called_the_headrest_s():
    from pipeline.sections.matrix import split_summary

    side = pd.DataFrame({"test": [1, 2], "head_angle": [6.0, 20.0], "head_angle_study": [0.0, 8.0],
                         "head_angle_at_contact": [-1.0, 5.0], "head_angle_after_contact": [6.0, 15.0],
                         "headrest_contact_end": [0.15, 0.15], "head_angle_time": [0.10, 0.12]})
    assert "peaks on the headrest" in split_summary(side)
    side.loc[0, "head_angle_time"] = 0.18  # test 1 peaks in the rebound, after leaving the headrest
    text = split_summary(side)
    assert "peaks on the headrest" not in text and text.endswith("(test 1), the head meets the headrest here with "
                                                                 "-1.0 deg and gains 6.0 deg after it.")
    assert "gains 6.0 to 15.0 deg after it meets the headrest (81 % of the peaks summed over the 2 cells" in text


def _body_text(pdf_path: Path) -> str:
    doc = pymupdf.open(pdf_path)
    first_appendix = next(page for _, title, page in doc.get_toc() if title.startswith("Appendix"))
    return re.sub(r"\s+", " ", " ".join(doc[i].get_text() for i in range(first_appendix - 1)))


def test_the_body_holds_no_config_key_module_name_file_path_or_hash(study):
    """Config keys, module names, file paths and the commit belong to the provenance appendix, not the body."""
    body = _body_text(study / "report.pdf")
    for pattern in (r"conf/", r"\bpipeline\.\w", r"\bmodels\.\w", r"\b\w+\.(?:yaml|py|csv|json)\b",
                    r"\b[\w.]+=\S", r"\b[0-9a-f]{10}\b"):
        assert not re.search(pattern, body), (pattern, re.search(pattern, body))


def test_every_reference_is_listed_and_cited_in_the_text(study):
    """The references section lists the sources of pipeline/document/references.py, the study by its title, and
    the text cites each where it leans on it ([n]); a citation of an unlisted source is an error."""
    from pipeline.document.model import Document, Paragraph, Section
    from pipeline.document.references import REFERENCES

    body = _body_text(study / "report.pdf")
    listing = body[body.index("References This section shows"):]
    text = body[: body.index("References This section shows")]
    assert "Modelling and analysis of interactions between occupant, seatback and headrest in rear impact" in listing
    assert "neither its authors nor its venue" in listing
    for n in range(1, len(REFERENCES) + 1):
        assert f"[{n}]" in listing
    cited = {int(n) for n in re.findall(r"\[(\d+)\]", text)}
    # the study's own sections cite the study, the neck, the criteria and the filters; the ISO/TS 18571 rating is
    # cited where the sled comparison has it (not in this fixture)
    assert cited >= {list(REFERENCES).index(k) + 1 for k in ("study", "mertz", "tarriere", "svensson", "j211",
                                                              "iso6487", "bostrom", "schmitt", "euroncap")}
    with pytest.raises(KeyError, match="no_such_source"):
        Document("t", "s", "h", Section("f", "F", [Paragraph("see {cite:no_such_source}")]), []).finish()


def test_the_two_seatback_models_are_called_a_comparison_with_their_iso_rating(tmp_path):
    """The sled runs compare one seatback model with the other (no test curves): the summary calls it a
    model-to-model comparison and gives the ISO/TS 18571 rating of one against the other when the stage rated it."""
    inputs = _inputs(tmp_path, _study_table())
    sc = pd.read_csv(tmp_path / "sled" / "sled_comparison.csv").assign(iso_rating=[0.62, 0.88])
    sc.to_csv(tmp_path / "sled" / "sled_comparison.csv", index=False)
    doc = _make(inputs, tmp_path / "out")
    items = " ".join(" ".join(b.items) for b in doc.front.blocks if hasattr(b, "items")).replace("\xa0", " ")
    assert "Model-to-model comparison (Section 3; no test curves available)" in items
    assert "rated against each other by ISO/TS 18571 [8], their 2 channels score 0.62 to 0.88 (mean 0.75" in items
    assert "Verification (Section 3): the 2 component rigs reproduce their own input curves" in items
