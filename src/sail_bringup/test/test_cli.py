"""The ``sailbot`` command: help, version, subcommand registry and doctor."""

from __future__ import annotations

import importlib
import os
import subprocess
import sys
from pathlib import Path

import pytest

from sail_bringup import __version__
from sail_bringup.cli.main import SUBCOMMANDS, command_name, main

SAILBOT = Path(sys.executable).with_name("sailbot")


def run_cli(*args: str, env: dict[str, str] | None = None, timeout: float = 60) -> subprocess.CompletedProcess[str]:
    return subprocess.run([str(SAILBOT), *args], capture_output=True, text=True, timeout=timeout,
                          env=env if env is not None else os.environ.copy())


def test_help_lists_every_subcommand() -> None:
    res = run_cli("--help")
    assert res.returncode == 0
    for path in SUBCOMMANDS:
        assert importlib.import_module(path).NAME in res.stdout


def test_version() -> None:
    res = run_cli("--version")
    assert res.returncode == 0 and res.stdout.strip() == f"sailbot {__version__}"


@pytest.mark.parametrize("path", SUBCOMMANDS)
def test_every_subcommand_has_help(path: str) -> None:
    mod = importlib.import_module(path)
    res = run_cli(mod.NAME, "--help")
    assert res.returncode == 0, res.stderr
    assert "usage: sailbot " + mod.NAME in res.stdout


@pytest.mark.parametrize("path", SUBCOMMANDS)
def test_a_modules_name_is_the_command_that_finds_it(path: str) -> None:
    assert command_name(path) == importlib.import_module(path).NAME


def test_a_command_imports_its_own_module_only() -> None:
    code = ("import sys; import sail_bringup.cli.main as m; p = m.build_parser('open-loop'); "
            "print(sorted(x for x in sys.modules if x.startswith('sail_bringup.cli.') and x != m.__name__))")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert res.returncode == 0, res.stderr
    assert res.stdout.strip() == "['sail_bringup.cli.open_loop']"


def test_an_unknown_command_lists_every_command() -> None:
    res = run_cli("no-such-command")
    assert res.returncode == 2
    assert "invalid choice: 'no-such-command'" in res.stderr
    for path in SUBCOMMANDS:
        assert f"'{command_name(path)}'" in res.stderr
    res = run_cli("-h", "open-loop")  # a top-level option first: the top-level help, every command in it
    assert res.returncode == 0
    for path in SUBCOMMANDS:
        assert command_name(path) in res.stdout


def test_subcommand_modules_are_cheap_to_import() -> None:
    code = ("import sys; import sail_bringup.cli.main as m; m.build_parser(); "
            "heavy = [x for x in ('rclpy', 'matplotlib', 'scipy', 'rosbags') if x in sys.modules]; "
            "print(heavy); sys.exit(1 if heavy else 0)")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert res.returncode == 0, f"building the parser imported heavy modules: {res.stdout}"


def test_blas_runs_on_one_thread_unless_the_user_chose(monkeypatch: pytest.MonkeyPatch) -> None:
    """OpenBLAS's thread pool would spin ~0.1 s of CPU at numpy's import in each process sailbot starts."""
    monkeypatch.setenv("OPENBLAS_NUM_THREADS", "2")  # undone at the end: this process's environment as it was
    monkeypatch.delenv("OPENBLAS_NUM_THREADS")
    assert main([]) == 2
    assert os.environ["OPENBLAS_NUM_THREADS"] == "1"
    monkeypatch.setenv("OPENBLAS_NUM_THREADS", "4")
    assert main([]) == 2
    assert os.environ["OPENBLAS_NUM_THREADS"] == "4"


def test_no_command_prints_help_and_fails(capsys: pytest.CaptureFixture[str]) -> None:
    assert main([]) == 2
    assert "usage: sailbot" in capsys.readouterr().out


def test_doctor_passes() -> None:
    res = run_cli("doctor", timeout=60)
    assert res.returncode == 0, res.stdout + res.stderr
    assert "FAIL" not in res.stdout
    assert "PASS  pub/sub self-test" in res.stdout
    assert "PASS  physics kernels" in res.stdout and "ahead-of-time build in use" in res.stdout


def test_doctor_warns_when_the_kernels_run_through_numbas_jit() -> None:
    res = run_cli("doctor", "--skip-selftest", env={**os.environ, "SAILBOT_AOT": "0"})
    assert res.returncode == 0, res.stdout + res.stderr
    assert "WARN  physics kernels" in res.stdout and "SAILBOT_AOT=0" in res.stdout
    assert "fix: run `make setup`" in res.stdout


def test_doctor_fails_with_discovery_off_and_says_how_to_fix() -> None:
    env = os.environ.copy()
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "OFF"
    res = run_cli("doctor", "--timeout", "3", env=env, timeout=60)
    assert res.returncode == 1
    assert "FAIL  pub/sub self-test" in res.stdout
    assert "fix: export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST" in res.stdout


def test_doctor_rejects_a_bad_domain_id() -> None:
    env = os.environ.copy()
    env["ROS_DOMAIN_ID"] = "250"
    res = run_cli("doctor", "--skip-selftest", env=env)
    assert res.returncode == 1
    assert "FAIL  domain id" in res.stdout and "0-101" in res.stdout
