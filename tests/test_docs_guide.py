"""The user guide's code and numbers: the code of the quick pages runs as written, and the
figures the guide states are checked against references written out here (scipy's DOP853 on
the equation, scipy's PCHIP, adaptive quadrature of the continuous spectrum), not against the
package's earlier output."""

from __future__ import annotations

import itertools
import math
import re
import warnings
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import quad, solve_ivp
from scipy.interpolate import PchipInterpolator

import rollmotion as rm
from conftest import ROOT, shared_path

GUIDE = ROOT / "docs" / "guide"
_BLOCK = re.compile(r"^\.\. code-block:: python\n\n((?:(?:   .*)?\n)+)", re.M)

#: The pages whose code runs in a few seconds and needs no file of the user's. The others:
#: decay (reads the user's record), sweeps (a million trajectories, a dask cluster), response,
#: parametric and waves (tens of seconds each; the review scripts ran them as written).
QUICK_PAGES = ("models", "simulate", "hpm", "ikeda")


def blocks(page: str) -> list[str]:
    text = (GUIDE / f"{page}.rst").read_text("utf-8")
    return [re.sub(r"^   ", "", b, flags=re.M) for b in _BLOCK.findall(text)]


@pytest.mark.parametrize("page", QUICK_PAGES)
def test_the_code_of_a_guide_page_runs_as_written(
    page: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # As the guide's index says: one script per page, after these two imports (review 24:
    # simulate.rst used a ship it never defined).
    code = blocks(page)
    assert code, page
    monkeypatch.chdir(tmp_path)  # the pages write roll.csv and the like
    if page == "ikeda":  # its KVLCC2 comparison reads the model test (linked, not copied)
        record = shared_path("data", "kvlcc2-roll-decay", "model_test_21337.csv")
        (tmp_path / record.name).symlink_to(record)
    namespace: dict[str, object] = {"np": np, "rm": rm}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rm.RangeWarning)  # Ikeda's hull is inside, KVLCC2's not
        for block in code:
            exec(compile(block, f"{page}.rst", "exec"), namespace)


def test_the_parametric_page_roll_of_a_gz_ship() -> None:
    # parametric.rst, "In Python": a GZ table (PCHIP on its odd extension, GM its slope at 0),
    # Mathieu form a = 0.3 at twice ω0, from 3°: up to 43.1°, then a steady 40.7°.
    heel = np.radians([0, 10, 20, 30, 40, 50, 60, 70, 80])
    gz = np.array([0, 0.17, 0.36, 0.52, 0.58, 0.50, 0.33, 0.10, -0.14])
    pchip = PchipInterpolator(np.r_[-heel[:0:-1], heel], np.r_[-gz[:0:-1], gz])
    gm = float(pchip.derivative()(0.0))
    w0 = 2 * np.pi / 18.0
    d1, d2, h = 2 * 0.03 * w0, 0.1, 0.3

    def rhs(t: float, y: np.ndarray) -> list[float]:
        restoring = (1 + h * math.cos(2 * w0 * t)) * w0**2 * float(pchip(y[0])) / gm
        return [y[1], -d1 * y[1] - d2 * abs(y[1]) * y[1] - restoring]

    t = np.linspace(0.0, 1500.0, 15_001)
    ref = solve_ivp(rhs, (0.0, 1500.0), [math.radians(3.0), 0.0], method="DOP853", rtol=1e-10,
                    atol=1e-12, t_eval=t).y[0]  # fmt: skip
    table = rm.Restoring.from_gz(np.degrees(heel), gz, natural_period=18.0, units="deg")
    ship = rm.RollModel(rm.Damping(linear=d1, quadratic=d2), table,
                        parametric=rm.Parametric(amplitude=h, frequency=2 * w0))  # fmt: skip
    traj = rm.simulate(ship, math.radians(3.0), 0.0, t_end=1500.0, dt=0.1)
    np.testing.assert_allclose(traj.x, ref, atol=2e-5)
    late = traj.t >= 500.0
    # max|x| read at the steps: low by at most (ω·dt)²/8 of itself, 1.5e-4 here
    assert math.degrees(np.max(np.abs(traj.x))) == pytest.approx(43.1, abs=0.05)
    assert math.degrees(np.max(np.abs(traj.x[late]))) == pytest.approx(40.7, abs=0.05)
    assert math.degrees(np.max(np.abs(ref[t >= 500.0]))) == pytest.approx(40.7, abs=0.05)


def test_the_decay_page_kvlcc2_fit_rms() -> None:
    # decay.rst: fitted over the 60 s after the release, rms 0.23 % of the release amplitude;
    # over the whole 67 s record, 0.26 % (review 24: the guide said 0.23 % for the fit its code
    # shows, which runs over the whole record).
    t, x = rm.io.read_decay(shared_path("data", "kvlcc2-roll-decay", "model_test_21337.csv"))
    release = rm.decay.analyze(t, x).t_start
    sixty = rm.identify(t, x, t_end=release + 60.0)
    whole = rm.identify(t, x)
    assert sixty.t[-1] - sixty.t_start == pytest.approx(60.0, abs=0.02)
    assert 0.00225 < sixty.relative_rms < 0.00240
    assert 0.00250 < whole.relative_rms < 0.00265


def _jonswap(w: float, hs: float, tp: float, gamma: float) -> float:
    """DNV-RP-C205 (2010) §3.5.5, written out: S_J = A_γ·S_PM·γ^exp(-(ω-ωp)²/(2σ²ωp²))."""
    wp = 2 * math.pi / tp
    pm = 5 / 16 * hs**2 * wp**4 * w**-5 * math.exp(-1.25 * (w / wp) ** -4)
    sigma = 0.07 if w <= wp else 0.09
    peak = math.exp(-((w - wp) ** 2) / (2 * sigma**2 * wp**2))
    return (1 - 0.287 * math.log(gamma)) * pm * gamma**peak


@pytest.mark.parametrize(("k0", "d1", "tp", "bound"), [
    (0.4, 0.05, 10.0, 1e-4),  # the ship of waves.rst: 4e-5
    (0.0225, 0.005, 6.0, 4e-4),  # ω0 = 0.14 ωp: 3.0e-4
    (1.44, 0.05, 10.0, 1e-4),  # ω0 = 1.9 ωp: 4.4e-5
    (1.44, 0.2, 16.0, 2e-3),  # ω0 = 3.1 ωp, heavily damped: 1.3e-3
])  # fmt: skip
def test_the_waves_page_linear_response_on_the_default_grid(k0: float, d1: float, tp: float,
                                                            bound: float) -> None:  # fmt: skip
    # waves.rst: σx on the default grid ([0.3, 6]·ωp, 2000 points) against the integral of the
    # continuous spectrum over all frequencies, S_x = (k0·r·ω²/g)²·S(ω)/((k0 - ω²)² + (d1·ω)²).
    ship = rm.RollModel(rm.Damping(linear=d1), rm.Restoring(c1=k0))
    sea = rm.waves.jonswap(hs=4.0, tp=tp, gamma=3.3)
    rms = rm.waves.linear_response(ship, rm.waves.beam_sea(sea, ship, effective_slope=0.8)).roll_rms

    def s_x(w: float) -> float:
        moment = (k0 * 0.8 * w * w / 9.80665) ** 2
        return moment * _jonswap(w, 4.0, tp, 3.3) / ((k0 - w * w) ** 2 + (d1 * w) ** 2)

    cuts = [1e-4, *sorted([math.sqrt(k0), 2 * math.pi / tp]), 80.0]
    pieces = (quad(s_x, a, b, limit=2000, epsrel=1e-12)[0] for a, b in itertools.pairwise(cuts))
    variance = math.fsum(pieces)
    assert abs(rms / math.sqrt(variance) - 1) < bound


def test_the_paper_examples_evidence_in_their_docstrings() -> None:
    # paper.example1/example2 docstrings: the printed forms against the published tables, by
    # DOP853 of the equations written out (review 24: example2 said 2.7e-2 for |x'|·x', which
    # is its error at t = 0.7; the largest, at t = 0.6, is 3.0e-2).
    from pandas import read_csv

    def decay(accel: Callable[[float, float], float], x0: float, t: np.ndarray) -> np.ndarray:
        sol = solve_ivp(lambda _, y: [y[1], accel(y[0], y[1])], (0.0, float(t[-1])), [x0, 0.0],
                        method="DOP853", rtol=1e-13, atol=1e-15, t_eval=t)  # fmt: skip
        return np.asarray(sol.y[0])

    table1 = read_csv(shared_path("paper", "table1_published.csv"))
    t, published = table1["t"].to_numpy(), table1["numerical"].to_numpy()

    def example1(beta3: float, damping: str) -> float:
        def accel(x: float, v: float) -> float:
            d = {"square": 0.04 * v + 0.004 * v * v, "printed": (0.04 + 0.002 * abs(v)) * abs(v)}
            return -d[damping] - 0.3948 * x - beta3 * x**3 - 0.3948e-4 * x**5

        return float(np.max(np.abs(decay(accel, 1.0, t) - published)))

    assert example1(0.3948e-2, "square") < 3e-8
    assert 5.0e-3 < example1(0.3948e-2, "printed") < 5.2e-3
    assert example1(0.3948e-4, "square") > 1.6e-3 and example1(0.3948e-4, "printed") > 1.6e-3
    table2 = read_csv(shared_path("paper", "table2_published.csv"))
    t, published = table2["t"].to_numpy(), table2["numerical"].to_numpy().copy()
    published[np.isclose(t, 0.6)] = -0.249683043  # the misprint

    def example2(law: str) -> np.ndarray:
        def accel(x: float, v: float) -> float:
            quadratic = v * v if law == "square" else abs(v) * v
            return -0.2 * (v + quadratic) - 25.0 * (x + 0.5 * x**3)

        return np.abs(decay(accel, 0.25, t) - published)

    assert np.max(example2("square")) < 1.5e-7
    physical = example2("physical")
    assert float(np.max(physical)) == pytest.approx(3.02e-2, abs=5e-4)
    assert t[np.argmax(physical)] == pytest.approx(0.6)


def test_no_docstring_shows_doubled_braces() -> None:
    # review 24: paper.example1/2 documented `damping : {{"paper", "physical"}}` (braces doubled
    # as in an f-string, in a plain docstring), which the API reference printed as such.
    import importlib
    import inspect

    modules = [rm] + [importlib.import_module(f"rollmotion.{name}") for name in (
        "basin", "decay", "ikeda", "io", "models", "paper", "parametric", "response", "tables",
        "waves")]  # fmt: skip
    doubled = []
    for module in modules:
        for name in getattr(module, "__all__", ()):
            obj = getattr(module, name)
            members = [obj, *(m for _, m in inspect.getmembers(obj) if callable(m))]
            for member in members if inspect.isclass(obj) else [obj]:
                doc = inspect.getdoc(member) or ""
                if re.search(r"\{\{[\"']", doc):  # LaTeX has }} of its own; a set of names not
                    doubled.append(f"{module.__name__}.{name}")
    assert not doubled


def test_gz_in_waves_on_the_crest_between_the_angles() -> None:
    # parametric.rst and gz_in_waves: R0 ± R1 are the crest and trough tables at their angles,
    # and between them differ from the PCHIP of the crest table by up to 2.2 % of its peak.
    angle = np.arange(0, 71, 10.0)
    crest = np.array([0, 0.05, 0.12, 0.18, 0.20, 0.15, 0.05, -0.08])
    trough = np.array([0, 0.20, 0.42, 0.62, 0.72, 0.70, 0.58, 0.38])
    waves = rm.Restoring.gz_in_waves(angle, crest, trough, natural_period=20.0, gm=0.75,
                                     units="deg")  # fmt: skip
    r1 = waves.parametric(frequency=0.6).restoring
    scale = (2 * np.pi / 20.0) ** 2 / 0.75  # ωn²/GM (1/(s²·m))
    knots = np.radians(angle)
    on_crest = waves.restoring.moment(knots) + r1.moment(knots)
    np.testing.assert_allclose(on_crest, scale * crest, rtol=0, atol=1e-16)
    x = np.linspace(0.0, knots[-1], 7001)
    crest_table = PchipInterpolator(np.r_[-knots[:0:-1], knots], np.r_[-crest[:0:-1], crest])
    gap = np.abs(waves.restoring.moment(x) + r1.moment(x) - scale * crest_table(x))
    assert float(np.max(gap)) / (scale * crest.max()) == pytest.approx(0.0224, abs=5e-4)
    assert math.degrees(x[np.argmax(gap)]) == pytest.approx(44.4, abs=0.5)


def test_the_parametric_page_fold_past_which_a_roll_lingers() -> None:
    # parametric.rst: the |v|v-damped hardening branch (a = 0.15, d1 = 0.02, d2 = 0.05,
    # c1 = 0.25, c3 = +0.1) folds at r = 2.20515, max|x| = 0.8407 rad (review 24: it said 2.20513).
    # The reference: a roll of two encounter periods with det(M - I) = 0, by DOP853 shooting.
    from scipy.optimize import fsolve

    def flow(t: float, y: np.ndarray, we: float) -> np.ndarray:
        x, v = y[0], y[1]
        k = 1 + 0.15 * math.cos(we * t)
        jac = np.array([[0.0, 1.0], [-k * (0.25 + 0.3 * x * x), -0.02 - 0.1 * abs(v)]])
        accel = -0.02 * v - 0.05 * abs(v) * v - k * (0.25 * x + 0.1 * x**3)
        return np.r_[v, accel, (jac @ y[2:].reshape(2, 2)).ravel()]

    def residual(z: np.ndarray) -> list[float]:
        we = 0.5 * z[2]
        y = solve_ivp(flow, (0.0, 4 * math.pi / we), np.r_[z[:2], 1.0, 0.0, 0.0, 1.0], args=(we,),
                      method="DOP853", rtol=1e-12, atol=1e-14).y[:, -1]  # fmt: skip
        return [y[0] - z[0], y[1] - z[1], float(np.linalg.det(y[2:].reshape(2, 2) - np.eye(2)))]

    fold = fsolve(residual, [0.596, -0.346, 2.2051], xtol=1e-13)
    assert fold[2] == pytest.approx(2.20515, abs=5e-6)
    ship = rm.RollModel(rm.Damping(linear=0.02, quadratic=0.05), rm.Restoring(c1=0.25, c3=0.1),
                        parametric=rm.Parametric(0.15, 1.1))  # fmt: skip
    folds = rm.frequency_response(ship, (0.9, 1.2), harmonics=15).folds
    upper = max(folds, key=lambda f: f.amplitude)
    assert upper.frequency / 0.5 == pytest.approx(fold[2], abs=1e-7)
    assert upper.amplitude == pytest.approx(0.8407, abs=1e-4)


def test_every_section_title_of_the_guide_stands_after_a_blank_line() -> None:
    """A title right after a paragraph's last line (waves.rst, "Oblique seas and forward
    speed", review 25) is no section to docutils: "Unexpected section title"."""
    bad = []
    for page in sorted(GUIDE.glob("*.rst")):
        lines = page.read_text("utf-8").splitlines()
        for i in range(2, len(lines)):
            under, title, before = lines[i], lines[i - 1], lines[i - 2]
            if (re.fullmatch(r"([-=~^])\1{2,}", under) and title.strip()
                    and len(under) >= len(title.rstrip()) and before.strip()
                    and not re.fullmatch(r"([-=~^])\1{2,}", before)):  # fmt: skip
                bad.append(f"{page.name}:{i}: {title}")
    assert not bad, bad
