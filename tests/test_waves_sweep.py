"""rm.sweep with sea=rm.waves.Seaway: every trajectory its own realisation, computed in the core.

Results are fixed by (seed, trajectory index) alone: bit for bit across threads, chunk sizes,
kernel copies, blocks, stores resumed and dask; each trajectory is rm.simulate of its
realisation within 1e-9 of the roll rms; roll_rms and velocity_rms are those of the kept
records; a linear ship's Monte-Carlo roll rms equals linear_response within its interval; the
capsize probability's intervals cover the truth; bad input is named."""

from __future__ import annotations

import dataclasses
import math
import warnings

import numpy as np
import pytest

import rollmotion as rm
from rollmotion import _rollcore

LINEAR = rm.RollModel(rm.Damping(linear=0.05), rm.Restoring(c1=0.4))
SOFT = rm.RollModel(rm.Damping(linear=0.03, quadratic=0.1), rm.Restoring(c1=0.4, c3=-0.5))


def sea_of(ship, hs=4.0, gamma=3.3, seed=1, **kwargs):
    exc = rm.waves.beam_sea(rm.waves.jonswap(hs, 10.0, gamma), ship, effective_slope=0.8)
    return rm.waves.Seaway(exc, seed=seed, **kwargs)


def same_bits(a, b) -> bool:
    a, b = np.asarray(a), np.asarray(b)
    if a.dtype == np.uint8:
        return bool(np.array_equal(a, b))
    return a.shape == b.shape and bool(np.all(a.view(np.uint64) == b.view(np.uint64)))


def assert_identical(a, b) -> None:
    for name, value in a.arrays().items():
        assert same_bits(value, b.arrays()[name]), name


SEA = sea_of(SOFT, hs=10.0)
KW = {"t_end": 301.37, "dt": 0.05, "capsize_angle": 0.85, "sea": SEA}


@pytest.fixture(scope="module")
def reference():
    n = 300
    return rm.sweep(SOFT, np.zeros(n), 0.0, keep_every=7, **KW)


def test_the_reference_has_both_outcomes(reference):
    assert 5 < reference.capsized.sum() < 295
    assert reference.roll_rms.shape == reference.velocity_rms.shape == (300,)
    assert np.all(reference.roll_rms > 0) and np.all(np.isfinite(reference.velocity_rms))


@pytest.mark.parametrize("options", [{"threads": 1}, {"chunk_size": 37}, {"chunk_size": 64},
                                     {"block_size": 100, "progress": True}])  # fmt: skip
def test_bit_for_bit_across_threads_chunks_and_blocks(reference, options):
    r = rm.sweep(SOFT, np.zeros(300), 0.0, keep_every=7, **KW, **options)
    assert_identical(reference, r)


@pytest.mark.parametrize("isa", rm.sweep_isas())
def test_bit_for_bit_on_every_kernel_copy(reference, isa):
    kw = {k: v for k, v in KW.items() if k != "sea"}
    out = _rollcore.seaway_sweep(SOFT._core, SEA.core, np.zeros(300), np.zeros(300), isa=isa,
                                 keep_every=7, **kw)  # fmt: skip
    assert out["isa"] == isa
    for name, value in reference.arrays().items():
        assert same_bits(value, out[name]), name


def test_a_trajectory_does_not_depend_on_the_others(reference):
    # trajectories 200..299 alone, as the last third of a sweep of 300 with other initial states
    x0 = np.concatenate([np.full(200, 0.2), np.zeros(100)])
    r = rm.sweep(SOFT, x0, 0.0, keep_every=7, **KW)
    for name in ("max_abs_x", "status", "roll_rms", "x"):
        assert same_bits(getattr(r, name)[200:], getattr(reference, name)[200:]), name


def test_a_resumed_store_equals_an_uninterrupted_sweep(reference, tmp_path):
    store = tmp_path / "store"
    first = rm.sweep(SOFT, np.zeros(300), 0.0, keep_every=7, store=store, block_size=64, **KW)
    assert_identical(reference, first)
    blocks = sorted(store.glob("block-*"))
    assert len(blocks) == 5
    for path in blocks[1::2]:  # as if cut off: two blocks lost
        path.unlink()
    resumed = rm.sweep(SOFT, np.zeros(300), 0.0, keep_every=7, store=store, block_size=64, **KW)
    assert_identical(reference, resumed)
    # another seed is another sweep: the store refuses it
    other = {**KW, "sea": sea_of(SOFT, hs=10.0, seed=2)}
    with pytest.raises(rm.InvalidArgumentError, match="store"):
        rm.sweep(SOFT, np.zeros(300), 0.0, keep_every=7, store=store, block_size=64, **other)


def test_bit_for_bit_on_a_two_worker_dask_cluster(reference):
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:  # fmt: skip
        r = rm.sweep(SOFT, np.zeros(300), 0.0, keep_every=7, client=client, block_size=64, **KW)
    assert_identical(reference, r)


def test_rms_are_those_of_the_kept_records(reference):
    r = rm.sweep(SOFT, np.zeros(300), 0.0, keep_every=1, **KW)
    complete = r.status == 0
    x, v = r.x[complete], r.v[complete]
    np.testing.assert_allclose(r.roll_rms[complete], np.sqrt(np.mean(x**2, axis=1)), rtol=1e-12)
    np.testing.assert_allclose(r.velocity_rms[complete], np.sqrt(np.mean(v**2, axis=1)),
                               rtol=1e-12)  # fmt: skip
    # up to the stop: the accepted states before the capsize
    j = int(np.flatnonzero(r.capsized)[0])
    upto = ~np.isnan(r.x[j])
    upto[np.flatnonzero(upto)[-1]] = False  # the state past the angle is not accepted
    assert r.roll_rms[j] == pytest.approx(np.sqrt(np.mean(r.x[j, upto] ** 2)), rel=1e-12)
    # a warm-up leaves the first seconds out
    warm = rm.sweep(SOFT, np.zeros(300), 0.0, keep_every=1, **{**KW, "sea": sea_of(
        SOFT, hs=10.0, warmup=100.0)})  # fmt: skip
    late = r.t >= 100.0
    np.testing.assert_allclose(warm.roll_rms[complete],
                               np.sqrt(np.mean(x[:, late] ** 2, axis=1)), rtol=1e-12)  # fmt: skip


@pytest.mark.parametrize(("gamma", "d1"), [(3.3, 0.05), (3.3, 0.15), (1.0, 0.05), (1.0, 0.15)])
def test_linear_monte_carlo_roll_rms_equals_linear_response(gamma, d1):
    ship = LINEAR.replace(d1=d1)
    sea = sea_of(ship, gamma=gamma, seed=5, warmup=400.0)
    lr = rm.waves.linear_response(ship, sea.excitation)
    n = 1500
    r = rm.sweep(ship, np.zeros(n), 0.0, t_end=2400.0, dt=0.1, sea=sea)
    ms = r.roll_rms**2
    half = 2.576 * ms.std(ddof=1) / math.sqrt(n)  # 99 %
    assert abs(ms.mean() - lr.roll_rms**2) < half, ms.mean() / lr.roll_rms**2 - 1
    vs = r.velocity_rms**2
    half_v = 2.576 * vs.std(ddof=1) / math.sqrt(n)
    assert abs(vs.mean() - lr.velocity_rms**2) < half_v
    assert half / lr.roll_rms**2 < 0.05


def rk4_reference(ship, forcing, x0, v0, t_end, dt):
    """A plain RK4 of the same equation in Python, the wave moment by the direct sum of its
    components (numpy's cos) at every stage time: independent of the core's evaluation."""
    steps = round(t_end / dt)
    stages = forcing(np.arange(2 * steps + 1) * (dt / 2))
    d, r = ship.damping, ship.restoring
    xs = np.empty(steps + 1)
    x, v = x0, v0
    xs[0] = x

    def acc(f, x, v):
        return f - (d.linear * v + d.quadratic * abs(v) * v) - x * (r.c1 + r.c3 * x * x)

    for i in range(steps):
        f0, fh, f1 = stages[2 * i : 2 * i + 3]
        k1x, k1v = v, acc(f0, x, v)
        k2x, k2v = v + dt / 2 * k1v, acc(fh, x + dt / 2 * k1x, v + dt / 2 * k1v)
        k3x, k3v = v + dt / 2 * k2v, acc(fh, x + dt / 2 * k2x, v + dt / 2 * k2v)
        k4x, k4v = v + dt * k3v, acc(f1, x + dt * k3x, v + dt * k3v)
        x += dt / 6 * (k1x + 2 * k2x + 2 * k3x + k4x)
        v += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
        xs[i + 1] = x
    return xs


@pytest.mark.parametrize("evaluation", ["interpolated", "direct"])
def test_each_trajectory_is_the_rk4_of_its_realisation(evaluation):
    """Trajectory j of the sweep against RK4 of rm.waves.realisation(seed, j) evaluated by its
    direct sum: within 1e-9 of the roll rms over the record (the core interpolates F within
    ~1e-13 of its amplitude sum and rounds in another order)."""
    sea = sea_of(SOFT, hs=6.0, seed=3, evaluation=evaluation)
    n, t_end, dt = 70, 600.0, 0.05
    r = rm.sweep(SOFT, np.zeros(n), 0.0, t_end=t_end, dt=dt, capsize_angle=1.2, sea=sea,
                 keep_every=1)  # fmt: skip
    assert (r.status == 0).all()
    worst = 0.0
    for j in (0, 1, 63, 64, 69):
        real = rm.waves.realisation(sea.excitation, seed=3, index=j, duration=t_end)
        xs = rk4_reference(SOFT, real.moment, 0.0, 0.0, t_end, dt)
        rms = np.sqrt(np.mean(xs**2))
        worst = max(worst, np.max(np.abs(r.x[j] - xs)) / rms)
    assert worst < 1e-9, worst


@pytest.mark.parametrize("t_end", [600.0, 333.337])
def test_each_trajectory_is_simulate_of_its_realisation(t_end):
    """rm.simulate of the model with realisation(j).harmonics as its forcing: bit for bit the
    sweep's trajectory j with evaluation="direct" (both step the canonical phasors), within
    1e-9 of the roll rms with "interpolated" (measured 8e-13); across tiles, a partial last
    step and a capsize."""
    dt = 0.05
    runs = {}
    for evaluation in ("direct", "interpolated"):
        sea = sea_of(SOFT, hs=8.0, seed=4, evaluation=evaluation)
        runs[evaluation] = rm.sweep(SOFT, np.zeros(70), 0.0, t_end=t_end, dt=dt,
                                    capsize_angle=0.85, sea=sea, keep_every=1)  # fmt: skip
    direct, interpolated = runs["direct"], runs["interpolated"]
    assert 0 < direct.capsized.sum() < 70
    worst = 0.0
    for j in (0, 1, 63, 64, 69, *np.flatnonzero(direct.capsized)[:2]):
        real = rm.waves.realisation(sea.excitation, seed=4, index=int(j), duration=t_end)
        ship = dataclasses.replace(SOFT, forcing=real.harmonics)
        one = rm.simulate(ship, 0.0, 0.0, t_end=t_end, dt=dt, capsize_angle=0.85)
        n = len(one.x)
        assert same_bits(direct.x[j, :n], one.x) and same_bits(direct.v[j, :n], one.v)
        assert direct.max_abs_x[j] == np.max(np.abs(one.x))
        if not direct.capsized[j]:
            rms = np.sqrt(np.mean(one.x**2))
            worst = max(worst, np.max(np.abs(interpolated.x[j] - one.x)) / rms)
    assert worst < 1e-9, worst


GZ_ANGLE = np.radians(np.arange(0.0, 46.0, 2.5))  # to 45 deg, vanishing at 80 deg
GZ_SHIP = rm.RollModel(
    rm.Damping(linear=0.03, quadratic=0.1),
    rm.Restoring.from_gz(GZ_ANGLE, np.sin(GZ_ANGLE) * (1 - GZ_ANGLE / 1.4), natural_period=10.0),
)
STOPS = {"completed": 0, "capsized": 1, "non_finite": 2, "out_of_range": 3}


@pytest.mark.parametrize("capsize_angle", [None, 0.75])
def test_a_gz_ship_is_simulate_of_its_realisation_on_every_kernel_copy(capsize_angle):
    """A GZ-table ship in a seaway: trajectory j (evaluation="direct") is bit for bit rm.simulate
    of realisation j, with the trajectories that step beyond the table's last angle (45 deg)
    stopping OUT_OF_RANGE there as simulate does (no capsize angle), or capsizing first (0.75
    rad); every kernel copy gives the same bits."""
    sea = sea_of(GZ_SHIP, hs=10.0, seed=4, evaluation="direct")
    t_end, dt, n = 300.0, 0.05, 70
    r = rm.sweep(GZ_SHIP, np.zeros(n), 0.0, t_end=t_end, dt=dt, capsize_angle=capsize_angle,
                 sea=sea, keep_every=1)  # fmt: skip
    stop = r.out_of_range if capsize_angle is None else r.capsized
    assert 5 < stop.sum() < n - 5, r  # measured: 19 out of range; 33 capsized
    assert not r.non_finite.any()
    for j in (0, 1, 63, 64, 69, *np.flatnonzero(stop)[:3], *np.flatnonzero(~stop)[:2]):
        real = rm.waves.realisation(sea.excitation, seed=4, index=int(j), duration=t_end)
        ship = dataclasses.replace(GZ_SHIP, forcing=real.harmonics)
        one = rm.simulate(ship, 0.0, 0.0, t_end=t_end, dt=dt, capsize_angle=capsize_angle)
        assert r.status[j] == STOPS[one.status.value], j
        k = len(one.x)
        assert same_bits(r.x[j, :k], one.x) and same_bits(r.v[j, :k], one.v), j
        assert np.isnan(r.x[j, k:]).all() and r.x_end[j] == one.x[-1], j
        assert same_bits(r.t_capsize[j], one.t_capsize if one.capsized else np.nan), j
    kw = {"t_end": t_end, "dt": dt, "capsize_angle": capsize_angle, "keep_every": 1,
          "direct": True}  # fmt: skip
    for isa in rm.sweep_isas():
        out = _rollcore.seaway_sweep(GZ_SHIP._core, sea.core, np.zeros(n), np.zeros(n), isa=isa,
                                     **kw)  # fmt: skip
        for name, value in r.arrays().items():
            assert same_bits(value, out[name]), (isa, name)


def test_a_gz_ship_with_damping_per_trajectory_is_simulate_of_its_realisation():
    """params={"d1", "d2"} on a GZ-table ship in a seaway (the kernel copy with coefficients per
    lane): trajectory j is rm.simulate of realisation j with its own damping, bit for bit."""
    sea = sea_of(GZ_SHIP, hs=10.0, seed=4, evaluation="direct")
    n = 67
    d1, d2 = np.linspace(0.01, 0.08, n), np.linspace(0.2, 0.02, n)
    r = rm.sweep(GZ_SHIP, np.zeros(n), 0.0, t_end=200.0, dt=0.05, sea=sea, keep_every=1,
                 params={"d1": d1, "d2": d2})  # fmt: skip
    assert 0 < r.out_of_range.sum() < n, r
    for j in (0, 40, 64, 66, *np.flatnonzero(r.out_of_range)[:2]):
        real = rm.waves.realisation(sea.excitation, seed=4, index=int(j), duration=200.0)
        ship = dataclasses.replace(GZ_SHIP.replace(d1=d1[j], d2=d2[j]), forcing=real.harmonics)
        one = rm.simulate(ship, 0.0, 0.0, t_end=200.0, dt=0.05)
        k = len(one.x)
        assert r.status[j] == STOPS[one.status.value], j
        assert same_bits(r.x[j, :k], one.x) and same_bits(r.v[j, :k], one.v), j


def test_leaving_the_gz_table_counts_as_a_capsize_with_a_warning():
    """A capsize angle beyond the table's last angle (1.0 rad > 45 deg): the trajectories stop
    OUT_OF_RANGE first, and the capsize statistics count them, saying so."""
    sea = sea_of(GZ_SHIP, hs=10.0, seed=4)
    r = rm.sweep(GZ_SHIP, np.zeros(70), 0.0, t_end=300.0, dt=0.05, capsize_angle=1.0, sea=sea)
    k = int(r.out_of_range.sum())
    assert k > 5 and not r.capsized.any(), r
    with pytest.warns(rm.errors.RangeWarning, match=f"{k} trajectories heeled beyond"):
        assert rm.waves.capsize_probability(r).count == k
    with pytest.warns(rm.errors.RangeWarning, match="GZ table"):
        assert rm.waves.capsize_rate(r).count == k
    with pytest.warns(rm.errors.RangeWarning, match="GZ table"):
        assert rm.waves.exceedance(r, [2.0]).count[0] == k  # beyond every state reached


def test_a_parametric_term_is_refused_in_a_seaway():
    ship = dataclasses.replace(SOFT, parametric=rm.Parametric(0.2, 1.0))
    with pytest.raises(rm.InvalidArgumentError, match=r"model\.parametric"):
        rm.sweep(ship, np.zeros(3), 0.0, t_end=10.0, dt=0.05, sea=SEA)


def test_equivalent_linearisation_against_monte_carlo_for_weak_quadratic_damping():
    """d1 = 0.03, d2 = 0.05 (d_eq = 0.0425 in this sea): the equivalent linear roll rms is 0.7 %
    below the Monte-Carlo one (95 % interval ±0.18 %; velocity rms 0.6 % below), the linear one
    23 % above; stated bounds."""
    ship = rm.RollModel(rm.Damping(linear=0.03, quadratic=0.05), rm.Restoring(c1=0.4))
    sea = sea_of(ship, seed=11, warmup=500.0)
    el = rm.waves.equivalent_linearisation(ship, sea.excitation)
    n = 1000
    r = rm.sweep(ship, np.zeros(n), 0.0, t_end=3000.0, dt=0.1, sea=sea)
    mc = math.sqrt(np.mean(r.roll_rms**2))
    assert -0.02 < el.roll_rms / mc - 1 < 0.0
    assert abs(el.velocity_rms / math.sqrt(np.mean(r.velocity_rms**2)) - 1) < 0.02
    assert rm.waves.linear_response(ship, sea.excitation).roll_rms / mc - 1 > 0.15


def test_roll_spectrum_of_kept_trajectories_is_the_linear_one():
    ship = LINEAR.replace(d1=0.1)
    sea = sea_of(ship, seed=4)
    r = rm.sweep(ship, np.zeros(200), 0.0, t_end=2400.0, dt=0.1, sea=sea, keep_every=5)
    s = rm.waves.roll_spectrum(r, warmup=300.0, segment=400.0)
    lr = rm.waves.linear_response(ship, sea.excitation)
    assert s.m0 == pytest.approx(lr.roll_rms**2, rel=0.03)
    assert s.peak_frequency == pytest.approx(lr.spectrum.peak_frequency, abs=2 * math.pi / 400)
    band = (s.frequency > 0.4) & (s.frequency < 0.9)
    expected = np.interp(s.frequency[band], lr.spectrum.frequency, lr.spectrum.density)
    # Welch's 400 s Hann segments smear the resonance (half-power width d1 = 0.1 rad/s) a little
    assert np.median(np.abs(s.density[band] / expected - 1)) < 0.1


def test_clopper_pearson_and_poisson_intervals_cover_the_truth():
    """200 small experiments of 200 realisations each (seeds 1..200) against the capsize
    probability and the rate per hour of a run of 1e5 (seed 1000, its own intervals ±0.0025 and
    ±0.035 /h): the 95 % intervals cover them in at least 95 % of the experiments, up to the
    sampling error of that count (±1.5 %). Measured: 194 of 200 for the probability (truth
    0.1838), 195 of 200 for the rate (truth 2.442 /h, exposure counted up to each capsize)."""
    ship = SOFT
    exc = rm.waves.beam_sea(rm.waves.jonswap(9.0, 10.0), ship, effective_slope=0.8)
    kw = {"t_end": 300.0, "dt": 0.1, "capsize_angle": 0.85}
    big = rm.sweep(ship, np.zeros(100_000), 0.0, sea=rm.waves.Seaway(exc, seed=1000), **kw)
    truth = rm.waves.capsize_probability(big)
    rate = rm.waves.capsize_rate(big)
    assert 0.05 < truth.value < 0.5 and truth.high - truth.low < 0.007
    assert rate.high - rate.low < 0.04 * rate.value
    inside = rate_inside = 0
    for seed in range(1, 201):
        r = rm.sweep(ship, np.zeros(200), 0.0, sea=rm.waves.Seaway(exc, seed=seed), **kw)
        e = rm.waves.capsize_probability(r)
        inside += e.low <= truth.value <= e.high
        q = rm.waves.capsize_rate(r)
        rate_inside += q.low <= rate.value <= q.high
    assert inside / 200 >= 0.93, inside
    assert rate_inside / 200 >= 0.93, rate_inside


# -- audit fixes (waves items 2 and 3) -----------------------------------------------------------
def test_c1_per_trajectory_in_a_beam_sea_is_refused():
    """F = k0·r·α is built for the k0 of beam_sea's model: trajectories with their own c1 met
    the moment of that k0 (roll rms a factor of 2 off, both ways, in the audit's example)."""
    sea = rm.waves.Seaway(rm.waves.beam_sea(rm.waves.jonswap(6.0, 10.0), SOFT,
                                            effective_slope=0.8), seed=1)  # fmt: skip
    with pytest.raises(rm.InvalidArgumentError, match=r"^params\['c1'\]\[0\] = 0\.2: the "
                       r"seaway's excitation F = k0·r·α was built by beam_sea for k0 = 0\.4 "
                       r"1/s², .*\(sweep each c1 with its own Seaway of beam_sea"):  # fmt: skip
        rm.sweep(SOFT, np.zeros(3), 0.0, t_end=60.0, dt=0.05, sea=sea,
                 params={"c1": np.array([0.2, 0.4, 0.8])})  # fmt: skip
    with pytest.raises(rm.InvalidArgumentError, match=r"^params\['c1'\]\[2\] = 0\.41"):
        rm.sweep(SOFT, np.zeros(3), 0.0, t_end=60.0, dt=0.05, sea=sea,
                 params={"c1": [0.4, 0.4, 0.41]})  # fmt: skip
    # c1 equal to k0, and c3 varying (k0 = R0'(0) does not depend on it), are that sweep
    plain = rm.sweep(SOFT, np.zeros(3), 0.0, t_end=60.0, dt=0.05, sea=sea)
    same = rm.sweep(SOFT, np.zeros(3), 0.0, t_end=60.0, dt=0.05, sea=sea,
                    params={"c1": np.full(3, 0.4), "c3": np.full(3, -0.5)})  # fmt: skip
    assert_identical(plain, same)
    # a moment given per unit wave amplitude (no k0 recorded) does not follow c1: accepted
    exc = rm.waves.excitation(rm.waves.jonswap(6.0, 10.0), lambda w: 0.32 * w**2 / 9.80665)
    r = rm.sweep(SOFT, np.zeros(2), 0.0, t_end=60.0, dt=0.05, params={"c1": [0.3, 0.5]},
                 sea=rm.waves.Seaway(exc, seed=1))  # fmt: skip
    assert len(r) == 2


def test_a_sweep_warns_when_its_realisations_repeat():
    """The Seaway's duration is 'the record length its realisations are checked not to repeat
    within; by default the sweep's t_end': the sweep now checks realisation 0, as
    rm.waves.realisation does."""
    exc = SEA.excitation
    with pytest.warns(rm.RangeWarning, match=r"^sea\.components = 1: realisation 0 comes back "
                      r"to 1\.00 of itself within 2000 s, .*use more components"):  # fmt: skip
        rm.sweep(SOFT, np.zeros(4), 0.0, t_end=2000.0, dt=0.1,
                 sea=rm.waves.Seaway(exc, seed=1, components=1, duration=2000.0))  # fmt: skip
    # the seaway's duration is checked, not the (shorter) t_end
    with pytest.warns(rm.RangeWarning, match=r"components = 2: .* within 3000 s"):
        rm.sweep(SOFT, np.zeros(2), 0.0, t_end=1.0, dt=0.1,
                 sea=rm.waves.Seaway(exc, seed=1, components=2, duration=3000.0))  # fmt: skip
    # what realisation() says of the same record
    with pytest.warns(rm.RangeWarning, match="with 2 components the record comes back"):
        rm.waves.Seaway(exc, seed=1, components=2, duration=3000.0).realisation(0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        # 100 components over 3 h: ρ = 0.28; a record shorter than its correlation time
        rm.sweep(SOFT, np.zeros(2), 0.0, t_end=10800.0, dt=0.5, sea=rm.waves.Seaway(exc, seed=1))
        rm.sweep(SOFT, np.zeros(2), 0.0, t_end=1.0, dt=0.1,
                 sea=rm.waves.Seaway(exc, seed=1, components=2))  # fmt: skip


@pytest.mark.parametrize(
    ("components", "duration"),
    [(1, 2000.0), (2, 2000.0), (5, 3000.0), (100, 600.0), (100, 10800.0), (400, 5000.0),
     (100, 30.0), (37, 1234.5)],
)  # fmt: skip
@pytest.mark.parametrize("amplitudes", ["equal", "rayleigh"])
def test_the_sweeps_repeat_check_is_the_direct_sum(components, duration, amplitudes):
    """Blocks of lags by the angle-addition formula (two matrix products) against the direct
    sum ρ(τ) = Σa²·cos(ωτ)/Σa² on the same lags, written out here."""
    from rollmotion.waves.realisation import repeat_peak

    for seed in (1, 2):
        sea = rm.waves.Seaway(SEA.excitation, seed=seed, components=components,
                              amplitudes=amplitudes)  # fmt: skip
        real = sea.realisation(3, duration, check=False)
        weights = real.amplitude**2 / np.sum(real.amplitude**2)
        dtau = math.pi / (8 * np.max(real.frequency))
        tau = np.arange(int(duration / dtau) + 1) * dtau
        rho = np.cos(np.multiply.outer(tau, real.frequency)) @ weights
        below = np.flatnonzero(rho < 0.5)
        rest = rho[2 * below[0] :] if below.size else np.empty(0)
        expected = max(0.0, float(rest.max())) if rest.size else 0.0
        fast, searched = repeat_peak(real.amplitude, real.frequency, duration)
        assert fast == pytest.approx(expected, abs=1e-12)
        assert searched == duration


def test_the_repeat_check_is_computed_once_per_seaway(monkeypatch):
    """Review: every sweep of the same seaway recomputed realisation 0's repeat correlation
    (88 ms for 1000 components over 3 h, seconds for 10⁴); it is kept per seaway and duration."""
    import importlib

    module = importlib.import_module("rollmotion.waves.realisation")  # not the function
    calls = []
    original = module.repeat_peak

    def counted(*args):
        calls.append(args[2])
        return original(*args)

    monkeypatch.setattr(module, "repeat_peak", counted)
    if hasattr(module, "_first_repeat_peak"):  # a fresh cache (none before the fix)
        module._first_repeat_peak.cache_clear()
    exc = SEA.excitation
    sea = rm.waves.Seaway(exc, seed=1, components=2, duration=3000.0)
    outcomes = []
    for seaway in (sea, sea, rm.waves.Seaway(exc, seed=1, components=2, duration=3000.0)):
        with pytest.warns(rm.RangeWarning, match="components = 2: realisation 0") as record:
            r = rm.sweep(SOFT, np.zeros(2), 0.0, t_end=20.0, dt=0.1, sea=seaway)
        outcomes.append(([str(w.message) for w in record], r.max_abs_x, r.x_end))
    assert calls == [3000.0]  # the second sweep, and an equal seaway's, did not recompute
    for messages, peak, end in outcomes[1:]:
        assert messages == outcomes[0][0]  # the same warning, given by every sweep
        np.testing.assert_array_equal(peak, outcomes[0][1])
        np.testing.assert_array_equal(end, outcomes[0][2])
    # the kept value is the direct sum ρ(τ) = Σa²·cos(ωτ)/Σa² over the lags, written out here
    real = sea.realisation(0, 3000.0, check=False)
    dtau = math.pi / (8 * np.max(real.frequency))
    tau = np.arange(int(3000.0 / dtau) + 1) * dtau
    rho = np.cos(np.multiply.outer(tau, real.frequency)) @ (
        real.amplitude**2 / np.sum(real.amplitude**2)
    )
    expected = float(rho[2 * np.flatnonzero(rho < 0.5)[0] :].max())
    assert f"comes back to {expected:.2f} of itself within 3000 s" in outcomes[0][0][0]
    cached = module.first_repeat_peak(exc, 1, 2, "equal", 3000.0)
    assert cached[0] == pytest.approx(expected, abs=1e-12) and calls == [3000.0]
    # what fixes it is the key: another duration, seed or component count is computed anew
    with pytest.warns(rm.RangeWarning):
        rm.sweep(SOFT, np.zeros(2), 0.0, t_end=20.0, dt=0.1,
                 sea=rm.waves.Seaway(exc, seed=1, components=2, duration=2000.0))  # fmt: skip
    with pytest.warns(rm.RangeWarning):
        rm.sweep(SOFT, np.zeros(2), 0.0, t_end=20.0, dt=0.1,
                 sea=rm.waves.Seaway(exc, seed=2, components=2, duration=3000.0))  # fmt: skip
    assert calls == [3000.0, 2000.0, 3000.0]


def test_the_repeat_check_of_one_component_is_its_cosine():
    from rollmotion.waves.realisation import repeat_peak

    # ρ(τ) = cos(ωτ): below 1/2 from ωτ = π/3, back to 1 at 2π (on the lag grid, π/(8ω) apart)
    w = 0.7
    assert repeat_peak(np.array([1.0]), np.array([w]), 2 * math.pi / w + 1.0)[0] == (
        pytest.approx(1.0, abs=1e-12)
    )
    # up to τ = 1.9π/ω only: ωτ = kπ/8, first below 1/2 at k = 3, the largest from k = 6 to
    # 15 (the lags reach the duration) is cos(15π/8); to 1.2π/ω (k = 6 to 9) every ρ is
    # negative, and the largest correlation is counted as 0
    rho, _ = repeat_peak(np.array([1.0]), np.array([w]), 1.9 * math.pi / w)
    assert rho == pytest.approx(math.cos(15 * math.pi / 8), abs=1e-12)
    assert repeat_peak(np.array([1.0]), np.array([w]), 1.2 * math.pi / w)[0] == 0.0
    # shorter than its correlation time: it never decorrelates, so it cannot repeat
    assert repeat_peak(np.array([1.0]), np.array([w]), 1.0) == (0.0, 1.0)


def test_the_seaways_tiles_count_towards_max_bytes():
    """Audit waves item 1 (the sweep's part): Seaway(components=10**12) aborted the interpreter
    in the core's allocation; the sweep's max_bytes now counts the realisations of the tiles
    it runs at once (Seaway.tile_bytes, 8·64·12 + 24 bytes per component, "interpolated")."""
    sea = rm.waves.Seaway(SEA.excitation, seed=1, components=1000)
    assert sea.tile_bytes == 6_168_000
    kw = {"t_end": 1.0, "dt": 0.1, "sea": sea, "threads": 1}
    with pytest.raises(rm.OutputTooLargeError, match=r"^sea\.components = 1000: the sweep would "
                       r"take 6168066 bytes \(0\.006 GiB: 6168000 for the realisations of 1 "
                       r"tiles of 64 trajectories run at once, 66 for the outputs\), more than "
                       r"max_bytes = 6000000"):  # fmt: skip
        rm.sweep(SOFT, np.zeros(2), 0.0, max_bytes=6_000_000, **kw)
    assert len(rm.sweep(SOFT, np.zeros(2), 0.0, max_bytes=6_200_000, **kw)) == 2
    # one tile per thread, no more threads than chunks of 256 trajectories
    with pytest.raises(rm.OutputTooLargeError, match=r"realisations of 2 tiles"):
        rm.sweep(SOFT, np.zeros(300), 0.0, max_bytes=10_000_000, **{**kw, "threads": 2})
    # the default limit (2 GiB) refuses 10**6 components (6.2 GB a tile) before anything is drawn
    with pytest.raises(rm.OutputTooLargeError, match=r"^sea\.components = 1000000: .* \(5\.744 "):
        rm.sweep(SOFT, np.zeros(2), 0.0, t_end=1.0, dt=0.1, threads=1,
                 sea=dataclasses.replace(sea, components=10**6))  # fmt: skip


def test_a_model_of_another_stiffness_than_the_beam_sea_is_refused():
    """Review of the audit fix: params['c1'] was refused, but a model of another c1 on the same
    seaway ran with the wave moment of the first ship (a factor 2 in roll rms)."""
    stiff = SOFT.replace(c1=0.8)
    with pytest.raises(
        rm.InvalidArgumentError, match=r"model: its stiffness at upright .* differs"
    ):
        rm.sweep(stiff, np.zeros(2), 0.0, t_end=60.0, dt=0.05, sea=SEA)


@pytest.mark.parametrize("case", ["warmup", "parametric"])
def test_a_seaway_sweep_the_core_refuses_leaves_the_store_unclaimed(case, tmp_path):
    """Review: the seaway kernel's own checks ran after the store had written its manifest."""
    store = tmp_path / "store"
    model, sea = SOFT, SEA
    if case == "warmup":
        sea = dataclasses.replace(SEA, warmup=50.0)
    else:
        model = rm.RollModel(SOFT.damping, SOFT.restoring, parametric=rm.Parametric(0.2, 1.0))
    with pytest.raises(rm.InvalidArgumentError, match=r"warmup = 50|model\.parametric"):
        rm.sweep(model, np.zeros(8), 0.0, t_end=20.0, dt=0.1, sea=sea, store=store)
    assert not store.exists() or not any(store.iterdir())
    done = rm.sweep(SOFT, np.zeros(8), 0.0, t_end=20.0, dt=0.1, sea=SEA, store=store)
    assert np.array_equal(done.roll_rms, rm.sweep(SOFT, np.zeros(8), 0.0, t_end=20.0, dt=0.1,
                                                  sea=SEA).roll_rms)  # fmt: skip


@pytest.mark.parametrize("evaluation", ["interpolated", "direct"])
@pytest.mark.parametrize("amplitudes", ["equal", "rayleigh"])
def test_a_linear_ship_rolls_as_the_closed_form_steady_state_of_its_components(
    evaluation, amplitudes
):
    """x'' + d1·x' + c1·x = Σ a_k·cos(ω_k·t + φ_k) has the steady state
    x(t) = Re Σ a_k·H(ω_k)·e^(i(ω_k·t + φ_k)), H(ω) = 1/(c1 − ω² + i·d1·ω): the sweep's kept
    roll after the start-up transient (e^(−d1·t/2) = 4e-11 at 600 s) against it, with the
    drawn components (checked against the independent Philox reference in
    test_waves_realisation) and nothing else of the package. Measured 3.2e-7 of σx (RK4 at
    dt = 0.05 s, (ω·dt)⁴ ≈ 1e-6); cos(ω·t − φ) instead would be off by 3.0 σx (review 22)."""
    d1, c1 = 0.08, 0.3948
    ship = rm.RollModel(rm.Damping(linear=d1), rm.Restoring(c1=c1))
    exc = rm.waves.beam_sea(rm.waves.jonswap(4.0, 10.0, 3.3), ship, effective_slope=0.8)
    sea = rm.waves.Seaway(exc, seed=9, amplitudes=amplitudes, evaluation=evaluation)
    n = 4
    r = rm.sweep(ship, np.zeros(n), 0.0, t_end=1200.0, dt=0.05, sea=sea, keep_every=20)
    a, w, p = rm.waves.realisations(exc, seed=9, first=0, count=n, amplitudes=amplitudes)
    keep = r.t >= 600.0
    sigma = rm.waves.linear_response(ship, exc).roll_rms
    for j in range(n):
        h = 1.0 / (c1 - w[j] ** 2 + 1j * d1 * w[j])
        steady = np.real((a[j] * h * np.exp(1j * p[j])) @ np.exp(1j * np.outer(w[j], r.t[keep])))
        assert np.max(np.abs(r.x[j, keep] - steady)) < 2e-6 * sigma, j
