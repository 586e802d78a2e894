"""What every page shares: the session's case, the caches (case text → Case → Result),
the bad-input guard, the metrics row and long runs with progress and cancel."""

from __future__ import annotations

import functools
import hmac
import logging
import math
import os
import time

import streamlit as st

from ..errors import InputError
from . import TOKEN_ENV, tables, workspace

log = logging.getLogger("aotdrag.app")


# --- access ---------------------------------------------------------------------------

def required_token() -> str | None:
    """The access token this server requires, or None (a loopback server without one)."""
    return os.environ.get(TOKEN_ENV) or None


def authorised() -> bool:
    """Whether this session may see results and upload: no token required, or the page was
    opened with ``?token=...`` equal to the server's (:func:`hmac.compare_digest`, so the
    time taken says nothing of the token), once in this session."""
    want = required_token()
    if want is None:
        return True
    ss = st.session_state
    if ss.get("_access") == want:
        return True
    given = st.query_params.get("token", "")
    if isinstance(given, str) and hmac.compare_digest(given.encode(), want.encode()):
        ss["_access"] = want
        return True
    return False


def access_denied() -> None:
    """The only thing a page shows without the token."""
    st.error("Access token required: open the address `aotdrag app` printed, with "
             "`?token=...`.", icon="🔒")


# --- the session's case ---------------------------------------------------------------------

def init_state() -> None:
    """On a new session: the bundled j-well example (or the one ``?example=NAME`` names),
    SI units (or ``?units=field``)."""
    ss = st.session_state
    if "doc_text" not in ss:
        name = st.query_params.get("example", workspace.DEFAULT_EXAMPLE)
        if name not in workspace.examples():
            name = workspace.DEFAULT_EXAMPLE
        text, files = workspace.example(name)
        ss.doc_text, ss.files, ss.source = text, files, name
        if st.query_params.get("units") in ("si", "field"):
            ss.units = st.query_params["units"]
    ss.setdefault("files", {})
    ss.setdefault("source", None)
    ss.setdefault("rev", 0)
    ss.setdefault("long", {})
    ss.setdefault("units", "si")
    ss.shown_errors = set()   # one message once per run, however many parts hit it


def set_case(text: str, files: dict | None = None, source: str | None = None) -> None:
    """Replace the session's case (resets the tables' edit state)."""
    ss = st.session_state
    ss.doc_text = text
    if files is not None:
        ss.files = files
    if source is not None:
        ss.source = source
    ss.rev += 1
    ss.long = {}


def update_doc(doc: dict) -> None:
    """Take an edit of the case (the tables keep their edit state)."""
    text = tables.dump(doc)
    if text != st.session_state.doc_text:
        st.session_state.doc_text = text
        st.session_state.long = {}


def doc() -> dict:
    return tables.parse(st.session_state.doc_text)


def units() -> str:
    return st.session_state.units


def _files_key() -> tuple:
    return tuple(sorted(st.session_state.files.items()))


@st.cache_resource(max_entries=64, show_spinner=False)
def _case(text: str, files: tuple):
    return workspace.load(text, dict(files))


@st.cache_resource(max_entries=16, show_spinner=False)
def _depths(key: str, files: tuple, _text: str):
    """The :class:`~aotdrag.app.depths.DepthSweep` of the case ``key`` (its text without
    the bit depth; ``_text`` the first text seen, not hashed: not part of the key)."""
    from .depths import DepthSweep
    return DepthSweep(_case(_text, files))


def case():
    """The session's :class:`~aotdrag.case.Case` (cached on the case text)."""
    return _case(st.session_state.doc_text, _files_key())


def result():
    """The session's :class:`~aotdrag.model.Result`: when the case changes only in its
    bit depth (the sidebar's control), through the sweep path, warm-started from the
    nearest depth visited, one result kept per depth (:mod:`aotdrag.app.depths`)."""
    from .depths import depth_free_key
    text, files = st.session_state.doc_text, _files_key()
    c = _case(text, files)
    return _depths(depth_free_key(tables.parse(text)), files, text).result(c)


def cache_key(*params) -> tuple:
    return (st.session_state.doc_text, _files_key(), *params)


# --- guard ------------------------------------------------------------------------------

def show_error(exc: BaseException) -> None:
    shown = st.session_state.setdefault("shown_errors", set())
    key = (type(exc).__name__, str(exc))
    if key in shown:
        return
    shown.add(key)
    if isinstance(exc, InputError):
        st.error(f"Bad input: {exc}", icon="⚠️")
    else:  # a bug: the message only, the traceback goes to the server log
        log.exception("unexpected error in the app")
        st.error(f"Unexpected error ({type(exc).__name__}): {exc}. The details are in the "
                 "server log.", icon="🛑")


def guard(fn):
    """Run a page or a part of one: InputError shows its message (naming the field), any
    other error a short message; a traceback never reaches the page."""
    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        try:
            return fn(*args, **kwargs)
        except Exception as exc:  # noqa: BLE001  (Streamlit's rerun/stop are BaseException)
            show_error(exc)
            return None
    return wrapper


# --- display ------------------------------------------------------------------------------

def fmt(value, kind: str, system: str | None = None, digits: int = 2) -> str:
    """SI ``value`` in the display unit of ``kind`` with its label, e.g. ``490.69 kN``."""
    from ..units import from_si
    if value is None:
        return "—"
    v, lab = from_si(value, kind, system or units())
    v = float(v)
    if math.isnan(v):
        return "—"
    if math.isinf(v):   # an AOT zone over the whole string
        return "whole string" if kind == "length" else "∞"
    return f"{v:,.{digits}f} {lab}"


def metrics(res) -> None:
    """Hookload, WOB, surface torque; with an AOT also the values without it."""
    system = units()
    t = res.tnd
    with_aot = res.with_aot is not None
    cols = st.columns(3)
    for col, label, attr, kind in ((cols[0], "Hookload", "hookload", "force"),
                                   (cols[1], "WOB", "wob", "force"),
                                   (cols[2], "Surface torque", "surface_torque", "torque")):
        value = getattr(t, attr)
        delta = None
        if with_aot:
            d = value - getattr(res.base, attr)
            delta = f"{'+' if d >= 0 else ''}{fmt(d, kind, system)} with the AOT"
        col.metric(label, fmt(value, kind, system, 2), delta=delta,
                   delta_color="off" if delta is None or attr != "hookload" else "normal",
                   help="with the AOT" if with_aot else None)
    if with_aot:
        cols = st.columns(3)
        for col, label, attr, kind in (
                (cols[0], "Hookload without AOT", "hookload", "force"),
                (cols[1], "WOB without AOT", "wob", "force"),
                (cols[2], "Surface torque without AOT", "surface_torque", "torque")):
            col.metric(label, fmt(getattr(res.base, attr), kind, system, 2))
    warn = warnings_of(res)
    for w in warn:
        st.warning(w, icon="⚠️")


def warnings_of(res) -> list[str]:
    """The result's warnings (lock-up, buckling, limits, non-convergence: ``res.warnings``)
    and the report's plain-language notes (AOT regime and zone), each once."""
    out = []
    for w in getattr(res, "warnings", None) or []:
        out.append(str(w.message))
    from ..report import warnings_of as report_warnings
    try:
        out += [str(w) for w in report_warnings(res)]
    except Exception:  # notes are a help, never a failure
        log.exception("report warnings failed")
    return list(dict.fromkeys(out))


# --- long runs ------------------------------------------------------------------------------

def long_run(name: str, key: tuple, label: str, fn, button: str = "Run", auto=False):
    """A computation that may take long: run on ``button`` with a progress bar and a Cancel
    button, keep the answer for this case and these parameters in the session. ``auto``:
    run at once (for runs that take about a second on the bundled cases).

    ``fn(progress)`` gets ``progress(fraction, text)``; each call lets Streamlit stop the
    run when the user presses Cancel (or changes an input). Returns the answer or None.
    """
    store = st.session_state.long
    full = (name, *key)
    if full in store:
        return store[full]
    if not auto:
        go = st.button(button, key=f"run_{name}", type="primary")
        if st.session_state.get(f"cancel_{name}"):
            st.info("Cancelled.")
        if not go:
            return None
        st.button("Cancel", key=f"cancel_{name}",
                  help="Stops the run (so does changing any input)")
    bar = st.progress(0.0, text=label)
    last = [0.0]

    def progress(fraction, text=None):
        now = time.perf_counter()
        if now - last[0] >= 0.1 or fraction >= 1:
            last[0] = now
            bar.progress(min(max(float(fraction), 0.0), 1.0), text=text or label)

    t0 = time.perf_counter()
    out = fn(progress)
    if auto:
        bar.empty()
    else:
        bar.progress(1.0, text=f"{label}: done in {time.perf_counter() - t0:.1f} s")
    store[full] = out
    return out
