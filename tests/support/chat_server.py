"""A real HTTP server on loopback that speaks the chat-completions protocol, scripted reply by reply.

Tests queue `Reply`s (an answer, an HTTP error, a slow answer) and read back every `RecordedRequest` exactly as it
arrived (headers and JSON body). It runs on 127.0.0.1 with an ephemeral port, one thread per request, so a client
that timed out on a slow reply can retry while the slow handler is still asleep.
"""

from __future__ import annotations

import json
import threading
import time
from collections import deque
from dataclasses import dataclass, field
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

CHAT_PATH = "/v1/chat/completions"


@dataclass(frozen=True)
class Reply:
    """What the server answers to one request."""

    status: int = 200
    content: str | None = None
    error: str | None = None
    headers: dict[str, str] = field(default_factory=dict)
    delay_s: float = 0.0
    prompt_tokens: int = 11
    completion_tokens: int = 7
    finish_reason: str = "stop"
    raw_body: str | None = None
    trickle_s: float = 0.0  # send the body one byte every trickle_s seconds

    @classmethod
    def answer(cls, content: str | dict, **kwargs) -> Reply:
        """A 200 with this assistant message (a dict is sent as its JSON text)."""
        return cls(content=content if isinstance(content, str) else json.dumps(content), **kwargs)

    @classmethod
    def raw(cls, body: str, status: int = 200) -> Reply:
        """This body exactly, as a broken server might send it."""
        return cls(status=status, raw_body=body)

    @classmethod
    def failure(cls, status: int, message: str, **kwargs) -> Reply:
        """An HTTP error with an OpenAI-style error body."""
        return cls(status=status, error=message, **kwargs)


@dataclass(frozen=True)
class RecordedRequest:
    """One request as it arrived; header names lower-cased (HTTP header names are case-insensitive)."""

    method: str
    path: str
    headers: dict[str, str]
    body: dict


class ChatServer:
    """Start with `with ChatServer() as server:`; `server.base_url` is what a client is given."""

    def __init__(self) -> None:
        self.requests: list[RecordedRequest] = []
        self._replies: deque[Reply] = deque()
        self._lock = threading.Lock()
        self.stopped = threading.Event()
        self._httpd = ThreadingHTTPServer(("127.0.0.1", 0), _handler(self))
        self._httpd.daemon_threads = True
        self._thread = threading.Thread(
            target=self._httpd.serve_forever, kwargs={"poll_interval": 0.02}, name="chat-server", daemon=True
        )

    @property
    def base_url(self) -> str:
        return f"http://127.0.0.1:{self._httpd.server_address[1]}/v1"

    def script(self, *replies: Reply) -> None:
        """Queue replies; each request takes the next one. With none left the server answers 418."""
        with self._lock:
            self._replies.extend(replies)

    @property
    def pending(self) -> int:
        with self._lock:
            return len(self._replies)

    def __enter__(self) -> ChatServer:
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.stopped.set()
        self._httpd.shutdown()
        self._httpd.server_close()
        self._thread.join(timeout=5)

    def _take(self, request: RecordedRequest) -> Reply:
        with self._lock:
            self.requests.append(request)
            if request.path != CHAT_PATH:
                return Reply.failure(404, f"no route {request.path}")
            return self._replies.popleft() if self._replies else Reply.failure(418, "no scripted reply left")


def _handler(server: ChatServer) -> type[BaseHTTPRequestHandler]:
    class Handler(BaseHTTPRequestHandler):
        protocol_version = "HTTP/1.1"

        def do_POST(self) -> None:  # noqa: N802 - the http.server hook name
            raw = self.rfile.read(int(self.headers.get("Content-Length", 0)))
            body = json.loads(raw) if raw else {}
            headers = {name.lower(): value for name, value in self.headers.items()}
            reply = server._take(RecordedRequest("POST", self.path, headers, body))
            if reply.delay_s:
                time.sleep(reply.delay_s)
            payload = _payload(reply, body.get("model", ""))
            try:
                self.send_response(reply.status)
                self.send_header("Content-Type", "application/json")
                self.send_header("Content-Length", str(len(payload)))
                for name, value in reply.headers.items():
                    self.send_header(name, value)
                self.end_headers()
                if reply.trickle_s:
                    for k in range(len(payload)):
                        if server.stopped.is_set():
                            return
                        self.wfile.write(payload[k : k + 1])
                        self.wfile.flush()
                        time.sleep(reply.trickle_s)
                else:
                    self.wfile.write(payload)
            except (BrokenPipeError, ConnectionResetError):
                pass  # the client gave up waiting (a timeout test)

        def log_message(self, format: str, *args: object) -> None:  # noqa: A002 - the http.server signature
            pass

    return Handler


def _payload(reply: Reply, model: str) -> bytes:
    if reply.raw_body is not None:
        return reply.raw_body.encode()
    if reply.status != 200:
        return json.dumps(
            {"error": {"message": reply.error, "type": "invalid_request_error", "param": None, "code": None}}
        ).encode()
    return json.dumps(
        {
            "id": "chatcmpl-test",
            "object": "chat.completion",
            "created": 0,
            "model": model,
            "choices": [
                {
                    "index": 0,
                    "message": {"role": "assistant", "content": reply.content},
                    "finish_reason": reply.finish_reason,
                }
            ],
            "usage": {
                "prompt_tokens": reply.prompt_tokens,
                "completion_tokens": reply.completion_tokens,
                "total_tokens": reply.prompt_tokens + reply.completion_tokens,
            },
        }
    ).encode()
