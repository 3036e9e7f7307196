"""Pure-function access to the model without integrating: state derivatives and body forces.

For the VPP (steady-state force/moment balance with scipy) and for tests. Every
function takes batch arrays (or scalars, broadcast to a batch of N) and returns
(N,) or (N, k) arrays. Frames: ENU world, FLU body, SI, radians.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sail_sim import model as m
from sail_sim.params import ModelParams
from sail_sim.waves import WAVE_VECTOR_LEN

_CALM_WAVE = np.zeros(WAVE_VECTOR_LEN)


def _col(x: np.ndarray | float, n: int) -> np.ndarray:
    return np.ascontiguousarray(np.broadcast_to(np.asarray(x, dtype=float), (n,)))


def _vec2(x: np.ndarray | None, n: int) -> np.ndarray:
    if x is None:
        return np.zeros((n, 2))
    return np.ascontiguousarray(np.broadcast_to(np.asarray(x, dtype=float), (n, 2)))


def derivatives(mp: ModelParams, state: np.ndarray, rudder_rad: np.ndarray | float, sheet_rad: np.ndarray | float,
                wind_enu_mps: np.ndarray | None = None, current_enu_mps: np.ndarray | None = None,
                t_s: float = 0.0, wave_vector: np.ndarray | None = None) -> np.ndarray:
    """d(state)/dt (N, 8) for ``state`` (N, 8) (layout :data:`sail_sim.model.STATE_NAMES`).

    ``rudder_rad`` is the actual rudder angle (positive turns to port), ``sheet_rad``
    the sheet limit in [0, sheet_max]; wind and current are ENU velocities (N, 2) or (2,).
    """
    s = np.ascontiguousarray(np.atleast_2d(np.asarray(state, dtype=float)))
    n = s.shape[0]
    out = np.empty_like(s)
    wv = _CALM_WAVE if wave_vector is None else np.asarray(wave_vector, dtype=float)
    m.batch_derivatives(s, _col(rudder_rad, n), _col(sheet_rad, n), _vec2(wind_enu_mps, n),
                        _vec2(current_enu_mps, n), wv, float(t_s), mp.P, out)
    return out


@dataclass(frozen=True)
class BodyForces:
    """Forces (N) and moments (N m) in body FLU about the CM, per boat, and their breakdown.

    ``X`` surge, ``Y`` sway, ``N`` yaw, ``K`` roll (includes the righting moment).
    ``parts`` maps every name of :data:`sail_sim.model.FORCE_NAMES` (``sail_X``,
    ``keel_Y``, ``hull_K``, ``awa_rad``, ``sail_rad`` ...) to its (N,) array.
    """

    X: np.ndarray
    Y: np.ndarray
    N: np.ndarray
    K: np.ndarray
    parts: dict[str, np.ndarray]


def body_forces(mp: ModelParams, u_water_mps: np.ndarray | float, v_water_mps: np.ndarray | float,
                r_radps: np.ndarray | float, heel_rad: np.ndarray | float, p_radps: np.ndarray | float,
                rudder_rad: np.ndarray | float, sheet_rad: np.ndarray | float, true_wind_body_mps: np.ndarray,
                current_body_mps: np.ndarray | None = None) -> BodyForces:
    """Forces and moments for a given relative velocity, heel, rudder, sheet and true wind; no integration.

    ``true_wind_body_mps`` (N, 2) or (2,) is the true wind velocity (where the air
    goes) in body FLU axes; ``current_body_mps`` the current in body axes (the
    sail sees the velocity over ground ``(u, v) + current``). Calm sea.
    Use :func:`true_wind_body` to build the wind from a true wind angle.
    """
    arrays = [np.asarray(a, dtype=float) for a in (u_water_mps, v_water_mps, r_radps, heel_rad, p_radps,
                                                    rudder_rad, sheet_rad)]
    n = int(max([a.size for a in arrays] + [np.atleast_2d(true_wind_body_mps).shape[0]]))
    state = np.zeros((n, m.NX))
    for idx, a in zip((m.IU, m.IV, m.IR, m.IPHI, m.IP), arrays[:5], strict=True):
        state[:, idx] = _col(a, n)
    out = np.empty((n, m.NF))
    # yaw 0: body axes coincide with ENU, so body vectors pass through unchanged
    m.batch_forces(state, _col(arrays[5], n), _col(arrays[6], n), _vec2(true_wind_body_mps, n),
                   _vec2(current_body_mps, n), _CALM_WAVE, 0.0, mp.P, out)
    parts = {name: out[:, i].copy() for i, name in enumerate(m.FORCE_NAMES)}
    return BodyForces(parts["X"], parts["Y"], parts["N"], parts["K"], parts)


def true_wind_body(tws_mps: np.ndarray | float, twa_rad: np.ndarray | float) -> np.ndarray:
    """True wind velocity in body FLU (N, 2) from its speed and angle.

    ``twa_rad`` is where the wind comes FROM, counter-clockwise from the bow
    (positive = from port, 0 = head to wind), like ``awa_rad``.
    """
    tws = np.atleast_1d(np.asarray(tws_mps, dtype=float))
    twa = np.atleast_1d(np.asarray(twa_rad, dtype=float))
    tws, twa = np.broadcast_arrays(tws, twa)
    return np.stack([-tws * np.cos(twa), -tws * np.sin(twa)], axis=1)
