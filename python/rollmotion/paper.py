"""The paper's two examples and its Tables 1 and 2, rebuilt from the package.

Rekha S., Gowthaman D., Balaganesan P., Achour B. (2022), "Analytical approach of two general
nonlinear ship motions in time domain", LARHYSS Journal. The paper's printed equations contain
typos; the forms used here are those that reproduce its tables (see ERRATA in the project's
documentation and the docstrings below).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from .errors import InvalidArgumentError
from .models import Damping, Restoring, RollModel
from .simulate import simulate
from .tables import Table

__all__ = ["Example", "example1", "example2", "published_table", "table1", "table2"]

DampingKind = Literal["paper", "physical"]


@dataclass(frozen=True)
class Example:
    """One of the paper's examples: the model, its initial state, and the spans it is read over.

    ``table_times`` are the rows of the paper's table; ``decay_end`` is a whole decay (about
    ten periods for Example 1, eight for Example 2), used for the error tables the paper lacks.
    """

    name: str
    model: RollModel
    x0: float
    v0: float
    damping_kind: DampingKind
    table_times: NDArray[np.float64]
    decay_end: float


def _damping_kind(damping: str) -> DampingKind:
    if damping not in ("paper", "physical"):
        raise InvalidArgumentError(f"damping = {damping!r}: must be 'paper' or 'physical'")
    return damping  # type: ignore[return-value]


def example1(damping: DampingKind = "paper") -> Example:
    """Example 1, Eqs. (3), (4) and (20): ``x'' + 2α1·x' + 2α2·x'² + β1·x + β3·x³ + β5·x⁵ = 0``.

    α1 = 0.02, α2 = 0.002, β1 = 0.3948, β3 = 0.3948e-2, β5 = 0.3948e-4; x(0) = 1, x'(0) = 0.

    Corrections (ERRATA): Eq. (20) prints β3 = 0.3948e-4, but only 0.3948e-2 reproduces Table 1
    (3e-8 against 1.7e-3 at t = 1 for any damping law); Eq. (3) prints the damping as
    (2α1 + α2·|x'|)·|x'|, but the tables were computed with 2α1·x' + 2α2·x'², the form of the
    paper's own p¹ equation (8) (3e-8 against 5e-3 at t = 1).

    ``damping="paper"`` uses that square term s2 = 2α2 (it is not dissipative);
    ``damping="physical"`` puts the same coefficient on Bass and Haddara's |x'|·x' instead.
    """
    kind = _damping_kind(damping)
    a1, a2 = 0.02, 0.002
    restoring = Restoring(c1=0.3948, c3=0.3948e-2, c5=0.3948e-4)
    d = (Damping(linear=2 * a1, square=2 * a2) if kind == "paper"
         else Damping(linear=2 * a1, quadratic=2 * a2))  # fmt: skip
    return Example("example1", RollModel(d, restoring), 1.0, 0.0, kind,
                   np.round(np.arange(11) * 0.1, 10), 100.0)  # fmt: skip


def example2(damping: DampingKind = "paper") -> Example:
    """Example 2, Eqs. (15), (16) and (22): ``x'' + 2ωζ(x' + ε·x'²) + ω²(x + μx³) = 0``.

    ω = 5, ζ = 0.02, ε = 1, μ = 0.5; x(0) = 0.25, x'(0) = 0 (Eq. (22)'s l = 0.25; Eq. (16)'s
    x(0) = 1 is not what the table used).

    Corrections (ERRATA): Eq. (15) prints Bass and Haddara's ε·|x'|·x', but Table 2's numerical
    column is reproduced only with ε·x'² (1e-7 against 2.7e-2), and Eq. (19) prints 2ωεζ·x0'
    where its HPM column needs 2ωεζ·x0'²; Table 2's printed -0.279683043 at t = 0.6 is
    -0.249683043 (the printed error agrees with that).

    ``damping="paper"`` uses the square term s2 = 2ωζε; ``damping="physical"`` uses |x'|·x'.
    """
    kind = _damping_kind(damping)
    omega, zeta, eps, mu = 5.0, 0.02, 1.0, 0.5
    d1 = 2 * omega * zeta
    d = (Damping(linear=d1, square=d1 * eps) if kind == "paper"
         else Damping(linear=d1, quadratic=d1 * eps))  # fmt: skip
    restoring = Restoring(c1=omega**2, c3=omega**2 * mu)
    return Example("example2", RollModel(d, restoring), 0.25, 0.0, kind,
                   np.round(np.arange(11) * 0.1, 10), 10.0)  # fmt: skip


#: Printed values that the errata correct: (table, column, t) -> corrected value.
PUBLISHED_CORRECTIONS: dict[tuple[int, str, float], float] = {
    (2, "numerical", 0.6): -0.249683043,
}


def published_table(
    number: Literal[1, 2], corrected: bool = True
) -> dict[str, NDArray[np.float64]]:
    """The paper's Table 1 or 2 as transcribed (package data), with the errata applied unless
    ``corrected=False``."""
    import csv  # here, not at the top: they are slow to import and rarely needed
    from importlib import resources

    if number not in (1, 2):
        raise InvalidArgumentError(f"number = {number!r}: the paper has Tables 1 and 2")
    text = resources.files("rollmotion").joinpath(f"data/table{number}_published.csv").read_text()
    rows = list(csv.DictReader(text.splitlines()))
    columns = {name: np.array([float(r[name]) for r in rows]) for name in rows[0]}
    if corrected:
        for (table, name, t), value in PUBLISHED_CORRECTIONS.items():
            if table == number:
                columns[name][np.isclose(columns["t"], t)] = value
    return columns


def _rk4_at(example: Example, dt: float) -> NDArray[np.float64]:
    times = example.table_times
    traj = simulate(example.model, example.x0, example.v0, t_end=float(times[-1]), dt=dt)
    index = np.rint(times / dt).astype(int)
    return np.asarray(traj.x[index], dtype=np.float64)


def table1(dt: float = 0.01) -> Table:
    """Table 1 rebuilt: Example 1 (paper damping) over 0-1 s.

    Columns: t; the published numerical, HPM and CWM values; our RK4 with step ``dt``; the
    absolute differences of our RK4 from the published numerical column, and of the published
    HPM and CWM from our RK4.
    """
    ex = example1("paper")
    pub = published_table(1)
    rk4 = _rk4_at(ex, dt)
    cols = {
        "t": pub["t"],
        "numerical_published": pub["numerical"],
        "rk4": rk4,
        "err_rk4": np.abs(rk4 - pub["numerical"]),
        "hpm_published": pub["hpm"],
        "err_hpm_published": np.abs(pub["hpm"] - rk4),
        "cwm_published": pub["cwm"],
        "err_cwm_published": np.abs(pub["cwm"] - rk4),
    }
    return Table.from_columns(
        f"Table 1: Example 1, roll angle x(t) (RK4 dt = {dt:g} s)",
        cols,
        _formats(cols, published_digits={"hpm_published": 5, "cwm_published": 5}),
        ["beta3 = 0.3948e-2 and damping 2*a1*x' + 2*a2*x'^2, as the paper's tables used (ERRATA)"],
    )


def table2(dt: float = 0.001) -> Table:
    """Table 2 rebuilt: Example 2 (paper damping) over 0-1 s; columns as in :func:`table1`
    without CWM."""
    ex = example2("paper")
    pub = published_table(2)
    rk4 = _rk4_at(ex, dt)
    cols = {
        "t": pub["t"],
        "numerical_published": pub["numerical"],
        "rk4": rk4,
        "err_rk4": np.abs(rk4 - pub["numerical"]),
        "hpm_published": pub["hpm"],
        "err_hpm_published": np.abs(pub["hpm"] - rk4),
    }
    return Table.from_columns(
        f"Table 2: Example 2, roll angle x(t) (RK4 dt = {dt:g} s)",
        cols,
        _formats(cols),
        ["damping 2*w*z*(x' + eps*x'^2), as the paper's table used (ERRATA)",
         "numerical at t = 0.6 printed -0.279683043, corrected to -0.249683043 (ERRATA)"],
    )  # fmt: skip


def _formats(cols: dict[str, NDArray[np.float64]],
             published_digits: dict[str, int] | None = None) -> dict[str, str]:  # fmt: skip
    formats = {"t": ".2f"}
    for name in cols:
        if name.startswith("err_"):
            formats[name] = ".3e"
        elif name != "t":
            formats[name] = f".{(published_digits or {}).get(name, 9)}f"
    return formats
