"""The live page's server: one loopback port, a token, any number of viewers, never in the run's way.

:class:`LiveServer` runs a `websockets <https://websockets.readthedocs.io>`_ server on 127.0.0.1 in a thread
of its own (its asyncio loop). One port serves the page (``GET /?token=...``), anything a feed adds
(``GET /replay/N?token=...`` for a campaign's recordings) and the viewers' WebSocket (``/ws?token=...``). The
token is random (:func:`secrets.token_urlsafe`) and compared in constant time; a request without it, or with
another, gets 403 and an empty body, before anything else is looked at.

A feed (:class:`~skilldsl.live.feed.RunFeed`, :class:`~skilldsl.live.campaign.CampaignFeed`) has
``snapshot() -> (data, cursor)``, ``cursor()``, ``changes(cursor) -> (delta or None, cursor)``, ``watchers``
and ``on_change``. When it has news it calls ``on_change`` (at most every few tens of milliseconds while a run
ticks), which wakes the server's pump: the pump takes the changes once, encodes them once, and offers the
text to every viewer's queue. A viewer's queue is bounded (:data:`QUEUE_SIZE` messages): a viewer too slow to
keep up has its queue emptied and gets a fresh snapshot when it is ready for one, so the run's thread never
waits for a viewer and memory does not grow with a stalled one. A viewer that joins late starts from a
snapshot of everything so far. Commands from the page (pause, step, breakpoints, forced results) go to the
run's :class:`~skilldsl.runtime.control.RunController`, which applies them in the run's own thread.
"""

from __future__ import annotations

import asyncio
import hmac
import json
import logging
import secrets
import threading
from collections.abc import Callable
from typing import Any
from urllib.parse import parse_qs, urlsplit

from skilldsl.errors import UserError

log = logging.getLogger(__name__)

#: messages a viewer may be behind before it is given a snapshot instead
QUEUE_SIZE = 32
#: seconds the server waits at the end for the viewers to take the last changes
DRAIN_TIMEOUT = 3.0
#: the only address it listens on
HOST = "127.0.0.1"
_RESYNC = object()


def _websockets():
    try:
        from websockets.asyncio.server import serve
    except ImportError:
        raise UserError("the live page needs the live extra: pip install 'skilldsl[live]'") from None
    return serve


class _Viewer:
    """One connected page: its socket and its bounded queue of messages to send."""

    def __init__(self, socket) -> None:
        self.socket = socket
        self.queue: asyncio.Queue = asyncio.Queue(QUEUE_SIZE)

    def offer(self, text: str) -> None:
        try:
            self.queue.put_nowait(text)
        except asyncio.QueueFull:   # too slow: forget what it has not taken, start it again from a snapshot
            while not self.queue.empty():
                self.queue.get_nowait()
            self.queue.put_nowait(_RESYNC)


class LiveServer:
    """Serves ``feed`` on ``127.0.0.1:port`` (0: a free port); ``page()`` returns the HTML page, ``routes`` maps
    further paths to functions of the path's last part that return HTML (or None: 404), ``commands(message)``
    handles what a viewer sends (a dict; returns an error text or None)."""

    def __init__(self, feed, page: Callable[[], str], port: int = 0,
                 commands: Callable[[dict[str, Any]], str | None] | None = None,
                 routes: dict[str, Callable[[str], str | None]] | None = None) -> None:
        self.feed = feed
        self.page = page
        self.port = port
        self.commands = commands
        self.routes = routes or {}
        self.token = secrets.token_urlsafe(18)
        self.viewers: set[_Viewer] = set()
        self.connected = threading.Event()   # set once the first viewer has connected
        self._serve = _websockets()
        self._loop: asyncio.AbstractEventLoop | None = None
        self._wakeup: asyncio.Event | None = None
        self._stopping: asyncio.Future | None = None
        self._thread: threading.Thread | None = None
        self._ready = threading.Event()
        self._failure: BaseException | None = None
        self._cursor: tuple = ()

    @property
    def url(self) -> str:
        return f"http://{HOST}:{self.port}/?token={self.token}"

    # -- lifetime (the caller's thread) -------------------------------------------------------------------------
    def start(self) -> LiveServer:
        """Listen (raises UserError if the port is taken) and serve in a thread of its own."""
        self._thread = threading.Thread(target=self._run, name="skilldsl-live", daemon=True)
        self._thread.start()
        self._ready.wait()
        if self._failure is not None:
            raise UserError(f"cannot serve the live page on {HOST}:{self.port}: {self._failure}")
        return self

    def wait_for_viewer(self) -> None:
        """Block until a viewer has connected (``--live-wait``); Ctrl-C still interrupts."""
        while not self.connected.wait(0.2):
            pass

    def close(self) -> None:
        """Let the viewers take the last changes (at most :data:`DRAIN_TIMEOUT` s), then stop serving."""
        if self._loop is None or self._thread is None or not self._thread.is_alive():
            return
        asyncio.run_coroutine_threadsafe(self._drain(), self._loop).result(DRAIN_TIMEOUT + 1)
        self._loop.call_soon_threadsafe(self._stopping.set_result, None)
        self._thread.join(5)

    def __enter__(self) -> LiveServer:
        return self.start()

    def __exit__(self, *exc) -> None:
        self.close()

    # -- the server's thread ------------------------------------------------------------------------------------
    def _run(self) -> None:
        try:
            asyncio.run(self._main())
        except BaseException as error:  # noqa: BLE001 - reported to start() or logged; the run goes on
            if not self._ready.is_set():
                self._failure = error
                self._ready.set()
            else:
                log.warning("the live page's server stopped: %s", error)

    async def _main(self) -> None:
        self._loop = asyncio.get_running_loop()
        self._wakeup = asyncio.Event()
        self._stopping = self._loop.create_future()
        async with self._serve(self._viewer, HOST, self.port, process_request=self._http,
                               max_size=2 ** 16, ping_interval=None, close_timeout=0.5) as server:
            self.port = server.sockets[0].getsockname()[1]
            self.feed.on_change = lambda: self._loop.call_soon_threadsafe(self._wakeup.set)
            _, self._cursor = self.feed.snapshot()
            pump = asyncio.create_task(self._pump())
            self._ready.set()
            await self._stopping
            pump.cancel()

    def _authorised(self, path: str) -> bool:
        given = parse_qs(urlsplit(path).query).get("token", [""])[0]
        return hmac.compare_digest(given.encode("utf-8"), self.token.encode("utf-8"))

    def _http(self, connection, request):
        """Every request: 403 without the token; the page, a feed's route, the WebSocket or 404."""
        if not self._authorised(request.path):
            return connection.respond(403, "")
        route = urlsplit(request.path).path
        if route == "/ws":
            return None   # go on with the WebSocket handshake
        head, _, tail = route.rpartition("/")
        if route == "/":
            html = self.page()
        elif head in self.routes:
            html = self.routes[head](tail)
        else:
            html = None
        if html is None:
            return connection.respond(404, "not found")
        response = connection.respond(200, html)
        response.headers["Content-Type"] = "text/html; charset=utf-8"
        response.headers["Cache-Control"] = "no-store"
        return response

    async def _viewer(self, socket) -> None:
        viewer = _Viewer(socket)
        viewer.offer(_RESYNC)   # begins with a snapshot (taken when it is sent: it covers all before it)
        if not self.viewers:    # nobody was told of the changes since: the snapshot carries them
            self._cursor = self.feed.cursor()
        self.viewers.add(viewer)
        self.feed.watchers = len(self.viewers)
        self.connected.set()
        sender = asyncio.create_task(self._send(viewer))
        try:
            async for message in socket:
                reply = self._command(message)
                if reply is not None:
                    viewer.offer(json.dumps({"type": "error", "message": reply}))
        except Exception as error:  # noqa: BLE001 - a viewer that goes away is no error of the run
            log.debug("viewer left: %s", error)
        finally:
            sender.cancel()
            self.viewers.discard(viewer)
            self.feed.watchers = len(self.viewers)

    async def _send(self, viewer: _Viewer) -> None:
        while True:
            item = await viewer.queue.get()
            if item is _RESYNC:
                data, _ = self.feed.snapshot()
                item = json.dumps({"type": "snapshot", "data": data}, separators=(",", ":"), default=repr)
            try:
                await viewer.socket.send(item)
            except Exception:  # noqa: BLE001 - the receiving side notices the closed socket and cleans up
                return
            viewer.queue.task_done()

    async def _pump(self) -> None:
        """Wait for news, take it from the feed once, offer it to every viewer."""
        while True:
            await self._wakeup.wait()
            self._wakeup.clear()
            self._publish()
            await asyncio.sleep(0.02)   # coalesce a burst of wake-ups into one message

    def _publish(self) -> None:
        delta, self._cursor = self.feed.changes(self._cursor)
        if delta is None or not self.viewers:
            return
        text = json.dumps(delta, separators=(",", ":"), default=repr)
        for viewer in list(self.viewers):
            viewer.offer(text)

    def _command(self, message) -> str | None:
        if self.commands is None:
            return "this page takes no commands"
        try:
            command = json.loads(message)
        except (TypeError, ValueError):
            return "not a JSON command"
        if not isinstance(command, dict):
            return "not a command"
        return self.commands(command)

    async def _drain(self) -> None:
        self._publish()
        sent = asyncio.gather(*(viewer.queue.join() for viewer in self.viewers))
        try:
            await asyncio.wait_for(sent, DRAIN_TIMEOUT)
        except TimeoutError:
            log.info("a viewer of the live page did not take the last changes in time")
        for viewer in list(self.viewers):
            await viewer.socket.close(1000, "the run has ended")
