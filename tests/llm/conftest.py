"""The loopback chat-completions server as a fixture."""

from __future__ import annotations

import pytest

from support.chat_server import ChatServer


@pytest.fixture
def chat_server():
    """A started `ChatServer` on 127.0.0.1; script its replies with `chat_server.script(...)`."""
    with ChatServer() as server:
        yield server
