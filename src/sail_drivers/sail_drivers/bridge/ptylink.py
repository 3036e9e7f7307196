"""Virtual serial cables: pty pairs joined back to back (what ``socat pty,link=A pty,link=B`` does).

A pty has one named end (the slave, ``/dev/pts/N``) and one anonymous end (the
master fd). Two processes that both open a port *by name* (the bridge and the
virtual MCU) therefore need two ptys whose masters are joined: :class:`PtyCable`
makes them, puts symlinks at the names you choose, sets both slaves raw (no echo,
no line editing, 8 bits), and copies bytes between the masters in a thread.

:meth:`PtyCable.cut` closes both ptys (each side sees its device vanish, as with
a pulled USB adapter) and :meth:`PtyCable.splice` makes new ones behind the same
names: the reconnection tests and ``sailbot run --hil virtual`` use this.

:class:`PtyEnd` is one pty whose master the caller keeps (a test talking to a
node directly). No rclpy import.
"""

from __future__ import annotations

import contextlib
import os
import select
import threading
import tty
from pathlib import Path

from sail_drivers.errors import SailDriversError

CHUNK = 4096


def _open_raw_pty() -> tuple[int, int, str]:
    master, slave = os.openpty()
    tty.setraw(slave)
    os.set_blocking(master, False)
    return master, slave, os.ttyname(slave)


def _place_link(link: Path, target: str) -> None:
    tmp = link.with_name(link.name + ".tmp")
    with contextlib.suppress(FileNotFoundError):
        tmp.unlink()
    tmp.symlink_to(target)
    os.replace(tmp, link)  # atomic: a reader sees the old or the new pty, never no name


class PtyEnd:
    """One raw pty: ``path`` (a symlink to the slave) for the program under test, ``master`` for the caller.

    The slave fd is kept open here too, so the master never reads EIO between two opens by the program.
    """

    def __init__(self, link: str | Path) -> None:
        self.link = Path(link)
        self.master, self._slave, self.slave_name = _open_raw_pty()
        _place_link(self.link, self.slave_name)

    @property
    def path(self) -> str:
        return str(self.link)

    def write(self, data: bytes) -> None:
        """Write all of ``data`` to the master (waits while the pty buffer is full)."""
        view = memoryview(data)
        while view:
            try:
                n = os.write(self.master, view)
            except BlockingIOError:
                select.select([], [self.master], [], 0.05)
                continue
            view = view[n:]

    def read(self, timeout_s: float = 0.0) -> bytes:
        """What the program wrote (waits up to ``timeout_s`` for the first byte)."""
        r, _, _ = select.select([self.master], [], [], timeout_s)
        if not r:
            return b""
        try:
            return os.read(self.master, CHUNK)
        except (BlockingIOError, OSError):
            return b""

    def close(self) -> None:
        """Close both ends and remove the name: the program's next read or write fails (its device is gone),
        and it cannot open the name again until :meth:`reopen` (as ``/dev/ttyUSB0`` with the adapter pulled out;
        the freed ``/dev/pts/N`` may soon belong to another program)."""
        with contextlib.suppress(FileNotFoundError):
            self.link.unlink()
        for fd in (self.master, self._slave):
            if fd >= 0:
                with contextlib.suppress(OSError):
                    os.close(fd)
        self.master = self._slave = -1

    def reopen(self) -> None:
        """A new pty behind the same link name (the device came back)."""
        self.close()
        self.master, self._slave, self.slave_name = _open_raw_pty()
        _place_link(self.link, self.slave_name)

    def remove(self) -> None:
        """Close and remove the name for good."""
        self.close()


class PtyCable:
    """Two named pty ends joined by a copying thread (see the module docstring).

    ``bytes_a_to_b`` and ``bytes_b_to_a`` count what crossed, ``bytes_dropped`` what did not fit
    (a full pty buffer: nobody reads that end). Use as a context manager or call :meth:`close`.
    """

    def __init__(self, link_a: str | Path, link_b: str | Path) -> None:
        if Path(link_a) == Path(link_b):
            raise SailDriversError(f"PtyCable: both ends are named {link_a}; they must differ")
        self.a = PtyEnd(link_a)
        self.b = PtyEnd(link_b)
        self.bytes_a_to_b = 0
        self.bytes_b_to_a = 0
        self.bytes_dropped = 0
        self._lock = threading.Lock()
        self._stop_r, self._stop_w = os.pipe()
        self._closed = False
        self._thread = threading.Thread(target=self._pump, name=f"ptycable-{self.a.link.name}", daemon=True)
        self._thread.start()

    @property
    def paths(self) -> tuple[str, str]:
        return self.a.path, self.b.path

    def _pump(self) -> None:
        while True:
            with self._lock:
                fds = [self.a.master, self.b.master]
            fds = [fd for fd in fds if fd >= 0]
            try:
                r, _, _ = select.select([*fds, self._stop_r], [], [], 0.2)
            except (OSError, ValueError):
                continue  # a master was closed by cut(): take the new fds
            if self._stop_r in r:
                os.read(self._stop_r, 64)
                if self._closed:
                    return
                continue
            with self._lock:
                for src, dst in ((self.a, self.b), (self.b, self.a)):
                    if src.master in r and src.master >= 0:
                        try:
                            data = os.read(src.master, CHUNK)
                        except (BlockingIOError, OSError):
                            continue
                        # counted before they are written: whoever reads them at the far end then sees the count
                        if src is self.a:
                            self.bytes_a_to_b += len(data)
                        else:
                            self.bytes_b_to_a += len(data)
                        if dst.master >= 0:
                            try:
                                os.write(dst.master, data)  # a wire: bytes nobody can take are lost
                            except (BlockingIOError, OSError):
                                self.bytes_dropped += len(data)

    def _wake(self) -> None:
        with contextlib.suppress(OSError):
            os.write(self._stop_w, b"x")

    def cut(self) -> None:
        """Close both ptys: each program's device disappears."""
        with self._lock:
            self.a.close()
            self.b.close()
        self._wake()

    def splice(self) -> None:
        """New ptys behind both names (after :meth:`cut`, or at any time)."""
        with self._lock:
            self.a.reopen()
            self.b.reopen()
        self._wake()

    def close(self) -> None:
        self._closed = True
        self._wake()
        self._thread.join(2.0)
        with self._lock:
            self.a.remove()
            self.b.remove()
        for fd in (self._stop_r, self._stop_w):
            with contextlib.suppress(OSError):
                os.close(fd)

    def __enter__(self) -> PtyCable:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
