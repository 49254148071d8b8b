"""
What the models derive from a static polar
==========================================

The static NACA 0012 polar at M 0.3 with its attached range, the Kirchhoff separation point and the exponential
fit of Leishman & Crouse (1989) Eq. (21).
"""

import matplotlib.pyplot as plt
import numpy as np

import dynstall as ds
from dynstall.cases import shipped_data

polar = ds.Polar.from_csv(shipped_data("naca0012_m03_static_polar.csv"))
a = polar.alpha_deg
sel = (a > -25) & (a < 25)
fit = polar.fit_f_exponential(+1)
x = np.radians(a[sel]) - polar.alpha0
a1 = fit.alpha1 - polar.alpha0
ax_ = np.abs(x)
f_fit = np.where(ax_ <= a1, 1 - 0.3 * np.exp((ax_ - a1) / fit.s1), 0.04 + 0.66 * np.exp((a1 - ax_) / fit.s2))

fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(9, 3.6))
ax1.plot(a[sel], polar.cn[sel], "k.-", ms=3, label="static $C_N$")
ax1.plot(a[sel], polar.cn_alpha * (np.radians(a[sel]) - polar.alpha0), "b--", label="attached line")
lo, hi = np.degrees(polar.attached_range)
ax1.axvspan(lo, hi, color="0.9", label="attached range")
ax1.axhline(polar.cn1, color="r", lw=0.8, label="$C_{N1}$")
ax1.set_xlabel("alpha [deg]")
ax1.legend(fontsize=7)
ax2.plot(a[sel], polar.f_st[sel], "k.", ms=3, label="Kirchhoff inversion")
ax2.plot(a[sel], f_fit, "r-", label="LC89 Eq. (21) fit")
ax2.set_xlabel("alpha [deg]")
ax2.set_ylabel("f")
ax2.legend(fontsize=7)
fig.tight_layout()
