"""
A ship by its GZ curve in a seaway: capsize probability, and what a polynomial fit changes
==========================================================================================

The ship is given as naval architects give it: a righting-lever table GZ(φ) (m) every 5 deg to
80 deg, GM = 1.0 m, natural roll period 12 s, angle of vanishing stability 65 deg.
:meth:`rollmotion.Restoring.from_gz` makes the restoring moment R(x) = ωn²·GZ(x)/GM of it
(scipy's PCHIP on the odd extension of the table), and :func:`rollmotion.sweep` with ``sea=``
runs every trajectory in its own realisation of a JONSWAP beam sea (Tp = 12 s, γ = 3.3).

The least-squares quintic over [0, 65 deg] (:meth:`~rollmotion.GzRestoring.to_polynomial`, what
the analytic methods need) follows the curve to 0.0094 1/s², yet its slope at the origin is
GM = 1.29 m instead of 1.0 m. The wave moment through the wave slope scales with GM
(:func:`rollmotion.waves.beam_sea`), so the fitted ship, given its own sea, capsizes far more
often; in the table ship's sea the two ships' 95 % intervals overlap at every wave height:
the curve is fitted well, its GM is not.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import rollmotion as rm

angle_deg = np.arange(0.0, 81.0, 5.0)
phi, vanishing = np.radians(angle_deg), np.radians(65.0)
gz_m = np.round(np.sin(phi) * (1 - (phi / vanishing) ** 2) * (1 + 1.2 * phi / vanishing), 3)
table = rm.Restoring.from_gz(angle_deg, gz_m, natural_period=12.0, gm=1.0, units="deg")
fit = table.to_polynomial(max_angle=table.angle_of_vanishing_stability)
damping = rm.Damping(linear=0.02, quadratic=0.08)
ship = rm.RollModel(damping, table)
fitted = rm.RollModel(damping, fit.restoring)
k = table.natural_frequency**2  # ωn² (1/s²): R/k = GZ/GM, the lever in m as GM = 1 m
print(f"vanishing angle {np.degrees(table.angle_of_vanishing_stability):.1f} deg; quintic fit: "
      f"max error {fit.max_error:.4f} 1/s², GM {fit.restoring.c1 / k:.2f} m")  # fmt: skip

# %%
# The curve, the table and the fit, as righting levers (m).
x = np.linspace(0.0, np.radians(80.0), 400)
fig, ax = plt.subplots(figsize=(7, 4), layout="constrained")
ax.plot(angle_deg, gz_m, "o", label="GZ table (hydrostatics)")
ax.plot(np.degrees(x), table.moment(x) / k, label="PCHIP of the table (rm.Restoring.from_gz)")
ax.plot(np.degrees(x), fit.restoring.moment(x) / k, "--",
        label=f"least-squares quintic to 65 deg (GM {fit.restoring.c1 / k:.2f} m)")  # fmt: skip
ax.axhline(0.0, color="0.6", lw=0.8)
ax.set_xlabel("heel angle φ (deg)")
ax.set_ylabel("righting lever GZ (m)")
ax.set_title("GZ curve, GM = 1.0 m, T = 12 s")
ax.legend(loc="lower left")

# %%
# Capsize within 20 minutes (a heel past 65 deg either way), 400 realisations per sea state.
# A beam sea's moment F = k0·r·α is built for one ship's k0 (a sweep refuses another ship in
# it); the table ship's moment is given to the fitted ship as a moment spectrum of its own,
# ``rm.waves.excitation(spectrum, M(ω))`` with M = k0·r·ω²/g (as from a seakeeping code), which
# does not follow the ship. With the same seed, its realisations are the table ship's.
heights = np.array([6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0])  # m
n, exposure = 400, 1200.0  # realisations, s
capsize_angle = table.angle_of_vanishing_stability  # rad
runs = {"GZ table": [], "quintic fit, its own sea": [], "quintic fit, the table ship's sea": []}
for hs in heights:
    spectrum = rm.waves.jonswap(hs=hs, tp=12.0, gamma=3.3)
    own = rm.waves.Seaway(rm.waves.beam_sea(spectrum, ship, effective_slope=0.8), seed=7)
    its = rm.waves.Seaway(rm.waves.beam_sea(spectrum, fitted, effective_slope=0.8), seed=7)
    k0 = rm.waves.restoring_stiffness(ship)  # R0'(0) of the PCHIP (1/s²), as beam_sea takes it
    moment = k0 * 0.8 * spectrum.frequency**2 / rm.waves.GRAVITY  # 1/s² per m of wave
    given = rm.waves.Seaway(rm.waves.excitation(spectrum, moment), seed=7)
    for name, model, sea in zip(runs, (ship, fitted, fitted), (own, its, given)):
        result = rm.sweep(model, np.zeros(n), 0.0, t_end=exposure, dt=0.05, sea=sea,
                          capsize_angle=capsize_angle, progress=False)  # fmt: skip
        runs[name].append(rm.waves.capsize_probability(result))
for name, estimates in runs.items():
    print(name, [f"{p.value:.3f}" for p in estimates])

# %%
fig, ax = plt.subplots(figsize=(7, 4), layout="constrained")
for (name, estimates), marker in zip(runs.items(), "os^"):
    value = np.array([p.value for p in estimates])
    low, high = np.array([p.low for p in estimates]), np.array([p.high for p in estimates])
    ax.errorbar(heights, value, yerr=[value - low, high - value], fmt=marker + "-", capsize=3,
                label=name)  # fmt: skip
ax.set_xlabel("significant wave height Hs (m)")
ax.set_ylabel("capsize probability within 1200 s")
ax.set_title(f"JONSWAP beam seas, Tp = 12 s; {n} realisations, 95 % intervals")
ax.set_ylim(-0.02, 1.02)
ax.legend(loc="upper left")
plt.show()
