"""Build the SC1095 C81 tables shipped in ``src/dynstall/data`` from ``shared/data/rotor`` (run from the repo root).

Usage::

    python examples/rotor_build_sc1095_c81.py [SHARED_DIR]

Two files are written (their provenance is in ``src/dynstall/data/NOTICE``):

``sc1095_genhel.c81``
    C_L and C_D: the GenHel UH-60A SC1095 table (Howlett, NASA CR-166309), M = 0.0-1.0, alpha = -32..32 deg,
    continued to +-180 deg with GenHel's whole-circle table (one low-Mach column, used at every Mach, as GenHel
    does).  C_M: the SC1095 "C81" moment table of anandaero747/bemt-rotor (M = 0-0.7, alpha = -10..20 deg; the
    M = 0.7, alpha = 8 deg entry -0.1765, an evident typo between -0.043 and -0.075, replaced by the mean of its
    neighbours), continued to +-180 deg with dynstall's flat-plate blend (``Polar.extrapolate_360``, cd90 = 2.05,
    GenHel's C_D at 90 deg).
``sc1095_cfd.c81``
    The same table with the smoother, higher-C_Lmax "CFD" SC1095 table of anandaero747/bemt-rotor
    (alpha = -10..20 deg, step 1) in place of GenHel's values for M <= 0.5 inside -10..20 deg (its M = 0 column
    is also used at M = 0.1 and 0.2, as its M = 0.3 column equals its M = 0 column); GenHel values elsewhere.
    It is the second table of the C_Lmax sensitivity study (Nguyen & Johnson 1998 report that Leishman-Beddoes
    depends on it).
"""

from __future__ import annotations

import csv
import sys
from pathlib import Path

import numpy as np

from dynstall.io.c81 import C81Airfoil, C81Block, write_c81
from dynstall.polar import Polar

REPO = Path(__file__).resolve().parents[1]


def _long(path, with_cm=True):
    rows = list(csv.DictReader(open(path)))
    machs = sorted({float(r["mach"]) for r in rows})
    out = {}
    for m in machs:
        sel = [r for r in rows if float(r["mach"]) == m]
        a = np.array([float(r["alpha_deg"]) for r in sel])
        cols = [np.array([float(r[c]) for r in sel]) for c in (("cl", "cd", "cm") if with_cm else ("cl", "cd"))]
        out[m] = (a, *cols)
    return out


def build(shared: Path):
    g = shared / "data" / "rotor" / "mscsim_docs_uh60_genhel"
    a_dir = shared / "data" / "rotor" / "anandaero_bemt_rotor_sc1095"
    cz = np.loadtxt(g / "SC1095_CR-166309_cz.csv", delimiter=",")
    cx = np.loadtxt(g / "SC1095_CR-166309_cx.csv", delimiter=",")
    full = np.loadtxt(g / "SC1095_CR-166309.csv", delimiter=",")
    machs = np.round(np.arange(11) * 0.1, 10)
    a_mid = cz[:, 0]
    outside = (full[:, 0] < a_mid[0] - 1e-9) | (full[:, 0] > a_mid[-1] + 1e-9)
    alpha = np.concatenate([full[outside & (full[:, 0] < 0), 0], a_mid, full[outside & (full[:, 0] > 0), 0]])

    def whole(mid_table, col):
        lo = full[outside & (full[:, 0] < 0), col]
        hi = full[outside & (full[:, 0] > 0), col]
        n_lo = lo.size
        out = np.empty((alpha.size, machs.size))
        out[:n_lo] = lo[:, None]
        out[n_lo : n_lo + a_mid.size] = mid_table[:, 1:]
        out[n_lo + a_mid.size :] = hi[:, None]
        return out

    cl = whole(cz, 1)
    cd = whole(cx, 2)
    # moment: anandaero "C81" table, typo fixed, extended with the flat-plate blend
    c81 = _long(a_dir / "SC1095_C81_long.csv")
    cm_machs = np.array(sorted(c81))
    cm_alpha = None
    cm_cols = []
    for m in cm_machs:
        a, lcl, lcd, lcm = c81[m]
        lcm = lcm.copy()
        if abs(m - 0.7) < 1e-9:
            j = int(np.flatnonzero(a == 8.0)[0])
            lcm[j] = 0.5 * (lcm[j - 1] + lcm[j + 1])
        ext = Polar(a, lcl, lcd, lcm, mach=float(m), name="SC1095 cm").extrapolate_360(cd90=2.05)
        grid = np.union1d(alpha, a)
        cm_alpha = grid if cm_alpha is None else cm_alpha
        cm_cols.append(np.interp(cm_alpha, ext.alpha_deg, ext.cm))
    cm_block = C81Block(cm_machs, cm_alpha, np.array(cm_cols).T)
    genhel = C81Airfoil(
        name="SC1095 GenHel CR-166309",
        cl=C81Block(machs, alpha, cl),
        cd=C81Block(machs, alpha, cd),
        cm=cm_block,
        source="GenHel NASA CR-166309 (CL, CD); bemt-rotor SC1095 C81 (CM); see dynstall/data/NOTICE",
    )
    # CFD variant
    cfd = _long(a_dir / "SC1095_CFD_long.csv")
    a_cfd = cfd[0.0][0]
    grid = np.union1d(alpha, a_cfd)
    new = {c: np.array([getattr(genhel, c).at(grid, m) for m in machs]).T for c in ("cl", "cd")}
    cm_new = np.array([genhel.cm.at(grid, m) for m in machs]).T
    inside = (grid >= a_cfd[0]) & (grid <= a_cfd[-1])
    for j, m in enumerate(machs):
        if m > 0.5 + 1e-9:
            continue
        src = cfd[0.0] if m < 0.3 + 1e-9 else cfd[float(round(m, 1))]
        for k, c in enumerate(("cl", "cd")):
            new[c][inside, j] = np.interp(grid[inside], src[0], src[1 + k])
        cm_new[inside, j] = np.interp(grid[inside], src[0], src[3])
    cfd_table = C81Airfoil(
        name="SC1095 CFD+GenHel",
        cl=C81Block(machs, grid, new["cl"]),
        cd=C81Block(machs, grid, new["cd"]),
        cm=C81Block(machs, grid, cm_new),
        source="bemt-rotor SC1095 CFD table (M <= 0.5, -10..20 deg) in GenHel CR-166309; see dynstall/data/NOTICE",
    )
    return genhel, cfd_table


def main(argv):
    shared = Path(argv[1]) if len(argv) > 1 else REPO.parent / "shared"
    genhel, cfd = build(shared)
    data = REPO / "src" / "dynstall" / "data"
    for t, name in ((genhel, "sc1095_genhel.c81"), (cfd, "sc1095_cfd.c81")):
        p = write_c81(t, data / name)
        print(f"wrote {p}: CL {t.cl.values.shape}, CD {t.cd.values.shape}, CM {t.cm.values.shape}")


if __name__ == "__main__":
    main(sys.argv)
