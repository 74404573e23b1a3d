"""A firm grasp holds the cable link between the pads with a weld, as many manipulation simulators model grasps.

The cable world welds both hands' firm grips (`cable_world.WELDED`).

Friction alone lets the coarse, light cable links roll and ride up out of the pads when the hand moves the cable
against the table or a clip just seated. So, once a hand squeezes with at least `WELD_GRIP_N` per pad, both pads
touch the cable and the fingers have stopped, the link between the pads is welded to the hand in the pose it has
then (an inactive `mjEQ_WELD` per hand and link, switched on with `eq_active`); the weld is switched off as soon
as the grip is lowered or the hand opens (a light feed grip lets the cable slide). Contacts still press on the pads,
so the tactile signals stay; the wrist F/T still measures the cable's tension, carried through the weld.
What the weld carries is load the pads would carry by friction: `force_on_hand` gives it, and the cable world
reports it on the pads (`CableWorld.pad_loads`).
"""

from __future__ import annotations

import mujoco
import numpy as np

from lemmo.sim.cable import link_name
from lemmo.sim.robot import ImpedanceHand

WELD_GRIP_N = 10.0  # per pad: a grip this firm holds the cable without slip (the feed's 2 N lets it slide)
FINGERS_STILL_M_S = 0.002  # the fingers have closed on the cable
WELD_SOLREF = (0.004, 1.0)  # as stiff as the cable's contacts
WELD_SOLIMP = (0.99, 0.999, 0.0005, 0.5, 2.0)


def grip_weld_name(hand: str, link: int) -> str:
    return f"{hand}_grip{link:02d}"


def add_grip_welds(spec: mujoco.MjSpec, hands: tuple[str, ...], n_links: int) -> None:
    """One inactive weld per hand and cable link (hand body first, so the pose is the link's in the hand frame)."""
    for hand in hands:
        for i in range(n_links):
            eq = spec.add_equality(type=mujoco.mjtEq.mjEQ_WELD, name=grip_weld_name(hand, i), name1=f"{hand}_hand",
                                   name2=link_name(i), objtype=mujoco.mjtObj.mjOBJ_BODY)
            eq.active = False
            eq.solref = list(WELD_SOLREF)
            eq.solimp = list(WELD_SOLIMP)


class GripWelds:
    """Switches each hand's grip weld on and off from its grasp command and the contacts on its pads."""

    def __init__(self, model: mujoco.MjModel, hands: dict[str, ImpedanceHand], n_links: int):
        self.hands = hands
        self.eqs = {h: np.array([model.equality(grip_weld_name(h, i)).id for i in range(n_links)]) for h in hands}
        self.links = np.array([model.body(link_name(i)).id for i in range(n_links)])
        self.hand_body = {h: model.body(f"{h}_hand").id for h in hands}
        self.link_of_geom = {int(g): i for i in range(n_links) for g in np.flatnonzero(model.geom_bodyid == self.links[i])}
        self.held: dict[str, int | None] = {h: None for h in hands}

    def update(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """Weld or release, per hand, for this step."""
        for name, hand in self.hands.items():
            force = hand.command.grasp_force_n
            firm = force is not None and force >= WELD_GRIP_N
            held = self.held[name]
            if held is not None and not firm:
                data.eq_active[self.eqs[name][held]] = 0
                self.held[name] = None
            elif held is None and firm:
                link = self._between_pads(data, hand)
                if link is not None:
                    self._weld(model, data, name, link)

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

    def _weld(self, model: mujoco.MjModel, data: mujoco.MjData, hand: str, link: int) -> None:
        """Weld `link` to `hand` in their current relative pose."""
        body, other = self.hand_body[hand], self.links[link]
        rot = data.xmat[body].reshape(3, 3)
        inverse, relative = np.zeros(4), np.zeros(4)
        mujoco.mju_negQuat(inverse, data.xquat[body])
        mujoco.mju_mulQuat(relative, inverse, data.xquat[other])
        eq = self.eqs[hand][link]
        model.eq_data[eq, :11] = np.r_[np.zeros(3), rot.T @ (data.xpos[other] - data.xpos[body]), relative, 1.0]
        data.eq_active[eq] = 1
        self.held[hand] = link

    def force_on_hand(self, data: mujoco.MjData, hand: str) -> np.ndarray | None:
        """The force (N, world frame) the held link exerts on `hand` through its weld now; None when not welded.

        A weld's first three constraint rows are the world-frame offset of its anchor on the hand from the one on
        the link, with Jacobian J_hand - J_link: the rows' force acts on the hand, and its opposite on the link.
        """
        link = self.held[hand]
        if link is None:
            return None
        eq = self.eqs[hand][link]
        rows = np.flatnonzero((data.efc_type[: data.nefc] == mujoco.mjtConstraint.mjCNSTR_EQUALITY) & (data.efc_id[: data.nefc] == eq))
        return np.array(data.efc_force[rows[:3]]) if len(rows) >= 3 else None
