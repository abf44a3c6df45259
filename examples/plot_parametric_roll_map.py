"""
A parametric-roll map against ship speed
========================================

A 220 m ship meets regular head waves as long as she is (λ = L). As a crest passes amidships
and then the troughs, her GZ curve shrinks and grows: the restoring is
``R0(x)·(1 + a·cos(ωe·t))``, with ``ωe`` the frequency of encounter, which grows with her speed.
At which speeds, and for which variation a of the GZ curve, does she roll parametrically, and
how far? :func:`rollmotion.parametric_roll` answers with the full nonlinear model (the GZ
curve as a table, quadratic damping) in one sweep over the grid, every cell with its own
parametric frequency and amplitude; :func:`rollmotion.stability_chart` gives the linear
threshold drawn over it.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import rollmotion as rm

LENGTH = 220.0  # m, λ = L
G = 9.80665  # m/s², as rm.waves.encounter_frequency's default
wave_frequency = np.sqrt(2 * np.pi * G / LENGTH)  # deep water: ω² = g·k (rad/s)
KNOT = 1852 / 3600  # m/s

gz = rm.Restoring.from_gz(
    [0, 10, 20, 30, 40, 50, 60, 70, 80],  # heel (deg)
    [0, 0.17, 0.36, 0.52, 0.58, 0.50, 0.33, 0.10, -0.14],  # GZ in calm water (m)
    natural_period=18.0,  # s, of small roll in calm water
    units="deg",  # GM: the curve's slope at 0 (m/rad), so that R'(0) = ω0²
)
omega0 = 2 * np.pi / 18.0  # rad/s
ship = rm.RollModel(rm.Damping(linear=2 * 0.03 * omega0, quadratic=0.1), gz)
vanishing = gz.angle_of_vanishing_stability

speed = np.linspace(0.0, 12.0, 97)  # m/s
encounter = rm.waves.encounter_frequency(wave_frequency, speed, 180.0)  # 180°: head seas (rad/s)
ratio = encounter / ship.natural_frequency  # ωe/ω0, increasing with speed in head seas
print(f"wave frequency {wave_frequency:.4f} rad/s, ω0 = {ship.natural_frequency:.4f} rad/s, "
      f"vanishing stability at {np.degrees(vanishing):.1f} deg; ωe/ω0 = {ratio[0]:.2f} at "
      f"rest, {ratio[-1]:.2f} at {speed[-1] / KNOT:.1f} kn")  # fmt: skip

# %%
# The map and the linear threshold
# --------------------------------
# Each cell runs 1650 s from a small heel (3°) and from a large one (25°); the steady amplitude
# is the largest ``|x|`` over the last 150 s. The map checks itself: a cell whose largest
# ``|x|`` over the two halves of those 150 s differ by more than 1 % has not settled
# (``roll.steady`` is False there, and a ``ConvergenceWarning`` names such cells). The linear
# chart of the same grid gives the threshold: the smallest variation of GZ at which the upright
# ship is unstable, at each speed.
a = np.linspace(0.0, 0.6, 61)  # relative variation of GZ in waves (-)
roll = rm.parametric_roll(ship, ratio, a, x0=np.radians([3.0, 25.0]), t_end=1650.0, dt=0.1,
                          settle=1500.0, capsize_angle=vanishing)  # fmt: skip
threshold = roll.chart().threshold
print(roll)
unsettled = ~roll.steady & ~roll.capsized  # a capsized run has no steady state either
print(f"not settled: {unsettled.sum()} of {unsettled.size} runs, near the tongue's edges")
print(f"capsized: {roll.capsized[0].mean():.1%} of the cells from 3°, "
      f"{roll.capsized[1].mean():.1%} from 25°")  # fmt: skip
j = int(np.nanargmin(threshold))
print(f"lowest threshold a = {threshold[j]:.4f} at {speed[j] / KNOT:.1f} kn "
      f"(ωe/ω0 = {ratio[j]:.3f}; first order in a: 4ζ = 0.12 at ωe/ω0 = 2)")  # fmt: skip

# %%
# The map
# -------
# Inside the tongue the small heel grows to a steady parametric roll (near the tongue's edges
# it grows slowly, and 1500 s do not reach the steady state everywhere). From the large heel
# the ship also rolls at lower speeds, outside the tongue: the softening GZ curve bends the
# response towards lower frequencies, and there the upright state is stable but not the only
# steady state (a subcritical region). At the largest variations she capsizes.
S, A = np.meshgrid(speed / KNOT, a)
fig, axes = plt.subplots(1, 2, figsize=(11, 4.6), sharey=True, layout="constrained")
for ax, field, dead, heel in zip(axes, roll.steady_amplitude_deg, roll.capsized, (3, 25)):
    shade = ax.pcolormesh(S, A, field, cmap="viridis", vmin=0, vmax=np.degrees(vanishing),
                          shading="nearest")  # fmt: skip
    ax.contourf(S, A, dead.astype(float), levels=[0.5, 1.5], colors="none", hatches=["xx"])
    ax.plot(speed / KNOT, threshold, "w--", lw=1.5, label="linear threshold (Floquet)")
    ax.set_title(f"from a heel of {heel}° (hatched: capsized)")
    ax.set_xlabel("ship speed (kn), head seas, λ = L")
    ax.set_ylim(a[0], a[-1])
axes[0].set_ylabel("variation a of GZ in waves (-)")
axes[0].legend(loc="upper left", facecolor="0.3", labelcolor="w")
fig.colorbar(shade, ax=axes, label="steady roll amplitude (deg)")
plt.show()
