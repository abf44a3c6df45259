"""
Roll in oblique seas under way: the sea met at the frequency of encounter
=========================================================================

A ship at speed U with the waves at heading β (180° head seas, 90° beam, 0° following) meets a
wave of frequency ω at :math:`\\omega_e = |\\omega - \\omega^2 U\\cos\\beta/g|`. From abaft the beam
three wave frequencies are met at each ωe below :math:`g/(4U\\cos\\beta)`, where the spectrum met
is infinite, and the shortest waves are overtaken. ``rm.waves.oblique_sea`` is the wave-slope
moment with the slope across the ship, :math:`k_0 r |\\sin\\beta|\\,\\alpha(t)`, carried into ωe;
the ship's linear and equivalent-linear roll follow from it as in beam seas. Quartering seas
bring the wave energy down to the ship's natural frequency: a ship under way may roll more
than in beam seas at rest.
"""

# %%
import numpy as np

import rollmotion as rm

ship = rm.RollModel(rm.Damping(linear=0.05, quadratic=0.02), rm.Restoring(c1=0.4, c3=-0.3))
sea = rm.waves.jonswap(hs=4.0, tp=10.0, gamma=3.3)
print(f"ωn = {ship.natural_frequency:.3f} rad/s, the waves' peak ωp = "
      f"{sea.peak_frequency:.3f} rad/s")  # fmt: skip

# %%
# The moment spectrum met at 6 m/s (11.7 kn)
# -------------------------------------------
import matplotlib.pyplot as plt

fig, ax = plt.subplots(figsize=(7.5, 4), layout="constrained")
for beta in (150.0, 90.0, 60.0, 30.0):
    # at 60° short waves beyond the grid (6·ωp) meet ωn too: a RangeWarning says their roll
    # is left out (the wave-slope model overstates what such short waves do to a hull)
    met = rm.waves.oblique_sea(sea, ship, heading=beta, speed=6.0, effective_slope=0.8)
    ax.plot(met.frequency, met.density, label=f"β = {beta:g}°")
ax.axvline(ship.natural_frequency, color="0.5", linestyle=":", label="ωn")
ax.set_yscale("log")  # from abaft the beam the density is infinite at the fold g/(4·U·cos β)
ax.set_xlim(0.0, 2.0)
ax.set_ylim(1e-7, 1.0)
ax.set_xlabel("frequency of encounter ωe (rad/s)")
ax.set_ylabel("S_F(ωe) ((rad/s²)²·s/rad)")
ax.set_title("Roll moment met at U = 6 m/s, Hs = 4 m, Tp = 10 s (β = 180°: head seas)")
ax.legend()

# %%
# Roll against heading and speed
# ------------------------------
# The equivalent-linear roll standard deviation (nonlinear damping and restoring linearised
# under a Gaussian roll), one curve per speed. Where 3σ passes the angle of vanishing stability
# the Gaussian roll it assumes does not hold (a RangeWarning says so): run rm.sweep there. The
# steep rise where the fold g/(4·U·cos β) passes the ship's equivalent natural frequency is
# that of a long-crested sea, whose spectrum met is infinite there; the spreading of a
# short-crested sea over directions (``rm.waves.short_crested_sea``) smooths it.
import warnings

headings = np.arange(5.0, 176.0, 2.5)
fig, ax = plt.subplots(figsize=(7.5, 4), layout="constrained")
for speed in (0.0, 3.0, 6.0, 9.0):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rm.RangeWarning)
        rms = [
            rm.waves.equivalent_linearisation(
                ship, rm.waves.oblique_sea(sea, ship, heading=b, speed=speed, effective_slope=0.8)
            ).roll_rms
            for b in headings
        ]
    ax.plot(headings, np.degrees(rms), label=f"U = {speed:g} m/s")
    print(f"U = {speed:g} m/s: the largest roll std {np.degrees(max(rms)):.2f} deg at "
          f"β = {headings[int(np.argmax(rms))]:g} deg")  # fmt: skip
# the same sea short-crested (DNV's cos² spreading about the mean heading), at 6 m/s
coarse = np.arange(5.0, 176.0, 5.0)
with warnings.catch_warnings():
    warnings.simplefilter("ignore", rm.RangeWarning)
    spread = [
        rm.waves.equivalent_linearisation(
            ship,
            rm.waves.short_crested_sea(
                sea, ship, heading=b, speed=6.0, spreading=2.0, directions=64, effective_slope=0.8
            ),
        ).roll_rms
        for b in coarse
    ]
ax.plot(coarse, np.degrees(spread), "C2--", label="U = 6 m/s, short-crested (cos² spreading)")
ax.axhline(np.degrees(ship.angle_of_vanishing_stability) / 3.0, color="0.5", linestyle=":",
           label="a third of the angle of vanishing stability")  # fmt: skip
ax.set_xlim(0.0, 180.0)
ax.set_xticks(np.arange(0.0, 181.0, 30.0))
ax.set_xlabel("wave heading β (deg): 0 following, 90 beam, 180 head seas")
ax.set_ylabel("roll standard deviation (deg)")
ax.set_title("Equivalent-linear roll, Hs = 4 m, Tp = 10 s, r = 0.8")
ax.legend(fontsize="small")
