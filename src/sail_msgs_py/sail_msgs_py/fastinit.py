"""A faster ``__init__`` for frozen, slotted dataclasses: the value objects a run makes by the hundred thousand.

A frozen dataclass's generated ``__init__`` stores each field with ``object.__setattr__(self, name, value)``
(its own ``__setattr__`` refuses): about 130 ns a field more than a plain class. :func:`fast_frozen_init`
replaces that ``__init__`` with one of the same signature that stores each field through its slot's
descriptor (``member.__set__(self, value)``), which skips the attribute-name lookup: about half the cost.
Nothing else changes: the class stays frozen (assignment still raises ``FrozenInstanceError``), and its
fields, defaults, ``repr``, equality, hash and pickling are the dataclass's own.

Only the simple case is served, and anything else is refused when the class is decorated (``TypeError``):
fields with a plain default or none, positional or keyword (no ``kw_only``), no ``default_factory``, no
``__post_init__``, no ``InitVar``. A field with ``init=False`` takes its default. No rclpy import.
"""

from __future__ import annotations

import dataclasses
import inspect
import types
from typing import Any, TypeVar

T = TypeVar("T")


def _member(cls: type, name: str) -> Any:
    """The slot descriptor of field ``name`` (the first class of the MRO that defines the name)."""
    d = next((k.__dict__[name] for k in cls.__mro__ if name in k.__dict__), None)
    if isinstance(d, types.MemberDescriptorType):
        return d
    raise TypeError(f"fast_frozen_init: {cls.__qualname__}.{name} is not a slot (use @dataclass(slots=True))")


def _same_params(a: Any, b: Any) -> bool:
    """The same parameter names and kinds, and the very same default objects (NaN defaults included)."""
    pa, pb = inspect.signature(a).parameters.values(), inspect.signature(b).parameters.values()
    return len(pa) == len(pb) and all(x.name == y.name and x.kind == y.kind and x.default is y.default
                                      for x, y in zip(pa, pb, strict=True))


def fast_frozen_init(cls: type[T]) -> type[T]:
    """Decorate a ``@dataclass(frozen=True, slots=True)`` class (put it above the dataclass decorator)."""
    params = getattr(cls, "__dataclass_params__", None)
    if params is None or not params.frozen or "__slots__" not in cls.__dict__:
        raise TypeError(f"fast_frozen_init: {cls.__qualname__} is not a @dataclass(frozen=True, slots=True)")
    if hasattr(cls, "__post_init__"):
        raise TypeError(f"fast_frozen_init: {cls.__qualname__} has a __post_init__ (keep the dataclass __init__)")
    ns: dict[str, Any] = {}
    args: list[str] = []
    body: list[str] = []
    for f in dataclasses.fields(cls):  # type: ignore[arg-type]
        if f.default_factory is not dataclasses.MISSING or f.kw_only:
            raise TypeError(f"fast_frozen_init: {cls.__qualname__}.{f.name} has a default_factory or is "
                            f"keyword-only (keep the dataclass __init__)")
        ns[f"_set_{f.name}"] = _member(cls, f.name).__set__
        if f.default is not dataclasses.MISSING:
            ns[f"_dflt_{f.name}"] = f.default
        if f.init:
            args.append(f.name if f.default is dataclasses.MISSING else f"{f.name}=_dflt_{f.name}")
            body.append(f"    _set_{f.name}(self, {f.name})")
        elif f.default is not dataclasses.MISSING:
            body.append(f"    _set_{f.name}(self, _dflt_{f.name})")
    src = f"def __init__(self, {', '.join(args)}):\n" + ("\n".join(body) or "    pass") + "\n"
    exec(compile(src, f"<fast_frozen_init {cls.__module__}.{cls.__qualname__}>", "exec"), ns)
    init = ns["__init__"]
    if not _same_params(init, cls.__init__):  # an InitVar, or anything else this does not reproduce
        raise TypeError(f"fast_frozen_init: {cls.__qualname__}.__init__{inspect.signature(cls.__init__)} is not "
                        f"its fields {inspect.signature(init)} (keep the dataclass __init__)")
    init.__qualname__ = f"{cls.__qualname__}.__init__"
    init.__module__ = cls.__module__
    init.__doc__ = cls.__init__.__doc__
    init.__annotations__ = dict(cls.__init__.__annotations__)
    cls.__init__ = init  # type: ignore[method-assign]
    return cls
