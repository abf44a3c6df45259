"""
An Ince–Strutt chart of parametric roll
=======================================

In head or following seas the righting lever changes as the crests pass: the restoring
becomes ``ω0²·(1 + h·cos(ωe·t))·x``, a Mathieu equation, and the upright ship turns unstable in
tongues around ``ωe/ω0 = 2, 1, 2/3, ...``. Which pairs of frequency ratio and amplitude are
unstable, and how small a variation of GZ is enough? :func:`rollmotion.stability_chart`
answers with the Floquet multipliers μ of the linearised equation over one encounter period
(unstable where ``max |μ| > 1``) and the threshold amplitude at each ratio, found by root
finding rather than read off the grid. The undamped chart is checked here against the
characteristic values of Mathieu's equation from ``scipy.special``.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np
from scipy.optimize import brentq
from scipy.special import mathieu_a, mathieu_b

import rollmotion as rm

ratio = np.linspace(0.5, 3.0, 251)  # ωe/ω0 (-)
h = np.linspace(0.0, 1.0, 101)  # relative amplitude of the restoring's variation (-)
undamped_ship = rm.RollModel(rm.Damping(linear=0.0), rm.Restoring(c1=1.0))  # ω0 = 1 rad/s
damped_ship = rm.RollModel(rm.Damping(linear=2 * 0.05), rm.Restoring(c1=1.0))  # ζ = 0.05
undamped = rm.stability_chart(undamped_ship, ratio, h)
damped = rm.stability_chart(damped_ship, ratio, h)
print(undamped)
print(f"unstable cells: {undamped.unstable.mean():.1%} undamped, {damped.unstable.mean():.1%} "
      f"with ζ = 0.05; multipliers' error estimate {undamped.error_estimate:.1e}")  # fmt: skip

# %%
# The threshold against Mathieu's characteristic values
# -----------------------------------------------------
# With s = ωe·t/2 the undamped equation is Mathieu's ``y'' + (α - 2q·cos 2s)·y = 0`` with
# ``α = 4/r²`` and ``q = -2h/r²`` (r = ωe/ω0); tongue n lies between the characteristic values
# ``b_n(q)`` and ``a_n(q)``. The sign of q only swaps ``a_n`` and ``b_n`` of the odd tongues
# (and leaves the even ones), so the edges are those at ``q = 2h/r²``: a point (r, h) lies on
# one where ``4/r² = a_n(2h/r²)`` or ``b_n(2h/r²)``. Solved for h by Brent's method, this is the
# threshold the chart must give.


def mathieu_threshold(r: float) -> float:
    """The smallest h at which (r, h) is on an edge of a tongue (NaN if none below h = 1)."""
    edges = []
    for n in (1, 2, 3, 4):
        for value in (mathieu_a, mathieu_b):
            gap = lambda hh, n=n, value=value: 4 / r**2 - value(n, 2 * hh / r**2)  # noqa: E731
            if gap(0.0) * gap(1.0) < 0:
                edges.append(brentq(gap, 0.0, 1.0, xtol=1e-14))
    return min(edges) if edges else np.nan


columns = np.flatnonzero(np.isfinite(undamped.threshold) & (undamped.threshold > 0.02))
reference = np.array([mathieu_threshold(r) for r in ratio[columns]])
error = np.abs(undamped.threshold[columns] - reference)
print(f"threshold against scipy's Mathieu values, {len(columns)} ratios: "
      f"largest difference {np.nanmax(error):.1e}")  # fmt: skip
i = int(np.argmin(np.abs(ratio - 2.0)))
print(f"damped threshold at r = 2: h = {damped.threshold[i]:.4f} (first order in h: 4ζ = 0.2)")

# %%
# The chart
# ---------
# Without damping the tongues reach down to h = 0; with damping (ζ = 0.05) they lift off, and
# the principal one (ωe = 2ω0) needs h > 4ζ = 0.2 at first order in h.
fig, axes = plt.subplots(1, 2, figsize=(12, 4.6), layout="constrained")
undamped.plot(ax=axes[0])
damped.plot(ax=axes[1])
axes[0].set_title("undamped, ζ = 0")
axes[1].set_title("ζ = 0.05")
q = np.linspace(1e-6, 2.0, 400)
for n in (1, 2, 3):
    for name, value in (("a", mathieu_a(n, q)), ("b", mathieu_b(n, q))):
        inside = value > 0
        axes[0].plot(2 / np.sqrt(value[inside]), 2 * q[inside] / value[inside], ":", color="k",
                     lw=1.0, label="scipy a_n, b_n" if (n, name) == (1, "a") else None)  # fmt: skip
axes[1].axhline(0.2, color="k", ls=":", lw=1.0, label="first order: h = 4ζ")
for ax in axes:
    ax.set_xlim(ratio[0], ratio[-1])
    ax.set_ylim(h[0], h[-1])
    ax.legend(loc="upper right")
plt.show()
