"""ament_python package sail_sim: sailbot physics and environment core, VPP, simulator and sensor-emulator nodes"""

from setuptools import find_packages, setup

PACKAGE = "sail_sim"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test", "test.*"]),
    # the ahead-of-time kernels, when `make setup` built them in the source tree (a colcon install uses them)
    package_data={PACKAGE: ["data/*.json", "aot/_kernels*.so", "aot/manifest.json"]},
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml"]),
    ],
    python_requires=">=3.11",
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="sailbot developers",
    maintainer_email="sailbot@example.org",
    description="sailbot physics and environment core, VPP, simulator and sensor-emulator nodes",
    license="Apache-2.0",
    tests_require=["pytest"],
    entry_points={
        "console_scripts": [
            "sim_node = sail_sim.nodes.sim_node:main",
            "gps_node = sail_sim.nodes.gps_node:main",
            "wind_vane_node = sail_sim.nodes.wind_vane_node:main",
            "imu_node = sail_sim.nodes.imu_node:main",
            "water_speed_node = sail_sim.nodes.water_speed_node:main",
        ],
    },
)
