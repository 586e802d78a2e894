"""The well-plan report: its sections in order (limits and warnings first), the contents,
every operation, the broomstick, the AOT explained, the case-study figures, the glossary; the
PDF with the same content page by page; it runs no model; nothing half-written; the PDF
degrades to a note without WeasyPrint."""

import base64
import re
import sys
from html.parser import HTMLParser
from pathlib import Path

import pytest
from typer.testing import CliRunner

import aotdrag
from aotdrag import report
from aotdrag.analysis import plan as plan_mod
from aotdrag.errors import InputError

EXAMPLES = Path(aotdrag.__file__).parent / "examples"
VOID = {"meta", "img", "br", "hr", "link", "input", "source", "col", "wbr"}
CASE_STUDY_FIGURES = ["weight_transfer", "trajectory", "profiles", "operations", "broomstick", "slide_aot",
                      "aot_friction", "aot_accuracy", "fig11", "fig12b", "fig13"]


class _Checker(HTMLParser):
    """Counts tags, collects ids, links, headings and text; checks every element closes."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.stack, self.counts, self.errors, self.images, self.text = [], {}, [], [], []
        self.ids, self.links, self.h2 = set(), [], []
        self._in_h2 = False

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        self.counts[tag] = self.counts.get(tag, 0) + 1
        if "id" in a:
            self.ids.add(a["id"])
        if tag == "a" and a.get("href", "").startswith("#"):
            self.links.append(a["href"][1:])
        if tag == "img":
            self.images.append(a)
        if tag == "h2":
            self._in_h2 = True
            self.h2.append("")
        if tag not in VOID:
            self.stack.append(tag)

    def handle_endtag(self, tag):
        if tag == "h2":
            self._in_h2 = False
        if not self.stack or self.stack[-1] != tag:
            self.errors.append(f"unexpected </{tag}> (open: {self.stack[-3:]})")
            return
        self.stack.pop()

    def handle_data(self, data):
        self.text.append(data)
        if self._in_h2:
            self.h2[-1] += data


def _parse(path):
    p = _Checker()
    p.feed(Path(path).read_text(encoding="utf-8"))
    p.close()
    return p


@pytest.fixture(scope="module")
def case_study(tmp_path_factory):
    out = tmp_path_factory.mktemp("report")
    stages = []
    plan = plan_mod.build(EXAMPLES / "case-study.yaml", fig11_step=100.0, fig12_step=300.0,
                          progress=stages.append)
    return plan, report.write_report(plan, out), out, stages


def test_case_study_report_sections_in_order(case_study):
    _plan, rep, out, stages = case_study
    assert {"run", "broomstick", "Fig. 11", "Fig. 12(b)", "Fig. 13"} <= set(stages)
    p = _parse(rep.html)
    assert not p.errors and not p.stack
    # contents first, then limits and warnings, then inputs ... glossary, versions
    assert p.h2[0] == "Contents" and p.h2[1] == "Limits and warnings"
    order = ["Limits and warnings", "Inputs", "Results", "Broomstick", "The AOT",
             "The AOT models against the coupled dynamics", "Case study: the paper's Figs. 11–13", "Glossary", "Model and constants"]
    assert [h for h in p.h2 if h in order] == order
    assert set(p.links) <= p.ids and len(p.links) >= len(order)   # contents links resolve
    assert rep.figures == CASE_STUDY_FIGURES
    assert p.counts["img"] == len(CASE_STUDY_FIGURES)
    for img in p.images:   # self-contained: every image is an embedded PNG
        assert base64.b64decode(img["src"].split(",", 1)[1])[:8] == b"\x89PNG\r\n\x1a\n"
    for name in rep.figures:
        assert (out / f"{name}.png").stat().st_size > 1000
        assert (out / f"{name}.svg").read_text().lstrip().startswith(("<?xml", "<svg"))
    assert p.counts["table"] == len(rep.tables)
    for name in rep.tables + ["fig12b", "fig13_tension", "profile", "slide_aot"]:
        assert (out / f"{name}.csv").stat().st_size > 0
    assert not list(out.glob(".tmp-*"))


def test_case_study_report_content(case_study):
    plan, rep, _out, _ = case_study
    text = " ".join(_parse(rep.html).text)
    # every operation, each with and without the AOT
    for mode in ("trip out", "trip in", "rotate off bottom", "slide", "drill rotating"):
        assert re.search(rf"<td>{mode}</td>", rep.html.read_text()), mode
    # the AOT's zone and model choice in plain words; the jargon explained
    assert "The AOT model is the paper's averaged-friction model" in text
    assert "zone length ∞" in text or re.search(r"vibrates [\d,]+ m of string", text)
    for term in ("λ_F", "wave", "∞", "lock-up"):
        assert re.search(rf"<td>[^<]*{re.escape(term)}[^<]*</td>", rep.html.read_text()), term
    # the warnings are the plan's, first; then the operating limits of analysis.limits
    assert plan.warnings and all(w["message"] in text for w in plan.warnings)
    lim = plan.limits
    assert lim is not None and lim.with_aot.wob_N > lim.without_aot.wob_N   # the AOT helps
    html = rep.html.read_text()
    first = html[html.index('id="warnings"'):html.index('id="inputs"')]
    assert "Operating limits" in first and "largest WOB" in first
    assert any(w["code"] == "helical_buckling" for w in plan.warnings)
    assert "Sim. AOT [klbf]" in text and "Eq. 11 α" in text and aotdrag.__version__ in text


def test_case_study_report_has_the_models_accuracy(case_study):
    """The section of the AOT models against the coupled dynamics: the case's model named,
    the summary of the shipped measurement in the case study's categories (one tool,
    Coulomb, moving, tool >= 100 m above the bit, slide) as table and CSV, the plot."""
    import pandas as pd

    from aotdrag.aot.models import accuracy
    plan, rep, out, _ = case_study
    html = rep.html.read_text()
    sec = html[html.index('id="aot-accuracy"'):html.index('id="case-study"')]
    text = " ".join(_parse(rep.html).text)
    assert "This case uses the averaged model" in text
    assert 'id="fig-aot_accuracy"' in sec and "aot_accuracy" in rep.tables
    summ = accuracy.summary(accuracy.load(), only=accuracy.labels(
        accuracy.case_categories(plan.case)))
    csv = pd.read_csv(out / "aot_accuracy.csv")
    assert list(dict.fromkeys(csv["category"])) == ["all", "1 tool", "Coulomb (mu_s = mu_d)",
                                                    "moving or rotating",
                                                    "lowest tool >= 100 m above the bit",
                                                    "mode: slide"]
    assert csv[["model", "category", "wells", "within"]].equals(
        summ[["model", "category", "wells", "within"]])
    one = summ[(summ["model"] == "averaged") & (summ["category"] == "1 tool")].iloc[0]
    assert f"1 tool: {one.within}/{one.wells} within 5 %" in text


def test_pdf_has_the_same_content_page_by_page(case_study):
    pypdf = pytest.importorskip("pypdf")
    _, rep, _out, _ = case_study
    if rep.pdf is None:
        pytest.skip("; ".join(rep.notes))
    reader = pypdf.PdfReader(str(rep.pdf))
    pages = [pg.extract_text() for pg in reader.pages]
    assert 10 <= len(pages) <= 30
    assert all(abs(float(pg.mediabox.width) - 595.3) < 1 for pg in reader.pages)   # A4
    assert "Contents" in pages[0]
    full = "\n".join(pages)
    for needle in ("Limits and warnings", "helical buckling", "Every operation",
                   "Broomstick", "Fig. 11", "Glossary", "Drill string, bit first"):
        assert needle in full, needle
    assert re.search(r"page 2 of \d+", pages[1])
    # the contents give the page of each section, and it is right
    m = re.search(r"Broomstick\s*\.*\s*(\d+)", pages[0])
    assert m and "Broomstick" in pages[int(m.group(1)) - 1]
    # real tables: the string table's components are there as text, one per row
    for comp in ("PDC", "Steerable mud motor", "MWD", "AOT"):
        assert re.search(r"\s+".join(comp.split()), full), comp   # a cell may wrap
    images = {name for pg in reader.pages
              for name in (pg["/Resources"].get("/XObject") or {})}   # shared resources
    assert len(images) == len(rep.figures)
    drawn = sum(len(re.findall(rb"/i\w+ Do", pg.get_contents().get_data()))
                for pg in reader.pages)
    assert drawn == len(rep.figures)          # each figure drawn once, on some page


def test_report_runs_no_model(tmp_path, monkeypatch):
    plan = plan_mod.build(EXAMPLES / "j-well.yaml")
    import aotdrag.analysis.broomstick
    import aotdrag.model

    def forbidden(*a, **k):
        raise AssertionError("the report ran the model")
    monkeypatch.setattr(aotdrag.model, "run", forbidden)
    monkeypatch.setattr(aotdrag.model, "static_tnd", forbidden)
    monkeypatch.setattr(aotdrag.analysis.broomstick, "broomstick", forbidden)
    from aotdrag.tnd.result import PointLoad
    # a stiff string's bit side force with its drop (high side < 0) and walk-right parts
    plan.result.tnd.point_loads = [PointLoad("bit", 2899.7, 1000.0, -800.0, 600.0, True)]
    rep = report.write_report(plan, tmp_path, pdf=False)
    p = _parse(rep.html)
    assert not p.errors
    assert "point_loads" in rep.tables
    assert re.search(r"<td>bit</td>\s*<td>2,899.7</td>\s*<td>1.00</td>\s*<td>-0.80</td>\s*"
                     r"<td>0.60</td>", rep.html.read_text())
    assert rep.figures == ["weight_transfer", "trajectory", "profiles", "operations",
                           "broomstick"]
    # the J-well locks up tripping in at friction x 1.2: flagged in the first section
    html = rep.html.read_text()
    first = html[html.index('id="warnings"'):html.index('id="inputs"')]
    assert "lock-up" in first and "friction × 1.2" in first


def test_pdf_degrades_to_a_note_without_weasyprint(tmp_path, monkeypatch):
    plan = plan_mod.build(EXAMPLES / "j-well.yaml", broomstick=False)
    (tmp_path / "report.pdf").write_bytes(b"%PDF-old")
    monkeypatch.setitem(sys.modules, "weasyprint", None)    # import fails
    rep = report.write_report(plan, tmp_path)
    assert rep.pdf is None and not (tmp_path / "report.pdf").exists()   # no stale PDF
    assert any("WeasyPrint is not installed" in n for n in rep.notes)
    assert "PDF not written: WeasyPrint is not installed" in rep.html.read_text()


def test_bad_case_raises_and_writes_nothing(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text((EXAMPLES / "case-study.yaml").read_text().replace("od: 4 in", "od: -4 in"))
    (tmp_path / "case-study-survey.csv").write_text(
        (EXAMPLES / "case-study-survey.csv").read_text())
    out = tmp_path / "out"
    with pytest.raises(InputError):
        report.write_report(plan_mod.build(bad), out)
    assert not out.exists()


def test_failure_midway_leaves_old_report_untouched(tmp_path, monkeypatch):
    out = tmp_path / "out"
    out.mkdir()
    (out / "report.html").write_text("old")
    plan = plan_mod.build(EXAMPLES / "j-well.yaml")
    from aotdrag import plots

    def boom(*a, **k):
        raise RuntimeError("disk on fire")
    monkeypatch.setattr(plots, "broomstick", boom)
    with pytest.raises(RuntimeError):
        report.write_report(plan, out)
    assert (out / "report.html").read_text() == "old"
    assert sorted(p.name for p in out.iterdir()) == ["report.html"]


def _app():
    from aotdrag.cli import app
    return app


def test_cli_report(tmp_path):
    r = CliRunner().invoke(_app(), ["report", str(tmp_path / "nope.yaml"), "--out",
                                    str(tmp_path / "o")])
    assert r.exit_code == 2 and "no such case" in r.output
    assert not (tmp_path / "o" / "report.html").exists()
    r = CliRunner().invoke(_app(), ["report", "j-well", "--out", str(tmp_path / "o"),
                                    "--no-pdf"])
    assert r.exit_code == 0, r.output
    assert "5 figures" in r.output and "warnings" in r.output
    assert (tmp_path / "o" / "report.html").is_file()
    assert not (tmp_path / "o" / "report.pdf").exists()


def test_field_data_section_with_calibration(tmp_path):
    """Synthetic field data made with known frictions (cased 0.13, open 0.24 sliding): the
    report shows the points on the broomstick and a calibration that finds the open-hole
    friction again."""
    data = EXAMPLES / "case-study-bha1-field-synthetic.csv"
    plan = plan_mod.build(EXAMPLES / "case-study-bha1.yaml", field_data=data)
    assert plan.calibration is not None and len(plan.field_data) > 100
    open_hole = next(s for s in plan.calibration.sections if s.kind == "open")
    assert open_hole.friction == pytest.approx(0.24, abs=0.02)
    rep = report.write_report(plan, tmp_path, pdf=False)
    assert {"field_broomstick", "field_residuals"} <= set(rep.figures)
    assert "Field data" in rep.sections and "calibration" in rep.tables
    html = rep.html.read_text()
    assert html.index('id="broomstick"') < html.index('id="field"') < html.index('id="glossary"')
    from aotdrag import plots
    fig = plots.broomstick(plan.broomstick, field=plan.field_data)
    assert len(fig.axes[0].collections) >= 3      # measured points of three modes
