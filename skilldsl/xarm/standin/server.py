"""The stand-in's servers: the command port and the report ports on one address, the controller in wall time.

A TEST DOUBLE, not a controller: it lets the real SDK (and the driver on it) run against a simulated arm on
loopback. Each stand-in takes one address; on Linux all of 127.0.0.0/8 is loopback, so tests give each
stand-in its own 127.0.0.N and never collide on the SDK's fixed ports (502, 30001-30003). Port 502 is below
1024: binding it needs root or ``sysctl net.ipv4.ip_unprivileged_port_start=0``.

Threads: one steps the controller every ``1 / step_hz`` s of wall time; one per listening port accepts; one per
client answers commands (in order, one at a time, as the SDK sends them) or pushes reports (the real-time
report at ``real_hz``, the normal and rich ones at ``report_hz``).
"""

from __future__ import annotations

import logging
import socket
import threading
import time

import numpy as np

from skilldsl.xarm.controller import SimulatedController
from skilldsl.xarm.standin.protocol import (
    COMMAND_PORT,
    NORMAL_PORT,
    REAL_PORT,
    RICH_PORT,
    Snapshot,
    report,
    split_frames,
)
from skilldsl.xarm.standin.registers import Registers

log = logging.getLogger(__name__)
_POLL_S = 0.1


class XArmStandIn:
    """A stand-in of an xArm controller at ``address`` around ``controller`` (default: a kinematic xArm6).

    ``with XArmStandIn("127.0.0.7") as standin:`` serves until the block ends; ``standin.controller`` is the
    simulated controller (to inject an error, press the emergency stop, read what it was sent), and
    :meth:`drop_connections` pulls the cable.
    """

    def __init__(self, address: str = "127.0.0.1", controller: SimulatedController | None = None,
                 step_hz: float = 200.0, real_hz: float = 100.0, report_hz: float = 10.0) -> None:
        self.address = address
        self.controller = controller or SimulatedController()
        self.registers = Registers(self.controller)
        self.step_hz, self.real_hz, self.report_hz = step_hz, real_hz, report_hz
        self._running = False
        self._accepting = False
        self._listeners: list[socket.socket] = []
        self._clients: set[socket.socket] = set()
        self._threads: list[threading.Thread] = []
        self._lock = threading.Lock()

    # -- life -------------------------------------------------------------------------------------------
    def start(self) -> XArmStandIn:
        self._running = self._accepting = True
        for port in (COMMAND_PORT, REAL_PORT, NORMAL_PORT, RICH_PORT):
            listener = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
            listener.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            try:
                listener.bind((self.address, port))
            except OSError as error:
                listener.close()
                self.stop()
                raise OSError(f"the xArm stand-in cannot listen on {self.address}:{port}: {error.strerror} "
                              "(port 502 needs root or net.ipv4.ip_unprivileged_port_start=0)") from None
            listener.listen(4)
            listener.settimeout(_POLL_S)
            self._listeners.append(listener)
            self._spawn(self._accept, listener, port)
        self._spawn(self._step_forever)
        return self

    def stop(self) -> None:
        self._running = self._accepting = False
        self._close_sockets(listeners=True)
        for thread in self._threads:
            if thread is not threading.current_thread():
                thread.join(timeout=2.0)
        self._threads.clear()

    def drop_connections(self) -> None:
        """Like a pulled cable: every connection closes and no new one is accepted."""
        self._accepting = False
        self._close_sockets(listeners=True)

    def __enter__(self) -> XArmStandIn:
        return self.start()

    def __exit__(self, *exc) -> None:
        self.stop()

    def _spawn(self, target, *args) -> None:
        thread = threading.Thread(target=target, args=args, daemon=True, name=f"xarm-standin {target.__name__}")
        self._threads.append(thread)
        thread.start()

    def _close_sockets(self, listeners: bool) -> None:
        with self._lock:
            doomed = list(self._clients) + (self._listeners if listeners else [])
            self._clients.clear()
            if listeners:
                self._listeners = []
        for sock in doomed:
            try:
                sock.shutdown(socket.SHUT_RDWR)
            except OSError:
                pass
            sock.close()

    # -- threads ----------------------------------------------------------------------------------------
    def _step_forever(self) -> None:
        period = 1.0 / self.step_hz
        last = time.monotonic()
        while self._running:
            time.sleep(period)
            now = time.monotonic()
            self.controller.step(min(now - last, 0.1))
            last = now

    def _accept(self, listener: socket.socket, port: int) -> None:
        while self._running and self._accepting:
            try:
                client, _ = listener.accept()
            except TimeoutError:
                continue
            except OSError:
                return
            client.settimeout(_POLL_S)
            client.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
            with self._lock:
                self._clients.add(client)
            self._spawn(self._serve_commands if port == COMMAND_PORT else self._push_reports, client, port)

    def _serve_commands(self, client: socket.socket, port: int) -> None:
        buffer = b""
        while self._running:
            try:
                data = client.recv(4096)
            except TimeoutError:
                continue
            except OSError:
                break
            if not data:
                break
            requests, buffer = split_frames(buffer + data)
            for request in requests:
                if request.protocol == 1:         # the SDK's heartbeat
                    continue
                try:
                    client.sendall(self.registers.answer(request))
                except OSError:
                    return
        self._forget(client)

    def _push_reports(self, client: socket.socket, port: int) -> None:
        period = 1.0 / (self.real_hz if port == REAL_PORT else self.report_hz)
        while self._running:
            try:
                client.sendall(report(port, self.snapshot()))
            except OSError:
                break
            time.sleep(period)
        self._forget(client)

    def _forget(self, client: socket.socket) -> None:
        with self._lock:
            self._clients.discard(client)
        client.close()

    def snapshot(self) -> Snapshot:
        """The controller's state as the reports carry it."""
        c = self.controller
        with c.lock:
            joints = c.joints()
            return Snapshot(state=c.state, mode=c.mode, cmd_num=c.cmd_num, joints=joints, pose=c.tcp_pose_mm_rad(),
                            error_code=c.error_code, warn_code=c.warn_code, enabled=c.enabled,
                            ft_external=c.ft_external(), ft_enabled=c.ft_enabled, tcp_offset=c.tcp_offset.copy(),
                            joint_speeds=np.zeros(7), count=int(c.time * 1000))
