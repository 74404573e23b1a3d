"""Chat messages with text and images, in the chat-completions wire format; images travel as PNG data URLs."""

from __future__ import annotations

import base64
from dataclasses import dataclass
from typing import Literal

import cv2
import numpy as np

from lemmo.llm.errors import LLMError

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
Image = np.ndarray | bytes
"""An RGB image as uint8 HxWx3 (or HxW grey), or the bytes of a PNG file."""


def image_data_url(image: Image) -> str:
    """`data:image/png;base64,...` for an RGB uint8 array (encoded with OpenCV) or PNG bytes (sent as they are)."""
    if isinstance(image, bytes | bytearray):
        if not bytes(image[:8]) == PNG_SIGNATURE:
            raise LLMError(
                f"image bytes are not a PNG file (they start {bytes(image[:8])!r}); expected PNG bytes "
                f"or a uint8 HxWx3 RGB array"
            )
        png = bytes(image)
    elif isinstance(image, np.ndarray):
        if image.dtype != np.uint8 or not (image.ndim == 2 or (image.ndim == 3 and image.shape[2] == 3)):
            raise LLMError(
                f"image array has dtype {image.dtype} and shape {image.shape}; expected uint8 HxWx3 (RGB) or HxW"
            )
        if image.size == 0:
            raise LLMError(f"image array is empty (shape {image.shape})")
        bgr = image if image.ndim == 2 else cv2.cvtColor(np.ascontiguousarray(image), cv2.COLOR_RGB2BGR)
        ok, encoded = cv2.imencode(".png", bgr)
        if not ok:
            raise LLMError(f"OpenCV could not encode an image of shape {image.shape} as PNG")
        png = encoded.tobytes()
    else:
        raise LLMError(f"image is a {type(image).__name__}; expected a uint8 HxWx3 RGB array or PNG bytes")
    return "data:image/png;base64," + base64.b64encode(png).decode("ascii")


@dataclass(frozen=True)
class Message:
    """One chat message: a role, its text and any images (already data URLs, so a message hashes and caches)."""

    role: Literal["system", "user", "assistant"]
    text: str
    image_urls: tuple[str, ...] = ()

    def to_wire(self) -> dict:
        """The chat-completions form: plain text content, or text and image_url parts when there are images."""
        if not self.image_urls:
            return {"role": self.role, "content": self.text}
        parts: list[dict] = [{"type": "text", "text": self.text}]
        parts += [{"type": "image_url", "image_url": {"url": url}} for url in self.image_urls]
        return {"role": self.role, "content": parts}


def system(text: str) -> Message:
    """The instructions that frame a stage."""
    return Message("system", text)


def user(text: str, *images: Image) -> Message:
    """A user turn: text, then images in the order given (key frames, plots)."""
    return Message("user", text, tuple(image_data_url(image) for image in images))


def assistant(text: str) -> Message:
    """A previous model answer (used by the repair round)."""
    return Message("assistant", text)
