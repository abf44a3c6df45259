"""The paper's examples and Tables 1 and 2, rebuilt with our RK4."""

from __future__ import annotations

import numpy as np
import pytest

import rollmotion as rm
from conftest import shared_path


def test_examples_carry_the_corrected_coefficients():
    e1 = rm.paper.example1()
    assert e1.model.restoring == rm.Restoring(0.3948, 0.3948e-2, 0.3948e-4)
    assert e1.model.damping == rm.Damping(linear=0.04, square=0.004)
    assert (e1.x0, e1.v0) == (1.0, 0.0)
    assert rm.paper.example1("physical").model.damping == rm.Damping(linear=0.04, quadratic=0.004)
    e2 = rm.paper.example2()
    assert e2.model.restoring == rm.Restoring(25.0, 12.5)
    assert e2.model.damping == rm.Damping(linear=0.2, square=0.2)
    assert (e2.x0, e2.v0) == (0.25, 0.0)
    assert "0.3948e-2" in (rm.paper.example1.__doc__ or "")
    assert "x'²" in (rm.paper.example2.__doc__ or "")


def test_unknown_damping_kind():
    with pytest.raises(ValueError, match="damping = 'linear'"):
        rm.paper.example1("linear")  # type: ignore[arg-type]


def test_table1_numerical_column_to_1e7():
    table = rm.paper.table1(dt=0.01)
    assert np.max(table["err_rk4"]) < 1e-7
    np.testing.assert_allclose(table["t"], np.arange(11) * 0.1, atol=1e-12)


def test_table2_numerical_column_to_2e7_with_the_corrected_row():
    table = rm.paper.table2(dt=0.001)
    assert np.max(table["err_rk4"]) < 2e-7
    row = np.isclose(table["t"], 0.6)
    assert table["numerical_published"][row] == pytest.approx(-0.249683043)
    # As printed, the row is off by 3e-2: the erratum is needed.
    printed = rm.paper.published_table(2, corrected=False)["numerical"][row]
    assert abs(printed - table["rk4"][row])[0] > 0.02


@pytest.mark.parametrize(
    ("table", "example", "dt", "tolerance"),
    [
        # RK4's own error at these steps (O(dt⁴)): 5e-10, 3.5e-6 and 1.5e-8
        (rm.paper.table1, rm.paper.example1, 0.03, 1e-8),
        (rm.paper.table1, rm.paper.example1, 0.3, 1e-5),
        (rm.paper.table2, rm.paper.example2, 0.007, 1e-7),
    ],
)
def test_rk4_column_is_at_the_table_times_when_dt_does_not_divide_them(
    table, example, dt, tolerance
):
    # audit core-cli 2: dt = 0.03 put x(0.09) in the t = 0.1 row (4e-4 off), dt = 0.3 put x(0)
    ex = example()
    rk4 = np.asarray(table(dt=dt)["rk4"])
    exact = rm.paper.reference_solution(ex, ex.table_times[1:])
    assert rk4[0] == ex.x0
    np.testing.assert_allclose(rk4[1:], exact, atol=tolerance, rtol=0)


def test_published_data_is_the_papers_transcription():
    for number in (1, 2):
        packaged = rm.paper.published_table(number, corrected=False)
        original = np.genfromtxt(shared_path("paper", f"table{number}_published.csv"),
                                 delimiter=",", names=True)  # fmt: skip
        for name in packaged:
            np.testing.assert_array_equal(packaged[name], original[name])


def test_published_hpm_errors_are_the_printed_differences():
    """Table 1's absolute HPM error is |HPM - numerical| of its own row, to the last printed digit
    (1e-9), once the t = 1.0 row's swapped digits are corrected (printed 0.000019545, 9.1e-8 off).
    """
    # review 23: the t = 1.0 misprint was not corrected, nor said anywhere
    for corrected in (True, False):
        pub = rm.paper.published_table(1, corrected=corrected)
        off = np.abs(pub["abs_err_hpm"] - np.abs(pub["hpm"] - pub["numerical"]))
        assert np.all(off[:-1] < 1e-9)
        assert (off[-1] < 1e-9) == corrected
    assert rm.paper.published_table(1, corrected=False)["abs_err_hpm"][-1] == 0.000019545
    pub2 = rm.paper.published_table(2)
    np.testing.assert_allclose(pub2["abs_err"], np.abs(pub2["hpm"] - pub2["numerical"]), atol=1e-9)


def test_published_cwm_errors_are_reproduced():
    """The paper's CWM error column is |CWM - RK4| to its printed rounding."""
    table = rm.paper.table1()
    published = rm.paper.published_table(1)
    np.testing.assert_allclose(table["err_cwm_published"], published["abs_err_cwm"], atol=1e-7)


def test_table_formats(tmp_path):
    table = rm.paper.table1()
    text = table.to_text()
    assert "0.809739454" in text and "Table 1" in text
    markdown = table.to_markdown()
    assert markdown.splitlines()[2].startswith("| t | numerical_published | rk4 |")
    csv_text = table.to_csv(tmp_path / "t1.csv")
    data = np.genfromtxt(tmp_path / "t1.csv", delimiter=",", names=True)
    np.testing.assert_array_equal(data["rk4"], table["rk4"])
    assert csv_text == (tmp_path / "t1.csv").read_text()
    frame = table.to_pandas()
    assert frame.shape == (11, len(table.names)) and frame.attrs["title"] == table.title


def test_figures_label_the_differences_with_their_unit(tmp_path, monkeypatch):
    # audit core-cli 13: the lower panel's label was "|HPM - RK4|", with no unit
    pytest.importorskip("matplotlib")
    from rollmotion import plotting

    labels = {}

    def keep(fig, path):
        labels[path.name] = [ax.get_ylabel() for ax in fig.axes]

    monkeypatch.setattr(plotting, "save_figure", keep)
    rm.paper.figures(tmp_path, orders=(2,))
    assert labels["example1_roll_angle.png"] == ["roll angle x (rad)", "|HPM - RK4| (rad)"]
    assert labels["example2_velocity.png"][1] == "|HPM - RK4| (rad/s)"
    assert labels["example1_restoring.png"][1] == "|HPM - RK4| (1/s²)"
    assert labels["example2_damping.png"][1] == "|HPM - RK4| (1/s²)"
    figure = plotting.hpm_comparison_figure([0.0, 1.0], {"a": [0.0, 1.0]}, [0.0, 1.0],
                                               ylabel="x", title="t", unit="deg")  # fmt: skip
    assert figure.axes[1].get_ylabel() == "|HPM - RK4| (deg)"


@pytest.mark.parametrize("corrected", [np.array([1.0, 2.0]), "yes", 1])
def test_published_table_corrected_must_be_a_bool(corrected):
    with pytest.raises(rm.InvalidArgumentError, match=r"corrected = .*: must be True or False"):
        rm.paper.published_table(1, corrected=corrected)


def test_reference_solution_beyond_its_limit_names_the_time_as_a_number():
    # review 23: the message read "t[1] = np.float64(20000.0): beyond 10000 s"
    with pytest.raises(rm.InvalidArgumentError, match=r"^t\[1\] = 20000\.0: beyond 10000 s"):
        rm.paper.reference_solution(rm.paper.example1(), np.array([0.0, 2e4]))
