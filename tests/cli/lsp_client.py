"""A minimal LSP client for tests: JSON-RPC with Content-Length framing over a subprocess's stdio."""

from __future__ import annotations

import json
import queue
import subprocess
import sys
import threading
from pathlib import Path


class Client:
    """``skilldsl lsp`` in a subprocess; :meth:`request` waits for the response, notifications queue up."""

    def __init__(self, cwd: Path, timeout: float = 60.0):
        self.process = subprocess.Popen([sys.executable, "-m", "skilldsl.cli", "lsp"], cwd=cwd, stdin=subprocess.PIPE,
                                        stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        self.timeout = timeout
        self.messages: queue.Queue = queue.Queue()
        self.notifications: list[dict] = []
        self._next_id = 0
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self) -> None:
        stream = self.process.stdout
        while True:
            headers = {}
            while (line := stream.readline()) not in (b"\r\n", b""):
                name, _, value = line.decode().partition(":")
                headers[name.strip().lower()] = value.strip()
            if not headers:
                return
            self.messages.put(json.loads(stream.read(int(headers["content-length"]))))

    def send(self, message: dict) -> None:
        body = json.dumps({"jsonrpc": "2.0", **message}).encode()
        self.process.stdin.write(b"Content-Length: %d\r\n\r\n" % len(body) + body)
        self.process.stdin.flush()

    def notify(self, method: str, params: dict) -> None:
        self.send({"method": method, "params": params})

    def request(self, method: str, params: dict):
        self._next_id += 1
        self.send({"id": self._next_id, "method": method, "params": params})
        while True:
            message = self.messages.get(timeout=self.timeout)
            if message.get("id") == self._next_id and "method" not in message:
                assert "error" not in message, message["error"]
                return message.get("result")
            self._keep(message)

    def notification(self, method: str, predicate=lambda params: True) -> dict:
        """The params of the first notification ``method`` (already received or next) that match."""
        for seen in self.notifications:
            if seen["method"] == method and predicate(seen["params"]):
                self.notifications.remove(seen)
                return seen["params"]
        while True:
            message = self.messages.get(timeout=self.timeout)
            if message.get("method") == method and "id" not in message and predicate(message["params"]):
                return message["params"]
            self._keep(message)

    def _keep(self, message: dict) -> None:
        if "id" in message and "method" in message:  # a request of the server (e.g. registerCapability)
            self.send({"id": message["id"], "result": None})
        elif "method" in message:
            self.notifications.append(message)

    def close(self) -> int:
        try:
            self.request("shutdown", None)
            self.notify("exit", None)
            return self.process.wait(timeout=self.timeout)
        finally:
            if self.process.poll() is None:
                self.process.kill()
            self.process.stdin.close()
