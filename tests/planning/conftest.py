"""Fixtures of the planning tests (the plans themselves are built in `fixtures`)."""

from __future__ import annotations

import pytest

from planning.fixtures import cable_demo_plan


@pytest.fixture
def demo_plan():
    return cable_demo_plan()


@pytest.fixture
def chat_server():
    """The loopback chat-completions server (tests/support), scripted reply by reply."""
    from support.chat_server import ChatServer

    with ChatServer() as server:
        yield server
