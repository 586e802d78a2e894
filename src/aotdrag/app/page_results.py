"""Results page (metrics, profiles along MD, AOT table) and Report page (HTML / PDF)."""

from __future__ import annotations

import streamlit as st

from . import charts, tables, ui, workspace


@st.cache_data(max_entries=16, show_spinner=False)
def _workbook(key, system) -> bytes:
    """results.xlsx of the session's result (``key``: :func:`ui.cache_key`, the case)."""
    from ..io import workbook_bytes
    from ..report.workbook import result_sheets
    return workbook_bytes(result_sheets(ui.result(), system))


def _on_depth(key):
    def cb():
        ui.update_doc(tables.set_operation(ui.doc(), ui.units(),
                                           bit_depth=st.session_state[key]))
        # the sidebar's bit-depth input shows the case's again
        for k in [k for k in st.session_state if str(k).startswith("op_bit_depth_")]:
            del st.session_state[k]
    return cb


def depth_slider(case, system) -> None:
    """A bit-depth slider over the hole (from just below the string's fixed length to TD):
    moving it changes the case's bit depth, and the result comes through the sweep path,
    warm-started from the nearest depth visited, kept per depth (:func:`ui.result`)."""
    from ..units import from_si
    scale = float(from_si(1.0, "length", system)[0])
    fixed = float(sum(c.length or 0.0 for c in case.string.components))
    hi = float(case.wellbore.depth)
    lo = min(hi, fixed + 1.0)
    if not hi > lo:
        return
    now = min(max(float(case.operation.bit_depth), lo), hi)
    key = f"results_depth_{st.session_state.rev}_{system}_{now:.3f}"
    st.slider(f"Bit at MD [{tables.unit('length', system)}]", min_value=round(lo * scale, 1),
              max_value=round(hi * scale, 1), value=round(now * scale, 1),
              step=round(10.0 * scale, 1), key=key, on_change=_on_depth(key),
              help="The result at another bit depth, warm-started from the nearest one "
                   "shown before (each depth's result is kept)")


@ui.guard
def results():
    res = ui.result()
    system = ui.units()
    st.title(res.case.name)
    depth_slider(res.case, system)
    st.caption(f"{res.case.operation.mode.replace('_', ' ')} at bit depth "
               f"{ui.fmt(res.mesh.bit_depth, 'length', system, 1)}, {res.tnd.model} string"
               + (f", AOT model {res.case.aot_model}" if res.with_aot is not None else "")
               + (f" ({res.aot_domain_text})" if res.aot_domain_text else ""))
    ui.metrics(res)
    st.plotly_chart(charts.profiles(res, system), key="profiles",
                    config={"displaylogo": False, "scrollZoom": True})
    from ..report import aot_table, results_table
    rt = results_table(res)
    with st.expander("Summary table", expanded=False):
        st.dataframe(rt[[c for c in rt.columns if c == "quantity" or
                         c.endswith(f"({system})")]], hide_index=True)
    d = res.to_dict()
    if "hookload_measured_N" in d:
        sh = d["sheaves"]
        c = st.columns(3)
        c[0].metric(f"Hookload read ({tables.SENSOR_LABELS.get(sh['hookload_sensor'])})",
                    ui.fmt(d["hookload_measured_N"], "force", system, 2),
                    help=f"{sh['lines']} lines, sheave efficiency "
                         f"{sh['sheave_efficiency']:.4f}, block {sh['direction']}")
        if "without_aot" in d:
            c[1].metric("Hookload read without AOT",
                        ui.fmt(d["without_aot"]["hookload_measured_N"], "force", system, 2))
        c[2].metric("Block efficiency", f"{sh['efficiency']:.3f}")
    if res.case.tortuosity:
        from ..report.rig import tortuosity_text
        st.caption(tortuosity_text(res.case, system))
    if d["tools"]:
        from ..report.rig import as_text, tools_frame
        st.subheader("Tools")
        st.dataframe(as_text(tools_frame(res), system), hide_index=True)
    if res.aot:
        st.subheader("AOTs")
        st.dataframe(aot_table(res, system), hide_index=True)
    st.download_button("Download results.xlsx", _workbook(ui.cache_key(), system),
                       file_name="results.xlsx", on_click="ignore",
                       mime="application/vnd.openxmlformats-officedocument.spreadsheetml.sheet",
                       help="Summary, along-string table, tools, warnings, survey and string, "
                            "as aotdrag run --out writes it, in the units shown")


@ui.guard
def report():
    st.title("Report")
    case = ui.case()
    st.write("The HTML report (inputs, results, figures, tables; self-contained) and its "
             "PDF, as `aotdrag report` writes them.")
    from ..report import is_case_study
    rig = st.checkbox("For the rig team: one or two pages in plain words (limits, road map, "
                      "broomstick with and without the AOT, tools, margins, warnings)",
                      value=False)
    study = st.checkbox("Add the paper's case-study figures (Figs. 11-13; slower)",
                        value=False, disabled=rig or not is_case_study(case))
    dyn = st.checkbox("Add the dynamic-vs-averaged comparison (slow)", value=False,
                      disabled=rig or not case.has_active_aot)

    def build(progress):
        stages = {"run": 0.1, "figures": 0.4, "case study": 0.6, "dynamic comparison": 0.7}

        def say(stage):
            progress(stages.get(stage, 0.5), f"report: {stage}")
        return workspace.report_files(case, include_dynamic=dyn and not rig,
                                      case_study=study and not rig, progress=say, rig=rig,
                                      units=ui.units())

    files = ui.long_run("report", ui.cache_key(study, dyn, rig, ui.units()),
                        "writing the report", build, button="Build report")
    if files:
        c1, c2 = st.columns(2)
        stem = "".join(ch if ch.isalnum() or ch in "-_" else "-" for ch in case.name)[:60]
        stem += "-rig" if rig else ""
        c1.download_button("Download HTML", files["report.html"], f"{stem}.html",
                           mime="text/html", on_click="ignore")
        if "report.pdf" in files:
            c2.download_button("Download PDF", files["report.pdf"], f"{stem}.pdf",
                               mime="application/pdf", on_click="ignore")
        else:
            c2.info("No PDF: matplotlib's PDF backend is not available here.")
