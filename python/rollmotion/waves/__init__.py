"""Roll in irregular seas: wave spectra, the roll excitation, realisations, spectral methods
and the statistics of Monte-Carlo sweeps.

.. code-block:: python

    import rollmotion as rm

    sea = rm.waves.jonswap(hs=4.0, tp=10.0, gamma=3.3)        # S(ω), m²·s/rad, ω in rad/s
    exc = rm.waves.beam_sea(sea, ship, effective_slope=0.8)  # S_F(ω) of F = k0·r·α(t)
    rm.waves.linear_response(ship, exc).roll_rms              # spectral
    rm.waves.equivalent_linearisation(ship, exc)              # nonlinear damping, Gaussian roll
    res = rm.sweep(ship, 0.0, 0.0, t_end=10800.0, dt=0.05, capsize_angle=0.9,
                   sea=rm.waves.Seaway(exc, seed=1))          # one realisation per trajectory
    rm.waves.capsize_probability(res), rm.waves.exceedance(res, [0.2, 0.3])

Conventions: angular frequency ω in rad/s, one-sided densities per rad/s, wave elevation in m,
moments per unit roll inertia (rad/s²), deep water, beam seas (heading 90°) unless the sea is
met under way (:func:`encountered`, :func:`oblique_sea`: 180° head seas). Everything here
is numpy and scipy; the sweep itself runs in the Rust core.
"""

from __future__ import annotations

from .directional import DEFAULT_DIRECTIONS, cos_power_spreading, short_crested_sea
from .encounter import ENCOUNTER_POINTS, encounter_frequency, encountered, oblique_sea
from .excitation import GRAVITY, Excitation, beam_sea, excitation, restoring_stiffness
from .linear import EquivalentLinear, LinearResponse, equivalent_linearisation, linear_response
from .realisation import (
    DEFAULT_COMPONENTS,
    Realisation,
    draw_components,
    realisation,
    realisations,
)
from .seaway import Seaway
from .spectra import Spectrum, default_frequencies, dnv_gamma, jonswap, pierson_moskowitz
from .statistics import (
    Estimate,
    Exceedance,
    capsize_probability,
    capsize_rate,
    clopper_pearson,
    exceedance,
    garwood,
    roll_spectrum,
    significant_roll_amplitude,
)

__all__ = [
    "DEFAULT_COMPONENTS",
    "DEFAULT_DIRECTIONS",
    "ENCOUNTER_POINTS",
    "GRAVITY",
    "EquivalentLinear",
    "Estimate",
    "Exceedance",
    "Excitation",
    "LinearResponse",
    "Realisation",
    "Seaway",
    "Spectrum",
    "beam_sea",
    "capsize_probability",
    "capsize_rate",
    "clopper_pearson",
    "cos_power_spreading",
    "default_frequencies",
    "dnv_gamma",
    "draw_components",
    "encounter_frequency",
    "encountered",
    "equivalent_linearisation",
    "exceedance",
    "excitation",
    "garwood",
    "jonswap",
    "linear_response",
    "oblique_sea",
    "pierson_moskowitz",
    "realisation",
    "realisations",
    "restoring_stiffness",
    "roll_spectrum",
    "short_crested_sea",
    "significant_roll_amplitude",
]
