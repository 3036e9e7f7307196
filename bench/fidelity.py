#!/usr/bin/env python3
"""Fidelity of derived boats against real ORC VPP polars: per-boat and overall errors, the fit, leave-four-out CV.

For each of the 16 boats of ``../shared/reference/polars/orc_calibration.json``:
``sailbot boat derive`` rules on its certificate ``sizes`` -> boat -> polar (the fast
compiled VPP path, :mod:`sail_sim.vpp.fast`, both sail sets and the reef levels, the fastest per cell)
-> errors against the ORC polar:

- speed: ``|ours / ORC - 1|`` over TWS 6-20 kn x TWA 52-150 deg (median, 90th percentile);
- beat: best upwind VMG error ``|ours / ORC - 1|`` and ``|beat angle - ORC's|`` (median over TWS);
- run: best downwind VMG error and ``|run angle - ORC's|`` (median over TWS).

``--fit`` fits the generic coefficients (:data:`sail_sim.coefficients.FIT_NAMES`, the
same for every boat) on all 16 boats by Nelder-Mead on a reduced grid, writes them to
``sail_sim/data/calibration.json`` with this command, then scores. ``--cv`` runs the
leave-four-out cross-validation: boats sorted by LOA, fold k holds out every 4th
boat from k; each fold is fitted from the defaults on the other 12 and scored on
its 4 (the honest figures). ``--plots DIR`` writes one overlay PNG per boat.
``--check K`` compares the fast path with the full equilibrium VPP on K boats.

Usage: ``.venv/bin/python bench/fidelity.py [--fit] [--cv] [--plots DIR] [--check 2] [--max-iter 10]``
It prints what it measures; nothing is hard-coded.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from scipy.optimize import least_squares
from tqdm import tqdm

from sail_sim.boat import BoatParams, boat_from_dict
from sail_sim.coefficients import CALIBRATION_PATH, FIT_NAMES, GenericCoefficients, generic_coefficients
from sail_sim.derive import derive_boat_dict, dims_from_dict
from sail_sim.params import model_params
from sail_sim.sailplan import SET_SPINNAKER, SET_UPWIND
from sail_sim.vpp.fast import fast_polar
from sail_sim.vpp.sail_sets import REEF_MIN_GAIN, candidate_sets, candidates, pick_fastest

REF = Path(__file__).resolve().parents[1] / "tests" / "data" / "orc_calibration.json"
"""A copy of ../shared/reference/polars/orc_calibration.json (16 ORC club-certificate polars), kept in the repo."""
KN = 1852.0 / 3600.0
BEAT_TWA = np.arange(30.0, 58.0, 2.0)
RUN_TWA = np.arange(126.0, 181.0, 3.0)
N_SCAN = 6
"""Sheet candidates of the fast path's scan (then golden section)."""
SPEED_TWA = (52.0, 60.0, 75.0, 90.0, 110.0, 120.0, 135.0, 150.0)


@dataclass
class RefBoat:
    name: str
    sizes: dict[str, float]
    loa: float
    tws_kn: np.ndarray
    twa_deg: np.ndarray
    speed_kn: np.ndarray  # (n_tws, n_twa)
    beat_angle: np.ndarray
    beat_vmg: np.ndarray
    run_angle: np.ndarray
    run_vmg: np.ndarray


def load_reference(path: Path) -> list[RefBoat]:
    data = json.loads(path.read_text(encoding="utf-8"))["boats"]
    out = []
    for name, e in data.items():
        v = e["vpp"]
        tws = np.array(v["tws_kn"], dtype=float)
        keep = (tws >= 6.0) & (tws <= 20.0)
        twa = np.array(v["twa_deg"], dtype=float)
        sp = np.array([[v["boat_speed_kn"][f"{a:g}"][i] for a in twa] for i in range(tws.size)], dtype=float)
        out.append(RefBoat(name, e["sizes"], float(e["sizes"]["loa"]), tws[keep], twa, sp[keep],
                           np.array(v["beat_angle_deg"], dtype=float)[keep], np.array(v["beat_vmg_kn"])[keep],
                           np.array(v["run_angle_deg"], dtype=float)[keep], np.array(v["run_vmg_kn"])[keep]))
    return sorted(out, key=lambda b: b.loa)


def derive(ref: RefBoat, co: GenericCoefficients) -> BoatParams:
    return boat_from_dict(derive_boat_dict(dims_from_dict({"name": ref.name, **ref.sizes}, f"<{ref.name}>"), co),
                          f"<{ref.name}>")


def polar_kn(boat: BoatParams, co: GenericCoefficients, tws_kn: np.ndarray, twa_deg: np.ndarray
             ) -> tuple[np.ndarray, np.ndarray]:
    """Fastest-candidate speed (kn) and the set index on the grid (n_tws, n_twa), fast path.

    The candidates of :func:`sail_sim.vpp.sail_sets.candidates`: the upwind set at each reef level
    (a deeper level only where the level above still won, as ``sailbot vpp`` does), the spinnaker
    unreefed; picked by :func:`sail_sim.vpp.sail_sets.pick_fastest` (a reef must gain > 0.2 %).
    """
    tw, ta = np.meshgrid(tws_kn * KN, np.radians(twa_deg), indexing="ij")
    cands = candidates(boat)
    speeds = np.full((len(cands), *tw.shape), -np.inf)
    best_up = np.full(tw.shape, -np.inf)
    best_reef = np.ones(tw.shape)
    levels: list[float] = []
    for k, (s, reef) in enumerate(cands):
        mp = model_params(boat, coeffs=co, sail_set=s, reef=reef)
        # the spinnaker never pays close-hauled, the headsail never dead downwind: skip those cells
        mask = (ta >= math.radians(75.0)) if s == SET_SPINNAKER else (ta <= math.radians(165.0))
        if s == SET_UPWIND and len(candidate_sets(boat)) == 1:
            mask = np.ones_like(mask)
        if s == SET_UPWIND and len(levels) >= 2:
            mask &= best_reef == levels[-1]
        if np.any(mask):
            u, _, _ = fast_polar(mp, tw[mask], ta[mask], n_scan=N_SCAN)
            speeds[k][mask] = np.where(np.isfinite(u), u / KN, -np.inf)
        if s == SET_UPWIND:
            levels.append(reef)
            deeper = np.isfinite(best_up) & (reef < best_reef)
            win = speeds[k] > np.where(deeper, best_up * (1.0 + REEF_MIN_GAIN), best_up)
            best_up = np.where(win, speeds[k], best_up)
            best_reef = np.where(win, reef, best_reef)
    pick = pick_fastest(speeds, np.array([r for _, r in cands]))
    best = np.take_along_axis(speeds, pick[None], axis=0)[0]
    which = np.array([s for s, _ in cands])[pick]
    return np.where(np.isfinite(best), best, np.nan), which


@dataclass
class Score:
    speed_err: np.ndarray  # all relative errors (signed) on the speed grid
    beat_vmg_err: np.ndarray
    beat_angle_diff: np.ndarray
    run_vmg_err: np.ndarray
    run_angle_diff: np.ndarray

    def summary(self) -> dict[str, float]:
        a = np.abs
        return {"speed_med": float(np.nanmedian(a(self.speed_err))), "speed_p90": float(np.nanpercentile(
            a(self.speed_err), 90)), "beat_vmg_med": float(np.nanmedian(a(self.beat_vmg_err))),
            "beat_angle_med": float(np.nanmedian(a(self.beat_angle_diff))),
            "run_vmg_med": float(np.nanmedian(a(self.run_vmg_err))),
            "run_angle_med": float(np.nanmedian(a(self.run_angle_diff)))}


def score(ref: RefBoat, co: GenericCoefficients, tws_sel: np.ndarray | None = None, coarse: bool = False
          ) -> tuple[Score, dict[str, np.ndarray]]:
    """Errors of one boat; ``tws_sel`` a subset of its TWS rows, ``coarse`` the fit's coarser angle grid."""
    boat = derive(ref, co)
    rows = np.arange(ref.tws_kn.size) if tws_sel is None else tws_sel
    tws = ref.tws_kn[rows]
    beat_twa, run_twa = (BEAT_TWA[::2], RUN_TWA[::2]) if coarse else (BEAT_TWA, RUN_TWA)
    twa = np.concatenate([beat_twa, np.array(SPEED_TWA), run_twa])
    sp, which = polar_kn(boat, co, tws, twa)
    nb, ns = beat_twa.size, len(SPEED_TWA)
    speed = sp[:, nb:nb + ns]
    serr = speed / ref.speed_kn[rows] - 1.0
    vb = sp[:, :nb] * np.cos(np.radians(beat_twa))
    vr = -sp[:, nb + ns:] * np.cos(np.radians(run_twa))
    vb = np.where(np.isfinite(vb), vb, -np.inf)
    vr = np.where(np.isfinite(vr), vr, -np.inf)
    ib, ir = np.argmax(vb, axis=1), np.argmax(vr, axis=1)
    bvmg = vb[np.arange(tws.size), ib]
    rvmg = vr[np.arange(tws.size), ir]
    sc = Score(serr.ravel(), bvmg / ref.beat_vmg[rows] - 1.0, beat_twa[ib] - ref.beat_angle[rows],
               rvmg / ref.run_vmg[rows] - 1.0, run_twa[ir] - ref.run_angle[rows])
    return sc, {"tws": tws, "twa": twa, "speed": sp, "set": which}


def residuals(refs: Sequence[RefBoat], co: GenericCoefficients) -> np.ndarray:
    """Fit residuals, every boat weighted alike: relative speed errors (scaled by 1/sqrt(cells)), beat and run VMG
    errors, beat-angle differences per 10 deg (on TWS 6, 10, 14, 20 kn and the coarse angle grid)."""
    out = []
    for r in refs:
        sel = np.array([i for i, t in enumerate(r.tws_kn) if t in (6.0, 10.0, 14.0, 20.0)])
        s, _ = score(r, co, sel, coarse=True)
        for arr, fill, w in ((s.speed_err, 1.0, 1.0), (s.beat_vmg_err, 1.0, 1.0), (s.run_vmg_err, 1.0, 1.5),
                             (s.beat_angle_diff / 10.0, 2.0, 1.5)):
            a = np.nan_to_num(np.asarray(arr, dtype=float), nan=fill)
            out.append(w * a / math.sqrt(a.size))
    return np.concatenate(out)


def fit(refs: Sequence[RefBoat], start: GenericCoefficients, max_iter: int, label: str) -> GenericCoefficients:
    """Robust (soft-L1) least squares in the logarithms of :data:`FIT_NAMES`, each within [0.3, 3.3] x default."""
    x0 = np.array([math.log(getattr(start, n)) for n in FIT_NAMES])

    def make(x: np.ndarray) -> GenericCoefficients:
        return start.replace(**{n: float(math.exp(v)) for n, v in zip(FIT_NAMES, x, strict=True)})

    bar = tqdm(total=max_iter * (x0.size + 1), desc=f"fit {label}", unit="eval", leave=False, file=sys.stderr)

    def f(x: np.ndarray) -> np.ndarray:
        bar.update(1)
        return residuals(refs, make(x))

    res = least_squares(f, x0, method="trf", loss="soft_l1", f_scale=0.1, diff_step=0.03, max_nfev=max_iter,
                        bounds=(x0 - 1.2, x0 + 1.2), x_scale=0.2)
    bar.close()
    return make(res.x)


def table(title: str, rows: list[tuple[str, dict[str, float]]]) -> None:
    print(f"\n{title}")
    print(f"  {'boat':22s} {'speed med':>9s} {'p90':>6s} {'beatVMG':>8s} {'beat deg':>8s} {'runVMG':>7s} "
          f"{'run deg':>7s}")
    for name, s in rows:
        print(f"  {name:22s} {100 * s['speed_med']:8.1f}% {100 * s['speed_p90']:5.1f}% {100 * s['beat_vmg_med']:7.1f}% "
              f"{s['beat_angle_med']:8.1f} {100 * s['run_vmg_med']:6.1f}% {s['run_angle_med']:7.1f}")


def pooled(scores: list[Score]) -> dict[str, float]:
    return Score(*(np.concatenate([getattr(s, f) for s in scores]) for f in
                   ("speed_err", "beat_vmg_err", "beat_angle_diff", "run_vmg_err", "run_angle_diff"))).summary()


def plot(ref: RefBoat, grid: dict[str, np.ndarray], folder: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(6, 6))
    ax = fig.add_subplot(projection="polar")
    ax.set_theta_zero_location("N")
    ax.set_theta_direction(-1)
    ax.set_thetamax(180)
    for i, tws in enumerate(grid["tws"]):
        c = plt.cm.viridis(i / max(len(grid["tws"]) - 1, 1))
        order = np.argsort(grid["twa"])
        ax.plot(np.radians(grid["twa"][order]), grid["speed"][i][order], color=c, lw=1.2, label=f"{tws:g} kn")
        ax.plot(np.radians(ref.twa_deg), ref.speed_kn[i], "o--", color=c, ms=3, lw=0.8)
    ax.set_title(f"{ref.name}: ours (lines) vs ORC VPP (dots), boat speed kn", fontsize=9)
    ax.legend(fontsize=7, loc="lower left", bbox_to_anchor=(0.0, -0.05))
    folder.mkdir(parents=True, exist_ok=True)
    p = folder / f"{ref.name}.png"
    fig.savefig(p, dpi=90)
    plt.close(fig)
    return p


def check_full(refs: Sequence[RefBoat], co: GenericCoefficients, k: int) -> None:
    from sail_sim.vpp.equilibrium import equilibrium_polar
    from sail_sim.vpp.grid import VppGrid
    from sail_sim.vpp.sail_sets import best_set_polar

    for r in list(refs)[:k]:
        boat = derive(r, co)
        twa = np.unique(np.concatenate([BEAT_TWA[::2], np.array(SPEED_TWA), RUN_TWA[::3]]))
        g = VppGrid.from_specs(tws_kn=",".join(f"{t:g}" for t in r.tws_kn), twa_deg=",".join(f"{a:g}" for a in twa))
        t0 = time.perf_counter()
        full = best_set_polar(boat, g, lambda mp, gg, boat=boat: equilibrium_polar(boat, gg, keep_frac=None, mp=mp),
                              coeffs=co)
        t_full = time.perf_counter() - t0
        t0 = time.perf_counter()
        fast, _ = polar_kn(boat, co, r.tws_kn, twa)
        t_fast = time.perf_counter() - t0
        fu = full.speed_mps / KN
        ok = np.isfinite(fu) & np.isfinite(fast) & (fu > 0.5)
        dev = np.abs(fast[ok] / fu[ok] - 1.0)
        print(f"fast path vs full equilibrium VPP, {r.name}: {ok.sum()} cells, median {100 * np.median(dev):.3f} %, "
              f"max {100 * dev.max():.2f} %; full {t_full:.2f} s, fast {t_fast:.3f} s")


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reference", default=str(REF), help="calibration polars (default: ../shared/reference/...)")
    ap.add_argument("--fit", action="store_true", help="fit the generic coefficients on all boats and save them")
    ap.add_argument("--cv", action="store_true", help="leave-four-out cross-validation (4 folds)")
    ap.add_argument("--max-iter", type=int, default=10, dest="maxfev",
                    help="least-squares function evaluations per fit, Jacobians not counted (default 10)")
    ap.add_argument("--plots", default=None, metavar="DIR", help="write one overlay PNG per boat")
    ap.add_argument("--check", type=int, default=0, metavar="K", help="check the fast path on K boats")
    ap.add_argument("--defaults", action="store_true", help="score with the default coefficients, not the fitted")
    args = ap.parse_args(argv)
    refs = load_reference(Path(args.reference))
    co = GenericCoefficients() if args.defaults else generic_coefficients()
    t0 = time.perf_counter()
    if args.fit:
        co = fit(refs, GenericCoefficients(), args.maxfev, "all 16")
        doc: dict[str, Any] = {
            "about": "Generic coefficients of the ORC-style force model (the same for every boat), fitted on the "
                     "16 ORC polars of orc_calibration.json. Regenerate: " + " ".join(["bench/fidelity.py", "--fit"]
                     + [a for a in (argv or sys.argv[1:]) if a != "--fit"]),
            "command": ".venv/bin/python bench/fidelity.py --fit --max-iter " + str(args.maxfev),
            "fitted": list(FIT_NAMES), "coefficients": co.as_dict(), "fit_wall_s": round(time.perf_counter() - t0, 1),
        }
        CALIBRATION_PATH.parent.mkdir(parents=True, exist_ok=True)
        CALIBRATION_PATH.write_text(json.dumps(doc, indent=1) + "\n", encoding="utf-8")
        print(f"fitted in {time.perf_counter() - t0:.0f} s, wrote {CALIBRATION_PATH}")
    print("coefficients: " + ", ".join(f"{k} {v:.4g}" for k, v in co.as_dict().items()))
    rows, scores = [], []
    for r in tqdm(refs, desc="score", leave=False, file=sys.stderr):
        s, grid = score(r, co)
        rows.append((r.name, s.summary()))
        scores.append(s)
        if args.plots:
            plot(r, grid, Path(args.plots))
    rows.append(("OVERALL (pooled)", pooled(scores)))
    table("Calibration (coefficients fitted on all 16 boats; in-sample)", rows)
    if args.check:
        check_full(refs, co, args.check)
    if args.cv:
        cv_rows, cv_scores = [], []
        t1 = time.perf_counter()
        for k in range(4):
            held = refs[k::4]
            train = [r for r in refs if r not in held]
            ck = fit(train, GenericCoefficients(), args.maxfev, f"fold {k + 1}/4")
            for r in held:
                s, _ = score(r, ck)
                cv_rows.append((f"{r.name} (fold {k + 1})", s.summary()))
                cv_scores.append(s)
        cv_rows.append(("OVERALL held-out (pooled)", pooled(cv_scores)))
        table(f"Leave-four-out cross-validation (each fold fitted on 12, scored on its 4; "
              f"{time.perf_counter() - t1:.0f} s)", cv_rows)
    print(f"\ntotal {time.perf_counter() - t0:.0f} s")
    return 0




if __name__ == "__main__":
    raise SystemExit(main())
