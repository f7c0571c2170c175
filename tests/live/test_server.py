"""The live page's server without a browser: the token, several viewers, a viewer too slow to keep up, the end."""

from __future__ import annotations

import asyncio
import json
import time
import urllib.error
import urllib.request

import pytest

from skilldsl.live import LiveServer, RunFeed
from skilldsl.live.server import QUEUE_SIZE

connect = pytest.importorskip("websockets.sync.client").connect
from websockets.exceptions import ConnectionClosedOK  # noqa: E402 - after the check that websockets is there


def socket_url(server: LiveServer, token: str | None = None) -> str:
    return f"ws://127.0.0.1:{server.port}/ws?token={server.token if token is None else token}"


@pytest.fixture
def served():
    feed = RunFeed()
    server = LiveServer(feed, lambda: "<html>page</html>").start()
    yield feed, server
    server.close()


def test_only_the_token_opens_anything(served):
    feed, server = served
    assert urllib.request.urlopen(server.url, timeout=5).read() == b"<html>page</html>"
    assert server.url.startswith("http://127.0.0.1:")
    for path in ("/", "/?token=", f"/?token={server.token.upper()}", f"/?token={server.token[:-1]}",
                 "/ws", "/favicon.ico"):
        with pytest.raises(urllib.error.HTTPError) as refused:
            urllib.request.urlopen(f"http://127.0.0.1:{server.port}{path}", timeout=5)
        assert (refused.value.code, refused.value.read()) == (403, b"")
    with pytest.raises(urllib.error.HTTPError) as missing:
        urllib.request.urlopen(f"http://127.0.0.1:{server.port}/nothing?token={server.token}", timeout=5)
    assert missing.value.code == 404


def test_viewers_get_a_snapshot_then_the_changes_in_order(served):
    feed, server = served
    feed.on_event({"event": "start", "t": 0.0, "tree": [{"node": "root", "depth": 0, "type": "Sequence"}]})
    with connect(socket_url(server)) as first, connect(socket_url(server)) as second:
        for viewer in (first, second):
            snapshot = json.loads(viewer.recv())
            assert snapshot["type"] == "snapshot" and [e["event"] for e in snapshot["data"]["events"]] == ["start"]
        assert server.connected.is_set() and feed.watchers == 2
        feed.on_event({"event": "status", "t": 0.0, "tick": 0, "node": "root", "from": "INVALID", "to": "RUNNING"})
        feed.on_event({"event": "paused", "t": 0.0, "tick": 0, "node": None, "when": "tick", "reason": "paused"})
        for viewer in (first, second):
            update = json.loads(viewer.recv())
            assert update["events"]["start"] == 1
            assert [e["event"] for e in update["events"]["items"]] == ["status", "paused"]
        first.send(json.dumps({"command": "pause"}))
        assert json.loads(first.recv()) == {"type": "error", "message": "this page takes no commands"}


def test_a_viewer_too_slow_to_keep_up_holds_up_nothing_and_is_resent_a_snapshot(served):
    feed, server = served
    feed.on_event({"event": "start", "t": 0.0, "tree": []})
    with connect(socket_url(server)) as slow:
        seen = len(json.loads(slow.recv())["data"]["events"])
        [viewer] = server.viewers
        send = viewer.socket.send

        async def slow_send(text):   # a viewer on a slow link: 0.2 s a message
            await asyncio.sleep(0.2)
            await send(text)

        viewer.socket.send = slow_send
        deepest = 0
        for tick in range(150):   # a run ticking on: events, wake-ups, never a wait for the viewer
            feed.on_event({"event": "feedback", "t": tick * 0.02, "tick": tick, "node": "root", "message": "m"})
            feed.on_control({"tick": tick})
            time.sleep(0.01)
            deepest = max(deepest, viewer.queue.qsize())
        assert deepest <= QUEUE_SIZE
        kinds = []
        while seen < len(feed.events):
            received = json.loads(slow.recv(timeout=30))
            kinds.append(received["type"])
            if received["type"] == "snapshot":
                seen = len(received["data"]["events"])
            elif "events" in received:
                assert received["events"]["start"] <= seen   # never a gap: from the snapshot on, in order
                seen = max(seen, received["events"]["start"] + len(received["events"]["items"]))
    assert "snapshot" in kinds and len(kinds) < 150 / 2   # it fell behind, was emptied, started again from one


def test_closing_tells_the_viewers_the_end(served):
    feed, server = served
    feed.on_event({"event": "start", "t": 0.0, "tree": []})
    with connect(socket_url(server)) as viewer:
        json.loads(viewer.recv())
        feed.on_event({"event": "summary", "t": 1.0, "status": "SUCCESS", "reason": "", "duration": 1.0,
                       "ticks": 50, "outcomes": []})
        feed.close()
        server.close()
        received = []
        with pytest.raises(ConnectionClosedOK) as closed:
            while True:
                received.append(json.loads(viewer.recv(timeout=5)))
    assert closed.value.rcvd.code == 1000 and closed.value.rcvd.reason == "the run has ended"
    assert received[-1]["ended"] and received[-1]["outcome"] == "SUCCESS after 1.00 s"


def test_a_port_in_use_is_a_clear_error(served):
    from skilldsl.errors import UserError

    _, server = served
    with pytest.raises(UserError, match=rf"cannot serve the live page on 127.0.0.1:{server.port}: .*in use"):
        LiveServer(RunFeed(), lambda: "", port=server.port).start()
