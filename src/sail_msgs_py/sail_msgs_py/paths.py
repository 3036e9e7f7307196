"""Where sailbot finds its configuration files (boats, missions, nodes, polars, experiments).

The workspace's ``config/`` folder is found, in this order:

1. the ``SAILBOT_CONFIG`` environment variable;
2. ``config/`` in the current directory or any of its parents (a checkout);
3. ``config/`` next to this package's source tree (an editable install from a checkout);
4. ``share/sail_bringup/config`` under ``AMENT_PREFIX_PATH`` prefixes (a colcon install).

:func:`resolve_config` turns a preset name (``first_class_8``) or a path into a file path.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

from sail_msgs_py.errors import SailMsgsError

CONFIG_ENV = "SAILBOT_CONFIG"
KINDS = ("boats", "missions", "nodes", "polars", "experiments")


class ConfigNotFoundError(SailMsgsError, FileNotFoundError):
    """A configuration file or folder could not be found."""


class ConfigFileError(SailMsgsError, ValueError):
    """A configuration file exists but cannot be read or is not valid YAML."""


def _candidates() -> list[Path]:
    out: list[Path] = []
    env = os.environ.get(CONFIG_ENV)
    if env:
        out.append(Path(env))
    cwd = Path.cwd().resolve()
    out += [d / "config" for d in (cwd, *cwd.parents)]
    out.append(Path(__file__).resolve().parents[3] / "config")
    for prefix in filter(None, os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep)):
        out.append(Path(prefix) / "share" / "sail_bringup" / "config")
    return out


def config_dir() -> Path:
    """The workspace ``config/`` folder (see the module docstring for the search order)."""
    for c in _candidates():
        if (c / "boats").is_dir():
            return c
    raise ConfigNotFoundError(
        "cannot find sailbot's config/ folder (with a boats/ subfolder); looked in: "
        + ", ".join(str(c) for c in _candidates()) + f". Set {CONFIG_ENV}=/path/to/config"
    )


def resolve_config(kind: str, name_or_path: str | os.PathLike[str]) -> Path:
    """A config file from a path, or from a preset name in ``config/<kind>/<name>.yaml``.

    ``kind`` is one of :data:`KINDS`. A name without a suffix gets ``.yaml``.
    Raises :class:`ConfigNotFoundError` naming what was tried.
    """
    if kind not in KINDS:
        raise ConfigNotFoundError(f"config kind {kind!r} is unknown; allowed: {', '.join(KINDS)}")
    p = Path(name_or_path).expanduser()
    tried = [p]
    if p.is_file():
        return p
    if len(p.parts) == 1:
        try:
            base = config_dir() / kind
        except ConfigNotFoundError:
            base = None
        if base is not None:
            cand = base / (p.name if p.suffix else p.name + ".yaml")
            tried.append(cand)
            if cand.is_file():
                return cand
            known = sorted(x.stem for x in base.glob("*.yaml"))
            raise ConfigNotFoundError(
                f"{kind[:-1]} {str(name_or_path)!r} not found (tried {', '.join(map(str, tried))}); "
                f"known {kind}: {', '.join(known) or 'none'}"
            )
    raise ConfigNotFoundError(f"{kind[:-1]} file {str(name_or_path)!r} does not exist")


def read_config_yaml(kind: str, name_or_path: str | os.PathLike[str]) -> tuple[object, Path]:
    """Resolve a config file (see :func:`resolve_config`) and parse its YAML: ``(data, path)``.

    Raises :class:`ConfigNotFoundError` or :class:`ConfigFileError` (both :class:`SailMsgsError`), each
    naming the file; callers re-raise them as their own package's error. The YAML is parsed by libyaml
    when PyYAML has it (``CSafeLoader``: the same safe constructor, five times faster on a boat file),
    else by PyYAML's own parser.
    """
    import yaml

    path = resolve_config(kind, name_or_path)
    loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
    try:
        return yaml.load(path.read_text(encoding="utf-8"), Loader=loader), path
    except yaml.YAMLError as exc:
        raise ConfigFileError(f"{path}: not valid YAML: {exc}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigFileError(f"{path}: cannot read: {exc}") from None


def ament_prefix_path() -> str:
    """``AMENT_PREFIX_PATH``, or this interpreter's prefix when unset (a plain venv from PyPI wheels)."""
    return os.environ.get("AMENT_PREFIX_PATH") or sys.prefix
