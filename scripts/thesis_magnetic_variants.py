"""What did the thesis's own code compute?  Discrete hypotheses for the Ch. 4 discrepancy.

geoswim's derived two-link model (m_t = (0.5, 1), no spring, Table 4.1: T_m = 0.1 s with
xi = c_t) peaks at 3.9 Hz with 0.225 BL/s (BL = 2L), against the thesis's 7.6 Hz and
0.092 BL/s, and gives 33.7 L (thesis Table 4.2: 18.12) for m = (1, 2)/2 under u_trans at
7.6 Hz over 100 s.  This script re-derives the N-link model *independently* of
``geoswim.magnetic`` -- the printed balances Eq. 4.2a-c / 4.5a-d with the link force and torque
of Eq. 2.18 and 2.20, written in SI with the link-start velocities
``p_{i+1}' = p_i' + L theta_i' n_i`` -- and switches single ingredients to what the thesis's code
may have done:

(a) ``xi`` of Table 4.1 is the *normal* drag ``c_n`` (so ``c_t = xi / 2``) instead of ``c_t``;
(b) Eq. 2.18's last term as printed, ``-L^2/2 theta' n`` without ``c_n``: its coefficient is
    1 N s m^-2 in an SI code (``b=1``) or 1 in units of ``xi`` in a dimensionless code
    (``b=xi``);
(c) every link's drag torque taken about its own end (the transfer ``(p_i - p_k) x F_i`` to the
    balance point dropped);
(d) the printed spring sign of Eq. 4.2c (``= -kappa phi``, anti-restoring), springs only;
(e) the sweep's measure: net displacement over a fixed 100 s from ``theta = 0`` (transients
    included) vs the steady speed; and, besides, displacement per *cycle*;
(f) the body length BL = L vs 2L.

The model is integrated by classical RK4 on a fixed phase grid (step <= 1 ms, numba, parallel over
trajectories); the 'correct' variant is checked against geoswim's DP8
integrator and its rates against ``geoswim.magnetic.state_rates`` (tests/test_thesis_variants.py).
Displacement over 100 s is ``p(C T) + (100 f - C) d`` once the stroboscopic map has converged
(``d`` = last cycle's displacement), which is exact on the limit cycle.

Run: ``.venv/bin/python scripts/thesis_magnetic_variants.py [--out DIR]`` (about a minute on
2 cores); writes ``thesis_variants.json`` and ``.csv`` and prints the tables used in
``docs/magnetic_thesis_comparison.md``.
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
from numba import njit, prange

from geoswim.core.files import write_text_atomic

#: Table 4.1 (SI); ``V = 1 m^3`` makes T_m = xi L^2 / (B M) = 0.1 s.
XI, L, V, H, B0, KAPPA = 0.1, 1.0, 1.0, 1.0, 1.0, 0.01
#: Thesis values compared against.
THESIS = {"peak_hz": 7.6, "speed_bl_s": 0.092, "table42_12": 18.12, "table43_12": 17.12}


@dataclass(frozen=True)
class Variant:
    """One hypothesis of what the thesis's code did (see the module docstring)."""

    xi_is: str = "c_t"  # (a): "c_t" (geoswim) or "c_n"
    coupling: str = "c_n"  # (b): coefficient of -L^2/2 theta' n in F: "c_n", "1" (SI), "xi"
    own_end_torques: bool = False  # (c)
    spring_sign: int = +1  # (d): +1 restoring (corrected), -1 as printed

    @property
    def name(self) -> str:
        parts = []
        if self.xi_is == "c_n":
            parts.append("a")
        if self.coupling != "c_n":
            parts.append(f"b={self.coupling}")
        if self.own_end_torques:
            parts.append("c")
        if self.spring_sign < 0:
            parts.append("d")
        return "+".join(parts) or "correct"

    def coefficients(self) -> tuple[float, float, float]:
        """``(c_t, c_n, k)`` [N s m^-2]; ``k`` multiplies ``-L^2/2 theta' n`` in Eq. 2.18."""
        ct, cn = (XI, 2 * XI) if self.xi_is == "c_t" else (XI / 2, XI)
        k = {"c_n": cn, "1": 1.0, "xi": XI}[self.coupling]
        return ct, cn, k


@njit(cache=True)
def rates(theta, bx, by, m, ct, cn, k, transfer, s_kappa):
    """``q' = (x', y', theta_1'..theta_N')`` [SI] from the balances Eq. 4.2 / 4.5.

    Unknowns ``z = (p_1', theta')``.  Link i (start ``p_i``, ``t_i, n_i``): velocity of its start
    ``v_i = p_1' + sum_{j<i} L theta_j' n_j``; force (Eq. 2.18)
    ``F_i = -c_t L <v_i,t> t - c_n L <v_i,n> n - k L^2/2 theta_i' n`` and torque about its start
    (Eq. 2.20) ``tau_i = -c_n (L^2/2 <v_i,n> + L^3/3 theta_i')``.  Rows: ``sum F_i = 0``;
    for ``j = 1..N``: ``sum_{i>=j} [transfer (p_i - p_j) x F_i + tau_i + tau_m,i] = s_kappa
    (theta_j - theta_{j-1})`` (zero for ``j = 1``), ``tau_m = V h m (B_y cos - B_x sin)``
    (Eq. 2.27).  Solved by Gaussian elimination with partial pivoting (the variants' systems
    need not be symmetric).
    """
    N = theta.size
    n_un = N + 2
    Vi = np.zeros((2, n_un))
    Vi[0, 0] = 1.0
    Vi[1, 1] = 1.0
    F = np.zeros((N, 2, n_un))
    tau = np.zeros((N, n_un))
    pos = np.zeros((N, 2))
    px = 0.0
    py = 0.0
    for i in range(N):
        c, s = math.cos(theta[i]), math.sin(theta[i])
        pos[i, 0], pos[i, 1] = px, py
        for u in range(n_un):
            tn = c * Vi[0, u] + s * Vi[1, u]
            nn = -s * Vi[0, u] + c * Vi[1, u]
            F[i, 0, u] = -ct * L * tn * c + cn * L * nn * s
            F[i, 1, u] = -ct * L * tn * s - cn * L * nn * c
            tau[i, u] = -cn * L**2 / 2 * nn
        F[i, 0, 2 + i] += k * L**2 / 2 * s
        F[i, 1, 2 + i] -= k * L**2 / 2 * c
        tau[i, 2 + i] -= cn * L**3 / 3
        Vi[0, 2 + i] += -L * s
        Vi[1, 2 + i] += L * c
        px += L * c
        py += L * s
    A = np.zeros((n_un, n_un))
    r = np.zeros(n_un)
    for i in range(N):
        for u in range(n_un):
            A[0, u] += F[i, 0, u]
            A[1, u] += F[i, 1, u]
    for j in range(N):
        for i in range(j, N):
            dx = pos[i, 0] - pos[j, 0]
            dy = pos[i, 1] - pos[j, 1]
            for u in range(n_un):
                A[2 + j, u] += transfer * (dx * F[i, 1, u] - dy * F[i, 0, u]) + tau[i, u]
            r[2 + j] -= V * H * m[i] * (math.cos(theta[i]) * by - math.sin(theta[i]) * bx)
        if j > 0:
            r[2 + j] += s_kappa * (theta[j] - theta[j - 1])
    for col in range(n_un):
        piv = col
        for row in range(col + 1, n_un):
            if abs(A[row, col]) > abs(A[piv, col]):
                piv = row
        if piv != col:
            for u in range(n_un):
                A[col, u], A[piv, u] = A[piv, u], A[col, u]
            r[col], r[piv] = r[piv], r[col]
        for row in range(col + 1, n_un):
            fac = A[row, col] / A[col, col]
            for u in range(col, n_un):
                A[row, u] -= fac * A[col, u]
            r[row] -= fac * r[col]
    z = np.zeros(n_un)
    for row in range(n_un - 1, -1, -1):
        acc = r[row]
        for u in range(row + 1, n_un):
            acc -= A[row, u] * z[u]
        z[row] = acc / A[row, row]
    return z


@njit(cache=True)
def _rhs(t, q, prm, m):
    """``u = B0 (bx_amp, by_amp sin(2 pi f t))``; ``prm = (ct, cn, k, transfer, s_kappa, f,
    bx_amp, by_amp)``."""
    by = prm[7] * B0 * math.sin(2 * math.pi * prm[5] * t)
    return rates(q[2:], prm[6] * B0, by, m, prm[0], prm[1], prm[2], prm[3], prm[4])


@njit(parallel=True, cache=True)
def _run(prm, m, cycles, steps, out):
    """Classical RK4 from ``q = 0``, ``steps[b]`` per field cycle; ``out[b, c]`` = state after
    ``c`` cycles (``c <= cycles[b]``)."""
    for b in prange(prm.shape[0]):
        n = m.shape[1] + 2
        q = np.zeros(n)
        out[b, 0] = q
        h = 1.0 / (prm[b, 5] * steps[b])
        for c in range(cycles[b]):
            for j in range(steps[b]):
                t = (c + j / steps[b]) / prm[b, 5]
                k1 = _rhs(t, q, prm[b], m[b])
                k2 = _rhs(t + h / 2, q + h / 2 * k1, prm[b], m[b])
                k3 = _rhs(t + h / 2, q + h / 2 * k2, prm[b], m[b])
                k4 = _rhs(t + h, q + h * k3, prm[b], m[b])
                q = q + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            out[b, c + 1] = q


def grid(freq: np.ndarray, settle_s: float = 4.0) -> tuple[np.ndarray, np.ndarray]:
    """Steps per cycle (``h <= 2 ms`` and at least 64 per cycle) and cycles (``>= 12`` and at
    least ``settle_s`` seconds, enough for the stroboscopic map to converge)."""
    steps = np.maximum(64, np.ceil(500 / freq)).astype(np.int64)
    cycles = np.maximum(12, np.ceil(settle_s * freq - 1e-9)).astype(np.int64)
    return steps, cycles


def simulate_rows(rows, settle_s: float = 4.0) -> list[np.ndarray]:
    """``rows``: tuples ``(variant, m, freq, kappa, (bx_amp, by_amp))`` -> per row the states
    at the cycle ends ``(cycles + 1, N + 2)`` from ``q = 0`` (cycles from :func:`grid`)."""
    prm, ms = [], []
    for var, m, f, kap, (ax, ay) in rows:
        ct, cn, k = var.coefficients()
        prm.append(
            (ct, cn, k, 0.0 if var.own_end_torques else 1.0, var.spring_sign * kap, f, ax, ay)
        )
        ms.append(m)
    prm = np.asarray(prm, dtype=float)
    steps, cycles = grid(prm[:, 5], settle_s)
    out = np.full((len(rows), int(cycles.max()) + 1, len(ms[0]) + 2), np.nan)
    _run(prm, np.asarray(ms, dtype=float), cycles, steps, out)
    return [out[b, : cycles[b] + 1] for b in range(len(rows))]


def over_100s(Y: np.ndarray, f: float, duration: float = 100.0) -> tuple[float, float, float]:
    """Net displacement [L] over ``duration`` from ``theta = 0`` (converged map extrapolated),
    the steady displacement per cycle [L] and the last change of the map (convergence)."""
    C = Y.shape[0] - 1
    d = Y[-1, :2] - Y[-2, :2]
    p = Y[-1, :2] + (duration * f - C) * d
    conv = float(np.max(np.abs(np.angle(np.exp(1j * (Y[-1, 2:] - Y[-2, 2:]))))))
    return float(np.hypot(*(p - Y[0, :2])) / L), float(np.hypot(*d) / L), conv


def frequencies() -> np.ndarray:
    """The sweep grid [Hz] over the thesis's 0-100 Hz range (0.25 Hz steps below 20 Hz)."""
    return np.unique(np.concatenate([np.arange(0.5, 20.0, 0.25), np.arange(20.0, 100.01, 5.0)]))


def parabolic_peak(x, y) -> tuple[float, float]:
    k = int(np.argmax(y))
    if 0 < k < len(x) - 1:
        c2, c1, c0 = np.polyfit(x[k - 1 : k + 2], y[k - 1 : k + 2], 2)
        if c2 < 0:
            xp = -c1 / (2 * c2)
            return float(xp), float(np.polyval([c2, c1, c0], xp))
    return float(x[k]), float(y[k])


def variants() -> list[Variant]:
    """(a) x (b) x (c), without the duplicate a+b=xi (= a: xi is c_n there)."""
    out = []
    for xi_is, coup, own in itertools.product(("c_t", "c_n"), ("c_n", "1", "xi"), (False, True)):
        if xi_is == "c_n" and coup == "xi":
            continue
        out.append(Variant(xi_is, coup, own))
    return out


def sweep(vs: list[Variant], fr: np.ndarray) -> dict:
    """Fig. 4.2 for every variant: measures (e) and peaks, speeds in BL/s for BL = 2L and L (f)."""
    rows = [(v, (0.5, 1.0), f, 0.0, (1.0, 1.0)) for v in vs for f in fr]
    meas = np.array([over_100s(Y, r[2]) for Y, r in zip(simulate_rows(rows), rows, strict=True)])
    res = {}
    for iv, v in enumerate(vs):
        d100, dc, conv = meas[iv * len(fr) : (iv + 1) * len(fr)].T
        ok = conv < 1e-6  # no limit cycle reached: the extrapolation would be meaningless
        d100, dc = np.where(ok, d100, np.nan), np.where(ok, dc, np.nan)
        if ok.sum() < 3:
            res[v.name] = {"variant": asdict(v), "converged_fraction": float(ok.mean())}
            continue
        f100, p100 = parabolic_peak(fr[ok], d100[ok])
        fs, ps = parabolic_peak(fr[ok], (dc * fr)[ok])
        fc, pc = parabolic_peak(fr[ok], dc[ok])
        res[v.name] = {
            "variant": asdict(v),
            "converged_fraction": float(ok.mean()),
            "peak_hz_100s": f100,
            "disp_100s_at_peak_L": p100,
            "speed_100s_BL2_per_s": p100 / 100 / 2,
            "speed_100s_BL1_per_s": p100 / 100,
            "peak_hz_steady": fs,
            "steady_speed_L_per_s": ps,
            "per_cycle_at_speed_peak_L": ps / fs,
            "peak_hz_per_cycle": fc,
            "per_cycle_at_its_peak_L": pc,
            "curve_100s_L": d100.tolist(),
            "curve_per_cycle_L": dc.tolist(),
        }
    return res


def tables(vs: list[Variant]) -> dict:
    """Table 4.2 (no spring) and Table 4.3's u_trans row (kappa = 0.01 N m, both spring signs)
    at 7.6 Hz, ``nan`` where no limit cycle is reached (the solution diverges or wanders),
    100 s from theta = 0 (integrated over the whole 100 s: springs relax over T_k = 10 s),
    ratios (1, r) realised as m_t = ratios / max(ratios)."""
    cols = {"(1,1)": (1.0, 1.0), "(1,2)": (0.5, 1.0), "(0,1)": (0.0, 1.0)}
    inputs = {"trans": (1.0, 1.0), "sin": (0.0, 1.0)}
    rows, keys = [], []
    for v in vs:
        for tab, kap, sign in (("4.2", 0.0, 1), ("4.3", KAPPA, 1), ("4.3-printed-sign", KAPPA, -1)):
            vv = Variant(v.xi_is, v.coupling, v.own_end_torques, sign)
            for inp, amp in inputs.items():
                if tab != "4.2" and inp != "trans":  # spring tables: the u_trans row
                    continue
                for col, m in cols.items():
                    rows.append((vv, m, 7.6, kap, amp))
                    keys.append((v.name, tab, inp, col))
    out: dict = {}
    spring = [r[3] > 0 for r in rows]
    Ys = iter(simulate_rows([r for r, sp in zip(rows, spring, strict=True) if not sp]))
    Ysp = iter(simulate_rows([r for r, sp in zip(rows, spring, strict=True) if sp], settle_s=100.0))
    for (vn, tab, inp, col), sp in zip(keys, spring, strict=True):
        if sp:  # whole 100 s integrated
            Y = next(Ysp)
            d = float(np.hypot(*(Y[-1, :2] - Y[0, :2])) / L)
            d = d if np.all(np.isfinite(Y[-1])) and d < 1e6 else float("nan")
        else:  # converged map extrapolated to 100 s
            d, _, cv = over_100s(next(Ys), 7.6)
            d = d if cv < 1e-6 else float("nan")
        out.setdefault(vn, {}).setdefault(tab, {}).setdefault(inp, {})[col] = d
    return out


def check_against_geoswim(fr_check=(1.0, 3.9, 7.6, 30.0)) -> dict:
    """The 'correct' variant vs geoswim's DP8 integration: states at the cycle ends and the
    last cycle's displacement at a few frequencies (same cycles from theta = 0)."""
    from geoswim.magnetic import MagneticChain, make_input, simulate_magnetic

    ch = MagneticChain(m_t=(0.5, 1.0))
    rows = [(Variant(), (0.5, 1.0), f, 0.0, (1.0, 1.0)) for f in fr_check]
    dg, ds, err = [], [], 0.0
    for Y, f in zip(simulate_rows(rows), fr_check, strict=True):
        G = simulate_magnetic(
            ch, make_input("trans", 1.0, f), np.arange(Y.shape[0]) / f, rtol=1e-10, atol=1e-12
        ).states
        err = max(err, float(np.max(np.abs(Y - G))))
        dg.append(float(np.hypot(*(G[-1, :2] - G[-2, :2]))))
        ds.append(float(np.hypot(*(Y[-1, :2] - Y[-2, :2]))))
    dg, ds = np.array(dg), np.array(ds)
    return {
        "frequencies": list(fr_check),
        "geoswim_per_cycle": dg.tolist(),
        "scratch_per_cycle": ds.tolist(),
        "max_rel_diff": float(np.max(np.abs(ds - dg) / dg)),
        "max_state_diff": err,
    }


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", type=Path, default=Path("."))
    args = ap.parse_args(argv)
    vs = variants()
    fr = frequencies()
    res = {
        "thesis": THESIS,
        "frequencies_hz": fr.tolist(),
        "check": check_against_geoswim(),
        "sweep": sweep(vs, fr),
        "tables": tables(vs),
    }
    args.out.mkdir(parents=True, exist_ok=True)
    write_text_atomic(args.out / "thesis_variants.json", json.dumps(res, indent=1))
    hdr = (
        "variant",
        "converged",
        "peak_Hz(100s)",
        "BL/s(BL=2L)",
        "BL/s(BL=L)",
        "peak_Hz(steady)",
        "L/cycle@peak",
        "peak_Hz(per-cycle)",
        "T4.2(1,2)",
        "T4.2(1,1)",
        "T4.2(0,1)",
        "T4.2sin(1,2)",
        "T4.3(1,2)",
        "T4.3printed(1,2)",
    )
    lines = [",".join(hdr)]
    chk = res["check"]
    print(
        f"check vs geoswim: max rel diff of per-cycle displacement "
        f"{chk['max_rel_diff']:.2e}, max state diff {chk['max_state_diff']:.2e}"
    )
    print(f"thesis: {THESIS}, i.e. {THESIS['table42_12'] / 760:.4f} L/cycle at 7.6 Hz")
    print(" | ".join(hdr))

    def fmt(d, key, spec):
        return format(d[key], spec) if key in d else "-"

    for v in vs:
        s, t = res["sweep"][v.name], res["tables"][v.name]
        vals = (
            v.name,
            f"{s['converged_fraction']:.2f}",
            fmt(s, "peak_hz_100s", ".2f"),
            fmt(s, "speed_100s_BL2_per_s", ".4f"),
            fmt(s, "speed_100s_BL1_per_s", ".4f"),
            fmt(s, "peak_hz_steady", ".2f"),
            fmt(s, "per_cycle_at_speed_peak_L", ".4f"),
            fmt(s, "peak_hz_per_cycle", ".2f"),
            f"{t['4.2']['trans']['(1,2)']:.2f}",
            f"{t['4.2']['trans']['(1,1)']:.3f}",
            f"{t['4.2']['trans']['(0,1)']:.3f}",
            f"{t['4.2']['sin']['(1,2)']:.3g}",
            f"{t['4.3']['trans']['(1,2)']:.2f}",
            f"{t['4.3-printed-sign']['trans']['(1,2)']:.2f}",
        )
        lines.append(",".join(vals))
        print(" | ".join(vals))
    write_text_atomic(args.out / "thesis_variants.csv", "\n".join(lines) + "\n")
    return res


if __name__ == "__main__":
    main()
