"""The usage ledger: tokens, images, requests, cache hits and latency per reasoning stage, with a total."""

from __future__ import annotations

from dataclasses import asdict, dataclass, fields


@dataclass
class StageUsage:
    """What one stage (or the total) cost. `requests` counts HTTP requests made, retries and repairs included;
    `latency_s` is the wall time spent waiting on the endpoint, backoff included; cache hits cost neither."""

    prompt_tokens: int = 0
    completion_tokens: int = 0
    images: int = 0
    requests: int = 0
    retries: int = 0
    repairs: int = 0
    cache_hits: int = 0
    latency_s: float = 0.0

    def add(self, other: StageUsage) -> None:
        for f in fields(self):
            setattr(self, f.name, getattr(self, f.name) + getattr(other, f.name))


class UsageLedger:
    """Usage per stage name, in the order stages first appeared."""

    def __init__(self) -> None:
        self._stages: dict[str, StageUsage] = {}

    def stage(self, name: str) -> StageUsage:
        """The (mutable) record of `name`, created empty on first use."""
        return self._stages.setdefault(name, StageUsage())

    @property
    def stages(self) -> dict[str, StageUsage]:
        return dict(self._stages)

    def total(self) -> StageUsage:
        total = StageUsage()
        for usage in self._stages.values():
            total.add(usage)
        return total

    def as_dict(self) -> dict:
        """Plain data for a JSON artifact: {"stages": {name: {...}}, "total": {...}}."""
        return {"stages": {name: asdict(u) for name, u in self._stages.items()}, "total": asdict(self.total())}
