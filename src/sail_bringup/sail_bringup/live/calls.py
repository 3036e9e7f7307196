"""Run rclpy work on the node's executor thread from the Foxglove server's threads, and wait for it.

The SDK calls its listener and service handlers on its own threads; rclpy
entities (clients, subscriptions) are made and used on the node's executor.
:class:`NodeCalls` queues a function; a steady timer of the node runs the queue
(rclpy's EventsExecutor has no guard conditions); :meth:`NodeCalls.call`
waits for the result, and when the function returns an rclpy ``Future``
(a service call), for that future too. Also: the parameter and service
requests that ``foxglove_node`` serves, over ``rcl_interfaces`` services.
"""

from __future__ import annotations

import importlib
import queue
import threading
from collections.abc import Callable
from typing import Any

from sail_bringup.bag.inbox import INBOX_SUFFIX
from sail_bringup.errors import BringupError

CALL_TIMEOUT_S = 5.0
PARAM_SEPARATOR = "."
"""A parameter's Foxglove name is ``<node fully qualified name>.<parameter>``, as foxglove_bridge names them."""
IGNORED_SERVICE_PREFIXES = ("rcl_interfaces/", "type_description_interfaces/")
"""Service types that are not offered to clients as services (parameters are offered as parameters)."""


class CallError(BringupError):
    """A request from a client could not be carried out on the graph."""


class NodeCalls:
    """See the module docstring. Create on the node's thread; :meth:`run_pending` is the timer's callback."""

    def __init__(self, node: Any, period_s: float = 0.02) -> None:
        from rclpy.clock import Clock, ClockType

        self.node = node
        self._queue: queue.SimpleQueue[Callable[[], None]] = queue.SimpleQueue()
        node.create_timer(period_s, self.run_pending, clock=Clock(clock_type=ClockType.STEADY_TIME))

    def run_pending(self) -> None:
        while True:
            try:
                job = self._queue.get_nowait()
            except queue.Empty:
                return
            job()

    def post(self, fn: Callable[[], Any]) -> None:
        """Run ``fn`` on the node's thread soon; do not wait."""
        self._queue.put(lambda: fn() and None)

    def call(self, fn: Callable[[], Any], timeout_s: float = CALL_TIMEOUT_S, what: str = "request") -> Any:
        """Run ``fn`` on the node's thread and return its result (an rclpy Future's result, once done)."""
        from rclpy.task import Future

        done = threading.Event()
        box: dict[str, Any] = {}

        def job() -> None:
            try:
                out = fn()
            except Exception as exc:
                box["error"] = exc
                done.set()
                return
            if isinstance(out, Future):
                def finished(f: Any) -> None:
                    try:
                        box["value"] = f.result()
                    except Exception as exc:
                        box["error"] = exc
                    done.set()

                out.add_done_callback(finished)
            else:
                box["value"] = out
                done.set()

        self._queue.put(job)
        if not done.wait(timeout_s):
            raise CallError(f"{what}: no answer within {timeout_s:g} s")
        if "error" in box:
            raise CallError(f"{what}: {box['error']}")
        return box.get("value")


def srv_class(srvtype: str) -> Any:
    """The rclpy class of ``pkg/srv/Name``."""
    try:
        pkg, kind, name = srvtype.split("/")
        return getattr(importlib.import_module(f"{pkg}.{kind}"), name)
    except (ValueError, ImportError, AttributeError) as exc:
        raise CallError(f"service type {srvtype!r} cannot be imported here ({exc})") from None


class ServiceCaller:
    """Calls ROS services on behalf of clients: request CDR in, response CDR out."""

    def __init__(self, calls: NodeCalls) -> None:
        self.calls = calls
        self._clients: dict[str, Any] = {}

    def handler(self, name: str, srvtype: str) -> Callable[[bytes], bytes]:
        cls = srv_class(srvtype)

        def handle(payload: bytes) -> bytes:
            from rclpy.serialization import deserialize_message, serialize_message

            try:
                request = deserialize_message(payload, cls.Request)
            except Exception as exc:
                raise CallError(f"{name}: the request is not a CDR {srvtype} request ({exc})") from None

            def start() -> Any:
                cli = self._clients.get(name)
                if cli is None:
                    cli = self._clients[name] = self.calls.node.create_client(cls, name)
                if not cli.service_is_ready():
                    raise CallError(f"service {name} is not available")
                return cli.call_async(request)

            return bytes(serialize_message(self.calls.call(start, what=f"call of {name}")))

        return handle


def split_param_name(full: str) -> tuple[str, str]:
    """``/sim_node.real_time_factor`` -> (``/sim_node``, ``real_time_factor``)."""
    node, sep, param = full.partition(PARAM_SEPARATOR)
    if not sep or not node.startswith("/") or not param:
        raise CallError(f"parameter name {full!r} is not of the form /node.parameter")
    return node, param


class ParameterCaller:
    """Reads and sets the graph's parameters through each node's ``rcl_interfaces`` services."""

    def __init__(self, calls: NodeCalls, skip_nodes: tuple[str, ...] = ()) -> None:
        self.calls = calls
        self.skip_nodes = set(skip_nodes)
        self._clients: dict[str, Any] = {}
        self._types: dict[str, int] = {}
        """Full name -> rcl_interfaces ParameterType of the last value read (to set a 2 as 2.0 on a double)."""

    def _client(self, node: str) -> Any:
        from rclpy.parameter_client import AsyncParameterClient

        cli = self._clients.get(node)
        if cli is None:
            cli = self._clients[node] = AsyncParameterClient(self.calls.node, node)
        return cli

    def nodes(self) -> list[str]:
        def names() -> list[str]:
            out = []
            for name, ns in self.calls.node.get_node_names_and_namespaces():
                full = (ns.rstrip("/") + "/" + name) if ns != "/" else "/" + name
                # an inbox node (sail_bringup.bag.inbox) has no parameters: its host has them
                if full not in self.skip_nodes and not name.startswith("_") and not name.endswith(INBOX_SUFFIX):
                    out.append(full)
            return sorted(out)

        return list(self.calls.call(names, what="node list"))

    def _ready(self, node: str) -> Any:
        cli = self._client(node)
        if not cli.services_are_ready():
            raise CallError(f"node {node} has no parameter services")
        return cli

    def get(self, full_names: list[str]) -> list[tuple[str, Any]]:
        """Values of ``/node.param`` names (all parameters of all nodes when empty); unknown ones are left out."""
        from rclpy.parameter import parameter_value_to_python

        wanted: dict[str, list[str]] = {}
        if full_names:
            for full in full_names:
                node, param = split_param_name(full)
                wanted.setdefault(node, []).append(param)
        else:
            for node in self.nodes():
                try:
                    res = self.calls.call(lambda n=node: self._ready(n).list_parameters(), what=f"{node} list")
                except CallError:
                    continue
                wanted[node] = sorted(res.result.names)
        out: list[tuple[str, Any]] = []
        for node, params in wanted.items():
            res = self.calls.call(lambda n=node, p=params: self._ready(n).get_parameters(p), what=f"{node} get")
            for name, value in zip(params, res.values, strict=False):
                if value.type == 0:  # PARAMETER_NOT_SET: the node has no such parameter
                    continue
                full = f"{node}{PARAM_SEPARATOR}{name}"
                self._types[full] = int(value.type)
                out.append((full, parameter_value_to_python(value)))
        return out

    def set(self, params: list[tuple[str, Any]]) -> tuple[list[tuple[str, Any]], list[str]]:
        """Set ``(/node.param, value)`` pairs; return the values after the attempt (a refused one keeps its
        own) and one line per parameter a node refused, with its reason."""
        from rclpy.parameter import Parameter

        by_node: dict[str, list[Parameter]] = {}
        for full, value in params:
            node, name = split_param_name(full)
            if self._types.get(full) == 3 and isinstance(value, int) and not isinstance(value, bool):
                value = float(value)  # a whole number typed into a double parameter
            by_node.setdefault(node, []).append(Parameter(name, value=value))
        refused: list[str] = []
        for node, plist in by_node.items():
            res = self.calls.call(lambda n=node, p=plist: self._ready(n).set_parameters(p), what=f"{node} set")
            for p, r in zip(plist, res.results, strict=False):
                if not r.successful:
                    refused.append(f"{node}{PARAM_SEPARATOR}{p.name}: {r.reason or 'refused by the node'}")
        return self.get([full for full, _ in params]), refused
