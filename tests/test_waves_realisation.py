"""rm.waves realisations: the counter-based random numbers (Philox4x64-10 against Random123's
known answers and a pure-Python implementation), stratified frequencies, the ensemble variance
of F against ∫S_F, the second-order statistics of a linear ship against linear_response,
records that do not repeat, bad input."""

from __future__ import annotations

import math
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest
from scipy.stats import chi2

import rollmotion as rm
from rollmotion.waves import realisation
from rollmotion.waves.realisation import SEAWAY_KEY
from waves_reference import components_of, philox_uniforms

SHIP = rm.RollModel(rm.Damping(linear=0.05), rm.Restoring(c1=0.4))
MASK = (1 << 64) - 1


def philox4x64_10(counter, key):
    """Salmon et al. (SC'11), Philox4x64 with 10 rounds, on Python integers."""
    c, k = list(counter), list(key)
    for _ in range(10):
        p0, p1 = 0xD2E7470EE14C6C93 * c[0], 0xCA5A826395121157 * c[2]
        c = [(p1 >> 64) ^ c[1] ^ k[0], p1 & MASK, (p0 >> 64) ^ c[3] ^ k[1], p0 & MASK]
        k = [(k[0] + 0x9E3779B97F4A7C15) & MASK, (k[1] + 0xBB67AE8584CAA73B) & MASK]
    return c


def test_philox_reference_gives_random123s_known_answers():
    # Random123 1.09, kat_vectors: philox4x64 10
    zero = [0x16554D9ECA36314C, 0xDB20FE9D672D0FDC, 0xD7E772CEE186176B, 0x7E68B68AEC7BA23B]
    ones = [0x87B092C3013FE90B, 0x438C3C67BE8D0224, 0x9CC7D7C69CD777B6, 0xA09CAEBF594F0BA0]
    assert philox4x64_10([0] * 4, [0, 0]) == zero
    assert philox4x64_10([MASK] * 4, [MASK] * 2) == ones


@pytest.mark.parametrize(("seed", "index"), [(0, 0), (1, 7), (2**64 - 1, 2**64 - 1), (12345, 99)])
def test_uniforms_are_philox_at_the_documented_key_and_counter(seed, index):
    u = philox_uniforms(seed, [index, 3], 5)
    key = np.array([seed, SEAWAY_KEY], dtype=np.uint64)
    for k in range(5):
        words = philox4x64_10([k + 1, index, 0, 0], [seed, SEAWAY_KEY])
        assert u[0, k].tolist() == [(w >> 11) * 2.0**-53 for w in words[:3]]
        # numpy's own Philox adds one to the counter before each block
        counter = np.array([k, index, 0, 0], dtype=np.uint64)
        raw = np.random.Philox(key=key, counter=counter).random_raw(4)
        assert raw.tolist() == words
        assert u[1, k].tolist() == [
            (w >> 11) * 2.0**-53 for w in philox4x64_10([k + 1, 3, 0, 0], [seed, SEAWAY_KEY])[:3]
        ]


def excitation(hs=4.0, tp=10.0, gamma=3.3):
    """A beam-sea excitation, built once per sea state (the core's seaway is kept per object)."""
    return _EXCITATIONS.setdefault((hs, tp, gamma), _excitation(hs, tp, gamma))


_EXCITATIONS: dict = {}


def _excitation(hs, tp, gamma):
    return rm.waves.beam_sea(rm.waves.jonswap(hs, tp, gamma), SHIP, effective_slope=0.8)


@pytest.mark.parametrize("amplitudes", ["equal", "rayleigh"])
def test_core_components_equal_the_numpy_reference(amplitudes):
    e = excitation(gamma=1.0)
    a, w, p = rm.waves.realisations(e, seed=77, first=2**40, count=50, amplitudes=amplitudes)
    ra, rw, rp = components_of(e, 77, 2**40 + np.arange(50), 100, amplitudes)
    assert np.array_equal(w, rw) and np.array_equal(p, rp)
    np.testing.assert_allclose(a, ra, rtol=4e-16)  # log1p of two libraries


def test_one_component_per_equal_energy_bin():
    e = excitation()
    for n in (1, 7, 100):
        a, w, p = rm.waves.draw_components(e, seed=3, index=11, components=n)
        assert a.shape == w.shape == p.shape == (n,)
        # C(ω_k) / m0 in [k/N, (k+1)/N): C the cumulative of the piecewise-linear S_F
        grid, s = e.frequency, e.density
        fine = np.union1d(grid, w)
        density = np.interp(fine, grid, s)
        cumulative = np.concatenate(([0.0], np.cumsum(0.5 * (density[1:] + density[:-1])
                                                      * np.diff(fine))))  # fmt: skip
        c = np.interp(w, fine, cumulative) / e.m0
        k = np.arange(n)
        assert np.all(c >= k / n - 1e-12) and np.all(c < (k + 1) / n + 1e-12)
        assert np.all(np.diff(w) > 0)
        np.testing.assert_allclose(a, math.sqrt(2 * e.m0 / n), rtol=1e-15)
        assert np.all((p >= 0) & (p < 2 * math.pi))


def test_components_beyond_the_address_space_are_a_memory_error():
    # max_bytes raised out of the way: 8·2**50 bytes per array exceed any x86-64 or arm64
    # address space, so the allocation fails on every machine (it aborted the interpreter)
    with pytest.raises(MemoryError, match=r"components = 1125899906842624: .* not be allocated"):
        rm.waves.draw_components(excitation(), seed=1, index=0, components=2**50,
                                 max_bytes=2**64 - 1)  # fmt: skip


# The child's peak resident memory (KiB): VmHWM of its own address space. Not ru_maxrss,
# which Linux carries over exec from the parent's address space, so a child of a large pytest
# process reported the parent's peak (809164 KiB in both tests below after the full suite).
_PEAK_KIB = """
def peak_kib():
    with open("/proc/self/status") as status:
        return next(int(line.split()[1]) for line in status if line.startswith("VmHWM:"))
"""


def _in_a_child(body: str) -> str:
    """Runs ``body`` in a fresh interpreter (it changes the process's limits or gets SIGINT)."""
    code = ("import resource, os, signal, threading, rollmotion as rm\n" + _PEAK_KIB
            + textwrap.dedent(body))  # fmt: skip
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=120, env=os.environ | {"OPENBLAS_NUM_THREADS": "1"})  # fmt: skip
    assert done.returncode == 0, done.stderr
    return done.stdout


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="RLIMIT_AS is Linux's")
def test_components_refused_by_the_allocator_write_nothing_first():
    # three arrays of 0.96 GB under a 2.5 GB address space: the third is refused. The first two
    # were written before (peak 1.86 GB); now all are reserved first and nothing is touched
    out = _in_a_child("""
        sea = rm.waves.beam_sea(rm.waves.jonswap(4.0, 10.0, 3.3),
                                rm.RollModel(rm.Damping(linear=0.02), rm.Restoring(c1=0.25)))
        resource.setrlimit(resource.RLIMIT_AS, (2_500_000_000, 2_500_000_000))
        try:
            rm.waves.realisations(sea, seed=1, first=0, count=120_000, components=1000,
                                  max_bytes=2**62)
        except MemoryError as err:
            print(err)
        print(peak_kib())
    """)
    message, peak_kib = out.splitlines()
    assert message.startswith("count = 120000, components = 1000: the components (9.6000e8 bytes")
    assert int(peak_kib) < 400_000


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc/self/status")
def test_drawing_components_stops_at_ctrl_c():
    # 4e7 components (0.96 GB, about 2 s) with SIGINT after 0.1 s: the draw releases the
    # interpreter and checks for signals between blocks of 2**20 components, so it stops early
    # (before, it held the interpreter and filled everything)
    out = _in_a_child("""
        sea = rm.waves.beam_sea(rm.waves.jonswap(4.0, 10.0, 3.3),
                                rm.RollModel(rm.Damping(linear=0.02), rm.Restoring(c1=0.25)))
        threading.Timer(0.1, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
        try:
            rm.waves.realisations(sea, seed=1, first=0, count=400_000, components=100)
            print("finished")
        except KeyboardInterrupt:
            print("interrupted")
        print(peak_kib())
    """)
    status, peak_kib = out.splitlines()
    assert status == "interrupted"
    assert int(peak_kib) < 700_000


def test_fixed_by_seed_and_index_alone():
    e = excitation()
    one = rm.waves.draw_components(e, seed=5, index=42)
    again = rm.waves.draw_components(e, seed=5, index=42)
    for x, y in zip(one, again):
        assert np.array_equal(x, y)
    other_index = rm.waves.draw_components(e, seed=5, index=43)
    other_seed = rm.waves.draw_components(e, seed=6, index=42)
    assert not np.array_equal(one[2], other_index[2]) and not np.array_equal(one[2], other_seed[2])
    # the Rayleigh amplitudes do not change the frequencies or the phases
    rayleigh = rm.waves.draw_components(e, seed=5, index=42, amplitudes="rayleigh")
    assert np.array_equal(one[1], rayleigh[1]) and np.array_equal(one[2], rayleigh[2])
    assert not np.array_equal(one[0], rayleigh[0])


def mean_variance_interval(values, confidence=0.99):
    """The sample variance of values (zero-mean by construction) and the interval of its
    expectation, from the sample's own fourth moment (normal approximation of the mean of x²)."""
    squares = values**2
    n = len(squares)
    z = {0.95: 1.96, 0.99: 2.576}[confidence]
    half = z * squares.std(ddof=1) / math.sqrt(n)
    return squares.mean(), half


@pytest.mark.parametrize("amplitudes", ["equal", "rayleigh"])
def test_ensemble_variance_of_the_excitation_is_its_integral(amplitudes):
    e = excitation()
    times = np.array([0.0, 17.3, 1234.5, 10_799.0])
    n = 4000
    a, w, p = components_of(e, 9, np.arange(n), 100, amplitudes)
    values = np.einsum("jk,jkt->jt", a, np.cos(w[..., None] * times + p[..., None]))
    first = realisation(e, seed=9, index=1, duration=10_800.0, amplitudes=amplitudes, check=False)
    np.testing.assert_allclose(values[1], first.moment(times), rtol=1e-12, atol=1e-15)
    for column in values.T:
        mean, half = mean_variance_interval(column)
        assert abs(mean - e.variance) < half, (mean / e.variance - 1, half / e.variance)
    # and the record's own time average is Σa²/2: m0 exactly with equal amplitudes
    r = realisation(e, seed=9, index=0, duration=10_800.0)
    assert r.variance == pytest.approx(e.variance, rel=1e-14)
    t = np.arange(0.0, 200_000.0, 0.7)
    assert np.mean(r.moment(t) ** 2) == pytest.approx(r.variance, rel=0.02)


@pytest.mark.parametrize(("gamma", "d1"), [(3.3, 0.05), (3.3, 0.2), (1.0, 0.05), (1.0, 0.2)])
def test_linear_ship_mean_square_roll_over_the_ensemble_is_the_spectral_integral(gamma, d1):
    """A linear ship's steady roll to one realisation has time-average Σ|H(ω_k)|²·a_k²/2; its
    mean over realisations must be ∫|H|²·S_F (stratified sampling is unbiased), for a peaked and
    a broad spectrum and two dampings (one resonant and narrow)."""
    ship = SHIP.replace(d1=d1)
    e = excitation(gamma=gamma)
    lr = rm.waves.linear_response(ship, e)
    n = 3000
    a, w, _ = components_of(e, 21, np.arange(n), 100)
    ms = np.sum(a**2 * np.abs(lr.transfer(w)) ** 2, axis=1) / 2
    half = 2.576 * ms.std(ddof=1) / math.sqrt(n)
    assert abs(ms.mean() - lr.roll_rms**2) < half, ms.mean() / lr.roll_rms**2 - 1
    assert half / lr.roll_rms**2 < 0.05  # the check has teeth


def autocorrelation(x, max_lag):
    x = x - x.mean()
    spectrum = np.fft.rfft(x, n=2 * len(x))
    acf = np.fft.irfft(np.abs(spectrum) ** 2)[: max_lag + 1]
    overlap = len(x) - np.arange(max_lag + 1)
    acf = acf / overlap
    return acf / acf[0]


def test_records_do_not_repeat_within_their_duration():
    e = excitation()
    duration, dt = 10_800.0, 0.25
    t = np.arange(0.0, duration, dt)
    lags = slice(int(100.0 / dt), int(duration / 2 / dt))
    for index in range(2):
        r = realisation(e, seed=4, index=index, duration=duration)
        acf = autocorrelation(r.moment(t), int(duration / 2 / dt))
        assert acf[lags].max() < 0.5
        assert r.repeat_correlation() < 0.5
    # an equally spaced set (Δω = 2π/3600 s) repeats after an hour, and both measures see it
    w = np.arange(1, 400) * (2 * math.pi / 3600.0)
    w = w[(w > 0.4) & (w < 2.0)]
    rng = np.random.default_rng(0)
    periodic = rm.waves.Realisation(np.ones(len(w)), w, rng.uniform(0, 2 * math.pi, len(w)), 0, 0,
                                    duration)  # fmt: skip
    acf = autocorrelation(periodic.moment(t), int(duration / 2 / dt))
    assert acf[int(3600.0 / dt)] > 0.6
    assert periodic.repeat_correlation() > 0.99


def test_too_few_components_are_flagged():
    with pytest.warns(rm.RangeWarning, match="comes back to"):
        realisation(excitation(), seed=1, index=0, duration=10_800.0, components=3)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"seed": -1}, "seed = -1: must be an integer in"),
        ({"seed": 2**64}, "seed = 18446744073709551616"),
        ({"seed": 1.5}, "seed = 1.5"),
        ({"index": -3}, "index = -3"),
        ({"duration": 0.0}, "duration = 0.0: must be > 0"),
        ({"duration": float("inf")}, "duration = inf: must be finite"),
        ({"components": 0}, "components = 0: must be an integer >= 1"),
        ({"amplitudes": "gaussian"}, "amplitudes = 'gaussian'"),
    ],
)
def test_bad_input_is_named(kwargs, message):
    args = {"seed": 1, "index": 0, "duration": 100.0, **kwargs}
    with pytest.raises(rm.InvalidArgumentError, match=message):
        realisation(excitation(), **args)
    with pytest.raises(rm.InvalidArgumentError, match=r"must be a rollmotion\.waves\.Excitation"):
        realisation(rm.waves.jonswap(4.0, 10.0), seed=1, index=0, duration=10.0)
    flat = rm.waves.excitation(rm.waves.jonswap(4.0, 10.0), 0.0)
    with pytest.raises(rm.InvalidArgumentError, match="has no energy"):
        realisation(flat, seed=1, index=0, duration=10.0)


def test_seaway_checks_its_arguments():
    e = excitation()
    sea = rm.waves.Seaway(e, seed=3)
    assert sea.components == 100 and sea.duration is None
    r = sea.realisation(5, duration=600.0)
    direct = realisation(e, seed=3, index=5, duration=600.0)
    assert np.array_equal(r.phase, direct.phase)
    with pytest.raises(rm.InvalidArgumentError, match="duration: the seaway has none"):
        sea.realisation(5)
    for kwargs, message in [({"seed": -2}, "seed = -2"), ({"components": 0}, "components = 0"),
                            ({"duration": -1.0}, "duration = -1.0"),
                            ({"warmup": -1.0}, "warmup = -1.0"),
                            ({"amplitudes": "x"}, "amplitudes = 'x'")]:  # fmt: skip
        with pytest.raises(rm.InvalidArgumentError, match=message):
            rm.waves.Seaway(e, **{"seed": 1, **kwargs})
    with pytest.raises(rm.InvalidArgumentError, match=r"must be a rollmotion\.waves\.Excitation"):
        rm.waves.Seaway(rm.waves.jonswap(4.0, 10.0), seed=1)


def test_chi_square_sanity_of_the_phases():
    """Phases are uniform on [0, 2π): a χ² test over 20 bins at the 0.1 % level."""
    phases = np.concatenate([rm.waves.draw_components(excitation(), seed=8, index=j)[2]
                             for j in range(200)])  # fmt: skip
    counts, _ = np.histogram(phases, bins=20, range=(0, 2 * math.pi))
    expected = len(phases) / 20
    statistic = np.sum((counts - expected) ** 2 / expected)
    assert statistic < chi2.ppf(0.999, 19)
