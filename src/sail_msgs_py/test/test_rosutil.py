"""Which executor the nodes spin on (no rclpy needed to choose it)."""

from __future__ import annotations

import pytest

from sail_msgs_py.errors import SailbotError
from sail_msgs_py.rosutil import EXECUTOR_ENV, ExecutorChoiceError, executor_name


def test_the_events_executor_is_the_default(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv(EXECUTOR_ENV, raising=False)
    assert executor_name() == "events"
    monkeypatch.setenv(EXECUTOR_ENV, "")
    assert executor_name() == "events"


def test_the_environment_and_an_explicit_value_choose(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(EXECUTOR_ENV, " Single ")
    assert executor_name() == "single"
    assert executor_name("events") == "events"


def test_an_unknown_executor_names_the_variable_and_the_choices(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(EXECUTOR_ENV, "multi")
    with pytest.raises(ExecutorChoiceError, match=r"SAILBOT_EXECUTOR = 'multi': allowed: events, single"):
        executor_name()
    assert issubclass(ExecutorChoiceError, SailbotError)
