"""fast_frozen_init: the objects of the dataclass __init__, still frozen; refusals of what it does not serve."""

from __future__ import annotations

import dataclasses
import inspect
import math
import pickle
from dataclasses import InitVar, dataclass, field
from typing import ClassVar

import pytest

from sail_msgs_py.fastinit import fast_frozen_init


@fast_frozen_init
@dataclass(frozen=True, slots=True)
class Pickled:
    a: float
    b: str = "b"


def _twins() -> tuple[type, type]:
    def make() -> type:
        @dataclass(frozen=True, slots=True)
        class Value:
            t_s: float
            name: str
            x: float = 1.5
            nan: float = math.nan
            vec: tuple[float, float] | None = None
            _cache: float | None = field(default=None, init=False, repr=False, compare=False)
            kind: ClassVar[str] = "value"

        return Value

    return make(), fast_frozen_init(make())


@pytest.mark.parametrize(("args", "kwargs"), [
    ((1.0, "a"), {}), ((2.0, "b", 3.0), {}), ((2.0,), {"name": "c", "vec": (1.0, 2.0)}),
    ((), {"t_s": -0.0, "name": "", "x": math.inf, "nan": 0.0}),
])
def test_same_objects_as_the_dataclass_init(args: tuple, kwargs: dict) -> None:
    plain, fast = _twins()
    a, b = plain(*args, **kwargs), fast(*args, **kwargs)
    assert repr(a).replace("Value", "") == repr(b).replace("Value", "")
    assert [repr(getattr(a, f.name)) for f in dataclasses.fields(a)] == \
        [repr(getattr(b, f.name)) for f in dataclasses.fields(b)]
    assert b == fast(*args, **kwargs) and hash(b) == hash(fast(*args, **kwargs))
    assert b._cache is None and b.kind == "value"


def test_same_signature_still_frozen_and_pickles() -> None:
    plain, fast = _twins()
    assert str(inspect.signature(plain.__init__)) == str(inspect.signature(fast.__init__))
    assert fast.__init__.__qualname__ == f"{fast.__qualname__}.__init__"
    v = fast(1.0, "a")
    with pytest.raises(dataclasses.FrozenInstanceError):
        v.x = 2.0  # type: ignore[misc]
    p = Pickled(2.0)
    assert pickle.loads(pickle.dumps(p)) == p and pickle.loads(pickle.dumps(p)).b == "b"
    for bad in ((), (1.0,), (1.0, "a", 2.0, 3.0, None, 4.0)):
        with pytest.raises(TypeError):
            fast(*bad)
    with pytest.raises(TypeError):
        fast(1.0, "a", y=2.0)


def test_refuses_what_it_does_not_reproduce() -> None:
    @dataclass(frozen=True)
    class NoSlots:
        a: float

    @dataclass(slots=True)
    class NotFrozen:
        a: float

    @dataclass(frozen=True, slots=True)
    class PostInit:
        a: float

        def __post_init__(self) -> None:
            pass

    @dataclass(frozen=True, slots=True)
    class Factory:
        a: list[float] = field(default_factory=list)

    @dataclass(frozen=True, slots=True, kw_only=True)
    class KwOnly:
        a: float

    @dataclass(frozen=True, slots=True)
    class WithInitVar:
        a: float
        scale: InitVar[float] = 1.0

    for cls, why in ((NoSlots, "slots=True"), (NotFrozen, "frozen=True"), (PostInit, "__post_init__"),
                     (Factory, "default_factory"), (KwOnly, "keyword-only"), (WithInitVar, "keep the dataclass")):
        with pytest.raises(TypeError, match=why):
            fast_frozen_init(cls)


def test_the_hot_value_classes_use_it() -> None:
    """The classes the in-process loop makes most often carry the fast __init__."""
    from sail_msgs_py.msgconv import OdomState
    from sail_msgs_py.readings import GpsReading, ImuReading, WaterSpeedReading, WindReading

    for cls in (OdomState, GpsReading, ImuReading, WaterSpeedReading, WindReading):
        assert cls.__init__.__code__.co_filename.startswith("<fast_frozen_init"), cls
