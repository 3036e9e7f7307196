"""One source for every physics kernel, run compiled ahead of time or by numba: the ``njit`` of sail_sim.

The kernel modules (:data:`sail_sim.kernel_cache.KERNEL_MODULES`) decorate their functions with
:func:`njit` from here instead of numba's. The decorator imports nothing: it returns a :class:`Kernel`,
and numba is imported only when a kernel must be compiled. A kernel called from Python runs:

- the ahead-of-time build of the same source (:mod:`sail_sim.aot`, made by ``make setup``), when that
  build is fresh (built from these very sources) and was compiled for the types of this call: the
  same numba front end and LLVM, so the same bits, and no numba import, typing or cache loading at
  start-up;
- otherwise numba's JIT dispatcher (``cache=True`` as before). Any call the build does not cover
  (other argument types, keywords, a kernel called only from inside other kernels) goes there, so the
  build is an optimisation and never changes what a call computes.

The modules keep their :class:`Kernel` objects, so every call from Python passes here. numba compiles
each kernel against a copy of its module's globals in which the kernels are their dispatchers, so
kernels calling kernels (and ``inline="always"``) compile exactly as with plain ``numba.njit``. A
:class:`Kernel` reaching numba's typing from elsewhere (a helper jitted in a test or a bench) types as
its dispatcher.

A kernel whose loop over boats is written with :func:`prange` has a threaded twin,
``kernel.variant("threads", parallel=True)``: the same source compiled by numba with ``parallel=True``
(JIT only, cached apart under its own name); each boat's arithmetic is the same, so are its bits.
:meth:`Kernel.math_variant` compiles a kernel and everything it calls on another ``math`` module
(:mod:`sail_sim.vecmath`, for the vector kernels).
"""

from __future__ import annotations

import os
import sys
import types
from collections.abc import Callable
from typing import Any, TypeVar, overload

AOT_ENV = "SAILBOT_AOT"
"""Set to ``0`` to ignore the ahead-of-time build (every kernel through numba's JIT)."""

_REGISTRY: list[Kernel] = []
_NUMBA_GLOBALS: dict[str, dict[str, Any]] = {}
_typeof_registered = False
_recording: dict[str, dict[tuple[Any, ...], int]] | None = None
_depth = 0


def prange(*args: int) -> range:
    """``range`` in Python and in a serial compilation; numba's ``prange`` where a kernel compiles with
    ``parallel=True`` (:meth:`Kernel.variant`). For loops whose iterations are independent (one boat each)."""
    return range(*args)


class Kernel:
    """A kernel function: ``py_func`` plus numba options; calls go to the AOT build or numba's dispatcher."""

    def __init__(self, py_func: Callable[..., Any], options: dict[str, Any]) -> None:
        self.py_func = py_func
        self.options = options
        self.__name__ = py_func.__name__
        self.__qualname__ = py_func.__qualname__
        self.__module__ = py_func.__module__
        self.__doc__ = py_func.__doc__
        self.__wrapped__ = py_func
        self._dispatcher: Any = None
        self._variants: dict[str, Any] = {}
        self._call: Callable[..., Any] = self._first_call

    @property
    def key(self) -> str:
        """``module:function``, e.g. ``sail_sim.advance:rk4_advance``: the name the AOT build lists."""
        return f"{self.__module__}:{self.__name__}"

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        if kwargs:
            return self.dispatcher(*args, **kwargs)
        return self._call(*args)

    def _first_call(self, *args: Any) -> Any:
        if _recording is not None:
            self._call = self._record_call
        else:
            from sail_sim.aot import loader

            self._call = loader.entry(self) or self._jit_call
        return self._call(*args)

    def _jit_call(self, *args: Any) -> Any:
        return self.dispatcher(*args)

    def _record_call(self, *args: Any) -> Any:
        global _depth
        if _recording is None:
            raise RuntimeError(f"{self.key}: recording stopped while a kernel still records")
        if _depth == 0:  # a call from Python, not from inside another kernel
            import numba

            sig = tuple(numba.typeof(a) for a in args)  # type: ignore[no-untyped-call]
            seen = _recording.setdefault(self.key, {})
            seen[sig] = seen.get(sig, 0) + 1
        _depth += 1
        try:
            return self.py_func(*args)
        finally:
            _depth -= 1

    @property
    def dispatcher(self) -> Any:
        """numba's dispatcher of this kernel (imports numba on first use)."""
        if self._dispatcher is None:
            import numba

            _register_typeof()
            self._dispatcher = numba.njit(**self.options)(self._twin(_numba_globals(self.__module__), ""))
        return self._dispatcher

    def variant(self, name: str, replace: dict[str, Kernel] | None = None, **options: Any) -> Any:
        """numba's dispatcher of this kernel's source under other ``options`` (``parallel=True``), once per name.

        ``replace`` maps names of the kernel's module globals to kernels whose variant ``name`` (made
        before) the compilation calls instead: a multi-step kernel calling a threaded step. The compiled
        function is called ``<function>__<name>``, so that numba caches it apart from the kernel. JIT
        only: the ahead-of-time build does not hold variants.
        """
        if name not in self._variants:
            import numba

            _register_typeof()
            g = dict(_numba_globals(self.__module__))
            for glob, k in (replace or {}).items():
                if not isinstance(g.get(glob), numba.core.registry.CPUDispatcher):
                    raise KeyError(f"{self.key}: no kernel {glob!r} among its module's globals to replace")
                if name not in k._variants:
                    raise KeyError(f"{self.key}: {k.key} has no variant {name!r} yet; make it first")
                g[glob] = k._variants[name]
            self._variants[name] = numba.njit(**(self.options | options))(self._twin(g, "__" + name))
        return self._variants[name]

    def math_variant(self, name: str, math_module: types.ModuleType, **options: Any) -> Any:
        """numba's dispatcher of this kernel compiled on ``math_module`` instead of :mod:`math`, once per name.

        In the compilation the kernel's module global ``math`` is ``math_module`` (:mod:`sail_sim.vecmath`),
        and so it is, recursively, in every kernel it calls or inlines, whatever module they are in (each
        gets its own variant ``name``, made here unless made before). ``options`` apply to this kernel
        only, over its own: make a callee's variant first to give it options. The same source on other
        math: the vector kernels (:mod:`sail_sim.vector`). JIT only, cached under ``<function>__<name>``.
        """
        if name not in self._variants:
            import math

            import numba

            _register_typeof()
            g = dict(_numba_globals(self.__module__))
            # registered before its globals are filled in (numba reads them when it compiles): kernels of
            # two modules that import each other's find each other's variant
            self._variants[name] = numba.njit(**(self.options | options))(self._twin(g, "__" + name))
            for glob, val in vars(sys.modules[self.__module__]).items():
                if val is math:
                    g[glob] = math_module
                elif isinstance(val, Kernel):
                    g[glob] = val.math_variant(name, math_module)
        return self._variants[name]

    def _twin(self, g: dict[str, Any], suffix: str) -> types.FunctionType:
        """The kernel's function over the globals ``g``, named with ``suffix`` (numba's cache files follow the name)."""
        fn = self.py_func
        assert isinstance(fn, types.FunctionType), f"{self.key}: a kernel must be a plain function"
        twin = types.FunctionType(fn.__code__, g, fn.__name__ + suffix, fn.__defaults__, fn.__closure__)
        twin.__kwdefaults__ = fn.__kwdefaults__
        twin.__qualname__ = fn.__qualname__ + suffix
        twin.__module__ = fn.__module__
        twin.__doc__ = fn.__doc__
        return twin

    def __getattr__(self, name: str) -> Any:  # signatures, inspect_llvm, ...: numba's dispatcher
        if name.startswith("__") or name in ("_dispatcher", "_variants", "_call"):
            raise AttributeError(name)
        return getattr(self.dispatcher, name)

    def __repr__(self) -> str:
        return f"<sail_sim kernel {self.key}>"


def _numba_globals(module: str) -> dict[str, Any]:
    """The globals numba compiles ``module``'s kernels against: the module's, kernels replaced by dispatchers.

    One dict per module, brought up to date (in place) whenever one of its kernels gets its dispatcher,
    so that a kernel compiled later sees what the module defined since, as with plain numba.
    """
    import numba

    g = _NUMBA_GLOBALS.setdefault(module, {})
    fresh = [(name, val) for name, val in vars(sys.modules[module]).items()
             if not (name in g and (g[name] is val or isinstance(val, Kernel) or val is prange))]
    g.update(fresh)  # first, so that kernels of this module referring to each other find the dict complete
    for name, val in fresh:
        if isinstance(val, Kernel):
            g[name] = val.dispatcher
        elif val is prange:
            g[name] = numba.prange
    return g


def _register_typeof() -> None:
    global _typeof_registered
    if not _typeof_registered:
        import numba
        from numba.extending import typeof_impl

        @typeof_impl.register(Kernel)
        def _typeof_kernel(val: Kernel, c: Any) -> Any:
            return numba.typeof(val.dispatcher, c.purpose)  # type: ignore[no-untyped-call]

        _typeof_registered = True


F = TypeVar("F", bound=Callable[..., Any])


@overload
def njit(fn: F, /) -> F: ...


@overload
def njit(**options: Any) -> Callable[[F], F]: ...


def njit(*args: Any, **options: Any) -> Any:
    """``@njit`` or ``@njit(cache=True, inline="always")``: the function as a :class:`Kernel`.

    Typed as returning the function itself: a :class:`Kernel` takes the same arguments and returns the same.
    """
    if args and callable(args[0]) and not options:
        return _register(args[0], {})
    return lambda fn: _register(fn, options)


def _register(fn: Callable[..., Any], options: dict[str, Any]) -> Kernel:
    k = Kernel(fn, options)
    _REGISTRY.append(k)
    return k


def variant(kernel: Callable[..., Any], name: str, replace: dict[str, Callable[..., Any]] | None = None,
            **options: Any) -> Callable[..., Any]:
    """:meth:`Kernel.variant` of a function decorated with :func:`njit` (typed as the function itself)."""
    ks = [kernel, *(replace or {}).values()]
    bad = [k for k in ks if not isinstance(k, Kernel)]
    if bad:
        raise TypeError(f"not sail_sim kernels (decorated with sail_sim.jit.njit): {bad!r}")
    return kernel.variant(name, replace, **options)  # type: ignore[attr-defined,no-any-return]


def registry() -> list[Kernel]:
    """Every kernel decorated so far (in import order)."""
    return list(_REGISTRY)


def aot_wanted() -> bool:
    """False when :data:`AOT_ENV` is ``0``."""
    return os.environ.get(AOT_ENV, "1") != "0"


def start_recording() -> None:
    """From now on, run kernels as plain Python and remember the numba types of every call from Python.

    The AOT build's first step (:mod:`sail_sim.aot.build`): plain Python, because compiling everything
    with numba only to learn the argument types would double the build's time. Calls a kernel makes of
    another kernel are not recorded (numba compiles those inside the caller).
    """
    global _recording
    if any(k._call != k._first_call for k in _REGISTRY):
        raise RuntimeError("start_recording() must come before any kernel is called")
    _recording = {}


def stop_recording() -> dict[str, dict[tuple[Any, ...], int]]:
    """The calls seen since :func:`start_recording`: kernel key -> {argument types: count}."""
    global _recording
    seen, _recording = _recording or {}, None
    for k in _REGISTRY:
        k._call = k._first_call
    return seen
