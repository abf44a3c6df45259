"""The simplified Ikeda method: published values, its scaling laws, its range, and the fit of a
roll model's damping to it."""

from __future__ import annotations

import doctest
import math
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import rollmotion as rm
from rollmotion.ikeda import bilge_keel, eddy, friction, wave

G = 9.81


def base_ship(**changes):
    """Kawahara et al.'s base hull as rolldecay-estimators tests it: Lpp = 300 m, L/B = 6,
    B/d = 4, Cb = 0.65, Cm = 0.98, OG/d = -0.2, bBK/B = 0.025, lBK/Lpp = 0.2, ω̂ = 0.6, 10°."""
    beam = 300.0 / 6.0
    draft = beam / 4.0
    ship = {
        "lpp": 300.0,
        "beam": beam,
        "draft": draft,
        "cb": 0.65,
        "cmid": 0.98,
        "kg": draft + 0.2 * draft,
        "natural_frequency": 0.6 / math.sqrt(beam / (2 * G)),
        "amplitude": math.radians(10.0),
        "bilge_keel_length": 0.2 * 300.0,
        "bilge_keel_breadth": 0.025 * beam,
    }
    ship.update(changes)
    return ship


def quiet(**kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rm.RangeWarning)
        return rm.ikeda.simplified(**kwargs)


# -- published values ----------------------------------------------------------------------------
def test_rolldecay_estimators_base_ship():
    """martinlarsalbert/rolldecay-estimators, tests/test_simplified_ikeda.py: B44HAT =
    0.010156148773301035 for the base ship (their calculate_roll_damping, g = 9.81)."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # in range: no warning at all
        ik = rm.ikeda.simplified(**base_ship())
    assert float(ik.total) == pytest.approx(0.010156148773301035, rel=1e-9, abs=0)
    assert ik.in_range


# pciuh/roll-damping-streamlit, particulars/ship.csv and output/csv/ship-b44.csv (0 kn column):
# L = 230, B = 32.2, T = 10.8, Cb = 0.651, Cm = 0.985, KG = 14.37 m, T_phi = 29 s, bilge keels
# 36 m x 0.6 m; g = 9.80665, rho = 1025.9; B44 (N m s) printed to 0.1, and B^44 to 1e-8.
PCIUH_SHIP = {
    "lpp": 230.0,
    "beam": 32.2,
    "draft": 10.8,
    "cb": 0.651,
    "cmid": 0.985,
    "kg": 14.37,
    "natural_frequency": 2 * math.pi / 29.0,
    "amplitude": np.radians(np.arange(1, 20, 2)),
    "bilge_keel_length": 36.0,
    "bilge_keel_breadth": 0.6,
    "g": 9.80665,
    "rho": 1025.9,
}
PCIUH_B44 = np.array(
    [
        37103279.5,
        56972674.3,
        78151716.8,
        100583373.2,
        124186678.9,
        148857105.4,
        174467484.5,
        200869487.1,
        227895636.1,
        255361815.7,
    ]
)
PCIUH_B44_HAT = np.array(
    [
        0.00085834,
        0.001318,
        0.00180795,
        0.00232688,
        0.00287291,
        0.00344363,
        0.0040361,
        0.00464688,
        0.0052721,
        0.00590749,
    ]
)


def test_pciuh_table_to_its_printed_precision_with_their_friction_factor():
    """pciuh's fric() multiplies by 4/3·π where Ikeda's formula (and the paper's program,
    4.0/3.0/PI) has 4/(3π): their friction is π² times ours. With that factor applied, their
    table is reproduced to its last printed digit (0.05 N·m·s: 1.4e-9 relative at 1°, 2e-10 at
    19°), which checks the wave, eddy and bilge-keel terms at ten amplitudes."""
    ik = rm.ikeda.simplified(**PCIUH_SHIP)
    theirs = ik.total + (math.pi**2 - 1.0) * ik.friction
    np.testing.assert_array_less(np.abs(theirs * ik.b44_scale - PCIUH_B44), 0.05 + 1e-12)
    np.testing.assert_array_less(np.abs(theirs - PCIUH_B44_HAT), 0.5e-8 + 1e-15)
    relative = np.abs(theirs * ik.b44_scale - PCIUH_B44) / PCIUH_B44
    assert np.all(relative[2:] < 1e-9)
    # Without the factor their table is not matched: our friction is 2.6 % of our B44 at 1°, so
    # their B44 there is 19 % above ours.
    assert abs(ik.b44[0] - PCIUH_B44[0]) / PCIUH_B44[0] > 0.18


def test_docstring_examples():
    import rollmotion.ikeda._simplified as module

    assert doctest.testmod(module, raise_on_error=True).attempted >= 1


# -- the formulas' own laws ----------------------------------------------------------------------
hulls = st.fixed_dictionaries(
    {
        "lpp": st.floats(50, 400),
        "beam_draft": st.floats(2.5, 4.5),
        "l_b": st.floats(4.0, 8.0),
        "cb": st.floats(0.5, 0.84),
        "cmid": st.floats(0.9, 0.99),
        "og_draft": st.floats(-1.5, 0.2),
        "omega_hat": st.floats(0.05, 1.0),
        "phi_deg": st.floats(1.0, 30.0),
        "b_bk": st.floats(0.01, 0.06),
        "l_bk": st.floats(0.05, 0.4),
    }
)


def particulars(h):
    beam = h["lpp"] / h["l_b"]
    draft = beam / h["beam_draft"]
    return {
        "lpp": h["lpp"],
        "beam": beam,
        "draft": draft,
        "cb": h["cb"],
        "cmid": h["cmid"],
        "kg": draft * (1 - h["og_draft"]),
        "amplitude": math.radians(h["phi_deg"]),
        "natural_frequency": h["omega_hat"] / math.sqrt(beam / (2 * G)),
        "bilge_keel_length": h["l_bk"] * h["lpp"],
        "bilge_keel_breadth": h["b_bk"] * beam,
    }


@settings(max_examples=60, deadline=None)
@given(hulls)
def test_friction_scales_as_the_square_root_of_viscosity(h):
    p = particulars(h)
    a = rm.ikeda.simplified(**p, nu=1.0e-6)
    b = rm.ikeda.simplified(**p, nu=4.0e-6)
    assert float(b.friction) == pytest.approx(2.0 * float(a.friction), rel=1e-12)
    for name in ("wave", "eddy", "bilge_keel"):
        assert float(getattr(b, name)) == float(getattr(a, name))


@settings(max_examples=60, deadline=None)
@given(hulls)
def test_amplitude_dependence_of_each_component(h):
    """Friction and wave terms do not depend on φa; the eddy term is proportional to it."""
    p = particulars(h)
    a = rm.ikeda.simplified(**p)
    b = rm.ikeda.simplified(**{**p, "amplitude": 0.5 * p["amplitude"]})
    assert float(b.friction) == pytest.approx(float(a.friction), rel=1e-12)
    assert float(b.wave) == float(a.wave)
    assert float(b.eddy) == pytest.approx(0.5 * float(a.eddy), rel=1e-12)
    assert float(a.total) > 0 and float(a.bilge_keel) > 0


@settings(max_examples=40, deadline=None)
@given(hulls, st.floats(2.0, 100.0))
def test_froude_scaling_leaves_all_but_friction_unchanged(h, scale):
    """Lengths / λ, ω·√λ: ω̂ and every ratio are kept, so are B̂_W, B̂_E, B̂_BK; B̂_F grows as
    λ^(3/4) (B̂_F ∝ √(ν ω / L), the Reynolds effect)."""
    p = particulars(h)
    model = {
        k: (
            v / scale
            if k in ("lpp", "beam", "draft", "kg", "bilge_keel_length", "bilge_keel_breadth")
            else v
        )
        for k, v in p.items()
    }
    model["natural_frequency"] = p["natural_frequency"] * math.sqrt(scale)
    full, small = rm.ikeda.simplified(**p), rm.ikeda.simplified(**model)
    for name in ("wave", "eddy", "bilge_keel"):
        assert float(getattr(small, name)) == pytest.approx(float(getattr(full, name)), rel=1e-9)
    assert float(small.friction) == pytest.approx(scale**0.75 * float(full.friction), rel=1e-12)
    scaled = rm.ikeda.froude_scale({k: p[k] for k in ("lpp", "beam", "draft", "kg")}, scale)
    assert scaled["lpp"] == pytest.approx(model["lpp"], rel=1e-15)


def test_zero_bilge_keel_gives_no_bilge_keel_term_and_the_limit_is_continuous():
    ship = base_ship(bilge_keel_length=0.0, bilge_keel_breadth=0.0)
    ik = quiet(**ship)
    assert float(ik.bilge_keel) == 0.0
    with_keels = rm.ikeda.simplified(**base_ship())
    for name in ("friction", "wave", "eddy"):
        assert float(getattr(ik, name)) == float(getattr(with_keels, name))
    # The regression itself goes to zero linearly as the keels get shorter (f3 ∝ l).
    hull = {
        "beam_draft": 4.0,
        "cb": 0.65,
        "cmid": 0.98,
        "og_draft": -0.2,
        "omega_hat": 0.6,
        "amplitude": math.radians(10),
        "breadth_beam": 0.025,
    }
    small = [float(bilge_keel(**hull, length_lpp=eps)) for eps in (1e-4, 1e-6, 1e-8)]
    assert small[1] / small[0] == pytest.approx(1e-2, rel=1e-3)
    assert small[2] / small[1] == pytest.approx(1e-2, rel=1e-5)
    assert float(bilge_keel(**hull, length_lpp=0.0)) == 0.0


def test_wave_term_vanishes_at_low_frequency():
    hull = {"beam_draft": 4.0, "cb": 0.65, "cmid": 0.98, "og_draft": -0.2}
    values = [float(wave(**hull, omega_hat=w)) for w in (0.6, 0.1, 0.01, 1e-3)]
    assert values[0] > values[1] > values[2] > values[3] >= 0 and values[3] < 1e-30


def test_component_functions_broadcast_and_match_the_result():
    ik = rm.ikeda.simplified(**base_ship())
    bd, ogd = ik.beam / ik.draft, ik.og / ik.draft
    hull = {
        "beam_draft": bd,
        "cb": ik.cb,
        "cmid": ik.cmid,
        "og_draft": ogd,
        "omega_hat": ik.omega_hat,
    }
    assert float(wave(**hull)) == float(ik.wave)
    assert float(eddy(**hull, amplitude=ik.amplitude)) == float(ik.eddy)
    assert float(
        friction(
            lpp=ik.lpp,
            beam=ik.beam,
            draft=ik.draft,
            cb=ik.cb,
            og=ik.og,
            amplitude=ik.amplitude,
            frequency=ik.natural_frequency,
        )
    ) == float(ik.friction)


def test_amplitude_and_frequency_broadcast():
    phi = np.radians([[2.0], [6.0], [12.0]])
    omega = np.array([0.2, 0.3, 0.4, 0.5])
    ship = base_ship(amplitude=phi, natural_frequency=omega)
    ik = rm.ikeda.simplified(**ship)
    assert ik.total.shape == (3, 4) and ik.wave.shape == (3, 4)
    for i in range(3):
        for j in range(4):
            one = rm.ikeda.simplified(**base_ship(amplitude=phi[i, 0], natural_frequency=omega[j]))
            for name in (*rm.ikeda.COMPONENTS, "total"):
                assert float(getattr(one, name)) == getattr(ik, name)[i, j]
    frame = ik.to_pandas()
    assert len(frame) == 12 and frame.attrs["lpp"] == 300.0
    assert list(frame.columns[:4]) == [
        "amplitude",
        "amplitude_deg",
        "natural_frequency",
        "omega_hat",
    ]


def test_dimensional_damping_and_damping_ratio():
    ik = rm.ikeda.simplified(**base_ship(), gm=2.0, rho=1000.0)
    volume = 0.65 * 300.0 * 50.0 * 12.5
    assert ik.displacement == volume
    assert float(ik.b44) == pytest.approx(
        float(ik.total) * 1000.0 * volume * 50.0**2 * math.sqrt(2 * G / 50.0), rel=1e-15
    )
    # ζ = B44/(2(I + A)ω) with (I + A) = ρg∇GM/ω², and the same as B̂44·ω̂·B/GM.
    omega = float(ik.natural_frequency)
    inertia = 1000.0 * G * volume * 2.0 / omega**2
    assert float(ik.damping_ratio) == pytest.approx(
        float(ik.b44) / (2 * inertia * omega), rel=1e-14
    )
    assert float(ik.damping_ratio) == pytest.approx(
        float(ik.total) * float(ik.omega_hat) * 50.0 / 2.0, rel=1e-14
    )
    heavier = rm.ikeda.simplified(**base_ship(), gm=2.0, rho=1025.0)
    assert float(heavier.total) == float(ik.total)
    assert float(heavier.damping_ratio) == pytest.approx(float(ik.damping_ratio), rel=1e-14)


# -- range and bad input --------------------------------------------------------------------
OUT_OF_RANGE = [
    ("Cb", {"cb": 0.45}, "0.45", "0.5 to 0.85"),
    ("Cb", {"cb": 0.9}, "0.9", "0.5 to 0.85"),
    ("B/d", {"draft": 25.0, "kg": 30.0}, "2", "2.5 to 4.5"),
    ("B/d", {"draft": 10.0, "kg": 12.0}, "5", "2.5 to 4.5"),
    ("OG/d", {"kg": 32.5}, "-1.6", "-1.5 to 0.2"),
    ("OG/d", {"kg": 9.375}, "0.25", "-1.5 to 0.2"),
    ("Cm", {"cmid": 0.995}, "0.995", "0.9 to 0.99"),
    ("Cm", {"cmid": 0.85}, "0.85", "0.9 to 0.99"),
    ("bBK/B", {"bilge_keel_breadth": 0.25}, "0.005", "0.01 to 0.06"),
    ("bBK/B", {"bilge_keel_breadth": 3.5}, "0.07", "0.01 to 0.06"),
    ("lBK/Lpp", {"bilge_keel_length": 9.0}, "0.03", "0.05 to 0.4"),
    ("lBK/Lpp", {"bilge_keel_length": 150.0}, "0.5", "0.05 to 0.4"),
    ("ω̂", {"natural_frequency": [0.5, 1.0]}, "0.7982 to 1.596", "0 to 1"),
]


@pytest.mark.parametrize(("quantity", "change", "value", "span"), OUT_OF_RANGE)
def test_every_quantity_out_of_range_warns_with_its_value_and_range(quantity, change, value, span):
    with pytest.warns(rm.RangeWarning) as record:
        ik = rm.ikeda.simplified(**base_ship(**change))
    messages = [str(w.message) for w in record if str(w.message).startswith(f"{quantity} = ")]
    assert len(messages) == 1, [str(w.message) for w in record]
    assert f"{quantity} = {value} " in messages[0] and span in messages[0]
    assert messages[0] in ik.out_of_range and not ik.in_range
    assert issubclass(rm.RangeWarning, UserWarning)
    with pytest.raises(rm.InvalidArgumentError, match="strict=True"):
        rm.ikeda.simplified(**base_ship(**change), strict=True)


def test_bilge_keel_ratios_are_not_checked_without_bilge_keels():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ik = rm.ikeda.simplified(**base_ship(bilge_keel_length=0.0, bilge_keel_breadth=0.0))
    assert ik.in_range


def test_negative_eddy_term_inside_the_range_is_called_out():
    """The eddy regression's A_E changes sign at Cb = 0.843 to 0.846, inside the stated range."""
    with pytest.warns(rm.RangeWarning, match="eddy component is negative"):
        ik = rm.ikeda.simplified(**base_ship(cb=0.848))
    assert float(ik.eddy) < 0
    with pytest.raises(rm.InvalidArgumentError, match="negative"):
        rm.ikeda.simplified(**base_ship(cb=0.848), strict=True)


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"lpp": -300.0}, "lpp = -300.0: must be > 0"),
        ({"beam": float("nan")}, "beam = nan: must be finite"),
        ({"draft": "deep"}, "draft = 'deep': must be a real number"),
        ({"cb": 1.2}, "cb = 1.2: must be in"),
        ({"cmid": 0.0}, "cmid = 0.0: must be in"),
        ({"kg": float("inf")}, "kg = inf: must be finite"),
        ({"nu": 0.0}, "nu = 0.0: must be > 0"),
        ({"amplitude": 10.0}, "amplitude = 10.0 rad .*573"),
        ({"amplitude": [0.1, -0.1]}, "amplitude = -0.1: must be finite and > 0"),
        ({"amplitude": [0.1, float("nan")]}, "amplitude = nan"),
        # the hostile suite's find: an object array of 10**400 was an OverflowError from numpy
        (
            {"natural_frequency": np.array([10**400], dtype=object)},
            r"^natural_frequency\[0\] = 1\.000000e\+400 \(an integer of 401 digits\): beyond",
        ),
        ({"amplitude": [0.1, np.complex128(1j)]}, r"^amplitude: .* not complex"),
        ({"amplitude": True}, r"^amplitude: .* not booleans"),
        ({"natural_frequency": 0.0}, "natural_frequency = 0.0: must be finite and > 0"),
        ({"amplitude": [0.1, 0.2], "natural_frequency": [0.3, 0.4, 0.5]}, "do not broadcast"),
        ({"bilge_keel_breadth": 0.0}, "give both"),
        ({"bilge_keel_length": -1.0}, "bilge_keel_length = -1.0: must be >= 0"),
        ({"gm": -1.0}, "gm = -1.0: must be > 0"),
        # review 22: G at or below the keel, keels longer than the ship or past the centreline
        # were only a RangeWarning of OG/d, lBK/Lpp or bBK/B (kg = -5 gave a negative friction)
        ({"kg": 0.0}, r"^kg = 0\.0: must be > 0 \(m above the keel\)$"),
        ({"kg": -5.0}, r"^kg = -5\.0: must be > 0"),
        (
            {"bilge_keel_length": 301.0},
            r"^bilge_keel_length = 301\.0: must be <= lpp = 300\.0 \(m\)$",
        ),
        (
            {"bilge_keel_breadth": 25.0},
            r"^bilge_keel_breadth = 25\.0: must be < beam/2 = 25\.0 \(m\)$",
        ),
    ],
)
def test_bad_input_is_a_clear_error(change, message):
    with pytest.raises(rm.InvalidArgumentError, match=message):
        quiet(**base_ship(**change))


def test_damping_ratio_without_gm_says_what_is_missing():
    ik = rm.ikeda.simplified(**base_ship())
    with pytest.raises(rm.InvalidArgumentError, match="gm = None"):
        _ = ik.damping_ratio


def test_overflowing_regression_is_an_error_not_inf():
    with pytest.raises(rm.InvalidArgumentError, match="friction regression gives non-finite"):
        quiet(**base_ship(amplitude=1e-200))


def test_empty_amplitude_or_frequency_is_a_clear_error():
    # audit ikeda-identify-gz item 3: it was numpy's "zero-size array to reduction operation"
    with pytest.raises(rm.InvalidArgumentError, match=r"amplitude = \[\]: empty \(shape \(0,\)\)"):
        quiet(**base_ship(amplitude=[]))
    with pytest.raises(rm.InvalidArgumentError, match=r"natural_frequency = .*: empty"):
        quiet(**base_ship(natural_frequency=np.zeros((2, 0))))


HULL = {"beam_draft": 4.0, "cb": 0.65, "cmid": 0.98, "og_draft": -0.2}
FRICTION = {"lpp": 300.0, "beam": 50.0, "draft": 12.5, "cb": 0.65, "og": -2.5, "amplitude": 0.1,
            "frequency": 0.3}  # fmt: skip
KEELS = {"amplitude": 0.1, "breadth_beam": 0.025, "length_lpp": 0.2}


@pytest.mark.parametrize(
    ("component", "args", "message"),
    [
        (wave, {**HULL, "omega_hat": 0.0}, r"omega_hat = 0\.0: must be > 0"),
        (wave, {**HULL, "omega_hat": [0.5, -0.5]}, r"omega_hat\[1\] = -0\.5: must be > 0"),
        (wave, {**HULL, "beam_draft": 0.0, "omega_hat": 0.5}, r"beam_draft = 0\.0: must be > 0"),
        (wave, {**HULL, "cmid": -0.1, "omega_hat": 0.5}, r"cmid = -0\.1: must be in \(0, 1\]"),
        (eddy, {**HULL, "cb": 0.0, "omega_hat": 0.5, "amplitude": 0.1}, r"cb = 0\.0: must be in"),
        (eddy, {**HULL, "omega_hat": 0.5, "amplitude": 0.0}, r"amplitude = 0\.0: must be in "
         r"\(0, π/2\] \(rad; degrees"),
        (eddy, {**HULL, "omega_hat": 0.5, "amplitude": 10.0}, r"amplitude = 10\.0: must be in"),
        (friction, {**FRICTION, "frequency": 0.0}, r"frequency = 0\.0: must be > 0 \(rad/s\)"),
        (friction, {**FRICTION, "amplitude": [[0.1], [0.0]]}, r"amplitude\[1, 0\] = 0\.0"),
        (friction, {**FRICTION, "nu": -1e-6}, r"nu = -1e-06: must be > 0"),
        (friction, {**FRICTION, "draft": 0.0}, r"draft = 0\.0: must be > 0 \(m\)"),
        (bilge_keel, {**HULL, **KEELS, "omega_hat": 0.5, "length_lpp": -0.1},
         r"length_lpp = -0\.1: must be >= 0"),
    ],
)  # fmt: skip
def test_component_arguments_outside_their_domain_are_clear_errors(component, args, message):
    # audit item 4: these gave nan or ±inf with numpy RuntimeWarnings only
    with pytest.raises(rm.InvalidArgumentError, match=message):
        component(**args)


def test_component_domain_edges_are_accepted():
    box = {**HULL, "cb": 1.0, "cmid": 1.0}  # Cb = Cm = 1, far outside the regression's range
    assert np.isfinite(wave(**box, omega_hat=0.5)) and np.isfinite(eddy(**box, omega_hat=0.5,
                                                                        amplitude=0.1))  # fmt: skip
    assert float(eddy(**HULL, omega_hat=0.5, amplitude=0.5 * math.pi)) > 0.0
    assert float(bilge_keel(**HULL, **dict(KEELS, length_lpp=0.0), omega_hat=0.5)) == 0.0


# -- Damping.from_ikeda ---------------------------------------------------------------------------
def test_from_ikeda_fit_error_of_a_negative_b44_is_its_true_deviation():
    # audit item 5: Cb 0.9 (eddy < 0), keels of 0.5 m: B44 < 0 at every amplitude; fit_error
    # was -0.002 (divided by the negative B44), so no ConvergenceWarning, while it is 11 %
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rm.RangeWarning)
        ik = rm.ikeda.simplified(**base_ship(cb=0.9, natural_frequency=0.25, kg=15.0,
                                             amplitude=np.radians([10, 20, 30, 40]),
                                             bilge_keel_breadth=0.5), gm=2.0)  # fmt: skip
    assert np.all(ik.b44 < 0)
    # the line by an independent least squares (numpy's polyfit in u = 8/(3π)·ω·φa)
    u = 8.0 / (3.0 * math.pi) * 0.25 * ik.amplitude
    b2, b1 = np.polyfit(u, ik.b44, 1)
    deviation = np.max(np.abs(b1 + b2 * u - ik.b44) / np.abs(ik.b44))
    assert deviation == pytest.approx(0.1117, abs=1e-4)
    with (
        pytest.warns(rm.ConvergenceWarning, match=r"by up to 11\.2 %"),
        pytest.warns(rm.NegativeDampingWarning, match=r"B2 = -4\.6.*e\+09 N m s\^2.* negative "
                     r"for amplitudes above 0\.086.* rad"),
    ):  # fmt: skip
        fitted = rm.Damping.from_ikeda(ik)
    assert fitted.fit_error == pytest.approx(deviation, rel=1e-9)
    assert fitted.b1 == pytest.approx(b1, rel=1e-9) and fitted.b2 == pytest.approx(b2, rel=1e-9)
    root = -b1 / b2 / (8.0 / (3.0 * math.pi) * 0.25)  # the φa where B_eq = 0
    assert root == pytest.approx(0.0861, abs=1e-4)


@pytest.mark.filterwarnings("error::rollmotion.NegativeDampingWarning")
def test_from_ikeda_of_a_positive_estimate_does_not_warn_of_negative_damping():
    fitted = rm.Damping.from_ikeda(rm.ikeda.simplified(**base_ship(amplitude=AMPLITUDES), gm=2.5))
    assert fitted.linear > 0 and fitted.quadratic > 0 and fitted.fit_error >= 0


AMPLITUDES = np.radians(np.linspace(2.0, 15.0, 14))


def test_from_ikeda_without_bilge_keels_is_exact():
    """Friction and wave are the linear part B1, the eddy term (∝ φa) the quadratic part:
    B_E = (8/3π)·ω·φa·B2 exactly, so the fit error is rounding."""
    ik = quiet(
        **base_ship(amplitude=AMPLITUDES, bilge_keel_length=0.0, bilge_keel_breadth=0.0), gm=2.5
    )
    d = rm.Damping.from_ikeda(ik)
    assert isinstance(d, rm.Damping) and isinstance(d, rm.ikeda.FittedDamping)
    assert d.fit_error < 1e-12
    omega = float(ik.natural_frequency[0])
    assert d.inertia == pytest.approx(ik.rho * G * ik.displacement * 2.5 / omega**2, rel=1e-15)
    assert d.b1 == pytest.approx(float((ik.friction + ik.wave)[0]) * ik.b44_scale, rel=1e-12)
    b2 = ik.eddy * ik.b44_scale / (8.0 / (3.0 * math.pi) * omega * AMPLITUDES)
    np.testing.assert_allclose(d.b2, b2, rtol=1e-12)
    assert d.linear == pytest.approx(d.b1 / d.inertia, rel=1e-15)


def test_from_ikeda_reproduces_b_eq_within_its_stated_fit_error():
    ik = rm.ikeda.simplified(**base_ship(amplitude=AMPLITUDES), gm=2.5)
    d = rm.Damping.from_ikeda(ik)
    assert 0.01 < d.fit_error < 0.05  # the bilge-keel regression is not linear in φa
    b_eq = (d.linear + 8.0 / (3.0 * math.pi) * d.frequency * AMPLITUDES * d.quadratic) * d.inertia
    deviation = np.abs(b_eq - ik.b44) / ik.b44
    assert np.all(deviation <= d.fit_error * (1 + 1e-9))
    assert np.max(deviation) == pytest.approx(d.fit_error, rel=1e-9)
    np.testing.assert_allclose(d.equivalent_b44(AMPLITUDES), b_eq, rtol=1e-14)


def test_from_ikeda_inertia_options():
    ik = rm.ikeda.simplified(**base_ship(amplitude=AMPLITUDES))
    given_inertia = rm.Damping.from_ikeda(ik, inertia=4.0e10)
    assert given_inertia.inertia == 4.0e10
    assert given_inertia.linear * 4.0e10 == pytest.approx(given_inertia.b1, rel=1e-15)
    other = rm.Damping.from_ikeda(ik, gm=3.0, natural_frequency=0.5, displacement=1.0e5)
    assert other.inertia == pytest.approx(ik.rho * G * 1.0e5 * 3.0 / 0.25, rel=1e-15)
    assert other.b1 == pytest.approx(given_inertia.b1, rel=1e-12)


def test_from_ikeda_decay_has_the_ikeda_damping_ratio():
    """End to end: the decay simulated with the fitted d1, d2 has, cycle by cycle, the Ikeda
    ζ at the cycle's amplitude (the energy relation, for light damping)."""
    ik = quiet(
        **base_ship(amplitude=AMPLITUDES, bilge_keel_length=0.0, bilge_keel_breadth=0.0), gm=2.5
    )
    d = rm.Damping.from_ikeda(ik)
    omega = d.frequency
    model = rm.RollModel(d, rm.Restoring(c1=omega**2))
    period = 2 * math.pi / omega
    traj = rm.simulate(model, 0.25, 0.0, t_end=12 * period, dt=period / 400)
    decay = rm.decay.analyze(traj.t, traj.x, t_start=0.0)
    expected = quiet(
        **base_ship(
            amplitude=decay.cycle_amplitudes, bilge_keel_length=0.0, bilge_keel_breadth=0.0
        ),
        gm=2.5,
    ).damping_ratio
    np.testing.assert_allclose(decay.damping_ratios, expected, rtol=0.01)


def test_from_ikeda_warns_when_the_line_does_not_fit():
    ik = rm.ikeda.simplified(**base_ship(amplitude=AMPLITUDES), gm=2.5)
    with pytest.warns(rm.ConvergenceWarning, match="narrow the amplitude range"):
        rm.Damping.from_ikeda(ik, tol=1e-6)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"amplitude": 0.1}, "at least two amplitudes"),
        ({"amplitude": 0.1, "natural_frequency": [0.3, 0.4]}, "one frequency"),
        ({"amplitude": AMPLITUDES}, "gm = None"),
    ],
)
def test_from_ikeda_errors(kwargs, message):
    ik = rm.ikeda.simplified(**base_ship(**kwargs))
    with pytest.raises(rm.InvalidArgumentError, match=message):
        rm.Damping.from_ikeda(ik)


@pytest.mark.parametrize("tol", [-0.01, -1.0])
def test_from_ikeda_refuses_a_negative_tolerance(tol):
    """A negative tol made every fit warn ('tol = -100 %'); it is refused by name."""
    ik = rm.ikeda.simplified(**base_ship(amplitude=AMPLITUDES), gm=2.5)
    with pytest.raises(rm.InvalidArgumentError, match=r"tol = -[0-9.]+: must be >= 0"):
        rm.Damping.from_ikeda(ik, tol=tol)


@pytest.mark.parametrize("strict", ["no", "False", 0, 1, None, np.array([True])])
def test_simplified_strict_must_be_a_bool(strict):
    """strict='no' was truthy and so strict: only True or False is taken."""
    with pytest.raises(rm.InvalidArgumentError, match=r"strict = .*: must be True or False"):
        rm.ikeda.simplified(**base_ship(), strict=strict)


def test_from_ikeda_needs_an_ikeda_result_and_valid_inertia():
    with pytest.raises(rm.InvalidArgumentError, match="must be the IkedaDamping"):
        rm.Damping.from_ikeda({"b44": 1.0})
    ik = rm.ikeda.simplified(**base_ship(amplitude=AMPLITUDES))
    with pytest.raises(rm.InvalidArgumentError, match=r"inertia = -1\.0: must be > 0"):
        rm.Damping.from_ikeda(ik, inertia=-1.0)


@pytest.mark.parametrize("particulars", [None, [("lpp", 1.0)], [1, 2], "lpp", {1: 2.0}])
def test_particulars_that_are_not_a_mapping_are_clear_errors(particulars):
    # audit item 9: AttributeError / TypeError
    message = r"particulars = .*: must be a mapping of name -> value"
    with pytest.raises(rm.InvalidArgumentError, match=message):
        rm.ikeda.froude_scale(particulars, 68.0)
    t = np.arange(0.0, 60.0, 0.05)
    x = 0.1 * np.exp(-0.05 * t) * np.cos(2.0 * t)
    with pytest.raises(rm.InvalidArgumentError, match=message):
        rm.ikeda.compare_decay(t, x, particulars=particulars)


# -- output ---------------------------------------------------------------------------------------
def test_csv_keeps_units_conventions_particulars_and_warnings(tmp_path):
    # audit item 6: the CSV of an extrapolated, unphysical estimate looked like a valid one
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        ik = rm.ikeda.simplified(lpp=300.0, beam=50.0, draft=12.5, cb=0.9, cmid=0.98, kg=15.0,
                                 natural_frequency=0.3, amplitude=[0.05, 0.1, 0.2],
                                 gm=2.0)  # fmt: skip
    warned = [str(w.message) for w in caught if issubclass(w.category, rm.RangeWarning)]
    assert len(warned) == 2 and "not physical" in warned[1]
    lines = ik.to_csv(tmp_path / "ik.csv").splitlines()
    comments = [line for line in lines if line.startswith("#")]
    assert lines[0].split(",")[-2:] == ["b44", "damping_ratio"]
    assert comments[0] == "# Roll damping from hull particulars (simplified Ikeda method)"
    assert comments[1].startswith("# units: amplitude rad, amplitude_deg deg, natural_frequency "
                                  "rad/s, omega_hat -,") and "b44 N m s" in comments[1]  # fmt: skip
    assert "OG = d - KG = -2.5 m (positive downwards)" in comments[2]
    assert comments[3] == (
        "# note: particulars: lpp = 300.0 m, beam = 50.0 m, draft = 12.5 m, cb = 0.9, "
        "cmid = 0.98, kg = 15.0 m, bilge_keel_length = 0.0 m, bilge_keel_breadth = 0.0 m, "
        "rho = 1025.0 kg/m^3, nu = 1.14e-06 m^2/s, g = 9.81 m/s^2, gm = 2.0 m"
    )
    assert comments[4:] == [f"# note: {m}" for m in warned]  # every RangeWarning, verbatim
    data = np.genfromtxt(tmp_path / "ik.csv", delimiter=",", names=True)
    np.testing.assert_array_equal(data["damping_ratio"], ik.damping_ratio)
    assert ik.to_pandas().attrs["units"]["b44"] == "N m s"


KEELED = {"lpp": 300.0, "beam": 50.0, "draft": 12.5, "cmid": 0.98, "kg": 15.0,
          "bilge_keel_length": 60.0, "bilge_keel_breadth": 1.25}  # fmt: skip
DEGREES = np.linspace(2.0, 20.0, 10)


def test_plot_of_a_2d_result_draws_one_curve_per_frequency():
    # audit item 10: both frequencies' rows were flattened and sorted by amplitude (a sawtooth)
    pytest.importorskip("matplotlib")
    ik = rm.ikeda.simplified(**KEELED, cb=0.65, natural_frequency=[[0.2], [0.5]],
                             amplitude=np.radians(DEGREES))  # fmt: skip
    ax = ik.plot().axes[0]
    assert not ax.collections  # no stack
    lines = [line for line in ax.get_lines() if line.get_label().startswith("total")]
    assert len(lines) == 2
    for line, row in zip(lines, ik.total):
        np.testing.assert_allclose(line.get_xdata(), DEGREES, rtol=1e-12)
        np.testing.assert_array_equal(line.get_ydata(), row)
    assert "0.2 rad/s" in lines[0].get_label() and "0.5 rad/s" in lines[1].get_label()


def test_plot_with_a_negative_component_shows_it_and_a_readable_note():
    # audit item 10: a stack with ylim (0, None) hid the negative eddy band; the note sat on red
    pytest.importorskip("matplotlib")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rm.RangeWarning)
        ik = rm.ikeda.simplified(**KEELED, cb=0.90, natural_frequency=0.3,
                                 amplitude=np.radians(DEGREES))  # fmt: skip
    assert np.all(ik.eddy < 0)
    ax = ik.plot().axes[0]
    assert not ax.collections  # lines, not a stack
    by_label = {line.get_label(): line for line in ax.get_lines()}
    np.testing.assert_array_equal(by_label["eddy making $\\hat B_E$"].get_ydata(), ik.eddy)
    np.testing.assert_array_equal(by_label["total $\\hat B_{44}$"].get_ydata(), ik.total)
    low, high = ax.get_ylim()
    top = max(float(np.max(getattr(ik, c))) for c in (*rm.ikeda.COMPONENTS, "total"))
    assert low <= float(np.min(ik.eddy)) and high > top + 0.1 * (high - low)  # room for the note
    (note,) = [t for t in ax.texts if "not physical" in t.get_text()]
    assert note.get_text() == "outside the regression's range: Cb\nnegative, not physical: eddy"
    assert note.get_bbox_patch().get_facecolor()[:3] == (1.0, 1.0, 1.0)
    assert note.get_position() == (0.99, 0.98) and note.get_va() == "top"


@pytest.mark.parametrize("path", [3, b"x.csv"])
def test_ikeda_csv_path_must_be_a_path(path):
    # audit item 8: TypeError from os.fspath / pathlib
    with pytest.raises(rm.InvalidArgumentError, match=r"path = .*: must be a path"):
        rm.ikeda.simplified(**base_ship()).to_csv(path)


def test_table_csv_and_plot(tmp_path):
    ik = rm.ikeda.simplified(**base_ship(amplitude=AMPLITUDES), gm=2.5)
    text = ik.table().to_text()
    assert "friction" in text and "bilge_keel" in text and "OG = d - KG" in text
    csv = ik.to_csv(tmp_path / "ikeda.csv")
    data = np.genfromtxt(tmp_path / "ikeda.csv", delimiter=",", names=True)
    np.testing.assert_array_equal(data["total"], ik.total)
    assert csv.splitlines()[0].startswith("amplitude,amplitude_deg")
    pd = pytest.importorskip("pandas")
    np.testing.assert_array_equal(pd.read_csv(tmp_path / "ikeda.csv", comment="#")["b44"], ik.b44)
    figure = ik.plot(tmp_path / "ikeda.png")
    assert (tmp_path / "ikeda.png").stat().st_size > 10_000
    assert "amplitude" in figure.axes[0].get_xlabel()
    by_frequency = rm.ikeda.simplified(**base_ship(natural_frequency=np.linspace(0.1, 0.6, 20)))
    figure = by_frequency.plot()
    assert "omega" in figure.axes[0].get_xlabel()
    assert "IkedaDamping(shape=(20,)" in repr(by_frequency)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"natural_frequency": 1.4e308}, r"non-finite values for these particulars .*ω̂ = 1.79"),
        # (bBK/B's overflow, named before, is now refused as a keel past the centreline)
        ({"beam": 5e-324}, r"^bilge_keel_breadth = 0\.5: must be < beam/2 = 0\.0 \(m\)$"),
        (
            {"beam": 5e-324, "bilge_keel_length": 0.0, "bilge_keel_breadth": 0.0},
            r"^the friction regression gives non-finite values .*B/d = 0,",
        ),
    ],
)
def test_particulars_whose_ratios_overflow_are_refused_by_name(kwargs, match):
    """The randomized hostile run's finds: an overflow RuntimeWarning, and an error naming the
    internal ratio breadth_beam."""
    hull = {"lpp": 230.0, "beam": 32.2, "draft": 10.8, "cb": 0.651, "cmid": 0.98, "kg": 14.37,
            "natural_frequency": 0.2, "amplitude": 0.1, "bilge_keel_length": 36.0,
            "bilge_keel_breadth": 0.5}  # fmt: skip
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        warnings.simplefilter("ignore", rm.RangeWarning)
        with pytest.raises(rm.InvalidArgumentError, match=match):
            rm.ikeda.simplified(**{**hull, **kwargs})


@pytest.mark.parametrize(
    ("component", "kwargs"),
    [
        (eddy, {"beam_draft": 4.0, "cb": 1e-300, "cmid": 0.98, "og_draft": -0.2,
                "omega_hat": 0.5, "amplitude": 0.1}),
        (wave, {"beam_draft": 4.0, "cb": 0.65, "cmid": 0.98, "og_draft": -1e300,
                "omega_hat": 0.5}),
    ],
)  # fmt: skip
def test_a_component_beyond_a_floats_range_is_refused_naming_its_arguments(component, kwargs):
    # review: the domain checks let these through as -inf and inf
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        with pytest.raises(rm.InvalidArgumentError, match=r"gives non-finite values for .*cb ="):
            component(**kwargs)
