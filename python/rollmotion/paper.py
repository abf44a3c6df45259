"""The paper's two examples and its Tables 1 and 2, rebuilt from the package.

Rekha S., Gowthaman D., Balaganesan P., Achour B. (2022), "Analytical approach of two general
nonlinear ship motions in time domain", LARHYSS Journal. The paper's printed equations contain
typos; the forms used here are those that reproduce its tables (see ERRATA in the project's
documentation and the docstrings below).
"""

from __future__ import annotations

import numbers
from collections.abc import Mapping
from collections.abc import Set as AbstractSet
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
from numpy.typing import NDArray

from . import _rollcore
from ._validation import choice, flag, float_array, integer, integers, path_like, shown
from .errors import InvalidArgumentError
from .models import Damping, Restoring, RollModel
from .simulate import simulate
from .tables import Table

if TYPE_CHECKING:
    from pathlib import Path

    from ._hpm import HpmSeries

__all__ = [
    "MAX_REFERENCE_TIME",
    "MULTISTAGE_STEP",
    "Example",
    "closed_form",
    "example1",
    "example2",
    "figures",
    "hpm_series",
    "order_error_table",
    "published_table",
    "reference_solution",
    "table1",
    "table2",
]

DampingKind = Literal["paper", "physical"]


@dataclass(frozen=True)
class Example:
    """One of the paper's examples: the model, its initial state, and the spans it is read over.

    ``table_times`` are the rows of the paper's table; ``decay_end`` is a whole decay (about
    ten periods for Example 1, eight for Example 2), used for the error tables the paper lacks.

    Attributes
    ----------
    name : str
        "example1" or "example2".
    model : RollModel
        The equation, with the errata applied.
    x0, v0 : float
        The initial roll angle (rad) and velocity (rad/s).
    damping_kind : {"paper", "physical"}
        The damping law (see :func:`example1`).
    table_times : ndarray
        The times of the paper's table rows (s).
    decay_end : float
        The end of a whole decay (s).
    """

    name: str
    model: RollModel
    x0: float
    v0: float
    damping_kind: DampingKind
    table_times: NDArray[np.float64]
    decay_end: float


def _damping_kind(damping: str) -> DampingKind:
    return choice("damping", damping, ("paper", "physical"))  # type: ignore[return-value]


def _paper_number(number: Any, what: str) -> int:
    """1 or 2 (an int, not 1.0, True or an array)."""
    if isinstance(number, (int, np.integer)) and not isinstance(number, bool) and number in (1, 2):
        return int(number)
    raise InvalidArgumentError(f"number = {shown(number)}: the paper has {what} 1 and 2")


def _example(example: Any) -> Example:
    if not isinstance(example, Example):
        raise InvalidArgumentError(
            f"example = {shown(example)}: must be a rollmotion.paper.Example (example1() or "
            "example2())"
        )
    return example


def example1(damping: DampingKind = "paper") -> Example:
    """Example 1, Eqs. (3), (4) and (20): ``x'' + 2α1·x' + 2α2·x'² + β1·x + β3·x³ + β5·x⁵ = 0``.

    α1 = 0.02, α2 = 0.002, β1 = 0.3948, β3 = 0.3948e-2, β5 = 0.3948e-4; x(0) = 1, x'(0) = 0.

    Corrections (ERRATA): Eq. (20) prints β3 = 0.3948e-4, but only 0.3948e-2 reproduces Table 1
    (3e-8 against 1.7e-3 at t = 1 for any damping law); Eq. (3) prints the damping as
    (2α1 + α2·|x'|)·|x'|, but the tables were computed with 2α1·x' + 2α2·x'², the form of the
    paper's own p¹ equation (8) (3e-8 against 5e-3 at t = 1).

    ``damping="paper"`` uses that square term s2 = 2α2 (it is not dissipative);
    ``damping="physical"`` puts the same coefficient on Bass and Haddara's |x'|·x' instead.

    Parameters
    ----------
    damping : {"paper", "physical"}
        The damping law: the paper's square term s2·x'² (what its tables used), or Bass and
        Haddara's d2·|x'|·x' with the same coefficient.

    Returns
    -------
    Example

    Raises
    ------
    InvalidArgumentError
        ``damping`` is neither "paper" nor "physical".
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
    column is reproduced only with ε·x'² (1e-7 against 3.0e-2 at t = 0.6), and Eq. (19)
    prints 2ωεζ·x0' where its HPM column needs 2ωεζ·x0'²; Table 2's printed -0.279683043 at
    t = 0.6 is -0.249683043 (the printed error agrees with that).

    ``damping="paper"`` uses the square term s2 = 2ωζε; ``damping="physical"`` uses |x'|·x'.

    Parameters
    ----------
    damping : {"paper", "physical"}
        The damping law: the paper's square term s2·x'² (what its tables used), or Bass and
        Haddara's d2·|x'|·x' with the same coefficient.

    Returns
    -------
    Example

    Raises
    ------
    InvalidArgumentError
        ``damping`` is neither "paper" nor "physical".
    """
    kind = _damping_kind(damping)
    omega, zeta, eps, mu = 5.0, 0.02, 1.0, 0.5
    d1 = 2 * omega * zeta
    d = (Damping(linear=d1, square=d1 * eps) if kind == "paper"
         else Damping(linear=d1, quadratic=d1 * eps))  # fmt: skip
    restoring = Restoring(c1=omega**2, c3=omega**2 * mu)
    return Example("example2", RollModel(d, restoring), 0.25, 0.0, kind,
                   np.round(np.arange(11) * 0.1, 10), 10.0)  # fmt: skip


#: Printed values that the errata correct: (table, column, t) -> corrected value. Table 1's
#: t = 1.0 absolute error is printed 0.000019545, with two digits swapped: its own row gives
#: |0.80972 - 0.809739454| = 0.000019454, as every other row of that column is |HPM - numerical|
#: to the last digit (not in the ERRATA, which the tables' values do not need).
PUBLISHED_CORRECTIONS: dict[tuple[int, str, float], float] = {
    (1, "abs_err_hpm", 1.0): 0.000019454,
    (2, "numerical", 0.6): -0.249683043,
}


def published_table(
    number: Literal[1, 2], corrected: bool = True
) -> dict[str, NDArray[np.float64]]:
    """The paper's Table 1 or 2 as transcribed (package data), with the errata applied unless
    ``corrected=False``.

    Parameters
    ----------
    number : {1, 2}
        The table.
    corrected : bool
        Apply the errata (``PUBLISHED_CORRECTIONS``: Table 2's numerical value at t = 0.6
        and Table 1's absolute HPM error at t = 1.0); False gives the columns as printed.
        (Table 1's HPM value at t = 0.9, printed "084468", is transcribed 0.84468 in both.)

    Returns
    -------
    dict of str to ndarray
        The columns: ``t`` (s) and the published values of x (rad), ``numerical``, ``hpm``
        (and ``cwm`` in Table 1).

    Raises
    ------
    InvalidArgumentError
        ``number`` is neither 1 nor 2, or ``corrected`` is not True or False.
    """
    import csv  # here, not at the top: they are slow to import and rarely needed
    from importlib import resources

    number = _paper_number(number, "Tables")  # type: ignore[assignment]
    text = resources.files("rollmotion").joinpath(f"data/table{number}_published.csv").read_text()
    rows = list(csv.DictReader(text.splitlines()))
    columns = {name: np.array([float(r[name]) for r in rows]) for name in rows[0]}
    if flag("corrected", corrected):
        for (table, name, t), value in PUBLISHED_CORRECTIONS.items():
            if table == number:
                columns[name][np.isclose(columns["t"], t)] = value
    return columns


def _rk4_at(example: Example, dt: float) -> NDArray[np.float64]:
    """RK4's x at exactly the table times: read from one run at the times on its grid (i·dt,
    within the grid's 1e-9 of a step), each other time the end of its own run (whose last step
    is the shorter one left, as :func:`rollmotion.simulate` takes it).
    """
    times = example.table_times
    traj = simulate(example.model, example.x0, example.v0, t_end=float(times[-1]), dt=dt)
    with np.errstate(over="ignore", invalid="ignore"):
        index = np.rint(times / dt)
    on_grid = (index < traj.t.size) & (np.abs(index * dt - times) <= 1e-9 * dt)
    x = np.asarray(traj.x[np.where(on_grid, index, 0).astype(int)], dtype=np.float64)
    for k in np.flatnonzero(~on_grid):
        x[k] = simulate(example.model, example.x0, example.v0, t_end=float(times[k]),
                        dt=dt).x[-1]  # fmt: skip
    return x


def _rk4_and_hpm_columns(
    ex: Example, pub: dict[str, NDArray[np.float64]], dt: float
) -> dict[str, NDArray[np.float64]]:
    """The columns Tables 1 and 2 share: t, the published numerical and HPM values, our RK4 and
    our exact two-term HPM, and their absolute differences.
    """
    rk4 = _rk4_at(ex, dt)
    ours = hpm_series(ex, order=2).x(ex.table_times)
    return {
        "t": pub["t"],
        "numerical_published": pub["numerical"],
        "rk4": rk4,
        "err_rk4": np.abs(rk4 - pub["numerical"]),
        "hpm_published": pub["hpm"],
        "err_hpm_published": np.abs(pub["hpm"] - rk4),
        "hpm": ours,
        "err_hpm": np.abs(ours - rk4),
    }


def table1(dt: float = 0.01) -> Table:
    """Table 1 rebuilt: Example 1 (paper damping) over 0-1 s.

    Columns: t; the published numerical, HPM and CWM values; our RK4 with step ``dt``; our
    exact two-term HPM x0 + x1 (``hpm``, :func:`hpm_series` at order 2); the absolute
    differences of our RK4 from the published numerical column, and of the published HPM, our
    HPM and the published CWM from our RK4.

    Parameters
    ----------
    dt : float
        The RK4 step (s), > 0; 0.01 reproduces the published numerical column to 3e-8. A step
        that does not divide the table times ends each of them with a shorter step, so that
        the ``rk4`` column is x at exactly the times of its row.

    Returns
    -------
    Table

    Raises
    ------
    InvalidArgumentError
        ``dt`` not finite and > 0.
    """
    ex = example1("paper")
    pub = published_table(1)
    cols = _rk4_and_hpm_columns(ex, pub, dt)
    rk4 = cols["rk4"]
    cols["cwm_published"] = pub["cwm"]
    cols["err_cwm_published"] = np.abs(pub["cwm"] - rk4)
    return Table.from_columns(
        f"Table 1: Example 1, roll angle x(t) (RK4 dt = {dt:g} s)",
        cols,
        _formats(cols, published_digits={"hpm_published": 5, "cwm_published": 5}),
        [
            "beta3 = 0.3948e-2 and damping 2*a1*x' + 2*a2*x'^2, as the paper's tables used "
            "(ERRATA)",
            "hpm: the exact two-term series x0 + x1; the published column is its rounded closed "
            "form, Eq. (21)",
        ],
    )


def table2(dt: float = 0.001) -> Table:
    """Table 2 rebuilt: Example 2 (paper damping) over 0-1 s; columns as in :func:`table1`
    without CWM.

    Parameters
    ----------
    dt : float
        The RK4 step (s), > 0; 0.001 reproduces the published numerical column to 1e-7. A step
        that does not divide the table times ends each of them with a shorter step (see
        :func:`table1`).

    Returns
    -------
    Table

    Raises
    ------
    InvalidArgumentError
        ``dt`` not finite and > 0.
    """
    ex = example2("paper")
    cols = _rk4_and_hpm_columns(ex, published_table(2), dt)
    return Table.from_columns(
        f"Table 2: Example 2, roll angle x(t) (RK4 dt = {dt:g} s)",
        cols,
        _formats(cols),
        ["damping 2*w*z*(x' + eps*x'^2), as the paper's table used (ERRATA)",
         "numerical at t = 0.6 printed -0.279683043, corrected to -0.249683043 (ERRATA)",
         "hpm: the exact two-term series x0 + x1 (rollmotion.hpm, order 2)"],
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


# -- HPM: the paper's series, its closed forms, the order table and the figures ----------------
#: Stage length h (s) of the multistage series in :func:`order_error_table`: a quarter of the
#: natural period of each example (10.0 s and 1.26 s).
MULTISTAGE_STEP: dict[str, float] = {"example1": 2.5, "example2": 0.25}
#: The latest time :func:`reference_solution` integrates to (s): DOP853 at rtol 1e-13 takes
#: about 0.3 s per 1e4 s of Example 1.
MAX_REFERENCE_TIME = 1e4
_MAX_ORDER: int = _rollcore.HPM_MAX_ORDER
#: The highest order :func:`order_error_table` builds. Its |v|·v columns rebuild the series at
#: every one of 40 stages, and each order more takes about twice as long (on one core: orders
#: 1-6 together 8 s, order 7 about 15 s, 8 about 35 s, 10 about 2 min; 12 passes the core's
#: MAX_PRODUCTS), while from order 6 on those columns stay at the floor of the Fourier series of
#: |v|·v (2e-7 and 5e-8 rad for Example 1, 1.4e-7 rad multistage for Example 2).
_TABLE_MAX_ORDER = 7


def hpm_series(example: Example, order: int = 2, stage: float | None = None,
               harmonics: int | None = None, rtol: float | None = None) -> HpmSeries:  # fmt: skip
    """The HPM series of an example (``order=2``: the paper's two-term x0 + x1).

    Parameters
    ----------
    example : Example
        :func:`example1` or :func:`example2`.
    order, stage, harmonics : int, float or None, int or None
        As for :func:`rollmotion.hpm`: the number of terms, the stage length (s) of a
        multistage series, the harmonics of |v|·v.
    rtol : float, optional
        As for :func:`rollmotion.hpm` (None: its default).

    Returns
    -------
    HpmSeries

    Raises
    ------
    InvalidArgumentError
        Not an Example, or an argument :func:`rollmotion.hpm` refuses.
    """
    from ._hpm import DEFAULT_RTOL, hpm

    example = _example(example)
    return hpm(example.model, example.x0, example.v0, order=order, stage=stage,
               harmonics=harmonics, rtol=DEFAULT_RTOL if rtol is None else rtol)  # fmt: skip


def closed_form(number: Literal[1, 2], digits: int = 6) -> str:
    """The corrected closed form of the paper's two-term HPM: Eq. (21) for Example 1, Eq. (23)
    for Example 2 (paper damping), terms of one exponent merged.

    Eq. (21) prints e^(-0.01t) for the group that decays as e^(-0.04t). Eq. (23) does not meet
    x(0) = 0.25: it is this exact series from x(0) = 0.42 (every amplitude and phase to its
    printed digits, 0.5689·e^(-0.1t)·cos(4.999t + 0.64011) included), while Table 2 and this
    function start from Eq. (22)'s l = 0.25 (there that group is 0.269851·cos(4.999t + 0.256482)).

    Parameters
    ----------
    number : {1, 2}
        The example.
    digits : int
        Significant digits of each coefficient, 1 to 17.

    Returns
    -------
    str

    Raises
    ------
    InvalidArgumentError
        ``number`` is neither 1 nor 2, or ``digits`` is out of 1-17.
    """
    number = _paper_number(number, "Examples")  # type: ignore[assignment]
    digits = integer("digits", digits, low=1, high=17)  # a float has 17 significant digits
    ex = example1("paper") if number == 1 else example2("paper")
    return hpm_series(ex, order=2).formula(digits=digits)


def reference_solution(example: Example, t: NDArray[np.float64]) -> NDArray[np.float64]:
    """x(t) of an example by scipy's DOP853 at rtol 1e-13, atol 1e-15 (the high-accuracy
    reference of the error tables).

    Parameters
    ----------
    example : Example
        :func:`example1` or :func:`example2`.
    t : array_like
        Times (s), >= 0, strictly increasing, up to :data:`MAX_REFERENCE_TIME`.

    Returns
    -------
    ndarray
        x(t) (rad).

    Raises
    ------
    InvalidArgumentError
        Not an Example, or times that are empty, negative, not strictly increasing or beyond
        :data:`MAX_REFERENCE_TIME`.
    """
    from scipy.integrate import solve_ivp

    example = _example(example)
    c = example.model.coefficients()
    d1, d2, d3, s2 = c["d1"], c["d2"], c["d3"], c["s2"]
    c1, c3, c5 = c["c1"], c["c3"], c["c5"]
    forcing = example.model.forcing

    def rhs(time: float, y: NDArray[np.float64]) -> list[float]:
        x, v = float(y[0]), float(y[1])
        f = 0.0 if forcing is None else float(forcing.moment(time))
        x2 = x * x
        a = f - v * (d1 + d2 * abs(v) + v * (s2 + d3 * v)) - x * (c1 + x2 * (c3 + c5 * x2))
        return [v, a]

    times = float_array("t", t)
    if times.size == 0 or times[0] < 0 or np.any(np.diff(times) <= 0):
        raise InvalidArgumentError(f"t = {shown(t)}: must be times >= 0, increasing strictly")
    if times[-1] > MAX_REFERENCE_TIME:
        raise InvalidArgumentError(
            f"t[{times.size - 1}] = {float(times[-1])!r}: beyond {MAX_REFERENCE_TIME:g} s, "
            "where the reference (DOP853 at rtol 1e-13) takes minutes"
        )
    if times[-1] == 0.0:
        return np.full(times.size, example.x0)
    sol = solve_ivp(rhs, (0.0, float(times[-1])), [example.x0, example.v0], method="DOP853",
                    rtol=1e-13, atol=1e-15, t_eval=times)  # fmt: skip
    return np.asarray(sol.y[0])


def order_error_table(orders: tuple[int, ...] = (1, 2, 3, 4, 5, 6), points: int = 2001) -> Table:
    """The table the paper lacks: max |x_HPM - x_exact| over a whole decay (0-100 s for
    Example 1, 0-10 s for Example 2) for each order, paper and physical damping, one stage and
    multistage (h from :data:`MULTISTAGE_STEP`), at ``points`` uniform times, against
    :func:`reference_solution`. The low orders are inaccurate on purpose, so the series are
    built without the convergence warning (``rtol=inf``).

    Parameters
    ----------
    orders : tuple of int
        The orders, each from 1 to 7: each order more takes about twice as long (order 7
        about 15 s), while from order 6 on the physical columns stay at the floor of the
        Fourier series of |v|·v (1e-7 rad); for a higher order, build one series with
        :func:`hpm_series` and compare it with :func:`reference_solution`.
    points : int
        Uniform times over each decay, from 2.

    Returns
    -------
    Table
        A row per order; a column (rad) per example, damping law, and single or multistage.

    Raises
    ------
    InvalidArgumentError
        An order or ``points`` out of range.
    """
    if hasattr(orders, "__iter__") and not isinstance(orders, (str, bytes, Mapping, AbstractSet)):
        # once, so that a generator is read once, and an array's numbers are told the limit too
        zero_d = isinstance(orders, np.ndarray) and orders.ndim == 0
        orders = orders if zero_d else tuple(orders)
    # The order limit is checked first, so that a huge order is told the table's limit, not the
    # core's 2**64 - 1.
    for i, order in enumerate(orders if isinstance(orders, tuple) else ()):
        if isinstance(order, numbers.Integral) and not isinstance(order, (bool, np.bool_)) \
                and order > _TABLE_MAX_ORDER:  # fmt: skip
            text = shown(order)  # 10**5000 has no str
            raise InvalidArgumentError(
                f"orders[{i}] = {text}: must be <= {_TABLE_MAX_ORDER} in order_error_table (its "
                "|v|·v columns rebuild the series at each of 40 stages, and each order more "
                "takes about twice as long: order 7 about 15 s, order 10 about 2 min; from "
                "order 6 on they stay at the floor of the Fourier series of |v|·v, 1e-7 rad): "
                f"for one series of order {text}, use rm.paper.hpm_series(example, "
                f"order={text}, stage=...) against rm.paper.reference_solution"
            )
    orders = integers("orders", orders, low=1, high=_TABLE_MAX_ORDER)
    points = integer("points", points, low=2, high=10**7)
    cols: dict[str, NDArray[np.float64]] = {"order": np.array(orders, dtype=np.float64)}
    for make in (example1, example2):
        for kind in ("paper", "physical"):
            ex = make(kind)
            t = np.linspace(0.0, ex.decay_end, points)
            exact = reference_solution(ex, t)
            short = ex.name.replace("example", "ex")
            h = MULTISTAGE_STEP[ex.name]
            for stage, label in ((None, f"{short}_{kind}"), (h, f"{short}_{kind}_h{h:g}")):
                cols[label] = np.array([
                    np.max(np.abs(hpm_series(ex, order=n, stage=stage, rtol=np.inf).x(t)
                                  - exact))
                    for n in orders
                ])  # fmt: skip
    formats = dict.fromkeys(cols, ".1e")
    formats["order"] = ".0f"
    return Table.from_columns(
        "HPM max |error| over a whole decay (ex1: 0-100 s, ex2: 0-10 s), by order",
        cols,
        formats,
        ["exact: scipy DOP853, rtol 1e-13, atol 1e-15; order n = terms x0 ... x(n-1)",
         "_h<h>: multistage, restarted every h seconds; physical = |v|v damping, "
         "Fourier series with the default harmonics"],
    )  # fmt: skip


def figures(out: str | Path, orders: tuple[int, ...] = (2, 5)) -> list[Path]:
    """Writes the paper's figures as PNG into ``out`` (needs matplotlib, the extra ``[plot]``):
    for each example (paper damping), roll angle, velocity, restoring and damping moments of the
    HPM series of ``orders`` against RK4 (Figs. 2, 4-10), and the envelope curves (Fig. 11,
    Eq. (25) and the real envelope of the peaks).

    Parameters
    ----------
    out : path-like
        The folder to write into (created if needed).
    orders : tuple of int
        The HPM orders to draw, each from 1 to 12.

    Returns
    -------
    list of pathlib.Path
        The files written.

    Raises
    ------
    InvalidArgumentError
        An order out of range, or ``out`` not a path.
    MissingDependencyError
        matplotlib is not installed (the extra ``[plot]``).
    OSError
        A file cannot be written.
    """
    from . import plotting

    orders = integers("orders", orders, low=1, high=_MAX_ORDER)
    folder = path_like("out", out)
    folder.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    for ex, dt in ((example1("paper"), 0.01), (example2("paper"), 0.001)):
        traj = simulate(ex.model, ex.x0, ex.v0, t_end=ex.decay_end, dt=dt)
        # The figures show the low orders' errors: no convergence warning.
        series = {n: hpm_series(ex, order=n, rtol=np.inf) for n in orders}
        label = ex.name.replace("example", "Example ")
        for quantity, ylabel, reference in (
            ("x", "roll angle x (rad)", traj.x),
            ("v", "roll velocity x' (rad/s)", traj.v),
            ("restoring", "restoring moment R(x) (1/s²)", traj.restoring),
            ("damping", "damping moment D(x') (1/s²)", traj.damping),
        ):
            curves = {f"HPM, order {n}": getattr(s, quantity)(traj.t) for n, s in series.items()}
            title = f"{label}: {ylabel.split(' (')[0]}"
            fig = plotting.hpm_comparison_figure(traj.t, curves, reference, ylabel=ylabel,
                                                 title=title)  # fmt: skip
            name = {"x": "roll_angle", "v": "velocity"}.get(quantity, quantity)
            path = folder / f"{ex.name}_{name}.png"
            plotting.save_figure(fig, path)
            written.append(path)
        best = series[max(orders)].x(traj.t)
        fig = plotting.envelope_figure(traj.t, traj.x, best, x0=ex.x0, d1=ex.model.damping.linear,
                                       title=f"{label}: envelope")  # fmt: skip
        path = folder / f"{ex.name}_envelope.png"
        plotting.save_figure(fig, path)
        written.append(path)
    return written
