"""The ``colcon build`` / ``ros2 run`` contract (DESIGN section 2).

Builds the workspace with colcon into a temporary folder and checks that every
package is in the ament index and that every console script declared in a
package's ``setup.py`` lands in ``install/<pkg>/lib/<pkg>/``, where ``ros2 run``
looks for executables; that config/ is installed to ``share/sail_bringup/config``; and
that, from a folder outside the checkout, the installed ``sim_node`` (with the installed
parameter file) and ``sailbot run default --engine inprocess`` find their files and run.
"""

from __future__ import annotations

import ast
import json
import os
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
PACKAGES = ("sail_msgs_py", "sail_sim", "sail_pilot", "sail_drivers", "sail_bringup")
COLCON = Path(sys.executable).with_name("colcon")


def console_scripts(pkg: str) -> list[str]:
    """Executable names declared in ``src/<pkg>/setup.py`` (read with ast, not executed)."""
    tree = ast.parse((REPO / "src" / pkg / "setup.py").read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.keyword) and node.arg == "entry_points":
            eps = ast.literal_eval(node.value)
            return [spec.split("=")[0].strip() for spec in eps.get("console_scripts", [])]
    return []


@pytest.fixture(scope="module")
def colcon_install(tmp_path_factory: pytest.TempPathFactory) -> Path:
    base = tmp_path_factory.mktemp("colcon")
    res = subprocess.run(
        [str(COLCON), "--log-base", str(base / "log"), "build", "--base-paths", str(REPO / "src"),
         "--build-base", str(base / "build"), "--install-base", str(base / "install")],
        cwd=base, capture_output=True, text=True, timeout=600,
    )
    assert res.returncode == 0, f"colcon build failed:\n{res.stdout[-3000:]}\n{res.stderr[-3000:]}"
    return base / "install"


@pytest.mark.parametrize("pkg", PACKAGES)
def test_package_is_in_the_ament_index(colcon_install: Path, pkg: str) -> None:
    marker = colcon_install / pkg / "share" / "ament_index" / "resource_index" / "packages" / pkg
    assert marker.is_file(), f"{marker} missing"
    assert (colcon_install / pkg / "share" / pkg / "package.xml").is_file()


@pytest.mark.parametrize("pkg", PACKAGES)
def test_console_scripts_are_where_ros2_run_looks(colcon_install: Path, pkg: str) -> None:
    for exe in console_scripts(pkg):
        path = colcon_install / pkg / "lib" / pkg / exe
        assert path.is_file(), f"{exe} of {pkg} is not at {path}"
        assert path.stat().st_mode & 0o111, f"{path} is not executable"


@pytest.mark.parametrize("pkg", PACKAGES)
def test_package_xml_is_format_3_ament_python(pkg: str) -> None:
    root = ET.parse(REPO / "src" / pkg / "package.xml").getroot()
    assert root.get("format") == "3"
    assert root.findtext("name") == pkg
    assert root.find("export/build_type").text == "ament_python"  # type: ignore[union-attr]
    deps = {e.text for e in root if e.tag.endswith("depend")}
    if pkg != "sail_msgs_py":
        assert "sail_msgs_py" in deps, f"{pkg} must depend on sail_msgs_py"
    assert (REPO / "src" / pkg / "resource" / pkg).is_file()


def test_sailbot_cli_is_declared() -> None:
    assert "sailbot" in console_scripts("sail_bringup")


def test_config_is_installed_to_share(colcon_install: Path) -> None:
    """Every file under config/ lands in share/sail_bringup/config/ with its subfolder."""
    share = colcon_install / "sail_bringup" / "share" / "sail_bringup" / "config"
    files = sorted(p.relative_to(REPO / "config") for p in (REPO / "config").rglob("*") if p.is_file())
    assert {"boats", "missions", "nodes", "polars", "experiments"} <= {f.parts[0] for f in files}
    for f in files:
        assert (share / f).read_bytes() == (REPO / "config" / f).read_bytes(), f"{f} is not installed to {share}"


def sourced_env(install: Path) -> dict[str, str]:
    """The environment after ``. install/setup.sh``, on top of the venv as the underlay (as /opt/ros/jazzy is).

    Nothing points at the checkout: no SAILBOT_CONFIG, no PYTHONPATH of ours.
    """
    base = {k: v for k, v in os.environ.items() if k not in ("SAILBOT_CONFIG", "PYTHONPATH", "AMENT_PREFIX_PATH")}
    base["AMENT_PREFIX_PATH"] = sys.prefix
    res = subprocess.run(["sh", "-c", f". {install / 'setup.sh'} && env -0"], env=base, capture_output=True,
                         timeout=60, check=True)
    env = dict(item.split("=", 1) for item in res.stdout.decode().split("\0") if "=" in item)
    assert env["AMENT_PREFIX_PATH"].split(os.pathsep)[-1] == sys.prefix
    return env


@pytest.mark.slow
@pytest.mark.ros
def test_the_install_runs_from_anywhere(colcon_install: Path, tmp_path: Path) -> None:
    """From a folder outside the checkout, the installed sim_node and sailbot find their files and run."""
    env = sourced_env(colcon_install)
    share = colcon_install / "sail_bringup" / "share" / "sail_bringup" / "config"
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    assert REPO not in elsewhere.resolve().parents
    where = subprocess.run([sys.executable, "-c", "import sail_sim, sail_msgs_py.paths as p; "
                            "from sail_sim.aot import loader; "
                            "print(sail_sim.__file__); print(p.config_dir()); print(loader.in_use())"],
                           cwd=elsewhere, env=env, capture_output=True, text=True, timeout=60)
    assert where.returncode == 0, where.stderr
    code_file, config, aot = where.stdout.split()
    assert aot == "True", "the install lacks the ahead-of-time kernels `make setup` built (package_data)"
    assert Path(code_file).is_relative_to(colcon_install), f"imports the checkout, not the install: {code_file}"
    assert Path(config) == share

    from sail_msgs_py import topics
    from sail_msgs_py.procs import ProcessGroup, ros_env
    from sail_msgs_py.rosutil import READY_PATTERN, Probe, ros_session

    with ProcessGroup(log_dir=tmp_path / "logs") as group:
        sim = group.start_exe("sim_node", [str(colcon_install / "sail_sim" / "lib" / "sail_sim" / "sim_node"),
                                           "--ros-args", "--params-file", str(share / "nodes" / "sim_node.yaml")],
                              env=ros_env(base=env), cwd=elsewhere)
        sim.wait_for_log(READY_PATTERN, 120)
        with ros_session([]):
            probe = Probe("install_probe")
            odoms = probe.collect(topics.SIM_ODOM)
            assert probe.spin_until(lambda: len(odoms) >= 3, timeout_s=60), sim.tail()
            probe.close()
        assert "first_class_8" in sim.log_text()  # the boat named by the installed parameter file
        assert group.stop_all()["sim_node"] == 0, sim.tail()

    sailbot = colcon_install / "sail_bringup" / "lib" / "sail_bringup" / "sailbot"
    run = subprocess.run([str(sailbot), "run", "default", "--engine", "inprocess", "--out", str(tmp_path / "run")],
                         cwd=elsewhere, env=env, capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr[-3000:]
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["mission_file"] == "default.yaml" and summary["boat"] == "first_class_8"
    assert summary["sim_time_s"] > 0
