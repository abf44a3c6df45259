"""rm.identify on noisy decays: the issue's reference decay (d1 0.02, d2 0.1, c1 1, c3 -0.1,
x0 0.2 rad, 60 s at 100 Hz) with an offset and white or low-pass filtered noise of 2, 5 and
10 % of the amplitude, several seeds each. The accuracy reached is stated in the tolerances
(about twice the rms relative error measured over 20 seeds); at every seed the error stays
within four of the fit's own standard errors."""

from __future__ import annotations

import re
import warnings

import numpy as np
import pytest

import rollmotion as rm

TRUE = {"d1": 0.02, "d2": 0.1, "c1": 1.0, "c3": -0.1}
X0, OFFSET, DURATION, DT = 0.2, 0.003, 60.0, 0.01
SEEDS = range(6)

#: rms relative errors measured over 20 seeds (white: d1 3.2, 8.5, 18 %, d2 5.6, 15, 31 %,
#: c1 0.04, 0.09, 0.18 %, c3 26, 65, 128 %; low-pass noise, near the roll band, is about four
#: times worse). c3 = -0.1 changes the restoring by 0.4 % at 0.2 rad: noise hides it first.
ACCURACY = {  # (noise, level): d1, d2, c1, c3
    ("white", 0.02): (0.06, 0.11, 8e-4, 0.5),
    ("white", 0.05): (0.16, 0.3, 1.8e-3, 1.3),
    ("white", 0.10): (0.35, 0.6, 3.6e-3, 2.6),
    ("low-pass", 0.02): (0.28, 0.5, 3.5e-3, 2.5),
    ("low-pass", 0.05): (0.7, 1.3, 8.5e-3, 6.0),
    ("low-pass", 0.10): (1.5, 2.8, 1.7e-2, 12.0),
}


@pytest.fixture(scope="module")
def decay():
    run = rm.simulate(rm.RollModel.from_coefficients(**TRUE), X0, 0.0, t_end=DURATION, dt=DT)
    return run.t, run.x


def unit_noise(kind, seed, size):
    white = np.random.default_rng(seed).standard_normal(size)
    if kind == "white":
        return white
    from scipy.signal import butter, sosfilt

    filtered = sosfilt(butter(2, 2.0, fs=1.0 / DT, output="sos"), white)
    return filtered / np.std(filtered)


@pytest.mark.parametrize(("kind", "level"), list(ACCURACY))
def test_noisy_decays_are_identified(decay, kind, level):
    t, x = decay
    errors, scores = [], []
    for seed in SEEDS:
        noisy = x + OFFSET + level * X0 * unit_noise(kind, seed, t.size)
        with warnings.catch_warnings():
            # At 5 and 10 % noise d1 or d2 can come out negative: said, and tested elsewhere.
            warnings.simplefilter("ignore", rm.NegativeDampingWarning)
            fit = rm.identify(t, noisy)
        assert fit.rms == pytest.approx(level * X0, rel=0.05)  # the residual is the noise
        errors.append([fit.coefficients[k] / v - 1 for k, v in TRUE.items()])
        scores.append([(fit.coefficients[k] - v) / fit.standard_errors[k]
                       for k, v in TRUE.items()]
                      + [(fit.offset - OFFSET) / fit.standard_errors["offset"]])  # fmt: skip
    rms = np.sqrt(np.mean(np.square(errors), axis=0))
    np.testing.assert_array_less(rms, ACCURACY[kind, level])
    assert np.max(np.abs(scores)) < 4.0


@pytest.mark.parametrize(("seed", "fault"), [(1, "does not complete"), (3, "c1 = -32")])
def test_a_fit_lost_in_noise_names_the_noise_not_a_fixed_restoring(seed: int, fault: str) -> None:
    """At noise 20 % of a decay's amplitude the fit runs astray (x0 = 21 rad with an offset
    cancelling it, or c1 < 0): an error, whose message blamed "a fixed restoring that does not
    fit it, or a GZ table" that was never given (review 23). It now names the noise."""
    from scipy.integrate import solve_ivp

    t = np.arange(0.0, 80.0 + 1e-9, 0.05)
    rhs = lambda _, y: [y[1], -0.02 * y[1] - 0.1 * abs(y[1]) * y[1] - y[0] + 0.4 * y[0] ** 3]  # noqa: E731
    x = solve_ivp(rhs, (0.0, 80.0), [0.3, 0.0], t_eval=t, method="DOP853", rtol=1e-11,
                  atol=1e-13).y[0]  # fmt: skip
    noisy = x + 0.06 * np.random.default_rng(seed).standard_normal(t.size)
    with pytest.raises(rm.ConvergenceError, match=fault) as caught:
        rm.identify(t, noisy)
    message = str(caught.value)
    assert "GZ table" not in message and "fixed restoring" not in message, message
    noise = re.search(r"too noisy to fit \(its noise is ([\d.]+) % of its amplitude\)", message)
    assert noise and 18 < float(noise.group(1)) < 24, message  # the noise added: 0.06 of 0.3
