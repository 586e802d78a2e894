"""The result of a T&D computation, shared by the soft and the stiff string."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    import pandas as pd


@dataclass(frozen=True)
class PointLoad:
    """Resultant wall force on one component (stiff string), N: ``force`` its magnitude,
    ``high_side`` / ``right_side`` its components (high side up, normal to the hole axis;
    right side = tangent × high side), acting at ``md`` (m): a blade's contact node, or the
    force-weighted mean MD of a component in contact along its length. A positive
    high-side force at the bit pushes it to build, a positive right-side force to walk
    right."""

    name: str
    md: float
    force: float
    high_side: float
    right_side: float
    blade: bool = False

    def to_dict(self) -> dict:
        return {"name": self.name, "md_m": self.md, "force_N": self.force,
                "high_side_N": self.high_side, "right_side_N": self.right_side}


@dataclass
class TndResult:
    """Profiles along the string (surface → bit) and summary values, SI.

    md : node MD (m); tension : effective tension at nodes (N, + tension);
    torque : at nodes (N m); contact_force : wall contact per length per element (N/m);
    mu_axial, mu_tangential : friction coefficients used per element;
    f_sinusoidal, f_helical : critical buckling loads per element (N, compressive);
    buckling : 0 none, 1 sinusoidal, 2 helical per element;
    viscous : the mud's drag on a trip (:class:`~aotdrag.tnd.viscous.StringDrag`) or None.
    """

    md: np.ndarray
    tension: np.ndarray
    torque: np.ndarray
    contact_force: np.ndarray
    mu_axial: np.ndarray
    mu_tangential: np.ndarray
    f_sinusoidal: np.ndarray
    f_helical: np.ndarray
    buckling: np.ndarray
    h: np.ndarray
    model: str = "soft"
    block_weight: float = 0.0
    iterations: int = 1
    point_contact: np.ndarray | None = None   # N at nodes (stiff string)
    lateral: np.ndarray | None = None          # lateral displacement (n+1, 2) m (stiff string)
    point_loads: list[PointLoad] | None = None  # resultant per component, bit first (stiff)
    bit_force: tuple[float, float] | None = None  # bit (high side, right side) N (stiff)
    extra: dict = field(default_factory=dict)
    viscous: object = None   # tnd.viscous.StringDrag on a trip with a mud rheology

    @property
    def hookload(self) -> float:
        """Tension at the top of the string plus the block weight, N."""
        return float(self.tension[0] + self.block_weight)

    @property
    def wob(self) -> float:
        return float(-self.tension[-1]) + 0.0  # no "-0.0" off bottom

    @property
    def surface_torque(self) -> float:
        return float(self.torque[0])

    @property
    def bit_side_force(self) -> float | None:
        """Magnitude of the wall's resultant force on the bit, N (stiff string)."""
        if self.bit_force is not None:
            return float(np.hypot(*self.bit_force))
        return None if self.point_contact is None else float(self.point_contact[-1])

    @property
    def md_e(self) -> np.ndarray:
        return 0.5 * (self.md[1:] + self.md[:-1])

    @property
    def neutral_point(self) -> float | None:
        """Deepest MD above which the string is in tension (first zero of the effective
        tension counted from the bit), m; None when the whole string is in tension or
        in compression."""
        t = self.tension
        if not np.isfinite(t).all() or t[-1] >= 0 or t[0] <= 0:  # NaN: no solution
            return None
        k = np.nonzero(t >= 0)[0][-1]  # last node in tension counted from the surface
        t0, t1 = t[k], t[k + 1]
        return float(self.md[k] + (self.md[k + 1] - self.md[k]) * t0 / (t0 - t1))

    @property
    def compressed_length(self) -> float:
        comp = 0.5 * (self.tension[1:] + self.tension[:-1]) < 0
        return float(self.h[comp].sum())

    @property
    def sinusoidal_length(self) -> float:
        return float(self.h[self.buckling == 1].sum())

    @property
    def helical_length(self) -> float:
        return float(self.h[self.buckling == 2].sum())

    @property
    def buckled_length(self) -> float:
        return float(self.h[self.buckling > 0].sum())

    def summary(self) -> dict:
        out = {
            "hookload_N": self.hookload, "wob_N": self.wob,
            "surface_torque_Nm": self.surface_torque, "neutral_point_m": self.neutral_point,
            "compressed_length_m": self.compressed_length,
            "sinusoidal_buckled_length_m": self.sinusoidal_length,
            "helical_buckled_length_m": self.helical_length,
        }
        if self.point_contact is not None:
            out["bit_side_force_N"] = self.bit_side_force
        if self.bit_force is not None:
            out["bit_high_side_force_N"] = float(self.bit_force[0])
            out["bit_right_side_force_N"] = float(self.bit_force[1])
        if self.viscous is not None:
            out["viscous_drag_N"] = self.viscous.total
            out["surge_pressure_Pa"] = self.viscous.surge_pressure
        return out

    def arrays(self) -> dict:
        out = {
            "md_m": self.md.tolist(), "tension_N": self.tension.tolist(),
            "torque_Nm": self.torque.tolist(),
            "contact_force_N_per_m": self.contact_force.tolist(),
            "mu_effective": self.mu_axial.tolist(),
            "buckling": self.buckling.astype(int).tolist(),
        }
        if self.point_loads is not None:
            out["point_loads"] = [p.to_dict() for p in self.point_loads]
        if self.viscous is not None:
            out["viscous_drag_N_per_m"] = np.asarray(self.viscous.force).tolist()
        return out

    def to_frame(self) -> pd.DataFrame:
        """Per-node table; element quantities are given at the element's lower node
        (the bit node repeats the last element)."""
        import pandas as pd  # here: a sweep's worker processes never tabulate
        def at_nodes(e):
            return np.append(e, e[-1])
        return pd.DataFrame({
            "md_m": self.md, "tension_N": self.tension, "torque_Nm": self.torque,
            "contact_force_N_per_m": at_nodes(self.contact_force),
            "mu_axial": at_nodes(self.mu_axial), "mu_tangential": at_nodes(self.mu_tangential),
            "f_sinusoidal_N": at_nodes(self.f_sinusoidal), "f_helical_N": at_nodes(self.f_helical),
            "buckling": at_nodes(self.buckling),
        })
