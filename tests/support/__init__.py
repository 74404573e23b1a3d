"""Test support shared by test folders: the loopback chat-completions server."""
