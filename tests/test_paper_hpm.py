"""The paper's HPM: the HPM columns of Tables 1 and 2, the corrected closed forms, the
accuracy figures of the issue against the shared high-accuracy references, the order table,
the figures and the reproduce command."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

import rollmotion as rm
from conftest import shared_path
from rollmotion import cli, paper


def _reference(name: str) -> dict[str, np.ndarray]:
    path = shared_path("reference", f"{name}.csv")
    with path.open() as handle:
        rows = list(csv.DictReader(handle))
    return {key: np.array([float(r[key]) for r in rows]) for key in rows[0]}


def test_table2_hpm_column_is_reproduced_to_1e_8() -> None:
    table = paper.table2()
    published = paper.published_table(2)
    np.testing.assert_allclose(table["hpm"], published["hpm"], rtol=0, atol=1e-8)
    np.testing.assert_allclose(table["err_hpm"], np.abs(table["hpm"] - table["rk4"]), atol=0)
    assert table.names.index("err_hpm") == table.names.index("hpm") + 1


def test_table1_hpm_column_to_the_papers_rounding() -> None:
    table = paper.table1()
    published = paper.published_table(1)
    # The published column is the closed form (21), rounded to 4-5 digits: 4e-5 at t = 0.
    assert np.max(np.abs(table["hpm"] - published["hpm"])) < 5e-5
    # The exact two-term series is closer to the truth than its printed rounding.
    assert np.all(table["err_hpm"] <= table["err_hpm_published"] + 1e-12)
    for name in ("cwm_published", "err_cwm_published", "hpm_published", "err_hpm_published"):
        assert name in table.names


def test_closed_forms() -> None:
    eq21 = paper.closed_form(1)
    assert "e^(-0.04t)·(-0.00200203 + 0.000667644·cos(1.25603t + 3.09914))" in eq21
    eq23 = paper.closed_form(2, digits=5)
    # Eq. (23)'s frequencies and phases, with amplitudes that meet x(0) = 0.25.
    for piece in ("cos(4.999t - 1.6108)", "cos(14.997t - 0.090007)", "cos(9.998t + 3.1149)"):
        assert piece in eq23
    with pytest.raises(rm.InvalidArgumentError, match=r"^number = 3"):
        paper.closed_form(3)  # type: ignore[arg-type]


def test_eq23_is_the_two_term_series_from_x0_042() -> None:
    """Eq. (23) as printed, (amplitude, decay, frequency, phase) of each group, is the exact
    two-term series of Example 2 from x(0) = 0.42 to the last printed digit; from Table 2's
    x(0) = 0.25 its e^(-0.1t) group has another phase (0.2565, not 0.64011).
    """
    # review 23: closed_form said Eq. (23)'s phases agree with the series from 0.25
    printed = [(0.3475, 0.3, 4.999, -1.6108), (0.00116, 0.3, 14.997, -0.09001),
               (-0.01765, 0.2, 0.0, 0.0), (0.00588, 0.2, 9.998, 3.11492),
               (0.5689, 0.1, 4.999, 0.64011)]  # fmt: skip

    def terms(x0: float) -> list[tuple[float, ...]]:
        table = rm.hpm(paper.example2().model, x0, 0.0, order=2).terms_of(0, merged=True)
        names = ("amplitude", "decay", "frequency", "phase")
        return list(zip(*(np.asarray(table[name]) for name in names), strict=True))

    def half_unit(value: float) -> float:  # half a unit of the last printed digit
        text = repr(abs(value))
        return 0.5 * 10.0 ** -(len(text.split(".")[1]) if "." in text else 0)

    got = terms(0.42)
    assert len(got) == len(printed)
    for want, have in zip(printed, got, strict=True):
        for w, h in zip(want, have, strict=True):
            assert abs(h - w) <= half_unit(w) + 1e-12, (want, have)
    assert abs(terms(0.25)[-1][3] - 0.256482) < 1e-6


@pytest.mark.parametrize(
    ("example", "kind", "order", "stage", "bound"),
    [
        ("example1", "paper", 5, None, 1e-8),
        ("example2", "paper", 5, None, 1e-5),
        ("example2", "physical", 4, 0.25, 1e-5),
    ],
)
def test_accuracy_over_a_whole_decay(example: str, kind: str, order: int, stage: float | None,
                                     bound: float) -> None:  # fmt: skip
    ref = _reference(f"{example}_{'square' if kind == 'paper' else 'absquad'}")
    ex = getattr(paper, example)(kind)
    s = paper.hpm_series(ex, order=order, stage=stage)
    assert ref["t"][-1] == ex.decay_end
    assert np.max(np.abs(s.x(ref["t"]) - ref["x"])) < bound
    assert np.max(np.abs(s.v(ref["t"]) - ref["v"])) < 10 * bound * ex.model.natural_frequency


def test_order_error_table_converges() -> None:
    table = paper.order_error_table(orders=(2, 3, 4), points=401)
    assert table.names[0] == "order" and len(table.names) == 9
    for name in table.names[1:]:
        errors = table[name]
        if name != "ex2_physical":  # one stage of |v|v damping barely converges
            assert errors[2] < errors[1] < errors[0], name
    assert table["ex1_paper"][0] == pytest.approx(5.5e-4, rel=0.05)


@pytest.mark.parametrize(
    ("orders", "index", "order"),
    [((10,), 0, "10"), ((12,), 0, "12"), ((2, 8), 1, "8"), (np.array([9]), 0, "9"),
     ([10**30], 0, r"1\.000000e\+30 \(an integer of 31 digits\)"),
     ((n for n in (3, 10**30)), 1, r"1\.000000e\+30 \(an integer of 31 digits\)")],
)  # fmt: skip
def test_order_error_table_refuses_orders_above_7_at_once_naming_orders(
    orders: tuple[int, ...], index: int, order: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    # review: (10,) ran for minutes (the |v|v columns rebuild an order-10 series at each of 40
    # stages) and (12,) failed late with an error naming `order`, which the caller never passed;
    # 10**30 was told the core's limit 2**64 - 1 instead of the table's 7
    def no_series(*args: object, **kwargs: object) -> None:
        raise AssertionError("a series was built before the orders were checked")

    monkeypatch.setattr(paper, "hpm_series", no_series)
    monkeypatch.setattr(paper, "reference_solution", no_series)
    with pytest.raises(rm.InvalidArgumentError, match=rf"^orders\[{index}\] = {order}: must be "
                       rf"<= 7 in order_error_table .* rm\.paper\.hpm_series\(example, "
                       rf"order={order}, stage=\.\.\.\)"):  # fmt: skip
        paper.order_error_table(orders=orders)


@pytest.mark.parametrize(("orders", "kind"), [({1: 2}, "dict"), ({2, 3}, "set")])
def test_order_error_table_refuses_a_dict_or_a_set_of_orders(orders: object, kind: str) -> None:
    # review: {1: 2} ran the table of order 1 (the dict's keys), and a set's rows came in the
    # set's own order
    with pytest.raises(rm.InvalidArgumentError, match=rf"^orders = .*: must be a sequence of "
                       rf"integers \(a tuple, list or array\), not a {kind}$"):  # fmt: skip
        paper.order_error_table(orders=orders)  # type: ignore[arg-type]
    with pytest.raises(rm.InvalidArgumentError, match=rf"not a {kind}$"):
        paper.figures(".", orders=orders)  # type: ignore[arg-type]


def test_an_order_above_the_table_is_one_hpm_series_against_the_reference() -> None:
    # what the error advises, for the one column still converging at order 7 (1.8e-10 rad):
    # Example 2, paper damping, stages of 0.25 s, against the shared DOP853 reference (rtol
    # 1e-13): order 10 reaches 1.5e-13 rad, the reference's own accuracy, in well under a second
    ref = _reference("example2_square")
    s = paper.hpm_series(paper.example2("paper"), order=10, stage=0.25, rtol=np.inf)
    assert np.max(np.abs(s.x(ref["t"]) - ref["x"])) < 1e-12


def test_figures_are_written(tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    written = paper.figures(tmp_path, orders=(2,))
    names = sorted(p.name for p in written)
    assert len(names) == 10
    assert "example1_roll_angle.png" in names and "example2_envelope.png" in names
    for path in written:
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_reproduce_prints_closed_forms_and_writes_everything(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    # The full order table is slow-ish; the command's wiring is what is tested here.
    small = paper.order_error_table
    monkeypatch.setattr(paper, "order_error_table", lambda: small(orders=(1, 2), points=201))
    monkeypatch.setattr(paper, "figures", lambda out: [])
    assert cli.main(["reproduce", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "Eq. (21) corrected" in out and "Eq. (23) corrected" in out
    assert "HPM max |error|" in out
    assert (tmp_path / "hpm_order_errors.csv").exists()
    assert "wrote 0 figures" in out


def test_reproduce_says_when_matplotlib_is_missing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    from rollmotion.errors import MissingDependencyError

    def missing(out: object) -> list[Path]:
        raise MissingDependencyError("matplotlib is needed")

    monkeypatch.setattr(paper, "order_error_table", lambda: paper.Table.from_columns("t", {}))
    monkeypatch.setattr(paper, "figures", missing)
    assert cli.main(["reproduce", "--out", str(tmp_path)]) == 0
    lines = [line for line in capsys.readouterr().out.splitlines() if "figures" in line]
    assert lines == [
        "figures skipped: matplotlib is not installed (pip install 'rollmotion[plot]')"
    ]
