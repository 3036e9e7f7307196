"""The ``colcon build`` / ``ros2 run`` contract (DESIGN section 2).

Builds the workspace with colcon into a temporary folder and checks that every
package is in the ament index and that every console script declared in a
package's ``setup.py`` lands in ``install/<pkg>/lib/<pkg>/``, where ``ros2 run``
looks for executables.
"""

from __future__ import annotations

import ast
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
