"""The figures as a report reader checks them: the drawn data equal independent values (np.degrees
of the rad values, grid points, own formulas), every axis has its unit, and the text is legible
(no label on another). Agg backend, small grids."""

from __future__ import annotations

import io
import warnings

import numpy as np
import pytest

import rollmotion as rm

plt = pytest.importorskip("matplotlib.pyplot")
from matplotlib.text import Text  # noqa: E402

SOFT = rm.RollModel(rm.Damping(linear=0.04, quadratic=0.1), rm.Restoring(c1=0.25, c3=-0.25),
                    forcing=rm.Harmonic(0.03, 0.48))  # fmt: skip


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def test_safe_basin_cells_are_centred_on_their_grid_states():
    """Review 25: the image spanned x[0]..x[-1], so cell k was drawn centred at
    x[0] + (k + 1/2)·(x[-1] - x[0])/n, up to half a cell (0.048 rad on 21 points) from x[k]."""
    basin = rm.safe_basin(SOFT, (-1.0, 1.0), (-0.6, 0.6), n=(21, 17), t_end=20.0, dt=0.1)
    image = basin.plot().axes[0].images[0]
    left, right, bottom, top = image.get_extent()
    rows, columns = image.get_array().shape
    centres_x = left + (np.arange(columns) + 0.5) * (right - left) / columns
    centres_v = bottom + (np.arange(rows) + 0.5) * (top - bottom) / rows
    np.testing.assert_allclose(centres_x, basin.x, rtol=0, atol=1e-12)
    np.testing.assert_allclose(centres_v, basin.v, rtol=0, atol=1e-12)
    drawn = np.ma.filled(image.get_array().astype(float), np.nan)
    np.testing.assert_array_equal(drawn, np.where(basin.safe, np.nan, basin.t_capsize))


def test_safe_basin_legend_names_the_safe_cells_and_the_well_and_keeps_them_apart():
    basin = rm.safe_basin(SOFT, (-1.0, 1.0), (-0.6, 0.6), n=(11, 9), t_end=20.0, dt=0.1)
    figure = basin.plot()
    ax = figure.axes[0]
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels == ["safe", "unforced safe well"]
    # the latest capsize's colour is not near white (magma's top is #fcfdbf)
    image = ax.images[0]
    latest = np.asarray(image.cmap(1.0)[:3])
    assert latest.min() < 0.75, latest


HARDENING = rm.RollModel(rm.Damping(linear=0.05), rm.Restoring(c1=1.0, c3=0.5),
                         forcing=rm.Harmonic(0.1, 1.0))  # fmt: skip


def _overlaps(figure, artists):
    """Pairs of artists whose drawn boxes intersect (pixels of the rendered figure)."""
    figure.canvas.draw()
    renderer = figure.canvas.get_renderer()
    boxes = [a.get_window_extent(renderer) for a in artists]
    return [(i, j) for i in range(len(boxes)) for j in range(i + 1, len(boxes))
            if boxes[i].overlaps(boxes[j])]  # fmt: skip


def test_response_fold_labels_do_not_overlap_and_the_legend_names_each_jump():
    """Review 25: a hardening curve's jump-up (left fold) was labelled right of its arrow and
    its jump-down (right fold) left of its arrow, so the two labels were drawn on each other
    (W = 1.134 and 1.353 rad/s here); the legend, inside the axes, covered the unstable branch."""
    curve = rm.frequency_response(HARDENING, (0.5, 2.0), harmonics=7)
    assert sorted(f.kind for f in curve.folds) == ["jump-down", "jump-up"]
    figure = curve.plot()
    ax = figure.axes[0]
    texts = [t for t in ax.texts if t.get_text().strip()]
    assert _overlaps(figure, texts) == []
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    for fold in curve.folds:
        assert f"fold, {fold.kind} at W = {fold.frequency:.4g} rad/s" in labels
    # the legend lies outside the axes, so it covers no curve
    legend = ax.get_legend().get_window_extent(figure.canvas.get_renderer())
    assert legend.y1 < ax.get_window_extent().y0
    # the right-hand axis is the left one in degrees (independent: np.degrees)
    right = next(c for c in ax.child_axes if c.get_ylabel())
    assert right.get_ylabel() == "max |x| (deg)"
    np.testing.assert_allclose(right.get_ylim(), np.degrees(ax.get_ylim()), rtol=1e-12)


@pytest.mark.parametrize("d1", [0.02, 0.08])  # a sharp tip low, a round one higher up
def test_stability_chart_tongue_label_is_clear_of_the_threshold_line(d1):
    """Review 25: the label "principal tongue ωe = 2ω0" was centred over the tongue's tip, on
    the threshold line (and the shaded cells)."""
    ship = rm.RollModel(rm.Damping(linear=d1), rm.Restoring(c1=0.25, c3=-0.1))
    chart = rm.stability_chart(ship, np.linspace(1.5, 2.7, 41), np.linspace(0.0, 1.0, 13))
    figure = chart.plot()
    ax = figure.axes[0]
    figure.canvas.draw()
    label = next(t for t in ax.texts if "principal" in t.get_text())
    # the text's own box (an Annotation's get_window_extent includes its arrow)
    box = Text.get_window_extent(label, figure.canvas.get_renderer())
    line = next(li for li in ax.lines if li.get_label() == "threshold (Floquet)")
    r, h = line.get_xdata(), line.get_ydata()
    dense = np.linspace(r[0], r[-1], 4000)
    finite = np.isfinite(h)
    curve = np.column_stack([dense, np.interp(dense, r[finite], h[finite])])
    points = ax.transData.transform(curve)
    inside = ((points[:, 0] > box.x0) & (points[:, 0] < box.x1) & (points[:, 1] > box.y0)
              & (points[:, 1] < box.y1))  # fmt: skip
    assert not inside.any()
    # it still points at the tip: ωe = 2ω0, the threshold there
    assert label.xy == pytest.approx((2.0, float(h[np.argmin(np.abs(r - 2.0))])))


def _dnv_jonswap(w, hs, tp, gamma):
    """DNV-RP-C205 (3.5.5.2), written out here: A_γ·S_PM·γ^exp(-(ω-ωp)²/(2σ²ωp²))."""
    wp = 2 * np.pi / tp
    pm = 5 / 16 * hs**2 * wp**4 * w**-5 * np.exp(-1.25 * (w / wp) ** -4)
    sigma = np.where(w <= wp, 0.07, 0.09)
    peak = gamma ** np.exp(-0.5 * ((w - wp) / (sigma * wp)) ** 2)
    return (1 - 0.287 * np.log(gamma)) * pm * peak


def test_spectrum_figures_draw_the_density_and_give_the_std_with_its_unit():
    """Review 25: the legend of a roll or moment spectrum gave 'std 0.0523' with no unit, and
    the figure had no title."""
    waves = rm.waves.jonswap(hs=4.0, tp=10.0, gamma=3.3)
    figure = waves.plot()
    ax = figure.axes[0]
    w, s = ax.lines[0].get_xydata().T
    np.testing.assert_allclose(s, _dnv_jonswap(w, 4.0, 10.0, 3.3), rtol=1e-12)
    assert ax.get_ylabel() == "spectral density S(ω) (m²·s/rad)"
    assert ax.get_xlabel() == "angular frequency ω (rad/s)"
    assert ax.get_title() == "wave elevation spectrum"
    ship = rm.RollModel(rm.Damping(linear=0.012, quadratic=0.05), rm.Restoring(c1=0.2025))
    moment = rm.waves.beam_sea(waves, ship, effective_slope=0.8)
    roll = rm.waves.linear_response(ship, moment)
    for spectrum, unit in ((moment, "rad/s²"), (roll.spectrum, "rad")):
        ax = rm.plotting.spectrum(spectrum).axes[0]
        w, s = ax.lines[0].get_xydata().T
        own = np.sqrt(np.trapezoid(s, w))  # the std of the drawn density, by the trapezoid rule
        label = ax.get_legend().get_texts()[0].get_text()
        assert f"std {own:.3g} {unit}, peak" in label, label
        assert ax.get_title() == f"{spectrum.quantity} spectrum"
    # an overlay keeps the first figure's title
    figure = waves.plot()
    rm.plotting.spectrum(roll.spectrum, ax=figure.axes[0])
    assert figure.axes[0].get_title() == "wave elevation spectrum"


def test_exceedance_figure_draws_degrees_and_refuses_another_unit():
    """Review 25: units="degrees" (or any string but "deg") drew radians without a word."""
    model = rm.RollModel(rm.Damping(linear=0.05), rm.Restoring(c1=0.2, c3=-0.2))
    sea = rm.waves.Seaway(rm.waves.beam_sea(rm.waves.jonswap(hs=6.0, tp=11.0), model), seed=3)
    result = rm.sweep(model, np.zeros(40), np.zeros(40), t_end=300.0, dt=0.1, sea=sea,
                      capsize_angle=1.0)  # fmt: skip
    thresholds = np.radians([0.0, 5.0, 10.0, 20.0, 40.0])
    e = rm.waves.exceedance(result, thresholds)
    ax = e.plot().axes[0]
    theta, p = ax.lines[0].get_xydata().T
    np.testing.assert_allclose(theta, np.degrees(thresholds), rtol=1e-14)
    own = np.array([np.mean((result.max_abs_x > t) | result.capsized) for t in thresholds])
    shown = own > 0
    np.testing.assert_allclose(p[shown], own[shown], rtol=1e-14)
    assert ax.get_xlabel() == "roll angle θ (deg)"
    assert ax.get_title() == "exceedance of the largest roll angle"
    with pytest.raises(rm.InvalidArgumentError, match=r"^units = 'degrees': must be one of"):
        e.plot(units="degrees")


def test_decay_fit_title_gives_each_coefficient_with_its_unit():
    """Review 25: the title listed 'd1 = 0.005274, d2 = 0.1035, c1 = 6.055, ...' with no units
    (x'' + d1·x' + d2·|x'|x' + c1·x + c3·x³ = 0 in rad and s: 1/s, 1/rad, 1/s², 1/(rad²·s²))."""
    model = rm.RollModel(rm.Damping(linear=0.02, quadratic=0.1), rm.Restoring(c1=1.0, c3=-0.1))
    traj = rm.simulate(model, 0.3, 0.0, t_end=60.0, dt=0.01)
    fit = rm.identify(traj.t, traj.x, damping=("linear", "quadratic"), restoring=("c1", "c3"))
    figure = rm.plotting.decay_fit(fit, units="deg")
    title = figure.axes[0].get_title()
    c = fit.coefficients
    for name, unit in (("d1", "1/s"), ("d2", "1/rad"), ("c1", "1/s²"), ("c3", "1/(rad²·s²)")):
        assert f"{name} = {c[name]:.4g} {unit}" in title, title
    assert c["d2"] == pytest.approx(0.1, rel=1e-3)  # a noiseless decay: the model's own values
    np.testing.assert_allclose(figure.axes[0].lines[0].get_ydata(), np.degrees(fit.measured),
                               rtol=1e-14)  # fmt: skip


def test_parametric_map_draws_degrees_and_names_the_amplitude_as_the_chart_does():
    """Review 25: the map's amplitude axis read "parametric amplitude a (-)" beside the chart's
    "parametric amplitude h = k1/k0 (-)" for the same Mathieu-form ship."""
    ship = rm.RollModel(rm.Damping(linear=0.02, quadratic=0.01), rm.Restoring(c1=0.25, c3=-0.1))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rm.ConvergenceWarning)
        m = rm.parametric_roll(ship, [1.8, 2.0, 2.2], [0.0, 0.3], x0=0.05, t_end=100.0, dt=0.1)
    figure = m.plot()
    ax = figure.axes[0]
    assert ax.get_ylabel() == m.chart().plot().axes[0].get_ylabel()
    assert ax.get_ylabel() == "parametric amplitude h = k1/k0 (-)"
    drawn = np.ma.filled(ax.collections[0].get_array().astype(float), np.nan).reshape(2, 3)
    np.testing.assert_allclose(drawn, np.degrees(m.steady_amplitude.reshape(2, 3)), rtol=1e-14)
    assert figure.axes[-1].get_ylabel() == "steady roll amplitude (deg)"
    assert m.plot(chart=False).axes[0].get_ylabel() == "parametric amplitude a (-)"


def _beyond_canvas(figure):
    """How far (in) the drawn artists reach beyond the figure: what a plain savefig cuts off."""
    figure.canvas.draw()
    tight = figure.get_tightbbox(figure.canvas.get_renderer())
    width, height = figure.get_size_inches()
    return max(-tight.x0, -tight.y0, tight.x1 - width, tight.y1 - height, 0.0)


def test_a_plain_savefig_cuts_nothing_off():
    """Review 25: without save_figure's tight box, the legends below the basin and the response
    curve (0.22 and 0.56 in) and the moment spectrum's y label (0.13 in) were off the canvas."""
    basin = rm.safe_basin(SOFT, (-1.0, 1.0), (-0.6, 0.6), n=(9, 7), t_end=10.0, dt=0.1)
    curve = rm.frequency_response(HARDENING, (0.5, 2.0), harmonics=7)
    ship = rm.RollModel(rm.Damping(linear=0.012), rm.Restoring(c1=0.2025))
    moment = rm.waves.beam_sea(rm.waves.jonswap(hs=4.0, tp=10.0), ship, effective_slope=0.8)
    for figure in (basin.plot(), curve.plot(), moment.plot()):
        assert _beyond_canvas(figure) < 0.01


def test_no_figure_raises_a_warning():
    """Every figure, drawn and saved, with every warning recorded: none (the inputs are made
    outside, so that only the plotting is watched)."""
    basin = rm.safe_basin(SOFT, (-1.0, 1.0), (-0.6, 0.6), n=(9, 7), t_end=10.0, dt=0.1)
    integrity = rm.integrity_curve(SOFT, [0.0, 0.03], n=(7, 7), t_end=10.0, dt=0.1)
    curve = rm.frequency_response(HARDENING, (0.5, 2.0), harmonics=7)
    mathieu = rm.RollModel(rm.Damping(linear=0.02), rm.Restoring(c1=0.25, c3=-0.1))
    chart = rm.stability_chart(mathieu, np.linspace(1.6, 2.4, 9), np.linspace(0.0, 0.4, 5))
    waves = rm.waves.jonswap(hs=4.0, tp=10.0)
    t = np.arange(0.0, 40.0, 0.02)
    traj = rm.simulate(rm.RollModel(rm.Damping(linear=0.05), rm.Restoring(c1=1.0)), 0.2, 0.0,
                       t_end=40.0, dt=0.02)  # fmt: skip
    analysis = rm.decay.analyze(traj.t, traj.x)
    ex = rm.paper.example1("paper")
    series = rm.hpm(ex.model, ex.x0, ex.v0, order=3)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        figures = [basin.plot(), integrity.plot(), curve.plot(backbone=True),
                   curve.plot(quantity="phase"), chart.plot(), waves.plot(),
                   rm.plotting.decay_analysis(analysis, traj.t, traj.x, units="deg"),
                   rm.plotting.hpm_comparison_figure(t, {"order 3": series.x(t)},
                                                     rm.simulate(ex.model, ex.x0, ex.v0,
                                                                 t_end=t[-1], dt=0.02).x,
                                                     ylabel="roll angle x (rad)", title="x"),
                   rm.plotting.envelope_figure(t, series.x(t), series.x(t), x0=ex.x0,
                                               d1=ex.model.damping.linear, title="e")]  # fmt: skip
        for figure in figures:
            figure.savefig(io.BytesIO(), format="png")
    assert [str(w.message) for w in caught] == []


def test_parametric_map_panel_titles_do_not_run_into_each_other():
    """Review 25: each panel's notes were one line under its x0 ("left the GZ table or overflowed:
    grey; not settled: × growing, · decaying"), wider than the panel, so the two panels' titles
    overlapped; and a polynomial ship, which has no GZ table, was said to have left it."""
    ship = rm.RollModel(rm.Damping(linear=0.02), rm.Restoring(c1=0.25, c3=-0.1))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rm.ConvergenceWarning)
        m = rm.parametric_roll(ship, np.linspace(1.6, 2.4, 5), [0.0, 0.25, 0.5], x0=[0.01, 0.6],
                               t_end=200.0, dt=0.1)  # fmt: skip
    assert m.non_finite.any() and not m.out_of_range.any()
    figure = m.plot()
    left, right = figure.axes[0].title, figure.axes[1].title
    assert _overlaps(figure, [left, right]) == []
    assert "overflowed: grey" in right.get_text() and "GZ table" not in right.get_text()
    assert _beyond_canvas(figure) < 0.01  # three lines of title stay on a plain savefig's canvas


# Machado, Oliveira and Fernandes (2009), severity 1, on linear RGB
_CVD = {"deuteranopia": np.array([[0.367322, 0.860646, -0.227968], [0.280085, 0.672501, 0.047413],
                                  [-0.011820, 0.042940, 0.968881]]),
        "protanopia": np.array([[0.152286, 1.052583, -0.204868], [0.114503, 0.786281, 0.099216],
                                [-0.003882, -0.048116, 1.051998]])}  # fmt: skip


def _lab(rgb):
    """CIE Lab (D65) of an sRGB colour seen by each kind of colour-blind eye."""
    c = np.asarray(rgb[:3], dtype=float)
    linear = np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)
    to_xyz = np.array([[0.4124, 0.3576, 0.1805], [0.2126, 0.7152, 0.0722],
                       [0.0193, 0.1192, 0.9505]])  # fmt: skip
    out = []
    for m in _CVD.values():
        xyz = to_xyz @ np.clip(m @ linear, 0, 1) / np.array([0.95047, 1.0, 1.08883])
        f = np.where(xyz > 216 / 24389, np.cbrt(xyz), (24389 / 27 * xyz + 16) / 116)
        out.append(np.array([116 * f[1] - 16, 500 * (f[0] - f[1]), 200 * (f[1] - f[2])]))
    return out


def _closest(colours):
    """The smallest CIE76 ΔE between two of ``colours`` for a deuteranope or a protanope."""
    labs = [_lab(c) for c in colours]
    return min(float(np.linalg.norm(a[k] - b[k])) for i, a in enumerate(labs)
               for b in labs[i + 1:] for k in range(len(_CVD)))  # fmt: skip


def test_ikeda_bands_and_sweep_markers_stay_apart_for_colour_blind_readers():
    """Review 25: tab10's orange and green bands (wave and eddy making) were ΔE 4.6 apart for a
    protanope, green and red (eddy, bilge keels) 7.3 for a deuteranope, as were the sweep-up and
    sweep-down markers; 10 is about what tells two colours apart."""
    ik = rm.ikeda.simplified(lpp=320, beam=58, draft=20.8, cb=0.81, cmid=0.98, kg=18.6,
                             natural_frequency=0.32, amplitude=np.radians([2.0, 10.0, 20.0]),
                             bilge_keel_length=96.0, bilge_keel_breadth=0.6)  # fmt: skip
    bands = ik.plot().axes[0].collections[:4]
    assert _closest([band.get_facecolor()[0] for band in bands]) > 15.0
    damped = HARDENING.replace(d1=0.3)  # steady within 200 s
    curve = rm.frequency_response(damped, (0.5, 2.0), harmonics=7)
    sweep = rm.response_sweep(damped, [0.6, 1.8], t_end=200.0, dt=0.05)
    lines = curve.plot(sweep=sweep).axes[0].lines
    marks = [li.get_color() for li in lines if li.get_label().startswith("sweep")]
    assert len(marks) == 2
    from matplotlib.colors import to_rgb

    # apart from each other, and from the curve's blue and the folds' orange
    assert _closest([to_rgb(c) for c in (*marks, "tab:blue", "tab:orange")]) > 15.0


def test_fit_command_draws_its_figure_in_the_record_s_unit(tmp_path, monkeypatch):
    """Review 25: `rollmotion fit decay.csv --units deg --plot fit.png` drew the record in rad
    (labelled rad, so right, but not in the unit the record was given in)."""
    from rollmotion import plotting
    from rollmotion.cli import main

    model = rm.RollModel(rm.Damping(linear=0.02, quadratic=0.1), rm.Restoring(c1=1.0, c3=-0.1))
    traj = rm.simulate(model, 0.3, 0.0, t_end=40.0, dt=0.01)
    csv = tmp_path / "decay.csv"
    np.savetxt(csv, np.column_stack([traj.t, np.degrees(traj.x)]), delimiter=",",
               header="time,phi", comments="")  # fmt: skip
    drawn = []
    original = plotting.decay_fit

    def spy(*args, **kwargs):
        drawn.append(original(*args, **kwargs))
        return drawn[-1]

    monkeypatch.setattr(plotting, "decay_fit", spy)
    plot = tmp_path / "fit.png"
    assert main(["fit", str(csv), "--units", "deg", "--plot", str(plot)]) == 0
    (figure,) = drawn
    top = figure.axes[0]
    assert top.get_ylabel() == "roll angle (deg)"
    record = top.lines[0].get_ydata()  # the CSV's own degrees, over the fit window
    assert np.max(np.abs(record)) == pytest.approx(np.degrees(0.3), rel=0.02)  # not 0.3


def test_decay_analysis_title_says_what_it_shows_and_the_periods_are_the_peaks():
    """The title names the figure and its means; T_d against my own mean spacing of the
    same-sign peaks (a linear decay: 1e-3 s), ζ against the closed form of the record."""
    omega, zeta = 1.5, 0.02
    t = np.arange(0.0, 60.0, 0.01)
    wd = omega * np.sqrt(1 - zeta**2)
    x = 0.2 * np.exp(-zeta * omega * t) * (np.cos(wd * t) + zeta * omega / wd * np.sin(wd * t))
    analysis = rm.decay.analyze(t, x)
    title = rm.plotting.decay_analysis(analysis, t, x, units="deg").axes[0].get_title()
    assert title.startswith(f"roll decay, {analysis.n_cycles} cycles: T_d = ")
    assert analysis.damped_period == pytest.approx(2 * np.pi / wd, abs=1e-3)
    assert f"T_d = {analysis.damped_period:.4g} s" in title
    assert analysis.damping_ratio == pytest.approx(zeta, abs=2e-4)
    assert f"ζ = {analysis.damping_ratio:.4g}" in title


def test_legends_below_the_axes_are_under_the_x_label():
    """Review 25: anchored at -0.13 of the axes height, the legend below the response curve
    reached up onto the x label once the constrained layout had made room for it."""
    basin = rm.safe_basin(SOFT, (-1.0, 1.0), (-0.6, 0.6), n=(9, 7), t_end=10.0, dt=0.1)
    curve = rm.frequency_response(HARDENING, (0.5, 2.0), harmonics=7)
    for figure in (basin.plot(), curve.plot(backbone=True)):
        figure.canvas.draw()
        renderer = figure.canvas.get_renderer()
        ax = figure.axes[0]
        legend = ax.get_legend().get_window_extent(renderer)
        label = ax.xaxis.label.get_window_extent(renderer)
        assert legend.y1 < label.y0, (legend, label)
        assert _beyond_canvas(figure) < 0.01
