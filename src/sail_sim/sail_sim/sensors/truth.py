"""Ground truth of one boat at one instant, as plain values: the input of every sensor emulator.

Frames and units (DESIGN section 3):

- position ``east_m``, ``north_m``: the ``map`` frame (ENU) around the mission origin, m, over ground;
- ``yaw_enu_rad``: heading of the bow, counter-clockwise from east, rad;
- body velocities are in *level* FLU axes (x forward along the bow's horizontal projection, y left,
  horizontal; the yaw-only frame of a 3/4-DOF model), m/s: ``u/v_water`` through the water,
  ``u/v_ground`` over ground (through the water plus the current);
- ``roll_rad`` (heel, positive = starboard side down, REP-103) and ``pitch_rad`` (positive = bow down);
- rates ``roll_rate_radps``, ``pitch_rate_radps``, ``yaw_rate_radps`` are the Euler-angle rates
  (d roll/dt, d pitch/dt, d yaw/dt: the yaw rate is about the vertical, as a 3/4-DOF model gives it);
  :meth:`TruthSample.body_rates_flu` turns them into the body angular velocity (p, q, r) a gyro sees;
- ``accel_flu_mps2``: acceleration of the centre of mass over ground in level FLU axes, m/s^2,
  *without* gravity (the IMU emulator adds the specific-force term);
- ``true_wind_enu_mps`` and ``current_enu_mps``: velocity vectors (where the air / water goes), ENU, m/s.

:func:`truth_from_odometry` builds a sample from what ``sim_node`` publishes (odometry, acceleration, wind,
current); :func:`truth_from_sim_outputs` from the physics ``Simulator.outputs()`` of boat i, through the
same values (:func:`published_truth`), so both engines' emulators see the same floats.
No rclpy import.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from sail_msgs_py.fastinit import fast_frozen_init
from sail_msgs_py.frames import body_to_world_enu, world_enu_to_body
from sail_msgs_py.msgconv import OdomState, odom_state
from sail_sim.sensors.errors import SensorError


@fast_frozen_init
@dataclass(frozen=True, slots=True)
class TruthSample:
    """The true state of one boat at ``t_s`` (see the module docstring for frames and units)."""

    t_s: float
    east_m: float
    north_m: float
    yaw_enu_rad: float
    u_water_mps: float = 0.0
    v_water_mps: float = 0.0
    u_ground_mps: float = 0.0
    v_ground_mps: float = 0.0
    yaw_rate_radps: float = 0.0
    roll_rad: float = 0.0
    pitch_rad: float = 0.0
    roll_rate_radps: float = 0.0
    pitch_rate_radps: float = 0.0
    accel_flu_mps2: tuple[float, float, float] = (0.0, 0.0, 0.0)
    true_wind_enu_mps: tuple[float, float] = (0.0, 0.0)
    current_enu_mps: tuple[float, float] = (0.0, 0.0)

    @property
    def vel_ground_enu_mps(self) -> tuple[float, float]:
        """Velocity over ground (east, north), m/s."""
        return body_to_world_enu(self.u_ground_mps, self.v_ground_mps, self.yaw_enu_rad)

    def body_rates_flu(self) -> tuple[float, float, float]:
        """Angular velocity in the (heeled) body frame FLU, rad/s, from the Euler-angle rates.

        For roll phi, pitch theta (ZYX Euler angles): p = phi' - psi' sin(theta),
        q = theta' cos(phi) + psi' sin(phi) cos(theta), r = -theta' sin(phi) + psi' cos(phi) cos(theta).
        """
        sphi, cphi = math.sin(self.roll_rad), math.cos(self.roll_rad)
        sth, cth = math.sin(self.pitch_rad), math.cos(self.pitch_rad)
        d_phi, d_th, d_psi = self.roll_rate_radps, self.pitch_rate_radps, self.yaw_rate_radps
        return (d_phi - d_psi * sth, d_th * cphi + d_psi * sphi * cth, -d_th * sphi + d_psi * cphi * cth)

    @property
    def sog_mps(self) -> float:
        """Speed over ground, m/s."""
        return math.hypot(self.u_ground_mps, self.v_ground_mps)

    @classmethod
    def from_world(
        cls,
        t_s: float,
        east_m: float,
        north_m: float,
        yaw_enu_rad: float,
        vel_water_enu_mps: tuple[float, float],
        current_enu_mps: tuple[float, float] = (0.0, 0.0),
        true_wind_enu_mps: tuple[float, float] = (0.0, 0.0),
        **rest: Any,
    ) -> TruthSample:
        """Build a sample from world-frame (ENU) velocities: through the water and the current, m/s.

        ``rest`` takes the remaining fields (rates, attitude, acceleration) by name.
        """
        u_w, v_w = world_enu_to_body(vel_water_enu_mps[0], vel_water_enu_mps[1], yaw_enu_rad)
        ge = vel_water_enu_mps[0] + current_enu_mps[0]
        gn = vel_water_enu_mps[1] + current_enu_mps[1]
        u_g, v_g = world_enu_to_body(ge, gn, yaw_enu_rad)
        return cls(
            t_s=float(t_s), east_m=float(east_m), north_m=float(north_m), yaw_enu_rad=float(yaw_enu_rad),
            u_water_mps=float(u_w), v_water_mps=float(v_w), u_ground_mps=float(u_g), v_ground_mps=float(v_g),
            true_wind_enu_mps=(float(true_wind_enu_mps[0]), float(true_wind_enu_mps[1])),
            current_enu_mps=(float(current_enu_mps[0]), float(current_enu_mps[1])),
            **rest,
        )


def truth_from_odometry(odom: OdomState, accel_flu_mps2: tuple[float, float],
                        true_wind_enu_mps: tuple[float, float], current_enu_mps: tuple[float, float]) -> TruthSample:
    """The truth the sensor emulators get, from what the simulator publishes: ``/sim/odom``
    (:class:`~sail_msgs_py.msgconv.OdomState`), ``/sim/accel`` (level FLU, m/s^2), ``/sim/true_wind`` and
    ``/sim/current`` (ENU, m/s). The one builder of both engines: the sensor nodes call it on the
    messages, the in-process engine on the same values (:func:`published_truth_of` of its output row, then
    :meth:`PublishedTruth.sample`: what :func:`truth_from_sim_outputs` does)."""
    roll, pitch, yaw = odom.rpy_rad
    cu, cv = world_enu_to_body(current_enu_mps[0], current_enu_mps[1], yaw)
    return TruthSample(
        t_s=odom.t_s, east_m=odom.east_m, north_m=odom.north_m, yaw_enu_rad=yaw,
        u_water_mps=float(odom.u_ground_mps - cu), v_water_mps=float(odom.v_ground_mps - cv),
        u_ground_mps=odom.u_ground_mps, v_ground_mps=odom.v_ground_mps,
        yaw_rate_radps=odom.angular_radps[2], roll_rad=roll, pitch_rad=pitch,
        roll_rate_radps=odom.angular_radps[0], pitch_rate_radps=odom.angular_radps[1],
        accel_flu_mps2=(float(accel_flu_mps2[0]), float(accel_flu_mps2[1]), 0.0),
        true_wind_enu_mps=(float(true_wind_enu_mps[0]), float(true_wind_enu_mps[1])),
        current_enu_mps=(float(current_enu_mps[0]), float(current_enu_mps[1])),
    )


@fast_frozen_init
@dataclass(frozen=True, slots=True)
class PublishedTruth:
    """What ``sim_node`` publishes of boat i at one instant (and what the in-process engine hands on)."""

    odom: OdomState
    accel_flu_mps2: tuple[float, float]
    true_wind_enu_mps: tuple[float, float]
    current_enu_mps: tuple[float, float]

    def sample(self) -> TruthSample:
        return truth_from_odometry(self.odom, self.accel_flu_mps2, self.true_wind_enu_mps, self.current_enu_mps)


def published_truth(out: Any, i: int = 0, t_s: float | None = None) -> PublishedTruth:
    """Boat ``i`` of a :class:`sail_sim.simulator.SimOutputs` as ``sim_node`` publishes it.

    ``t_s`` replaces the outputs' clock (a host that counts steps exactly, k * dt, avoids the drift
    of a summed float clock over a long run). The 4-DOF model has no pitch; its heel is the REP-103
    roll, its ``accel_body_mps2`` the kinematic acceleration over ground in level body axes (no gravity).
    """
    try:
        acc, wind, cur = out.accel_body_mps2[i], out.true_wind_enu_mps[i], out.current_enu_mps[i]
        return published_truth_of(float(out.t_s if t_s is None else t_s), out.east_m[i], out.north_m[i],
                                  out.heel_rad[i], out.yaw_enu_rad[i], out.u_ground_mps[i], out.v_ground_mps[i],
                                  out.p_radps[i], out.r_radps[i], acc, wind, cur)
    except AttributeError as exc:
        raise SensorError(f"published_truth: {type(out).__name__} is not a SimOutputs ({exc})") from None
    except IndexError:
        raise SensorError(f"published_truth: the simulator outputs have no boat {i}") from None


def published_truth_of(t_s: float, east_m: float, north_m: float, heel_rad: float, yaw_enu_rad: float,
                       u_ground_mps: float, v_ground_mps: float, p_radps: float, r_radps: float,
                       accel_body_mps2: Sequence[float], true_wind_enu_mps: Sequence[float],
                       current_enu_mps: Sequence[float]) -> PublishedTruth:
    """:func:`published_truth` of one boat's values (the fields of ``SimOutputs`` of that name, 2-vectors
    as sequences): what a host that reads the simulator's output row itself calls (the in-process engine)."""
    odom = odom_state(t_s, east_m, north_m, heel_rad, yaw_enu_rad, u_ground_mps, v_ground_mps, p_radps, r_radps)
    return PublishedTruth(odom, (float(accel_body_mps2[0]), float(accel_body_mps2[1])),
                          (float(true_wind_enu_mps[0]), float(true_wind_enu_mps[1])),
                          (float(current_enu_mps[0]), float(current_enu_mps[1])))


def truth_from_sim_outputs(out: Any, i: int = 0, t_s: float | None = None) -> TruthSample:
    """Boat ``i`` of the physics' ``Simulator.outputs()`` as the sensor emulators get it in either engine:
    through :func:`published_truth` and :func:`truth_from_odometry` (the stamp quantized to ns, the
    attitude through the odometry's quaternion, the water velocity from the ground velocity and the current)."""
    return published_truth(out, i, t_s).sample()
