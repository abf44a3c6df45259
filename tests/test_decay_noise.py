"""rm.decay.analyze on noisy records: exact linear decays with white and low-pass filtered noise
of 2, 5 and 10 % of the amplitude and an offset, several seeds each; the accuracy reached is
stated in the tolerances (about twice the rms error measured over 30 seeds). Also: the
smoothing against scipy's Savitzky–Golay filter, the noise model, a noisy hold before the
release, and the clear error beyond what can be resolved."""

from __future__ import annotations

import math

import numpy as np
import pytest

import rollmotion as rm
from rollmotion import _peaks

ZETA, OMEGA_N, AMPLITUDE, DT, DURATION, OFFSET = 0.03, 1.0, 0.2, 0.01, 60.0, 0.004
OMEGA_D = OMEGA_N * math.sqrt(1.0 - ZETA**2)
T_D, T_N = 2.0 * math.pi / OMEGA_D, 2.0 * math.pi / OMEGA_N
SEEDS = range(10)

#: rms over the seeds of the relative errors of ζ and T_d (T_n has T_d's), and of the offset
#: (rad). Measured over 30 seeds: white noise ζ 0.6, 1.4, 2.8 %, T_d 3e-4, 8e-4, 1.7e-3, offset
#: 1.3e-4, 3.4e-4, 6.1e-4 rad; low-pass noise ζ 2.4, 6.6, 16 % (ζ then runs low by 0.4, 2.3 and
#: 9 %: the noise near the roll frequency lifts the small peaks), T_d 1.7e-3, 3.7e-3, 9.5e-3,
#: offset 5.7e-4, 1.3e-3, 2.2e-3 rad (remeasured in review 24, seeds 0-29).
ACCURACY = {  # (noise, level): (ζ, T_d, offset)
    ("white", 0.02): (0.012, 6e-4, 3e-4),
    ("white", 0.05): (0.03, 1.6e-3, 7e-4),
    ("white", 0.10): (0.06, 3.5e-3, 1.3e-3),
    ("low-pass", 0.02): (0.05, 3.5e-3, 1.2e-3),
    ("low-pass", 0.05): (0.12, 8e-3, 3e-3),
    ("low-pass", 0.10): (0.28, 1.6e-2, 5e-3),
}


def clean_decay(t):
    return AMPLITUDE * np.exp(-ZETA * OMEGA_N * t) * np.cos(OMEGA_D * t) + OFFSET


def unit_noise(kind, seed, size):
    """White noise, or white noise through a second-order Butterworth low-pass at 2 Hz (a
    filtered sensor: correlated over about 0.1 s), of unit standard deviation."""
    white = np.random.default_rng(seed).standard_normal(size)
    if kind == "white":
        return white
    from scipy.signal import butter, sosfilt

    filtered = sosfilt(butter(2, 2.0, fs=1.0 / DT, output="sos"), white)
    return filtered / np.std(filtered)


@pytest.mark.parametrize(("kind", "level"), list(ACCURACY))
def test_noisy_linear_decays(kind, level):
    t = np.arange(0.0, DURATION, DT)
    rows = []
    for seed in SEEDS:
        x = clean_decay(t) + level * AMPLITUDE * unit_noise(kind, seed, t.size)
        result = rm.decay.analyze(t, x)
        # The release is found (late rather than early: by the time the decay takes to leave
        # the noise band, up to 0.16 of a period with low-pass noise of 10 %), and the peaks
        # alternate, half a period apart.
        assert 0.0 <= result.t_start < (0.15 if kind == "white" else 0.2) * T_D
        signs = np.sign(result.peak_values - result.offset)
        assert np.all(signs[1:] == -signs[:-1])
        # No spurious (half as long) or missed (twice) half-cycle; near the floor the times
        # of the peaks scatter, by up to 30 % with low-pass noise of 10 %.
        np.testing.assert_allclose(np.diff(result.peak_times), T_D / 2, rtol=0.4)
        assert result.n_cycles >= (10 if kind == "white" else 5)
        rows.append((result.damping_ratio / ZETA - 1, result.damped_period / T_D - 1,
                     result.natural_period / T_N - 1, result.offset - OFFSET,
                     (result.damping_ratio - ZETA) / result.damping_ratio_error))  # fmt: skip
    errors = np.sqrt(np.mean(np.square(rows), axis=0))
    zeta, period, offset = ACCURACY[kind, level]
    assert errors[0] < zeta
    assert errors[1] < period
    assert errors[2] < period
    assert errors[3] < offset
    if kind == "white":  # the stated error of ζ is honest (white noise: no bias)
        assert 0.6 < errors[4] < 1.6


@pytest.mark.parametrize("kind", ["white", "low-pass"])
def test_noise_is_measured(kind):
    t = np.arange(0.0, DURATION, DT)
    sigma = 0.05 * AMPLITUDE
    result = rm.decay.analyze(t, clean_decay(t) + sigma * unit_noise(kind, 1, t.size))
    if kind == "white":
        assert result.noise == pytest.approx(sigma, rel=0.05)
        assert result.noise_correlation_time < DT
    else:
        # What the smoothing removes: the part of the noise above the roll band (about 70 %
        # of this noise, correlated over 0.08 s); the peaks' scatter tells the rest.
        assert 0.6 * sigma < result.noise < 0.8 * sigma
        assert 0.05 < result.noise_correlation_time < 0.12
        assert result.peak_error > 0.5 * sigma


def test_smoothing_is_scipys_savitzky_golay():
    from scipy.signal import savgol_filter

    rng = np.random.default_rng(4)
    y = np.cumsum(rng.standard_normal(3000)) + rng.standard_normal(3000)
    for window in (7, 31, 157):
        ours = _peaks.smooth(y, window)
        theirs = savgol_filter(y, window, 5, mode="interp")
        # scipy fits powers of the unscaled offsets: its weights carry errors of about 5e-11
        # at 157 samples (ours are exact to 1e-16: below).
        np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-8 * np.max(np.abs(y)))


def test_smoothing_weights_are_exact():
    from fractions import Fraction

    window, degree = 157, 5
    half = window // 2
    offsets = [Fraction(i) for i in range(-half, half + 1)]
    # The central weights e0ᵀ(VᵀV)⁻¹Vᵀ in rationals: solve (VᵀV)·c = e0 by elimination.
    rows = [[sum(u ** (a + b) for u in offsets) for b in range(degree + 1)] + [Fraction(a == 0)]
            for a in range(degree + 1)]  # fmt: skip
    for i in range(degree + 1):
        for r in range(degree + 1):
            if r != i:
                factor = rows[r][i] / rows[i][i]
                rows[r] = [a - factor * b for a, b in zip(rows[r], rows[i])]
    c = [rows[i][-1] / rows[i][i] for i in range(degree + 1)]
    exact = np.array([float(sum(c[k] * u**k for k in range(degree + 1))) for u in offsets])
    np.testing.assert_allclose(_peaks.smooth(np.eye(window)[half], window)[::-1], exact,
                               rtol=0, atol=1e-15)  # fmt: skip


@pytest.mark.parametrize("level", [0.02, 0.05, 0.10])
def test_noisy_hold_before_the_release(level):
    t = np.arange(0.0, 70.0, DT)
    release = 10.0
    x = np.where(t < release, AMPLITUDE + OFFSET, clean_decay(np.maximum(t - release, 0.0)))
    x[: int(3.0 / DT)] = OFFSET  # upright, then heeled quickly and held
    for seed in range(4):
        noisy = x + level * AMPLITUDE * unit_noise("white", seed, t.size)
        result = rm.decay.analyze(t, noisy)
        # Never inside the hold; late by at most a tenth of a period at 10 % noise.
        assert release <= result.t_start < release + 0.1 * T_D
        assert t[rm.decay.find_release(t, noisy)] == result.t_start
        assert result.damping_ratio == pytest.approx(ZETA, rel=6 * level)


def test_beyond_what_can_be_resolved_is_a_clear_error():
    t = np.arange(0.0, DURATION, DT)
    x = clean_decay(t) + 0.5 * AMPLITUDE * unit_noise("white", 0, t.size)
    with pytest.raises(rm.InvalidArgumentError, match=r"too noisy .* The noise \(standard "
                       r"deviation 0\.\d+, \d+(\.\d+)? % of the release amplitude"):  # fmt: skip
        rm.decay.analyze(t, x)


def test_the_period_error_of_too_few_peaks_is_unknown_not_zero():
    """Four peaks (two cycles): the peaks' times get errors from their scatter, which needs
    six; the period's error was 0.0 ("T_d = 4.97282 +- 0 s" in the CLI, review 24), a claim
    of an exact period from a noisy record. It is NaN now, printed n/a; twenty peaks keep one.
    """
    rng = np.random.default_rng(3)
    t = np.arange(0.0, 60.0, 0.02)
    wd = 2 * np.pi / 5.0
    clean = 0.2 * np.exp(-0.05 * wd * t) * np.cos(wd * t)
    x = clean + 1e-3 * rng.standard_normal(t.size)
    short = rm.decay.analyze(t[t < 11.0], x[t < 11.0])
    assert len(short.peak_times) < 6 and math.isnan(short.damped_period_error)
    assert "+- n/a s" in short.summary()
    assert abs(short.damped_period - 5.0) < 0.05  # the period itself is still measured
    long = rm.decay.analyze(t, x)
    assert len(long.peak_times) >= 6 and 0.0 < long.damped_period_error < 0.05
