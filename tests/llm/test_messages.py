"""Messages in the chat-completions wire format; images as PNG data URLs with their colours intact."""

from __future__ import annotations

import base64

import cv2
import numpy as np
import pytest

from lemmo.llm import LLMError, Message, assistant, image_data_url, system, user


def png_of(url: str) -> bytes:
    head, data = url.split(",", 1)
    assert head == "data:image/png;base64"
    return base64.b64decode(data)


def test_an_rgb_array_becomes_a_png_that_decodes_to_the_same_pixels():
    rgb = np.zeros((6, 9, 3), np.uint8)
    rgb[..., 0] = 200  # red in RGB order
    rgb[2, 3] = (1, 2, 3)
    decoded = cv2.imdecode(np.frombuffer(png_of(image_data_url(rgb)), np.uint8), cv2.IMREAD_COLOR)
    np.testing.assert_array_equal(cv2.cvtColor(decoded, cv2.COLOR_BGR2RGB), rgb)


def test_a_grey_array_and_png_bytes_are_accepted():
    grey = np.arange(20, dtype=np.uint8).reshape(4, 5)
    decoded = cv2.imdecode(np.frombuffer(png_of(image_data_url(grey)), np.uint8), cv2.IMREAD_UNCHANGED)
    np.testing.assert_array_equal(decoded, grey)
    png = cv2.imencode(".png", grey)[1].tobytes()
    assert png_of(image_data_url(png)) == png  # sent byte for byte


@pytest.mark.parametrize(
    "image,message",
    [
        (np.zeros((4, 4, 3), np.float32), "dtype float32"),
        (np.zeros((4, 4, 4), np.uint8), r"shape \(4, 4, 4\)"),
        (np.zeros((0, 4, 3), np.uint8), "empty"),
        (b"\xff\xd8\xff\xe0 a jpeg", "not a PNG"),
        ("frame.png", "is a str"),
    ],
)
def test_a_bad_image_is_an_error_saying_what_is_expected(image, message):
    with pytest.raises(LLMError, match=message):
        image_data_url(image)


def test_text_only_messages_are_plain_strings_and_images_become_parts_in_order():
    assert system("frame").to_wire() == {"role": "system", "content": "frame"}
    assert assistant("{}").to_wire() == {"role": "assistant", "content": "{}"}
    a, b = np.zeros((2, 2, 3), np.uint8), np.full((2, 2, 3), 255, np.uint8)
    wire = user("two frames", a, b).to_wire()
    assert wire["role"] == "user" and wire["content"][0] == {"type": "text", "text": "two frames"}
    assert [p["image_url"]["url"] for p in wire["content"][1:]] == [image_data_url(a), image_data_url(b)]


def test_a_message_is_hashable_data():
    assert user("x", np.zeros((2, 2, 3), np.uint8)) == user("x", np.zeros((2, 2, 3), np.uint8))
    assert hash(Message("user", "x")) == hash(Message("user", "x"))
