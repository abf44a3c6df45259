"""rm.decay.analyze: peaks, decrement, damping ratio and periods against exact linear decays,
with noise and an offset, the release, the errors, and the KVLCC2 model test."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import rollmotion as rm
from conftest import shared_path


def linear_decay(zeta: float, omega_n: float, amplitude: float, t: np.ndarray) -> np.ndarray:
    """x = A·e^(-ζω_n·t)·cos(ω_d·t), exact: its same-sign peaks are T_d apart, ratio e^δ."""
    omega_d = omega_n * math.sqrt(1.0 - zeta**2)
    return amplitude * np.exp(-zeta * omega_n * t) * np.cos(omega_d * t)


def periods(zeta: float, omega_n: float) -> tuple[float, float]:
    return 2 * math.pi / (omega_n * math.sqrt(1 - zeta**2)), 2 * math.pi / omega_n


LINEAR_CASES = [  # zeta, omega_n (rad/s), amplitude (rad), dt (s), duration (s)
    (0.025, 2.0, 0.2, 0.01, 60.0),
    (0.005, 0.6283, 0.35, 0.05, 300.0),
    (0.1, 2.5, 0.15, 0.01, 30.0),
    (0.2, 6.0, 0.3, 0.005, 8.0),
]


@pytest.mark.parametrize(("zeta", "omega_n", "amplitude", "dt", "duration"), LINEAR_CASES)
def test_linear_decay_exact(zeta, omega_n, amplitude, dt, duration):
    t = np.arange(0.0, duration, dt)
    result = rm.decay.analyze(t, linear_decay(zeta, omega_n, amplitude, t))
    t_d, t_n = periods(zeta, omega_n)
    assert result.damping_ratio == pytest.approx(zeta, rel=1e-3)
    assert result.damped_period == pytest.approx(t_d, rel=1e-4)
    assert result.natural_period == pytest.approx(t_n, rel=1e-4)
    # Every cycle, not only the mean.
    np.testing.assert_allclose(result.damping_ratios, zeta, rtol=1e-3)
    np.testing.assert_allclose(result.damped_periods, t_d, rtol=1e-4)
    assert result.zeta_coefficients[1] == pytest.approx(0.0, abs=1e-3 * zeta / amplitude)


#: Tolerances of T_d and T_n with noise 1e-4 (rad): about four times the rms error over 40
#: seeds (2e-5, 4e-6, 2e-4 and 4e-4 of the period for the four cases: a heavily damped decay
#: has fewer, smaller peaks).
PERIOD_TOLERANCE_WITH_NOISE = {0.025: 1e-4, 0.005: 1e-4, 0.1: 1e-3, 0.2: 2e-3}


@pytest.mark.parametrize(("zeta", "omega_n", "amplitude", "dt", "duration"), LINEAR_CASES)
def test_linear_decay_with_noise_and_offset(zeta, omega_n, amplitude, dt, duration):
    rng = np.random.default_rng(7)
    t = np.arange(0.0, duration, dt)
    offset = 0.01
    x = linear_decay(zeta, omega_n, amplitude, t) + offset + 1e-4 * rng.standard_normal(t.size)
    result = rm.decay.analyze(t, x)
    t_d, t_n = periods(zeta, omega_n)
    tolerance = PERIOD_TOLERANCE_WITH_NOISE[zeta]
    assert result.damping_ratio == pytest.approx(zeta, rel=1e-3 if zeta < 0.05 else 3e-3)
    assert result.damped_period == pytest.approx(t_d, rel=tolerance)
    assert result.natural_period == pytest.approx(t_n, rel=tolerance)
    assert result.offset == pytest.approx(offset, abs=5e-5)
    assert result.noise == pytest.approx(1e-4, rel=0.15)
    assert result.noise_correlation_time < dt  # white


def test_offset_removed_half_cycle_decrements_do_not_alternate():
    zeta, omega_n = 0.02, 2.0
    t = np.arange(0.0, 60.0, 0.01)
    result = rm.decay.analyze(t, 0.02 + linear_decay(zeta, omega_n, 0.15, t))
    delta = 2 * math.pi * zeta / math.sqrt(1 - zeta**2)
    np.testing.assert_allclose(result.half_cycle_decrements, delta / 2, rtol=1e-4)
    # About zero instead of the offset, they alternate strongly.
    raw = np.abs(result.peak_values)
    alternating = np.log(raw[:-1] / raw[1:])
    assert np.all(np.abs(alternating - delta / 2) > 0.1 * delta)


def test_noise_makes_no_spurious_peaks():
    rng = np.random.default_rng(3)
    t = np.arange(0.0, 300.0, 0.01)
    x = linear_decay(0.02, 1.0, 0.2, t) + 0.005 + 1e-3 * rng.standard_normal(t.size)
    result = rm.decay.analyze(t, x)
    signs = np.sign(result.peak_values - result.offset)
    assert np.all(signs[1:] == -signs[:-1]), "peaks alternate in sign"
    half = np.diff(result.peak_times)
    t_d = periods(0.02, 1.0)[0]
    # A spurious peak would halve a half-period, a missed one double it; near the floor the
    # peaks' times scatter by a few per cent.
    np.testing.assert_allclose(half, t_d / 2, rtol=0.15)
    np.testing.assert_allclose(half[:40], t_d / 2, rtol=0.01)
    # Peaks stop where the decay sinks into the noise: at five times a peak's error (its
    # quartic fit over a third of a period averages 209 samples: about 0.13 of the noise) or
    # eight times the noise left by the smoothing (degree 5 over a quarter period, 157
    # samples: √h0 of white noise, h0 its central weight).
    from scipy.signal import savgol_coeffs

    assert result.peak_error == pytest.approx(1e-3 * 0.13, rel=0.2)
    smoothed = 1e-3 * math.sqrt(savgol_coeffs(157, 5)[78])
    floor = max(5 * result.peak_error, 8 * smoothed)
    assert result.amplitudes.min() >= floor
    expected = 2 * math.log(0.2 / floor) / (0.02 * 1.0) / t_d  # half-cycles above the floor
    assert abs(len(result.peak_times) - expected) <= 3
    assert result.noise == pytest.approx(1e-3, rel=0.05)


@settings(max_examples=30, deadline=None)
@given(
    zeta=st.floats(0.003, 0.25),
    omega_n=st.floats(0.4, 8.0),
    amplitude=st.floats(0.01, 0.8),
    offset=st.floats(-0.05, 0.05),
    phase=st.floats(-0.3, 0.3),
)
def test_linear_decay_property(zeta, omega_n, amplitude, offset, phase):
    # 40 samples per period, 12 cycles (or until the amplitude falls by 1e3).
    t_d = periods(zeta, omega_n)[0]
    cycles = min(12.0, math.log(1e3) / (zeta * omega_n * t_d))
    t = np.arange(0.0, max(cycles, 2.5) * t_d, t_d / 40)
    omega_d = 2 * math.pi / t_d
    x = offset + amplitude * np.exp(-zeta * omega_n * t) * np.cos(omega_d * t + phase)
    result = rm.decay.analyze(t, x, t_start=None)
    assert result.damping_ratio == pytest.approx(zeta, rel=2e-3)
    assert result.damped_period == pytest.approx(t_d, rel=2e-4)
    assert result.offset == pytest.approx(offset, abs=1e-6 * amplitude + 1e-12)
    assert np.all(np.diff(result.peak_times) > 0)
    signs = np.sign(result.peak_values - result.offset)
    assert np.all(signs[1:] == -signs[:-1])


def test_envelopes():
    zeta, omega_n, amplitude = 0.05, 2.0, 0.3
    t = np.arange(0.0, 40.0, 0.01)
    result = rm.decay.analyze(t, linear_decay(zeta, omega_n, amplitude, t), t_start=None)
    # The envelope passes through the peaks.
    np.testing.assert_allclose(result.envelope(result.peak_times), result.amplitudes, rtol=1e-12)
    # Eq. (25): x(0)·e^(-d·t/2) with d = 2ζω_n; the peaks of a linear decay lie on it times
    # cos(atan(ζ/√(1-ζ²))) = √(1-ζ²).
    np.testing.assert_allclose(
        result.paper_envelope(t), amplitude * np.exp(-zeta * omega_n * t), rtol=2e-3
    )
    np.testing.assert_allclose(
        result.amplitudes, math.sqrt(1 - zeta**2) * result.paper_envelope(result.peak_times),
        rtol=1e-4,
    )  # fmt: skip


def test_peak_refinement_below_the_sampling_step():
    # A coarse grid (25 samples per period): the refined peaks are far better than the samples.
    t_d = 2 * math.pi / math.sqrt(1 - 0.03**2)
    t = np.arange(0.0, 20 * t_d, t_d / 25)
    result = rm.decay.analyze(t, linear_decay(0.03, 1.0, 0.2, t), t_start=None)
    exact_times = (np.arange(1, len(result.peak_times) + 1) * math.pi - math.atan(0.03 /
                   math.sqrt(1 - 0.03**2))) / (2 * math.pi / t_d)  # fmt: skip
    # Peaks of e^-at·cos(wt): tan(wt) = -a/w, so t_k = (kπ - atan(a/w))/w.
    np.testing.assert_allclose(result.peak_times, exact_times, atol=1e-3 * (t_d / 25))


def test_release_after_a_hold_is_found():
    rng = np.random.default_rng(11)
    dt = 0.01
    t = np.arange(0.0, 70.0, dt)
    release = 10.0
    x = np.where(t < release, 0.2, linear_decay(0.03, 2.0, 0.2, np.maximum(t - release, 0.0)))
    x = x + 1e-4 * rng.standard_normal(t.size)
    x[: int(3.0 / dt)] = 1e-4 * rng.standard_normal(int(3.0 / dt))  # upright before the heel
    result = rm.decay.analyze(t, x)
    assert result.t_start == pytest.approx(release, abs=10 * dt)  # the walk out of the noise band
    assert result.damping_ratio == pytest.approx(0.03, rel=2e-3)


def test_pandas_series_with_a_time_index():
    pd = pytest.importorskip("pandas")
    t = np.arange(0.0, 40.0, 0.01)
    x = linear_decay(0.04, 1.5, 0.2, t)
    from_series = rm.decay.analyze(pd.Series(x, index=t))
    from_arrays = rm.decay.analyze(pd.Series(t), pd.Series(x))
    np.testing.assert_array_equal(from_series.peak_times, rm.decay.analyze(t, x).peak_times)
    np.testing.assert_array_equal(from_arrays.amplitudes, from_series.amplitudes)
    table = from_series.to_pandas()
    assert list(table.columns) == ["amplitude", "log_decrement", "damping_ratio",
                                   "damped_period", "natural_period"]  # fmt: skip
    assert len(table) == from_series.n_cycles
    np.testing.assert_allclose(table["damping_ratio"], 0.04, rtol=1e-3)


def test_a_series_indexed_by_sample_numbers_is_refused():
    # audit ikeda-identify-gz item 12: df["phi"] of read_csv has a RangeIndex; its sample
    # numbers were read as seconds (T_d = 314.16 s for 3.1416 s), silently
    pd = pytest.importorskip("pandas")
    t = np.arange(0.0, 60.0, 0.01)
    x = 0.2 * np.exp(-0.05 * t) * np.cos(2.0 * t)
    message = r"x: a pandas Series indexed by 0, 1, \.\.\., 5999 \(a RangeIndex of step 1\): " \
              r"sample numbers, not times in s"  # fmt: skip
    with pytest.raises(rm.InvalidArgumentError, match=message):
        rm.decay.analyze(pd.Series(x))
    # a slice of a frame keeps integers of step 1 (an Index, no longer a RangeIndex)
    with pytest.raises(rm.InvalidArgumentError, match=r"indexed by 500, 501, .* \(a Index of step"):
        rm.decay.analyze(pd.Series(x[500:], index=np.arange(500, 6000)))
    with pytest.raises(rm.InvalidArgumentError, match="sample numbers"):
        rm.identify(pd.Series(x))
    with pytest.raises(rm.InvalidArgumentError, match="sample numbers"):
        rm.decay.find_release(pd.Series(x), None)
    # times as the index, or as integers of another step, or floats every second, are times
    by_time = rm.decay.analyze(pd.Series(x, index=t))
    assert by_time.damped_period == pytest.approx(math.pi, rel=1e-6)
    slow = 0.2 * np.exp(-0.005 * np.arange(600.0)) * np.cos(0.2 * np.arange(600.0))
    by_second = rm.decay.analyze(pd.Series(slow, index=np.arange(600.0)))
    assert by_second.damped_period == pytest.approx(2 * math.pi / 0.2, rel=1e-3)
    assert rm.decay.analyze(pd.Series(x, index=np.arange(0, 12000, 2))).damped_period == (
        pytest.approx(200 * math.pi, rel=1e-6)
    )


@pytest.mark.parametrize(
    ("t", "x", "message"),
    [
        (np.arange(0, 3.0, 0.01), None, "x is missing"),
        (np.arange(0, 10.0, 0.01), np.zeros(5), "same length"),
        (np.array([0.0, 1.0, 1.0, 2.0] * 10), np.zeros(40), "increase strictly"),
        (np.arange(0, 10.0, 0.01), np.full(1000, np.nan), r"x\[0\] = nan"),
        (np.arange(0, 0.1, 0.01), np.zeros(10), "too short"),
    ],
)
def test_bad_records(t, x, message):
    with pytest.raises(rm.InvalidArgumentError, match=message):
        rm.decay.analyze(t, x)


def test_too_short_and_not_a_decay():
    t = np.arange(0.0, 4.0, 0.01)  # less than one cycle of a 6.3 s period
    with pytest.raises(rm.InvalidArgumentError, match="too short or not a decay"):
        rm.decay.analyze(t, linear_decay(0.02, 1.0, 0.2, t))
    t = np.arange(0.0, 60.0, 0.01)
    growing = 0.01 * np.exp(0.03 * t) * np.cos(t)
    with pytest.raises(rm.InvalidArgumentError, match="amplitudes grow"):
        rm.decay.analyze(t, growing, t_start=None)
    noise = 1e-3 * np.random.default_rng(0).standard_normal(t.size)
    with pytest.raises(rm.InvalidArgumentError, match="not a decay"):
        rm.decay.analyze(t, noise)
    with pytest.raises(rm.InvalidArgumentError, match="not a decay"):
        rm.decay.analyze(t, np.full(t.size, 0.1))
    ramp = np.linspace(0.0, 1.0, t.size)
    with pytest.raises(rm.InvalidArgumentError, match="too short or not a decay"):
        rm.decay.analyze(t, ramp, t_start=None)


def test_coarse_sampling_and_bad_options():
    t = np.arange(0.0, 200.0, 0.7)  # 9 samples per 6.3 s period
    with pytest.raises(rm.InvalidArgumentError, match="sampled too coarsely"):
        rm.decay.analyze(t, linear_decay(0.02, 1.0, 0.2, t), t_start=None)
    t = np.arange(0.0, 60.0, 0.01)
    x = linear_decay(0.02, 1.0, 0.2, t)
    with pytest.raises(rm.InvalidArgumentError, match="t_start = 'first'"):
        rm.decay.analyze(t, x, t_start="first")
    with pytest.raises(rm.InvalidArgumentError, match=r"t_start = 100\.0: outside the record"):
        rm.decay.analyze(t, x, t_start=100.0)
    with pytest.raises(rm.InvalidArgumentError, match="min_amplitude"):
        rm.decay.analyze(t, x, min_amplitude=math.nan)


def test_explicit_start_and_min_amplitude():
    t = np.arange(0.0, 120.0, 0.01)
    x = linear_decay(0.02, 1.0, 0.2, t)
    late = rm.decay.analyze(t, x, t_start=30.0)
    assert late.t_start == pytest.approx(30.0)
    assert late.peak_times[0] > 30.0
    few = rm.decay.analyze(t, x, min_amplitude=0.1)
    assert few.amplitudes.min() >= 0.1
    assert len(few.peak_times) < len(late.peak_times)


def exact_peaks(zeta: float, omega_n: float, amplitude: float, count: int):
    """Times and amplitudes of the extremes of :func:`linear_decay` after t = 0: tan(ω_d·t) =
    -ζω_n/ω_d, so t_k = (kπ - atan(ζω_n/ω_d))/ω_d, and |x| = A·e^(-ζω_n·t_k)·|cos(ω_d·t_k)|.
    """
    omega_d = omega_n * math.sqrt(1 - zeta**2)
    times = (np.arange(1, count + 1) * math.pi - math.atan(zeta * omega_n / omega_d)) / omega_d
    return times, np.abs(linear_decay(zeta, omega_n, amplitude, times))


@pytest.mark.parametrize("dropped", [0.02, 0.1])
def test_dropped_samples_are_resampled_before_the_peaks(dropped):
    # Review 23: the smoothing and the peak refinement work in samples; a record with dropped
    # samples analysed as it was put its peaks 0.75 % (2 % dropped) and 1.9 % (10 %) of a period
    # off, ζ 5e-4 and 2.5e-3 off, silently. Resampled by a cubic spline: 1e-5 of a period.
    t_d, _ = periods(0.03, 1.0)
    grid = np.arange(0.0, 30 * t_d, t_d / 50)
    keep = np.random.default_rng(5).uniform(size=grid.size) > dropped
    keep[0] = True
    t = grid[keep]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rm.RangeWarning)  # a run of dropped samples, a gap
        result = rm.decay.analyze(t, linear_decay(0.03, 1.0, 0.2, t), t_start=None)
    times, amplitudes = exact_peaks(0.03, 1.0, 0.2, len(result.peak_times))
    np.testing.assert_allclose(result.peak_times, times, rtol=0, atol=5e-5 * t_d)
    np.testing.assert_allclose(result.amplitudes, amplitudes, rtol=1e-4)
    assert result.damping_ratio == pytest.approx(0.03, rel=2e-5)
    assert result.damped_period == pytest.approx(t_d, rel=2e-6)
    assert result.resampled


def test_jittered_times_are_resampled():
    # Times jittered by ±20 % of the step, read as uniform, made ζ 3e-3 off.
    t_d, _ = periods(0.03, 1.0)
    grid = np.arange(0.0, 30 * t_d, t_d / 50)
    t = grid + 0.2 * (t_d / 50) * np.random.default_rng(5).uniform(-1, 1, grid.size)
    t[0] = 0.0
    result = rm.decay.analyze(t, linear_decay(0.03, 1.0, 0.2, t), t_start=None)
    assert result.damping_ratio == pytest.approx(0.03, rel=1e-5)
    assert result.damped_period == pytest.approx(t_d, rel=1e-6)
    assert result.resampled
    assert not rm.decay.analyze(grid, linear_decay(0.03, 1.0, 0.2, grid)).resampled


def test_a_gap_longer_than_the_sampling_the_analysis_needs_warns():
    t_d, _ = periods(0.03, 1.0)
    t = np.arange(0.0, 30 * t_d, t_d / 50)
    x = linear_decay(0.03, 1.0, 0.2, t)
    keep = np.abs(t - 10.3 * t_d) > t_d / 8  # a gap of a quarter period
    gap = r"t: a gap of 1\.\d+ s in the record after t = 6[34]\."
    with pytest.warns(rm.RangeWarning, match=gap):
        rm.decay.analyze(t[keep], x[keep])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        keep = np.abs(t - 10.3 * t_d) > t_d / 30  # a few samples: no gap to speak of
        rm.decay.analyze(t[keep], x[keep])


def test_a_negative_min_amplitude_is_refused():
    # Review 23: it was taken, and kept the extremes on the wrong side of the offset.
    t = np.arange(0.0, 60.0, 0.01)
    with pytest.raises(rm.InvalidArgumentError, match=r"min_amplitude = -0\.01: must be >= 0"):
        rm.decay.analyze(t, linear_decay(0.02, 1.0, 0.2, t), min_amplitude=-0.01)


def test_find_release_of_a_series():
    # Review 23: find_release documented a Series without x, but x was required.
    pd = pytest.importorskip("pandas")
    t = np.arange(0.0, 60.0, 0.01)
    x = np.where(t < 5.0, 0.2, linear_decay(0.02, 1.0, 0.2, t - 5.0))
    release = rm.decay.find_release(pd.Series(x, index=t))
    assert release == rm.decay.find_release(t, x)
    assert t[release] == pytest.approx(5.0, abs=0.1)


# -- the real KVLCC2 model test (not in the repository) ------------------------------------------
def kvlcc2():
    path = shared_path("data", "kvlcc2-roll-decay", "model_test_21337.csv")
    return rm.io.read_decay(path, time="time", angle="phi")


def test_kvlcc2_decay_analysis():
    t, x = kvlcc2()
    result = rm.decay.analyze(t, x)
    assert result.t_start == pytest.approx(24.92, abs=0.05)  # released near 24.9 s
    assert result.damped_period == pytest.approx(2.54, abs=0.01)
    assert abs(math.degrees(result.offset)) < 0.05
    # ζ falls with amplitude: about 0.009 near 9 degrees, 0.005 near 5 degrees.
    assert result.damping_ratio_at(math.radians(9.0)) == pytest.approx(0.0085, abs=0.001)
    assert result.damping_ratio_at(math.radians(5.0)) == pytest.approx(0.005, abs=0.001)
    assert result.zeta_coefficients[1] > 0
    assert 40 <= result.n_cycles <= 60


def test_decay_analysis_figure(tmp_path):
    pytest.importorskip("matplotlib")
    from rollmotion.plotting import decay_analysis

    t = np.arange(0.0, 40.0, 0.01)
    x = linear_decay(0.04, 1.5, 0.2, t)
    result = rm.decay.analyze(t, x)
    figure = decay_analysis(result, t, x, tmp_path / "decay.png", units="deg")
    assert (tmp_path / "decay.png").stat().st_size > 10_000
    top, bottom = figure.axes
    assert len(bottom.lines[0].get_xdata()) == result.n_cycles
    # Every axis has its unit; the ζ(A) line spans the measured amplitudes only.
    assert top.get_xlabel() == "time t (s)" and top.get_ylabel() == "roll angle (deg)"
    assert bottom.get_xlabel() == "amplitude of the cycle (deg)"
    assert bottom.get_ylabel() == "damping ratio zeta (-)"
    line = bottom.lines[1].get_xdata()
    assert line.min() == pytest.approx(math.degrees(result.cycle_amplitudes.min()), rel=1e-12)
    assert line.max() == pytest.approx(math.degrees(result.cycle_amplitudes.max()), rel=1e-12)


def test_decay_analysis_figure_draws_degrees_when_labelled_deg():
    """Review 25: units="deg" only relabelled the axes; the record, the peaks, the envelopes
    and the cycle amplitudes stayed in rad (a 0.2 rad decay drawn as 0.2 "deg")."""
    pytest.importorskip("matplotlib")
    from rollmotion.plotting import decay_analysis

    t = np.arange(0.0, 40.0, 0.01)
    x = linear_decay(0.04, 1.5, 0.2, t)
    result = rm.decay.analyze(t, x)
    figure = decay_analysis(result, t, x, units="deg")
    top, bottom = figure.axes
    record, peaks, envelope = top.lines[0], top.lines[1], top.lines[2]
    # independent: np.degrees of the rad values, to 1e-12 (the scale is one multiplication)
    np.testing.assert_allclose(record.get_ydata(), np.degrees(x), rtol=1e-12, atol=0)
    np.testing.assert_allclose(peaks.get_ydata(), np.degrees(result.peak_values), rtol=1e-12)
    after = t[t >= result.t_start]
    expected = np.degrees(result.offset + result.envelope(after))
    np.testing.assert_allclose(envelope.get_ydata(), expected, rtol=1e-12)
    expected = np.degrees(result.cycle_amplitudes)
    np.testing.assert_allclose(bottom.lines[0].get_xdata(), expected, rtol=1e-12)
    assert abs(top.get_ylim()[1]) > 10.0  # 0.2 rad = 11.5 deg
    rad = decay_analysis(result, t, x)  # the default draws rad, unchanged
    np.testing.assert_array_equal(rad.axes[0].lines[0].get_ydata(), x)
    assert rad.axes[0].get_ylabel() == "roll angle (rad)"


def test_decay_analysis_figure_refuses_a_record_in_degrees():
    pytest.importorskip("matplotlib")
    from rollmotion.plotting import decay_analysis

    t = np.arange(0.0, 40.0, 0.01)
    x = linear_decay(0.04, 1.5, 0.2, t)
    result = rm.decay.analyze(t, x)
    with pytest.raises(rm.InvalidArgumentError, match=r"^x: the record is .* in rad"):
        decay_analysis(result, t, np.degrees(x), units="deg")
    with pytest.warns(rm.RangeWarning):
        in_degrees = rm.decay.analyze(t, np.degrees(x))
    beyond = r"^analysis: amplitudes up to 1\d\.\d+ are beyond π/2 rad"
    with pytest.raises(rm.InvalidArgumentError, match=beyond):
        decay_analysis(in_degrees, t, np.degrees(x), units="deg")
    with pytest.raises(rm.InvalidArgumentError, match=r"^units = 'degrees'"):
        decay_analysis(result, t, x, units="degrees")  # type: ignore[arg-type]


@pytest.mark.parametrize("scale", [1e-250, 1e-12, 1e12, 1e300])
def test_the_analysis_is_scale_free(scale):
    import warnings

    t = np.arange(0.0, 60.0, 0.01)
    x = linear_decay(0.03, 1.0, 0.2, t) + 0.004
    reference = rm.decay.analyze(t, x)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no overflow, underflow or division on the way
        warnings.simplefilter("ignore", rm.RangeWarning)  # angles beyond π/2 above 1e1
        scaled = rm.decay.analyze(t, scale * x)
    assert scaled.damping_ratio == pytest.approx(reference.damping_ratio, rel=1e-12)
    assert scaled.damped_period == pytest.approx(reference.damped_period, rel=1e-12)
    assert scaled.offset / scale == pytest.approx(reference.offset, rel=1e-9)
    assert scaled.zeta_coefficients[1] * scale == pytest.approx(
        reference.zeta_coefficients[1], rel=1e-9
    )


def test_records_below_floating_point_precision_are_a_clear_error():
    t = np.arange(0.0, 60.0, 0.01)
    with pytest.raises(rm.InvalidArgumentError, match=r"x: the record's excursions \(2e-301\) "
                       r"are below 1e-292, where floating point loses its precision"):  # fmt: skip
        rm.decay.analyze(t, 1e-300 * linear_decay(0.03, 1.0, 0.2, t))


def test_what_the_hostile_suite_found_in_decay():
    """An empty record (np.median warned "Mean of empty slice"); the paper envelope long before
    the release (exp overflowed, with a RuntimeWarning): inf, as at t = −inf; ω(A) of a fit
    beyond A = 1e154, where A² overflows (0·inf was nan): A·√(3/4·c3) to leading order, and
    ζ(A) = d1/(2ω) then."""
    from rollmotion._decay_fit import equivalent_damping_ratio, natural_frequency

    t = np.arange(0.0, 40.0, 0.01)
    result = rm.decay.analyze(t, linear_decay(0.05, 2.0, 0.3, t), t_start=None)
    model = rm.RollModel(rm.Damping(0.05), rm.Restoring(0.4, 0.5))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(rm.InvalidArgumentError, match=r"^x: an empty record"):
            rm.decay.find_release(np.empty(0), np.empty(0))
        far = result.paper_envelope([-1e17, -math.inf, result.t_start])
        omega = natural_frequency(model, [1e200, -1e160, math.inf, 0.1])
        zeta = equivalent_damping_ratio(model, 1e200)
    assert far[0] == far[1] == math.inf and far[2] == pytest.approx(abs(result.x_release))
    np.testing.assert_allclose(omega[:2], math.sqrt(0.375) * np.array([1e200, 1e160]), rtol=1e-15)
    assert omega[2] == math.inf
    assert omega[3] == pytest.approx(math.sqrt(0.4 + 0.375 * 0.01), rel=1e-15)
    assert zeta == pytest.approx(0.05 / (2 * math.sqrt(0.375) * 1e200), rel=1e-15)


def test_a_record_of_angles_near_the_largest_float_is_refused_by_name():
    # the median of [-1e308, -1e308] overflowed (a RuntimeWarning), and the excursions of
    # [-1.7e308, 1.7e308, 1.7e308] about 1.7e308 overflow: both are records in no unit
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(rm.InvalidArgumentError, match=r"^x: not a decay: .*constant"):
            rm.decay.find_release([-1e308, -5e-324], [-1e308, -1e308])
        with pytest.raises(rm.InvalidArgumentError, match=r"^x: the record's excursions from"):
            rm.decay.find_release([0.0, 1.0, 2.0], [-1.7e308, 1.7e308, 1.7e308])
