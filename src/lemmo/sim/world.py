"""The physics loop shared by every simulated task: model, hands, sensors at their rates, listeners for samples.

A task's world is composed from entities (`lemmo.sim.builder`: the rig's hands, camera and table, the task's props);
`SimWorld` steps it. Every physics step applies each hand's impedance law; sensors are decimated to their own rates
and each sample goes to the listeners (a recorder, a bridge) as a `Sample`, the wrench samples also to the wrench
listeners (a robot's perception, which reads nothing else: without other listeners no other sample is made). Only
`sim/` sees this class.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import mujoco
import numpy as np

from lemmo.sim.robot import FINGERS, ImpedanceHand
from lemmo.sim.sensors import Rate, WrenchSensor, pad_load
from lemmo.sim.tactile import PadLoad


@dataclass(frozen=True)
class SensorRates:
    """Nominal sensor rates, Hz (the rig's: Bota SensOne, GelSight Mini, RealSense, Franka state)."""

    wrench_hz: float = 500.0
    state_hz: float = 100.0  # gripper width and end-effector pose
    tactile_hz: float = 25.0
    camera_hz: float = 10.0


@dataclass
class Sample:
    """One sensor sample: the demonstration stream it belongs to, its time and its fields."""

    stream: str
    t_s: float
    fields: dict[str, np.ndarray | PadLoad] = field(default_factory=dict)


Listener = Callable[[Sample], None]


class SimWorld:
    """Steps a compiled model with its hands under impedance control and publishes sensor samples."""

    def __init__(
        self,
        model: mujoco.MjModel,
        hands: dict[str, ImpedanceHand],
        wrench_sensors: dict[str, WrenchSensor],
        rates: SensorRates = SensorRates(),
    ):
        self.model = model
        self.data = mujoco.MjData(model)
        self.hands = hands
        self.wrench_sensors = wrench_sensors
        self.rates = rates
        dt = model.opt.timestep
        self._wrench_rate = Rate.of(rates.wrench_hz, dt)
        self._state_rate = Rate.of(rates.state_hz, dt)
        self._tactile_rate = Rate.of(rates.tactile_hz, dt)
        self._camera_rate = Rate.of(rates.camera_hz, dt)
        self.step_count = 0
        self.listeners: list[Listener] = []
        self.wrench_listeners: list[Listener] = []
        self.camera_listeners: list[Listener] = []
        self.tactile_enabled = False
        mujoco.mj_forward(model, self.data)
        for hand in hands.values():
            hand.hold_current(self.data)

    @property
    def t_s(self) -> float:
        return float(self.data.time)

    def rate_hz(self, kind: str) -> float:
        """Actual rate of 'wrench', 'state', 'tactile' or 'camera' after decimation."""
        return {
            "wrench": self._wrench_rate,
            "state": self._state_rate,
            "tactile": self._tactile_rate,
            "camera": self._camera_rate,
        }[kind].hz(self.model.opt.timestep)

    def step(self) -> bool:
        """One physics step; returns True when a wrench sample was published this step."""
        model, data = self.model, self.data
        for hand in self.hands.values():
            hand.apply(model, data)
        t_before = data.time
        mujoco.mj_step(model, data)
        if data.time <= t_before:  # MuJoCo resets diverged data (a bad position, velocity or acceleration)
            raise FloatingPointError(f"simulation diverged at t = {t_before:.3f} s (MuJoCo reset its data)")
        self.step_count += 1
        k = self.step_count
        t = float(data.time)
        wrench_due = self._wrench_rate.due(k)
        if wrench_due and (self.listeners or self.wrench_listeners):
            for name, sensor in self.wrench_sensors.items():
                sample = Sample(f"wrench/{name}", t, {"wrench": sensor.read(data)})
                for listener in self.wrench_listeners:
                    listener(sample)
                self._publish(sample)
        if self.listeners:
            self._publish_state_and_tactile(k, t)
        if self.camera_listeners and self._camera_rate.due(k):
            for listener in self.camera_listeners:
                listener(Sample("camera", t))
        return wrench_due

    def _publish_state_and_tactile(self, k: int, t: float) -> None:
        """The gripper, pose and tactile samples due at step `k` (time `t`), for the general listeners."""
        if self._state_rate.due(k):
            for name, hand in self.hands.items():
                cmd = hand.command
                command_width = 0.0 if cmd.grasp_force_n is not None else cmd.width_m
                self._publish(
                    Sample(
                        f"gripper/{name}",
                        t,
                        {"width_m": np.float64(hand.width_m(self.data)), "command_width_m": np.float64(command_width)},
                    )
                )
                self._publish(Sample(f"ee_pose/{name}", t, {"pose": hand.pose(self.data).as_array()}))
        if self.tactile_enabled and self._tactile_rate.due(k):
            for name, hand in self.hands.items():
                for finger, load in self.pad_loads(hand).items():
                    self._publish(Sample(f"tactile/{name}/{finger}", t, {"load": load}))

    def pad_loads(self, hand: ImpedanceHand) -> dict[str, PadLoad]:
        """The load on each gel pad of `hand` now, from its contacts (a `ComposedWorld`'s props may refine it)."""
        return {f: pad_load(self.model, self.data, hand.ids.pad_geoms[f], hand.ids.pad_sites[f]) for f in FINGERS}

    def _publish(self, sample: Sample) -> None:
        for listener in self.listeners:
            listener(sample)

    def run(self, duration_s: float) -> None:
        """Step for `duration_s` with the hands holding their commands."""
        for _ in range(int(round(duration_s / self.model.opt.timestep))):
            self.step()
