"""The fuzzing round's shared parts: each input is tried through `Tally.attempt`, which accepts a result or one of
lemmo's errors (a one-line message naming the file) and fails on anything else; the counts are printed at the end
of the run ("fuzz: N inputs tried, N handled").

Hypothesis runs few examples in the default run (FAST_EXAMPLES) and many behind `-m slow` (LONG_EXAMPLES).
"""

from __future__ import annotations

import importlib.util
import resource
import time
import traceback
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from lemmo.conditions.sandbox.errors import ConditionRejected
from lemmo.errors import LemmoError

FAST_EXAMPLES = 12
LONG_EXAMPLES = 300
EXAMPLES = [
    pytest.param(FAST_EXAMPLES, id="fast"),
    pytest.param(LONG_EXAMPLES, id="long", marks=pytest.mark.slow),
]
MAX_MESSAGE_CHARS = 2000
"""An error message is one line naming the file and field (a sandbox rejection lists one problem a line); it never
prints an expanded input."""
MAX_GROWTH_MB = 4096
"""Peak memory an input may add to the process: the bound lemmo promises (docs/bad_input.md). Load limits keep
claimed sizes far below it; the largest growth the fuzzing found is HDF5's own, 1.6 GB for a damaged global heap
collection (the meta record's storage) before it reports the damage."""
MAX_SECONDS = 60.0
"""Wall time an input may take to be accepted or refused (docs/bad_input.md): no input hangs."""


@dataclass
class Tally:
    """Inputs tried and how each ended, by fuzz target."""

    tried: Counter = field(default_factory=Counter)
    accepted: Counter = field(default_factory=Counter)
    named_errors: Counter = field(default_factory=Counter)
    slowest_s: dict[str, float] = field(default_factory=dict)

    def attempt(
        self, target: str, run: Callable[[], object], source: str | tuple[str, ...] | None = None
    ) -> LemmoError | None:
        """Run one input: return None if it was accepted, the LemmoError if it was refused; any other exception,
        an over-long message, a message naming none of `source`, memory growth or wall time beyond its bound fails the
        test."""
        sources = (source,) if isinstance(source, str) else source
        self.tried[target] += 1
        before, started = _peak_rss_mb(), time.perf_counter()
        try:
            run()
        except LemmoError as err:
            text = str(err)
            assert len(text) <= MAX_MESSAGE_CHARS, f"{target}: error message of {len(text)} chars: {text[:300]}..."
            assert "\n" not in text or isinstance(err, ConditionRejected), f"{target}: not one line: {text[:300]}"
            assert sources is None or any(s in text for s in sources), (
                f"{target}: error names none of {sources}: {text}"
            )
            self.named_errors[target] += 1
            return err
        except Exception:  # noqa: BLE001 - the finding: reported with its traceback
            pytest.fail(f"{target}: not one of lemmo's errors:\n{traceback.format_exc()}")
        finally:
            growth, seconds = _peak_rss_mb() - before, time.perf_counter() - started
            self.slowest_s[target] = max(self.slowest_s.get(target, 0.0), seconds)
            assert growth < MAX_GROWTH_MB, f"{target}: the input grew memory by {growth:.0f} MB"
            assert seconds < MAX_SECONDS, f"{target}: the input took {seconds:.1f} s"
        self.accepted[target] += 1
        return None


def damaged_copy(source: Path, patches: list[tuple[int, bytes]], folder: Path) -> Path:
    """`source` copied into `folder` with each (offset, bytes) patch written over it, its length kept."""
    data = bytearray(source.read_bytes())
    for offset, patch in patches:
        data[offset : offset + len(patch)] = patch
    path = folder / source.name
    path.write_bytes(bytes(data[: source.stat().st_size]))
    return path


def rosbag_writers():
    """The rosbag tests' bag writers (tests/interop/rosbag/conftest.py), loaded under a name of their own."""
    path = Path(__file__).resolve().parents[1] / "interop" / "rosbag" / "conftest.py"
    spec = importlib.util.spec_from_file_location("rosbag_bag_writers", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _peak_rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


_TALLY = Tally()


@pytest.fixture
def tally() -> Tally:
    return _TALLY


def pytest_terminal_summary(terminalreporter) -> None:
    if not _TALLY.tried:
        return
    terminalreporter.section("fuzz")
    for target in sorted(_TALLY.tried):
        terminalreporter.write_line(
            f"{target:28s} tried {_TALLY.tried[target]:5d}  accepted {_TALLY.accepted[target]:5d}  "
            f"named error {_TALLY.named_errors[target]:5d}  slowest {_TALLY.slowest_s[target]:6.2f} s"
        )
    total = sum(_TALLY.tried.values())
    handled = sum(_TALLY.accepted.values()) + sum(_TALLY.named_errors.values())
    terminalreporter.write_line(f"fuzz: {total} inputs tried, {handled} handled")
