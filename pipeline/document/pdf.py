"""The report as a PDF: the content model (pipeline/document/model.py) laid out by ReportLab's platypus on A4.

Flowing text, tables that split across pages with their header rows repeated, figures scaled to the text
width (SVG figures converted by svglib stay vector graphics; PNG figures are embedded as they are), a table of
contents with links and PDF bookmarks, a running header and "page n of N" on every page but the first. The
fonts are the DejaVu family that matplotlib ships (no system fonts needed), embedded in the file.
"""
from __future__ import annotations

import os
from pathlib import Path
from xml.sax.saxutils import escape

from reportlab.lib import colors
from reportlab.lib.enums import TA_LEFT, TA_RIGHT
from reportlab.lib.pagesizes import A4
from reportlab.lib.styles import ParagraphStyle
from reportlab.lib.units import mm
from reportlab.pdfbase import pdfmetrics
from reportlab.pdfbase.ttfonts import TTFont
from reportlab.platypus import (
    BaseDocTemplate,
    CondPageBreak,
    Flowable,
    Frame,
    Image,
    KeepTogether,
    PageBreak,
    PageTemplate,
    Paragraph,
    Preformatted,
    Spacer,
    Table,
    TableStyle,
)
from reportlab.platypus.doctemplate import ActionFlowable
from reportlab.platypus.tableofcontents import TableOfContents

from pipeline.document.model import Bullets, Code, Document, Figure, Heading
from pipeline.document.model import Paragraph as P
from pipeline.document.model import Table as T

PAGE_W, PAGE_H = A4
MARGIN_L = MARGIN_R = 18 * mm
MARGIN_T, MARGIN_B = 20 * mm, 17 * mm
TEXT_W = PAGE_W - MARGIN_L - MARGIN_R
TEXT_H = PAGE_H - MARGIN_T - MARGIN_B
HEADER_Y = PAGE_H - 11 * mm      # baseline of the running header
FOOTER_Y = 9 * mm                # baseline of the page number


def content_box() -> tuple[float, float, float, float]:
    """The text frame (x0, y0, x1, y1) in points from the top-left corner, as PyMuPDF measures a page."""
    return MARGIN_L, MARGIN_T, PAGE_W - MARGIN_R, PAGE_H - MARGIN_B


INK, MUTED, ACCENT = colors.HexColor("#1c1c1c"), colors.HexColor("#6b6b6b"), colors.HexColor("#1f5fa8")
RULE, HEAD, ZEBRA, GROUP = (colors.HexColor(c) for c in ("#c9ced6", "#e9edf3", "#f6f7f9", "#eef1f5"))
CLASS_COLOURS = {"good": colors.HexColor("#1b7a33"), "bad": colors.HexColor("#b3261e"), "muted": MUTED}

_FONTS = False


def _fonts() -> None:
    """The DejaVu family from matplotlib's data, registered for ReportLab and for svglib's text."""
    global _FONTS
    if _FONTS:
        return
    import matplotlib
    from reportlab.lib.fonts import addMapping
    from svglib import fonts as svgfonts

    ttf = Path(matplotlib.get_data_path()) / "fonts" / "ttf"
    svgfonts.register_font("DejaVu Sans", str(ttf / "DejaVuSans.ttf"), rlgFontName="DejaVuSans")
    for name in ("DejaVuSans-Bold", "DejaVuSans-Oblique", "DejaVuSansMono"):
        pdfmetrics.registerFont(TTFont(name, str(ttf / f"{name}.ttf")))
    for bold, italic, name in ((0, 0, "DejaVuSans"), (1, 0, "DejaVuSans-Bold"), (0, 1, "DejaVuSans-Oblique"),
                               (1, 1, "DejaVuSans-Bold")):
        addMapping("DejaVuSans", bold, italic, name)
    _FONTS = True


def _styles() -> dict[str, ParagraphStyle]:
    base = ParagraphStyle("body", fontName="DejaVuSans", fontSize=8.8, leading=12.2, textColor=INK, spaceAfter=4)
    s = {"body": base,
         "lead": ParagraphStyle("lead", base, textColor=ACCENT, fontSize=9.2, leading=12.6, spaceAfter=5),
         "note": ParagraphStyle("note", base, textColor=MUTED, fontSize=8.2, leading=11),
         "small": ParagraphStyle("small", base, fontSize=8, leading=10.5),
         "title": ParagraphStyle("title", base, fontName="DejaVuSans-Bold", fontSize=15, leading=19, spaceAfter=3),
         "subtitle": ParagraphStyle("subtitle", base, textColor=MUTED, fontSize=7.8, leading=10, spaceAfter=4),
         "h1": ParagraphStyle("h1", base, fontName="DejaVuSans-Bold", fontSize=13, leading=17, spaceBefore=10,
                              spaceAfter=5, keepWithNext=1),
         "h2": ParagraphStyle("h2", base, fontName="DejaVuSans-Bold", fontSize=9.6, leading=12.5, spaceBefore=6,
                              spaceAfter=2.5, textColor=ACCENT, keepWithNext=1),
         "caption": ParagraphStyle("caption", base, fontSize=8, leading=10.4, spaceBefore=2, spaceAfter=8),
         "tcaption": ParagraphStyle("tcaption", base, fontSize=8, leading=10.4, spaceBefore=0, spaceAfter=0),
         "bullet": ParagraphStyle("bullet", base, leftIndent=10, bulletIndent=1, spaceAfter=2),
         "code": ParagraphStyle("code", base, fontName="DejaVuSansMono", fontSize=6.8, leading=8.4),
         "toc0": ParagraphStyle("toc0", base, fontSize=9.5, leading=15, leftIndent=4)}
    return s


FRONT_MIN = 8.6  # pt: no text of the summary (its tables and captions too) smaller than this
BAND_PT = 7.6    # pt: the running header and the page number (counted with the text of every page)


def _compact(st: dict) -> dict:
    """The summary's styles: the same faces, tighter lines, and no text under FRONT_MIN (the first pages are the
    ones read on paper)."""
    out = dict(st)
    for k in ("body", "lead", "bullet", "caption", "tcaption", "note", "small", "subtitle"):
        s = st[k]
        size = max(FRONT_MIN, s.fontSize - 0.2)
        out[k] = ParagraphStyle(f"{k}-front", s, fontSize=size, leading=size * 1.3, bulletFontSize=size,
                                spaceAfter=max(0, s.spaceAfter - 1.5))
    out["h2"] = ParagraphStyle("h2-front", st["h2"], spaceBefore=4, spaceAfter=1.5)
    out["table"] = out["table_small"] = FRONT_MIN
    return out


def _p(text: str, style: ParagraphStyle) -> Paragraph:
    return Paragraph(escape(str(text)), style)


class _Heading(Paragraph):
    """A section heading: the table of contents, the bookmarks and the running header follow it."""

    def __init__(self, text, style, key, toc=True):
        super().__init__(escape(text), style)
        self.key, self.title, self.toc = key, text, toc


class _Figure(Flowable):
    """A figure drawn only from the second layout pass on: the first pass (which only collects the page
    numbers of the contents, see render_pdf) needs its size, not its thousands of paths."""

    def __init__(self, inner):
        super().__init__()
        self.inner, self.hAlign = inner, "CENTER"

    def wrap(self, aw, ah):
        self.width, self.height = self.inner.wrap(aw, ah)
        return self.width, self.height

    def draw(self):
        if getattr(getattr(self.canv, "_doctemplate", None), "layout_pass", 2) > 1:
            self.inner.drawOn(self.canv, 0, 0)


class _Doc(BaseDocTemplate):
    def __init__(self, path, doc: Document, **kw):
        super().__init__(str(path), pagesize=A4, leftMargin=MARGIN_L, rightMargin=MARGIN_R, topMargin=MARGIN_T,
                         bottomMargin=MARGIN_B, title=doc.title, author="whiplash-seat-study",
                         subject=doc.subtitle, invariant=1, **kw)  # invariant: no creation date, no random
        # document id; the same content gives the same bytes (dvc.yaml's head comment)
        self.model, self.section, self.page_first, self.layout_pass, self._carried = doc, "", None, 0, ""
        frame = Frame(MARGIN_L, MARGIN_B, TEXT_W, TEXT_H, id="text", leftPadding=0, rightPadding=0, topPadding=0,
                      bottomPadding=0)
        self.addPageTemplates([PageTemplate("page", [frame], onPageEnd=self._decorate)])

    def build(self, *a, **kw):
        """One layout pass; the page count of the previous pass gives "page n of N" (the passes lay out
        alike: the first only lacks the contents' page numbers)."""
        self.layout_pass += 1
        self.section, self.page_first, self._carried = "", None, ""
        self.total_pages = getattr(self, "_pages_last_pass", 0)
        out = super().build(*a, **kw)
        self._pages_last_pass = self.page
        return out

    def handle_pageBegin(self):
        self.page_first, self.page_used = None, False
        super().handle_pageBegin()

    def afterFlowable(self, flowable):
        if isinstance(flowable, (Spacer, CondPageBreak, PageBreak, ActionFlowable)):
            return  # not content: does not make the page's first heading
        if not self.__dict__.get("page_used") and isinstance(flowable, _Heading):
            self.page_first = flowable.title  # the page opens with this section
        self.page_used = True
        if isinstance(flowable, _Heading):
            self.section = flowable.title
            self.canv.bookmarkPage(flowable.key)
            if flowable.toc:
                self.canv.addOutlineEntry(flowable.title, flowable.key, 0)
                self.notify("TOCEntry", (0, flowable.title, self.page, flowable.key))

    def _decorate(self, canv, doc):
        """The running header: the document on the left, on the right the section the page opens with (the
        one it continues, or the one whose heading stands at its top)."""
        section = self.page_first or self._carried
        self._carried = self.section
        if doc.page == 1:
            return
        canv.saveState()
        canv.setFont("DejaVuSans", BAND_PT)
        canv.setFillColor(MUTED)
        canv.drawString(MARGIN_L, HEADER_Y, self.model.running_header)
        canv.drawRightString(PAGE_W - MARGIN_R, HEADER_Y, _fit(section, "DejaVuSans", BAND_PT, TEXT_W * 0.45))
        canv.drawRightString(PAGE_W - MARGIN_R, FOOTER_Y, f"page {doc.page} of {self.total_pages}"
                             if self.total_pages else f"page {doc.page}")
        canv.setStrokeColor(RULE)
        canv.setLineWidth(0.5)
        canv.line(MARGIN_L, HEADER_Y - 3, PAGE_W - MARGIN_R, HEADER_Y - 3)
        canv.restoreState()


def _fit(text: str, font: str, size: float, width: float) -> str:
    while text and pdfmetrics.stringWidth(text, font, size) > width:
        text = text[:-2] + "…" if not text.endswith("…") else text[:-2] + "…"
    return text


def _figure(f: Figure, st, max_h: float, vector: bool):
    path = Path(f.raster if f.raster and not vector else f.path)
    width = TEXT_W * min(max(f.width, 0.1), 1.0)
    if path.suffix.lower() == ".svg":
        from svglib.svglib import svg2rlg

        d = svg2rlg(str(path))
        w0, h0 = d.width, d.height
        s = min(width / w0, max_h / h0)
        d.scale(s, s)
        d.width, d.height = w0 * s, h0 * s
        flow = _Figure(d)
    else:
        from reportlab.lib.utils import ImageReader

        iw, ih = ImageReader(str(path)).getSize()
        s = min(width / iw, max_h / ih)
        flow = _Figure(Image(str(path), width=iw * s, height=ih * s))
    cap = Paragraph(f"<b>Figure {f.number}.</b> {escape(f.caption)}", st["caption"])
    return KeepTogether([Spacer(1, 3), flow, cap])


class _Row:
    """One row of a laid-out table: kind caption | groups | header | group | data, and its flowables."""

    def __init__(self, kind, cells, label=""):
        self.kind, self.cells, self.label = kind, cells, label


class _Table(Table):
    """A table whose caption and header repeat on every page it runs over, and whose rows after a page break
    are headed by their group again ("... (continued)"), so no row is read without its caption, header or
    group."""

    def __init__(self, *args, spec=None, widths=None, group_style=None, n_head=0, **kw):
        if spec is None:  # made by Table.split itself (its parts are only measured here)
            self.spec = None
            super().__init__(*args, **kw)
            return
        rows = spec
        self.spec, self.widths_, self.group_style, self.n_head = rows, widths, group_style, n_head
        n = len(widths)
        style = [("VALIGN", (0, 0), (-1, -1), "TOP"), ("LEFTPADDING", (0, 0), (-1, -1), 3),
                 ("RIGHTPADDING", (0, 0), (-1, -1), 3), ("TOPPADDING", (0, 0), (-1, -1), 1.6),
                 ("BOTTOMPADDING", (0, 0), (-1, -1), 2.2)]
        zebra = 0
        for r, row in enumerate(rows):
            if row.kind == "caption":
                style += [("SPAN", (0, r), (-1, r)), ("LEFTPADDING", (0, r), (0, r), 0),
                          ("BOTTOMPADDING", (0, r), (-1, r), 3.5)]
            elif row.kind == "groups":
                style.append(("BACKGROUND", (0, r), (-1, r), HEAD))
                j = 0
                for span, label in row.label:
                    if span > 1:
                        style.append(("SPAN", (j, r), (j + span - 1, r)))
                    if label:
                        style.append(("LINEBELOW", (j, r), (j + span - 1, r), 0.4, RULE))
                    j += span
            elif row.kind == "header":
                style += [("BACKGROUND", (0, r), (-1, r), HEAD),
                          ("LINEBELOW", (0, r), (-1, r), 0.8, colors.HexColor("#8b94a3"))]
            elif row.kind == "group":
                style += [("SPAN", (0, r), (-1, r)), ("BACKGROUND", (0, r), (-1, r), GROUP)]
                zebra = 0
            else:
                if zebra % 2:
                    style.append(("BACKGROUND", (0, r), (-1, r), ZEBRA))
                style.append(("LINEBELOW", (0, r), (-1, r), 0.25, RULE))
                zebra += 1
        data = [row.cells + [""] * (n - len(row.cells)) for row in rows]
        super().__init__(data, colWidths=widths, repeatRows=n_head, style=TableStyle(style), hAlign="LEFT")

    def split(self, availWidth, availHeight):
        parts = super().split(availWidth, availHeight)
        if self.spec is None or len(parts) != 2:
            return parts
        k = len(parts[0]._cellvalues)
        first, rest = self.spec[:k], self.spec[k:]
        while len(first) > self.n_head and first[-1].kind == "group":  # no group heading alone at a page foot
            rest.insert(0, first.pop())
        if len(first) <= self.n_head:
            return []
        if rest and rest[0].kind != "group":
            label = next((r.label for r in reversed(first) if r.kind == "group"), None)
            if label is not None:
                text = label if label.endswith("(continued)") else f"{label} (continued)"
                rest.insert(0, _Row("group", [Paragraph(escape(text), self.group_style)], text))
        make = lambda rows: _Table(spec=rows, widths=self.widths_, group_style=self.group_style,  # noqa: E731
                                   n_head=self.n_head)
        return [make(first), make(self.spec[:self.n_head] + rest)]


def _table(t: T, st) -> list:
    size = st.get("table_small", 7.5) if t.small else st.get("table", 7.8)
    leading = size * 1.24
    cell = ParagraphStyle("cell", st["body"], fontSize=size, leading=leading, spaceAfter=0)
    right = ParagraphStyle("cellr", cell, alignment=TA_RIGHT)
    head = ParagraphStyle("head", cell, fontName="DejaVuSans-Bold")
    headr = ParagraphStyle("headr", head, alignment=TA_RIGHT)
    group = ParagraphStyle("group", head, alignment=TA_LEFT)
    cols = list(t.columns.values())
    rows = t.rows()
    widths = _widths(t, rows, size)
    # the caption is the table's first row, repeated with the header on every page the table runs over, so a
    # table is never parted from its caption and may start low on a page
    spec = [_Row("caption", [Paragraph(f"<b>Table {t.number}.</b> {escape(t.caption)}", st["tcaption"])])]
    if t.header_groups:
        cells = []
        for label, span in t.header_groups:
            cells += [Paragraph(escape(label), ParagraphStyle("hg", head, alignment=1))] + [""] * (span - 1)
        spec.append(_Row("groups", cells, [(span, label) for label, span in t.header_groups]))
    spec.append(_Row("header", [Paragraph(escape(c.header), headr if c.numeric else head) for c in cols]))
    n_head = len(spec)
    styles = {}
    for g, cells in rows:
        if g is not None:
            spec.append(_Row("group", [Paragraph(escape(g), group)], g))
        row = []
        for c in cells:
            key = (c.align, c.cls)
            if key not in styles:
                base = right if c.align == "right" else cell
                styles[key] = ParagraphStyle(f"c{len(styles)}", base, textColor=CLASS_COLOURS.get(c.cls, INK),
                                             fontName="DejaVuSans-Bold" if c.cls in ("good", "bad", "strong")
                                             else "DejaVuSans")
            row.append(Paragraph(escape(c.text), styles[key]))
        spec.append(_Row("data", row))
    out = [Spacer(1, 3), _Table(spec=spec, widths=widths, group_style=group, n_head=n_head)]
    if t.note:
        out.append(_p(t.note, st["note"]))
    out.append(Spacer(1, 6))
    return out


def _widths(t: T, rows, size: float) -> list[float]:
    """Column widths over the text width, in the proportions the table asks for, but none narrower than its
    longest header word, its longest number or its longest word (so no word or value is broken)."""
    pad = 6.5
    cols = list(t.columns.values())
    need = []
    for j, c in enumerate(cols):
        words = c.header.split() or [""]
        w = max(pdfmetrics.stringWidth(x, "DejaVuSans-Bold", size) for x in words)
        for _, cells in rows:
            text = cells[j].text
            bold = "DejaVuSans-Bold" if cells[j].cls in ("good", "bad", "strong") else "DejaVuSans"
            parts = [text] if c.numeric or len(text) <= 14 else text.split()
            w = max(w, max((pdfmetrics.stringWidth(x, bold, size) for x in parts), default=0))
        need.append(w + pad)
    want = t.widths()
    total = sum(want)
    widths = [TEXT_W * x / total for x in want]
    for _ in range(len(cols)):
        short = [j for j in range(len(cols)) if widths[j] < need[j] - 0.01]
        if not short:
            break
        for j in short:
            widths[j] = need[j]
        free = [j for j in range(len(cols)) if widths[j] > need[j] + 0.01]
        excess = sum(widths) - TEXT_W
        room = sum(widths[j] - need[j] for j in free)
        if room <= 0:
            break
        for j in free:
            widths[j] -= excess * (widths[j] - need[j]) / room
    if sum(widths) > TEXT_W + 0.5:
        s = TEXT_W / sum(widths)  # too many columns for the page: everything narrower (words may wrap)
        widths = [w * s for w in widths]
    return widths


def _blocks(blocks, st, max_fig_h: float, vector: bool = True) -> list:
    out = []
    for b in blocks:
        if isinstance(b, P):
            out.append(_p(b.text, st.get(b.style, st["body"])))
        elif isinstance(b, Bullets):
            mark = None if b.style == "numbered" else "•"  # numbered items carry their number
            out += [Paragraph(escape(i), st["bullet"], bulletText=mark) for i in b.items]
            out.append(Spacer(1, 2))
        elif isinstance(b, Heading):
            out.append(_p(b.text, st["h2"]))
        elif isinstance(b, Code):
            chars = int(TEXT_W / (0.602 * st["code"].fontSize))
            out.append(Preformatted(b.text, st["code"], maxLineLength=chars, newLineChars=""))
        elif isinstance(b, T):
            out += _table(b, st)
        elif isinstance(b, Figure):
            out.append(_figure(b, st, max_fig_h, vector))
        else:
            raise TypeError(f"no PDF layout for {type(b).__name__}")
    return out


def render_pdf(doc: Document, path: Path, vector_stage_figures: bool = False) -> None:
    """Lay the document out into `path`. The report's own figures are SVG and stay vector graphics; a stage's
    figure that comes as SVG and PNG is embedded as its PNG unless `vector_stage_figures` (converting the
    stages' SVG, whose text is drawn glyph by glyph, costs seconds)."""
    _fonts()
    st = _styles()
    compact = _compact(st)
    front = [_p(doc.title, st["title"]), _p(doc.subtitle, compact["subtitle"]), Spacer(1, 2)]
    front += _blocks(doc.front.blocks, compact, max_fig_h=TEXT_H * 0.24)
    while isinstance(front[-1], Spacer):
        front.pop()
    # the summary flows over its pages at its own size (never scaled down), the contents on a page of their own
    story = [*front, PageBreak(), _Heading("Contents", st["h1"], "contents", toc=False)]
    toc = TableOfContents(dotsMinLevel=0)
    toc.levelStyles = [st["toc0"]]
    # the first pass lays the contents out with their titles and placeholder pages, so the second pass, which
    # has the pages, lays out alike and ends the build
    toc._entries = [(0, s.heading, 0, f"sec-{s.id}") for s in doc.sections]
    story += [toc, Spacer(1, 10)]
    for s in doc.sections:
        if s.number == "A" and s.appendix or (s.appendix and s is doc.sections[0]):
            story.append(PageBreak())
        else:
            story.append(CondPageBreak(TEXT_H * 0.22))
        story.append(_Heading(s.heading, st["h1"], f"sec-{s.id}"))
        story += _blocks(s.blocks, st, max_fig_h=TEXT_H * 0.62, vector=vector_stage_figures)
    pdf = _Doc(path, doc)
    pdf.multiBuild(story)
    os.utime(path, None)
