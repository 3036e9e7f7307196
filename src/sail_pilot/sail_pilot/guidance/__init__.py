"""Guidance strategies, chosen by name: ``get_strategy(name, params, polar)``.

Importing this package registers the built-in strategies (``alves``,
``sealeon``, ``layline``); see :mod:`sail_pilot.guidance.base` for the protocol.
"""

from sail_pilot.guidance import alves, layline, sealeon  # noqa: F401  (registration)
from sail_pilot.guidance.base import (
    MODES,
    Decision,
    GuidanceStrategy,
    Situation,
    StrategyBase,
    available_strategies,
    get_strategy,
    maneuver_between,
    register_strategy,
    side_of,
    strategy_entry,
    validate_params,
)

__all__ = [
    "MODES",
    "Decision",
    "GuidanceStrategy",
    "Situation",
    "StrategyBase",
    "available_strategies",
    "get_strategy",
    "maneuver_between",
    "register_strategy",
    "side_of",
    "strategy_entry",
    "validate_params",
]
