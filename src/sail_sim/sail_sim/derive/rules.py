"""The rules that turn principal dimensions into a complete boat file (every value ``{value, unit, source}``).

Each derived value's ``source`` names its rule. References: Larsson, L. and
Eliasson, R.E., *Principles of Yacht Design* (4th ed., 2014), "L&E" below;
Keuning, J.A. and Sonnenberg, U.B. (1998), DSYHS regressions ("K&S 1998");
Gerritsma, Keuning and Onnink (1992) for the canoe-body wetted surface; the
ORC VPP Documentation 2013 ("ORC"). Quantities no certificate lists use the
generic, calibrated coefficients of :mod:`sail_sim.coefficients` (the source
says so).

Range checks (a hull outside the regressions is refused, with the value and the
range): the DSYHS parameter ranges of :data:`sail_sim.delft.DSYHS_RANGE`
(length/displacement ``LWL / Vc^(1/3)``, ``LWL / BWL``, ``BWL / Tc``) and the
sail area/displacement ratio ``SA / Vol^(2/3)`` of :data:`SA_DISP_RANGE`
(the span of production keelboats that the calibration covers).
"""

from __future__ import annotations

import math
from typing import Any

from sail_sim.coefficients import GenericCoefficients, generic_coefficients
from sail_sim.delft import DSYHS_RANGE
from sail_sim.derive.dims import Dims, DimsError
from sail_sim.params import CANOE_VOLUME_FRAC, RHO_WATER_KGPM3

SA_DISP_RANGE = (10.0, 40.0)
"""Allowed upwind sail area / displacement ratio ``(main + genoa) / Vol^(2/3)`` (dimensionless, Vol in m^3).
Cruisers sit near 15-18, racers 20-25, sportboats up to 30 (L&E sec. 3)."""
LWL_LOA = 0.90
CM = 0.72
CP = 0.56
CWP = 0.69
LCB = 0.535
LCF = 0.555
BWL_BEAM = 0.84
C_IT = 0.04
P_MAIN = 3.9
FREEBOARD_LOA = 0.09
REEF_MIN = 0.6
"""The deepest reef of a derived boat (fraction of full hoist), unless DIMS gives ``reef_min``."""

V = dict[str, Any]


def _v(value: float, unit: str, source: str, ndigits: int = 4) -> V:
    return {"value": round(float(value), ndigits), "unit": unit, "source": source}


def _given(d: Dims, key: str) -> float | None:
    return d.extra.get(key)


def _pick(d: Dims, key: str, rule_value: float, unit: str, rule: str, nd: int = 4) -> tuple[float, V]:
    g = _given(d, key)
    if g is not None:
        return g, _v(g, unit, f"given: DIMS {key}", nd)
    return rule_value, _v(rule_value, unit, f"derived: {rule}", nd)


def _check(d: Dims, what: str, value: float, lo: float, hi: float, why: str) -> None:
    if not lo <= value <= hi:
        raise DimsError(source=d.source_path, path=what, value=float(f"{value:.3g}"),
                        allowed=f"inside [{lo:g}, {hi:g}], the range of {why}")


def derive_boat_dict(d: Dims, co: GenericCoefficients | None = None) -> dict[str, Any]:
    """The boat file (a mapping ready for YAML) of dimensions ``d``; raises :class:`DimsError` out of range."""
    c = co if co is not None else generic_coefficients()
    cal = "generic coefficient, calibrated (sail_sim/data/calibration.json)"
    lwl, lwl_v = _pick(d, "lwl", LWL_LOA * d.loa, "m", f"LWL = {LWL_LOA} LOA (production keelboats, L&E sec. 3)")
    if lwl > d.loa:
        raise DimsError(source=d.source_path, path="lwl", value=lwl, allowed=f"a number at most loa ({d.loa:g} m)")
    bwl, bwl_v = _pick(d, "bwl", BWL_BEAM * d.beam, "m", f"BWL = {BWL_BEAM} beam (L&E sec. 3)")
    vol = (d.displacement + d.crew) / RHO_WATER_KGPM3
    volc = CANOE_VOLUME_FRAC * vol
    cp, cp_v = _pick(d, "cp", CP, "1", "Cp = 0.56, DSYHS mid-range (K&S 1998)")
    _lcb, lcb_v = _pick(d, "lcb", LCB, "1", "LCB = 0.535 LWL from the bow, DSYHS mid-range (K&S 1998)")
    tc, tc_v = _pick(d, "canoe_draft", volc / (cp * CM * lwl * bwl), "m",
                     f"Tc = Vc / (Cp Cm LWL BWL), Cm = {CM}, Vc = {CANOE_VOLUME_FRAC} (displacement + crew) / rho")
    aw = CWP * lwl * bwl
    sc = (1.97 + 0.171 * bwl / tc) * (0.65 / CM) ** (1.0 / 3.0) * math.sqrt(volc * lwl)
    _check(d, "lwl / Vc^(1/3) (length/displacement)", lwl / volc ** (1.0 / 3.0), *DSYHS_RANGE["lwl_vol"],
           "the DSYHS regression")
    _check(d, "lwl / bwl", lwl / bwl, *DSYHS_RANGE["lwl_bwl"], "the DSYHS regression")
    _check(d, "bwl / canoe draft (beam/draft)", bwl / tc, *DSYHS_RANGE["bwl_tc"], "the DSYHS regression")
    if tc >= d.draft:
        raise DimsError(source=d.source_path, path="draft", value=d.draft,
                        allowed=f"a number above the canoe-body draft {tc:.3g} m")
    sa_up = d.main + d.genoa
    _check(d, "(main + genoa) / Vol^(2/3) (sail area/displacement)", sa_up / vol ** (2.0 / 3.0), *SA_DISP_RANGE,
           "the calibration boats")
    # appendages: the certificate's wetted surface less the canoe body's, both sides of each fin
    span_k = d.draft - tc
    app_rule = 0.05 * sa_up
    app = (d.wetted_surface - sc) / 2.0 if d.wetted_surface > sc else 0.0
    if app < 0.5 * app_rule:
        app, app_src = app_rule, "keel + rudder = 0.05 (main + genoa) (L&E sec. 9)"
    else:
        app_src = "keel + rudder = (wetted surface - Sc) / 2, Sc by Gerritsma et al. 1992 (L&E eq. 5.17)"
    ak, ak_v = _pick(d, "keel_area", 0.68 * app, "m2", f"keel = 0.68 of appendages; {app_src}")
    ar, ar_v = _pick(d, "rudder_area", 0.32 * app, "m2", f"rudder = 0.32 of appendages; {app_src}")
    span_r = 0.85 * span_k
    # the hull's friction acts on the canoe body alone: keel and rudder carry their own profile drag (cd0)
    wet, wet_src = sc, "derived: canoe body Sc (Gerritsma et al. 1992); keel and rudder friction is in their cd0"
    # stability
    bm = C_IT * lwl * bwl**3 / vol
    _gm, gm_v = _pick(d, "gm", max(bm - c.gm_draft_frac * d.draft, 0.05), "m",
                     f"GM = BM - {c.gm_draft_frac:.3f} draft, BM = {C_IT} LWL BWL^3 / Vol (L&E sec. 4); {cal}")
    # rig
    p_m = math.sqrt(P_MAIN * d.main)
    rig, rig_v = _pick(d, "rig_span", 1.1 * p_m, "m",
                       f"rig span = 1.1 P (boom above the deck), P = sqrt({P_MAIN} main) (L&E sec. 8)")
    h_ce = FREEBOARD_LOA * d.loa + 0.4 * p_m
    spin_area = max(d.spinnaker, d.spinnaker_asym)
    _hoist, hoist_v = _pick(d, "hoist_time", 8.0 + 0.15 * spin_area, "s",
                           "8 s + 0.15 s/m2 of spinnaker (crew hoist or drop, est.)", 2)
    _reef, reef_v = _pick(d, "reef_min", REEF_MIN, "1",
                         "two slab reefs in the main and a partly furled headsail leave about 0.6 of the hoist "
                         "(est.; the VPP picks the reef per cell, sail_sim.vpp.sail_sets)", 3)
    _reef_t, reef_t_v = _pick(d, "reef_time", 6.0 + 0.3 * d.main, "s",
                             "6 s + 0.3 s/m2 of main to take in (or shake out) the deepest reef (crew, est.)", 2)
    est = "derived: "
    return {
        "name": d.name,
        "description": d.description or f"{d.name}: derived by sailbot boat derive from {d.source_path}",
        "hull": {
            "lwl": lwl_v,
            "loa": _v(d.loa, "m", "given: DIMS loa"),
            "beam": _v(d.beam, "m", "given: DIMS beam"),
            "canoe_draft": tc_v,
            "mass": _v(d.displacement, "kg", "given: DIMS displacement (the crew is in section crew)", 1),
            "wetted_area": _v(wet, "m2", wet_src),
            "form_factor": _v(0.10, "1", est + "(1 + k) = 1.10 for yacht canoe bodies (L&E sec. 5)"),
            "residuary_cr_max": _v(0.0, "1", "unused: canoe_body gives the DSYHS residuary resistance"),
            "residuary_fn_half": _v(0.5, "1", "unused: canoe_body gives the DSYHS residuary resistance"),
            "residuary_exponent": _v(7.0, "1", "unused: canoe_body gives the DSYHS residuary resistance"),
            "crossflow_cd": _v(0.8, "1", est + "Hoerner 2-D cross-flow drag of a round-bilge section"),
            "gyradius_yaw": _v(0.25 * d.loa, "m", est + "0.25 LOA"),
            "linear_damping_time": _v(100.0, "s", est + "low-speed viscous decay time (M_ii / D_ii)"),
        },
        "canoe_body": {
            "bwl": bwl_v,
            "tc": tc_v,
            "cp": cp_v,
            "lcb": lcb_v,
            "lcf": _v(LCF, "1", est + f"LCF = {LCF} LWL from the bow, DSYHS mid-range (K&S 1998)"),
            "waterplane": _v(aw, "m2", est + f"Aw = {CWP} LWL BWL (L&E sec. 3)"),
            "wetted": _v(sc, "m2", est + "Sc = (1.97 + 0.171 BWL/Tc)(0.65/Cm)^(1/3) sqrt(Vc LWL) (Gerritsma 1992)"),
        },
        "stability": {
            "heel_enabled": True,
            "gm": gm_v,
            "gyradius_roll": _v(0.38 * d.beam, "m", est + "0.38 beam (ballast keel and mast)"),
            "roll_damping_ratio": _v(0.05, "1", est + "fraction of critical at rest"),
        },
        "crew": {
            "mass": _v(d.crew, "kg", "given: DIMS crew (ORC: crew weight on the rail)", 1),
            "rail_arm": _v(c.crew_arm_frac * d.beam, "m", f"derived: {c.crew_arm_frac} beam; {cal}"),
        },
        "keel": {
            "area": ak_v,
            "aspect_ratio": _v(span_k**2 / ak, "1", est + "span^2 / area, span = draft - canoe draft"),
            "end_plate_factor": _v(2.0, "1", est + "hull as a mirror plane doubles the effective AR"),
            "x": _v(0.014 * lwl, "m", est + "keel CE 0.014 LWL forward of the CM"),
            "depth_ce": _v(tc + 0.45 * span_k, "m", est + "canoe draft + 0.45 span"),
            "cd0": _v(0.012, "1", est + "NACA 63-012 section 0.008 x 1.5 (junction, roughness)"),
            "stall": _v(22.0, "deg", est + "low-AR fins stall late (Whicker & Fehlner)"),
        },
        "rudder": {
            "area": ar_v,
            "aspect_ratio": _v(span_r**2 / ar, "1", est + "span^2 / area, span = 0.85 keel span"),
            "end_plate_factor": _v(1.6, "1", est + "hull end plate with a root gap"),
            "x": _v(-0.46 * lwl, "m", est + "rudder stock 0.46 LWL aft of the CM"),
            "depth_ce": _v(0.45 * span_r, "m", est + "0.45 span below the hull"),
            "cd0": _v(0.012, "1", est + "as the keel"),
            "stall": _v(18.0, "deg", est + "spade rudder"),
            "max": _v(35.0, "deg", est + "usual mechanical stop"),
            "rate": _v(20.0, "deg/s", est + "tiller autopilot ram"),
        },
        "sail": {
            "area": _v(sa_up, "m2", "derived: main + genoa"),
            "aspect_ratio": _v(rig**2 / sa_up, "1", est + "rig span^2 / (main + genoa)"),
            "end_plate_factor": _v(1.3, "1", est + "deck and hull partly close the foot gap"),
            "x": _v(-0.04 * lwl, "m", est + "CE 0.04 LWL aft of the CM (neutral helm on a reach)"),
            "height_ce": _v(h_ce, "m", est + f"freeboard {FREEBOARD_LOA} LOA + 0.4 P above the waterline"),
            "cd0": _v(0.05, "1", "unused: the sail plan (ORC tables) replaces the single-wing sail"),
            "stall": _v(20.0, "deg", "unused: the sail plan (ORC tables) replaces the single-wing sail"),
            "sheet_max": _v(85.0, "deg", est + "boom against the shrouds"),
            "sheet_min": _v(15.0, "deg", est + "headsail sheeting angle 10-12 deg on the side deck plus the sag "
                            "of a cloth sail (L&E sec. 8): no drive inside ~25 deg of the true wind (BOATS.md)"),
            "luff": _v(5.0, "deg", est + "cloth luffing band: the set lifts only past about 5 deg of attack"),
        },
        "sail_plan": {
            "main": _v(d.main, "m2", "given: DIMS main"),
            "headsail": _v(d.genoa, "m2", "given: DIMS genoa"),
            "spinnaker": _v(d.spinnaker if d.spinnaker >= d.spinnaker_asym else 0.0, "m2",
                            "given: DIMS spinnaker (the larger of the two spinnakers is flown)"),
            "spinnaker_asym": _v(d.spinnaker_asym if d.spinnaker_asym > d.spinnaker else 0.0, "m2",
                                 "given: DIMS spinnaker_asym (the larger of the two spinnakers is flown)"),
            "rig_span": rig_v,
            "hoist_time": hoist_v,
            "reef_min": reef_v,
            "reef_time": reef_t_v,
        },
    }
