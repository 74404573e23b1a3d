"""A grasp holds the cable between the pads with an equality constraint, as many manipulation simulators model grasps.

The cable world constrains both hands' grips (`lemmo.tasks.cable.world.WELDED`).

Friction alone lets the coarse, light cable links roll and ride up out of the pads when the hand moves the cable
against the table or a clip just seated. So, once a hand closes on the cable (both pads touch the same link and
the fingers have stopped), the cable is tied to the hand where the pads hold it (inactive equalities per hand and
link, switched on with `eq_active`):

- a **firm** grip (at least `WELD_GRIP_N` per pad) welds the link to the hand in the pose it has then: it holds
  the stretch tension and the insertion push without slip;
- a **light** grip (a feed) connects the cable's centre line to the pads at one point and lets it slide through
  them as friction would: when the cable pulls along the channel between the pads (the hand's x) harder than the
  pads' friction, 2 * mu * grip force, the point slides along the cable at a rate that grows with the excess
  (`SLIP_RATE_M_S_PER_N`), handed on to the neighbouring link at a link's end; past the free end the cable has
  left the hand. Across its axis the cable cannot leave the pads, and it may turn between them.

Opening the hand frees the cable. Contacts still press on the pads, so the tactile signals stay; the wrist F/T still
measures the cable's tension, carried through the constraint. What it carries is load the pads would carry by
friction: `force_on_hand` gives it, and the cable world reports it on the pads (`lemmo.tasks.cable.world.Cable.pad_loads`).
"""

from __future__ import annotations

import mujoco
import numpy as np

from lemmo.sim.robot import ImpedanceHand
from lemmo.tasks.cable.body import link_name

WELD_GRIP_N = 10.0  # per pad: a grip this firm holds the cable without slip (the feed's 2 N lets it slide)
SLIP_RATE_M_S_PER_N = 0.2  # how fast a light grip slides along the cable per newton of pull beyond its friction
MAX_SLIP_M_S = 0.3
SLIP_FILTER_S = 0.01  # the pull is low-passed over this time before it is weighed against friction (no chatter)
FINGERS_STILL_M_S = 0.002  # the fingers have closed on the cable
SOLREF = (0.004, 1.0)  # as stiff as the cable's contacts
SOLIMP = (0.99, 0.999, 0.0005, 0.5, 2.0)
FIRM, LIGHT = "weld", "slide"


def grip_weld_name(hand: str, link: int, mode: str = FIRM) -> str:
    return f"{hand}_grip_{mode}{link:02d}"


def add_grip_welds(spec: mujoco.MjSpec, hands: tuple[str, ...], n_links: int) -> None:
    """Per hand and cable link, an inactive weld (firm grip) and connect (light grip), hand body first."""
    for hand in hands:
        for i in range(n_links):
            for mode, kind in ((FIRM, mujoco.mjtEq.mjEQ_WELD), (LIGHT, mujoco.mjtEq.mjEQ_CONNECT)):
                eq = spec.add_equality(
                    type=kind,
                    name=grip_weld_name(hand, i, mode),
                    name1=f"{hand}_hand",
                    name2=link_name(i),
                    objtype=mujoco.mjtObj.mjOBJ_BODY,
                )
                eq.active = False
                eq.solref = list(SOLREF)
                eq.solimp = list(SOLIMP)


class GripWelds:
    """Switches each hand's grip constraint on, over and off from its grasp command and the contacts on its pads."""

    def __init__(self, model: mujoco.MjModel, hands: dict[str, ImpedanceHand], n_links: int):
        self.hands = hands
        self.eqs = {
            (h, mode): np.array([model.equality(grip_weld_name(h, i, mode)).id for i in range(n_links)])
            for h in hands
            for mode in (FIRM, LIGHT)
        }
        self.links = np.array([model.body(link_name(i)).id for i in range(n_links)])
        self.link_length_m = float(np.linalg.norm(model.body_pos[self.links[1]])) if n_links > 1 else 0.0
        self.hand_body = {h: model.body(f"{h}_hand").id for h in hands}
        self.link_of_geom = {
            int(g): i for i in range(n_links) for g in np.flatnonzero(model.geom_bodyid == self.links[i])
        }
        self.held: dict[str, int | None] = {h: None for h in hands}
        self.mode: dict[str, str] = {h: FIRM for h in hands}
        self.along_m: dict[str, float] = {h: 0.0 for h in hands}  # where the pads hold the held link, from its start
        self.pull_n: dict[str, float] = {h: 0.0 for h in hands}  # the low-passed pull along the cable
        # +1 or -1: which way along the hand's x (the channel between the pads) the cable runs away from its anchor
        self.channel_sign: dict[str, float] = {h: 1.0 for h in hands}

    def update(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """Tie, switch, slide or free, per hand, for this step."""
        for name, hand in self.hands.items():
            force = hand.command.grasp_force_n
            held = self.held[name]
            if force is None:
                if held is not None:
                    self._free(data, name)
                continue
            mode = FIRM if force >= WELD_GRIP_N else LIGHT
            if held is None:
                link = self._between_pads(data, hand)
                if link is not None:
                    self._tie(model, data, name, link, mode)
                    self._orient_channel(data, name, link)
            elif mode != self.mode[name]:
                self._free(data, name)
                self._tie(model, data, name, held, mode)
                self._orient_channel(data, name, held)
            elif mode == LIGHT:
                self._slide(model, data, name, 2.0 * hand.spec.pad_friction * force)

    def _between_pads(self, data: mujoco.MjData, hand: ImpedanceHand) -> int | None:
        """The cable link both pads touch (the one nearest the TCP), once the fingers have stopped closing."""
        if np.abs(data.qvel[hand.ids.finger_dofs]).max() > FINGERS_STILL_M_S:
            return None
        touched: dict[str, set[int]] = {f: set() for f in hand.ids.pad_geoms}
        pads = {g: f for f, g in hand.ids.pad_geoms.items()}
        for g1, g2 in data.contact.geom[: data.ncon]:
            for pad, other in ((g1, g2), (g2, g1)):
                if int(pad) in pads and int(other) in self.link_of_geom:
                    touched[pads[int(pad)]].add(self.link_of_geom[int(other)])
        both = set.intersection(*touched.values())
        if not both:
            return None
        tcp = hand.tcp_position(data)
        return min(both, key=lambda i: float(np.linalg.norm(data.xipos[self.links[i]] - tcp)))

    def _tie(self, model: mujoco.MjModel, data: mujoco.MjData, hand: str, link: int, mode: str) -> None:
        """Tie `link` to `hand` where the pads hold it now: welded in its current relative pose, or connected at the
        point of its centre line nearest the TCP."""
        body, other = self.hand_body[hand], self.links[link]
        rot = data.xmat[body].reshape(3, 3)
        axis = data.xmat[other].reshape(3, 3)[:, 0]  # the link's x: along the cable, away from its anchor
        tcp = data.site_xpos[self.hands[hand].ids.tcp_site]
        along = float(np.clip((tcp - data.xpos[other]) @ axis, 0.0, self.link_length_m))
        eq = self.eqs[hand, mode][link]
        if mode == FIRM:
            inverse, relative = np.zeros(4), np.zeros(4)
            mujoco.mju_negQuat(inverse, data.xquat[body])
            mujoco.mju_mulQuat(relative, inverse, data.xquat[other])
            model.eq_data[eq, :11] = np.r_[np.zeros(3), rot.T @ (data.xpos[other] - data.xpos[body]), relative, 1.0]
        else:
            point = data.xpos[other] + along * axis
            model.eq_data[eq, :6] = np.r_[rot.T @ (point - data.xpos[body]), along, 0.0, 0.0]
        data.eq_active[eq] = 1
        self.held[hand], self.mode[hand], self.along_m[hand] = link, mode, along

    def _orient_channel(self, data: mujoco.MjData, hand: str, link: int) -> None:
        """Which way the cable runs through the pads, from the link the hand closed on (kept while it slides on)."""
        channel = data.xmat[self.hand_body[hand]].reshape(3, 3)[:, 0]
        self.channel_sign[hand] = 1.0 if channel @ data.xmat[self.links[link]].reshape(3, 3)[:, 0] >= 0.0 else -1.0

    def _free(self, data: mujoco.MjData, hand: str) -> None:
        data.eq_active[self.eqs[hand, self.mode[hand]][self.held[hand]]] = 0
        self.held[hand] = None

    def _slide(self, model: mujoco.MjModel, data: mujoco.MjData, hand: str, friction_n: float) -> None:
        """Move the light grip's point along the cable when the cable's pull along it exceeds `friction_n`."""
        link = self.held[hand]
        pull = self.force_on_hand(data, hand)
        if pull is None:
            return
        # Friction acts along the channel between the pads, whichever way the held link has turned at the grip point.
        channel = self.channel_sign[hand] * data.xmat[self.hand_body[hand]].reshape(3, 3)[:, 0]
        alpha = min(1.0, model.opt.timestep / SLIP_FILTER_S)
        self.pull_n[hand] += alpha * (float(pull @ channel) - self.pull_n[hand])
        along = self.pull_n[hand]  # < 0: the cable pulls the hand towards its anchor, so the pads slide away from it
        excess = abs(along) - friction_n
        if excess <= 0.0:
            return
        step = min(MAX_SLIP_M_S, SLIP_RATE_M_S_PER_N * excess) * model.opt.timestep * (1.0 if along < 0 else -1.0)
        s = self.along_m[hand] + step
        if 0.0 <= s <= self.link_length_m:
            model.eq_data[self.eqs[hand, LIGHT][link], 3] = s
            self.along_m[hand] = s
            return
        self._free(data, hand)
        nxt = link + (1 if s > 0.0 else -1)
        if 0 <= nxt < len(self.links):  # hand on to the neighbour; past the free end the cable has left the hand
            self._tie(model, data, hand, nxt, LIGHT)

    def force_on_hand(self, data: mujoco.MjData, hand: str) -> np.ndarray | None:
        """The force (N, world frame) the held link exerts on `hand` through its constraint now; None when free.

        A weld's or connect's first three constraint rows are the world-frame offset of its anchor on the hand from
        the one on the link, with Jacobian J_hand - J_link: the rows' force acts on the hand, its opposite on the link.
        """
        link = self.held[hand]
        if link is None:
            return None
        eq = self.eqs[hand, self.mode[hand]][link]
        rows = np.flatnonzero(data.efc_id[: data.ne] == eq)  # MuJoCo puts the equality rows first, `ne` of them
        return np.array(data.efc_force[rows[:3]]) if len(rows) >= 3 else None
