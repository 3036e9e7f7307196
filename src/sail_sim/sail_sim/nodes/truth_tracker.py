"""Rebuild a :class:`~sail_sim.sensors.truth.TruthSample` from the simulator's ground-truth topics.

The sensor-emulator nodes see the boat only through ``/sim/odom`` (pose in
``map``, twist over ground in level ``base_link`` axes), ``/sim/true_wind`` and
``/sim/current`` (ENU vectors). Acceleration is not in the odometry, so it is
the finite difference of successive ground velocities (in ENU, then rotated
into body axes). Pure Python: the node feeds it plain numbers.
"""

from __future__ import annotations

from sail_msgs_py.frames import body_to_world_enu, world_enu_to_body
from sail_sim.sensors.truth import TruthSample


class TruthTracker:
    """Keeps the latest wind and current, and differentiates velocity for acceleration."""

    def __init__(self) -> None:
        self.true_wind_enu_mps: tuple[float, float] = (0.0, 0.0)
        self.current_enu_mps: tuple[float, float] = (0.0, 0.0)
        self._prev: tuple[float, float, float] | None = None  # t_s, v_east, v_north
        self._accel_enu: tuple[float, float] = (0.0, 0.0)
        self.samples = 0

    def update(
        self, t_s: float, east_m: float, north_m: float, roll_rad: float, pitch_rad: float, yaw_enu_rad: float,
        u_ground_mps: float, v_ground_mps: float, p_radps: float, q_radps: float, r_radps: float,
    ) -> TruthSample:
        """The truth at ``t_s`` from one odometry sample (frames as in the module docstring)."""
        ve, vn = body_to_world_enu(u_ground_mps, v_ground_mps, yaw_enu_rad)
        if self._prev is not None and t_s > self._prev[0]:
            dt = t_s - self._prev[0]
            self._accel_enu = ((ve - self._prev[1]) / dt, (vn - self._prev[2]) / dt)
        self._prev = (t_s, float(ve), float(vn))
        ax, ay = world_enu_to_body(self._accel_enu[0], self._accel_enu[1], yaw_enu_rad)
        cu, cv = world_enu_to_body(self.current_enu_mps[0], self.current_enu_mps[1], yaw_enu_rad)
        self.samples += 1
        return TruthSample(
            t_s=float(t_s), east_m=float(east_m), north_m=float(north_m), yaw_enu_rad=float(yaw_enu_rad),
            u_water_mps=float(u_ground_mps - cu), v_water_mps=float(v_ground_mps - cv),
            u_ground_mps=float(u_ground_mps), v_ground_mps=float(v_ground_mps),
            yaw_rate_radps=float(r_radps), roll_rad=float(roll_rad), pitch_rad=float(pitch_rad),
            roll_rate_radps=float(p_radps), pitch_rate_radps=float(q_radps),
            accel_flu_mps2=(float(ax), float(ay), 0.0),
            true_wind_enu_mps=self.true_wind_enu_mps, current_enu_mps=self.current_enu_mps,
        )
