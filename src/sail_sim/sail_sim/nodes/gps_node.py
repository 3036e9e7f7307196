"""gps_node: the gps emulator node (see :mod:`sail_sim.nodes.sensor_node`)."""

import sys

from sail_sim.nodes.sensor_node import run_kind


def main(args: list[str] | None = None) -> None:
    sys.exit(run_kind("gps", args))


if __name__ == "__main__":
    main()
