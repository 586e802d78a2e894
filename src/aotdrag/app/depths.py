"""The app's bit-depth control on the sweep path: a case whose only change is its bit depth
is run by one :class:`~aotdrag.sweep.Continuation` (warm-started from the nearest depth the
user visited, the previous one when the control moves step by step), and each depth's
result is kept, so moving back shows it at once. The answer at a depth is the one of a
single run within the solver's tolerance (the Continuation's warm starts change where the
iterations begin, not where they end)."""

from __future__ import annotations

import json
import threading
from collections import OrderedDict

from ..sweep import Continuation


def depth_free_key(doc: dict) -> str:
    """The case document without its operation's bit depth, as a key: two cases with the
    same key differ at most in the bit depth."""
    d = dict(doc)
    op = d.get("operation")
    if isinstance(op, dict):
        d["operation"] = {k: v for k, v in op.items() if k != "bit_depth"}
    return json.dumps(d, sort_keys=True, default=str)


class DepthSweep:
    """Results of one case at the bit depths visited: one Continuation, a result per depth
    (the latest :data:`KEPT`), a lock (Streamlit sessions share the cached object)."""

    KEPT = 64

    def __init__(self, case):
        self.cont = Continuation(case)
        self.results: OrderedDict = OrderedDict()
        self.lock = threading.Lock()

    def result(self, case):
        """:func:`aotdrag.model.run` of ``case`` (this sweep's case at another bit depth)
        through the Continuation, or the result kept for its depth."""
        key = round(float(case.operation.bit_depth), 6)
        with self.lock:
            res = self.results.get(key)
            if res is None:
                res = self.results[key] = self.cont.run(case.operation, case=case)
                while len(self.results) > self.KEPT:
                    self.results.popitem(last=False)
            else:
                self.results.move_to_end(key)
            return res
