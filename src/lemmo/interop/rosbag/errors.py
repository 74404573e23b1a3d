"""Errors and warnings of ROS bag import and export; each names the bag (or mapping file) and the topic (or field)."""

from __future__ import annotations

from pathlib import Path

from lemmo.errors import LemmoError


class MappingError(LemmoError):
    """A mapping file is missing, not YAML, or does not match the mapping schema."""

    def __init__(self, path: str | Path | None, field: str, problem: str):
        self.path = None if path is None else str(path)
        self.field = field
        self.problem = problem
        super().__init__(f"{self.path or '(mapping)'}: {field}: {problem}")


class BagError(LemmoError):
    """A bag cannot be read or written, or one of its topics does not fit the stream it is mapped to.

    `topic` is the topic name, or '(bag)' / '(output)' for the bag as a whole.
    """

    def __init__(self, path: str | Path, topic: str, problem: str):
        self.path = str(path)
        self.topic = topic
        self.problem = problem
        super().__init__(f"{self.path}: {topic}: {problem}")


class MissingTopicError(BagError):
    """A topic named in the mapping is not in the bag, or has no messages."""


class MessageTypeError(BagError):
    """A mapped topic carries a message type its stream cannot be built from."""


class DefinitionError(LemmoError):
    """A folder of `.msg` definitions (`--msg-dir`) is missing, empty, or holds a file that does not parse."""

    def __init__(self, path: str | Path, problem: str):
        self.path = str(path)
        self.problem = problem
        super().__init__(f"{self.path}: {problem}")


class EncodingError(BagError):
    """An image topic uses a pixel encoding or compression format lemmo does not decode."""


class DisorderError(BagError):
    """Header stamps of a topic do not strictly increase (and the topic's policy is 'error')."""


class BagWarning(UserWarning):
    """Something in a bag was skipped (unmapped topics, dropped out-of-order messages); the text names the topic."""
