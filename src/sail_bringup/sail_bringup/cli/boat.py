"""``sailbot boat derive DIMS.yaml --out BOAT.yaml``: a complete boat file from principal dimensions.

DIMS is a flat YAML mapping in SI units with the ORC certificate's names
(DESIGN section 6): ``name``, ``loa``, ``beam``, ``draft`` (m), ``displacement``,
``crew`` (kg, the crew weight on the rail), ``main``, ``genoa``, ``spinnaker``
(symmetric), ``spinnaker_asym``, ``wetted_surface`` (m^2; 0 or absent = estimated;
a spinnaker area of 0 = none). Optional refinements, each replacing one rule:
``lwl``, ``bwl`` (m, waterline length and beam), ``canoe_draft`` (m), ``cp``
(prismatic coefficient), ``lcb`` (fraction of LWL from the bow), ``keel_area``,
``rudder_area`` (m^2), ``rig_span`` (m, effective rig span), ``gm`` (m),
``hoist_time`` (s, spinnaker hoist/drop), ``reef_min`` (deepest reef, fraction of full hoist; 1 = never
reefs), ``reef_time`` (s, to take in the deepest reef), ``description``.

Every derived value is written as ``{value, unit, source}`` with the rule named.
Bad input (missing, negative or unknown field, a hull outside the DSYHS regression
range or an unusual sail area/displacement) exits with code 2 and a message
``file: field: value: what is allowed``. The written file is loaded back before
the command reports success.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

NAME = "boat"
HELP = "boat files: derive a complete one from principal dimensions (boat derive DIMS.yaml --out BOAT.yaml)"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    sub = parser.add_subparsers(dest="boat_command", metavar="ACTION", required=True)
    p = sub.add_parser("derive", help="a complete boat file from DIMS (principal dimensions, SI)",
                       description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("dims", type=Path, help="DIMS YAML: name, loa, beam, draft, displacement, crew, main, genoa, "
                                           "spinnaker, spinnaker_asym, wetted_surface (+ optional refinements)")
    p.add_argument("--out", type=Path, required=True, metavar="BOAT.yaml", help="boat file to write")
    p.add_argument("--force", action="store_true", help="overwrite --out if it exists")


def boat_yaml(doc: dict[str, Any]) -> str:
    """The boat file as YAML with one ``key: {value, unit, source}`` line per value (like the presets)."""
    import json

    lines = []
    for key, val in doc.items():
        if not isinstance(val, dict):
            lines.append(f"{key}: {json.dumps(val, ensure_ascii=False)}")
            continue
        lines.append(f"{key}:")
        width = max(len(k) for k in val) + 1
        for k, v in val.items():
            if isinstance(v, dict):
                body = (f"{{value: {v['value']!r}, unit: {json.dumps(v['unit'])}, "
                        f"source: {json.dumps(v['source'], ensure_ascii=False)}}}")
            else:
                body = json.dumps(v)
            lines.append(f"  {(k + ':').ljust(width)} {body}")
    return "\n".join(lines) + "\n"


def run(args: argparse.Namespace) -> int:
    import yaml

    from sail_bringup.errors import UsageError
    from sail_sim.boat import load_boat
    from sail_sim.derive import derive_boat_dict, load_dims

    out: Path = args.out
    if out.exists() and not args.force:
        raise UsageError(f"--out {out}: exists; pass --force to overwrite")
    dims = load_dims(args.dims)
    doc = derive_boat_dict(dims)
    header = (f"# {dims.name}: derived by `sailbot boat derive {args.dims}`.\n"
              "# Every value: {value, unit, source}; the source names the rule (sail_sim.derive.rules).\n")
    text = header + boat_yaml(doc)
    yaml.safe_load(text)  # the writer's own check: valid YAML
    tmp = out.with_name(out.name + ".tmp")
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp.write_text(text, encoding="utf-8")
    try:
        boat = load_boat(tmp)
    except Exception:
        tmp.unlink(missing_ok=True)
        raise
    tmp.replace(out)
    sp = boat.sail_plan
    print(f"wrote {out}: {boat.name}, LWL {boat.hull.lwl_m:.2f} m, {boat.hull.mass_kg:.0f} kg + crew "
          f"{boat.crew.mass_kg if boat.crew else 0:.0f} kg, sails {boat.sail.area_m2:.1f} m2 upwind"
          + (f", spinnaker {max(sp.spinnaker_m2, sp.spinnaker_asym_m2):.1f} m2" if sp and sp.has_spinnaker else ""))
    return 0
