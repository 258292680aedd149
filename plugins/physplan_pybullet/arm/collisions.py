"""Collision queries of the arm (and what it holds) against a scene, with a clearance margin.

A configuration is *free* when every moving arm link, and the held object,
stays at least ``margin`` [m] away from every scene body that is not
ignored, and no two arm links more than two links apart along the chain come
within ``self_margin``. Closer pairs (a link and its neighbours) always touch
in Panda's meshes and are never checked; nor is the base link, which never
moves (whatever it stands on is not a collision of a motion). Bodies in
``touch`` may be touched by the fingers only.

A query teleports the arm and the held object: run queries inside a scene
snapshot (:meth:`~physplan_pybullet.arm.scene.Scene.save` / ``restore``).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from physplan_pybullet.arm.arm import PandaArm
from physplan_pybullet.arm.poses import Pose
from physplan_pybullet.engine import pybullet

__all__ = ["Attachment", "CollisionChecker"]


@dataclass(frozen=True)
class Attachment:
    """A body carried rigidly by the hand.

    :ivar body: its name in the scene.
    :ivar object_in_tool: its link frame in the arm's tool (grasp-target) frame.
    """

    body: str
    object_in_tool: Pose


class CollisionChecker:
    """Collision test of arm configurations; counts its queries in :attr:`checks`.

    :param arm: the arm; its scene holds the obstacles.
    :param margin: clearance [m] required between the arm (and held body) and the scene.
    :param ignore: scene bodies the arm may touch.
    :param touch: scene bodies only the fingers may touch (the object about to be grasped or just released:
        the palm and the rest of the arm keep the margin from it).
    :param attached: a body moving with the hand, or None.
    :param attached_ignore: scene bodies the held body may touch (its support while it is lifted off).
    :param fingers: finger openings [m] during the motion (the fingers' state now when None).
    :param self_margin: clearance [m] between arm links far apart along the chain.
    """

    def __init__(
        self,
        arm: PandaArm,
        *,
        margin: float = 0.01,
        ignore: Iterable[str] = (),
        touch: Iterable[str] = (),
        attached: Attachment | None = None,
        attached_ignore: Iterable[str] = (),
        fingers: Sequence[float] | None = None,
        self_margin: float = 0.002,
    ) -> None:
        self.arm = arm
        self.scene = arm.scene
        self.margin = float(margin)
        self.self_margin = float(self_margin)
        self.attached = attached
        self.fingers = tuple(fingers) if fingers is not None else arm.finger_positions()
        self.checks = 0
        scene = self.scene
        c = scene.client
        skip = set(ignore)
        self._held_uid = scene.body_id(attached.body) if attached is not None else -1
        self._held_home: tuple[Sequence[float], Sequence[float]] = ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))
        self._held_com_in_tool: tuple[Sequence[float], Sequence[float]] = self._held_home
        if attached is not None:
            skip.add(attached.body)
            home = scene.com_pose(attached.body)
            self._held_home = (home.position, home.orientation)
            com = attached.object_in_tool @ scene.com_offset(attached.body)
            self._held_com_in_tool = (com.position, com.orientation)
        self._obstacles = [(scene.body_id(name), name) for name in scene.names if name not in skip]
        touched = set(touch)
        # Per obstacle, the arm links whose closeness to it does not count: always the base (it never
        # moves, so whatever it stands on is not a collision of the motion), the fingers for ``touch``.
        hand_tips = {-1, *arm.finger_links}
        self._exempt = [hand_tips if name in touched else {-1} for _, name in self._obstacles]
        held_skip = set(attached_ignore) | skip
        self._held_obstacles = [(scene.body_id(name), name) for name in scene.names if name not in held_skip]
        # Obstacles do not move during a query: their boxes are read once.
        boxes = [pybullet.getAABB(uid, -1, physicsClientId=c) for uid, _ in self._obstacles]
        self._low = np.array([b[0] for b in boxes]).reshape(-1, 3) - self.margin
        self._high = np.array([b[1] for b in boxes]).reshape(-1, 3) + self.margin
        held_boxes = [pybullet.getAABB(uid, -1, physicsClientId=c) for uid, _ in self._held_obstacles]
        self._held_low = np.array([b[0] for b in held_boxes]).reshape(-1, 3) - self.margin
        self._held_high = np.array([b[1] for b in held_boxes]).reshape(-1, 3) + self.margin
        depth = _geometry_depths(arm)
        self._links = sorted(depth)
        fingers_set = set(arm.finger_links)
        self._self_pairs = [
            (a, b)
            for a in self._links
            for b in self._links
            if a < b and abs(depth[a] - depth[b]) >= 3 and not (a in fingers_set and b in fingers_set)
        ]
        row = {link: k for k, link in enumerate(self._links)}
        self._pair_mask = np.zeros((len(self._links), len(self._links)), dtype=bool)
        for a, b in self._self_pairs:
            self._pair_mask[row[a], row[b]] = True
        # The held body may touch the hand and fingers that hold it.
        hand_side = {arm.hand_link, *arm.finger_links}
        self._held_rows = np.array([row[link] for link in self._links if link not in hand_side], dtype=np.int64)

    def _set(self, q: Sequence[float]) -> None:
        arm = self.arm
        arm.set_configuration(q, self.fingers)
        if self.attached is not None:
            # Raw transforms: this runs for every check, and Pose objects validate themselves.
            c = self.scene.client
            tool = pybullet.getLinkState(arm.uid, arm.tool_link, computeForwardKinematics=True, physicsClientId=c)
            position, orientation = pybullet.multiplyTransforms(tool[4], tool[5], *self._held_com_in_tool)
            pybullet.resetBasePositionAndOrientation(self._held_uid, position, orientation, physicsClientId=c)

    def __call__(self, q: Sequence[float]) -> bool:
        """Whether configuration ``q`` [rad] (7) is free."""
        return not self.collision(q)

    def collision(self, q: Sequence[float]) -> str:
        """'' when ``q`` is free, otherwise the first collision found, named ("panda_hand within 4.1 mm of 'table'").

        The held body is put back where it was when the checker was made, so
        that checkers sharing a scene never see each other's teleports.
        """
        self.checks += 1
        self._set(q)
        if self.attached is None:
            return self._collision()
        try:
            return self._collision()
        finally:
            pybullet.resetBasePositionAndOrientation(
                self._held_uid, *self._held_home, physicsClientId=self.scene.client
            )

    def _collision(self) -> str:
        c = self.scene.client
        uid = self.arm.uid
        closest = pybullet.getClosestPoints
        aabb = pybullet.getAABB
        boxes = np.array([aabb(uid, link, physicsClientId=c) for link in self._links])
        lo, hi = boxes[:, 0], boxes[:, 1]
        low, high = lo.min(axis=0), hi.max(axis=0)
        near = np.nonzero(((self._low <= high) & (self._high >= low)).all(axis=1))[0]
        for k in near.tolist():
            body, name = self._obstacles[k]
            exempt = self._exempt[k]
            points = [p for p in closest(uid, body, self.margin, physicsClientId=c) if p[3] not in exempt]
            if points:
                point = min(points, key=lambda p: p[8])
                return f"{self.arm.link_names[point[3]]} within {point[8] * 1000:.1f} mm of {name!r}"
        m = self.self_margin
        # Every pair of link boxes at once; only the pairs that overlap go to the narrow phase.
        overlap = (lo[:, None, :] <= hi[None, :, :] + m).all(axis=2)
        candidates = np.nonzero(overlap & overlap.T & self._pair_mask)
        links = self._links
        for i, j in zip(candidates[0].tolist(), candidates[1].tolist(), strict=True):
            first, second = links[i], links[j]
            if closest(uid, uid, m, linkIndexA=first, linkIndexB=second, physicsClientId=c):
                names = self.arm.link_names
                return f"{names[first]} touches {names[second]}"
        if self.attached is not None:
            return self._held_collision(boxes)
        return ""

    def _held_collision(self, boxes: npt.NDArray[np.float64]) -> str:
        c = self.scene.client
        held = self._held_uid
        closest = pybullet.getClosestPoints
        low, high = pybullet.getAABB(held, -1, physicsClientId=c)
        lo, hi = np.array(low), np.array(high)
        near = np.nonzero(np.all(self._held_low <= hi, axis=1) & np.all(self._held_high >= lo, axis=1))[0]
        assert self.attached is not None
        for k in near.tolist():
            body, name = self._held_obstacles[k]
            points = closest(held, body, self.margin, physicsClientId=c)
            if points:
                distance = min(p[8] for p in points)
                return f"held {self.attached.body!r} within {distance * 1000:.1f} mm of {name!r}"
        m = self.margin
        rows = self._held_rows
        near_links = np.all(boxes[rows, 0] <= hi + m, axis=1) & np.all(boxes[rows, 1] >= lo - m, axis=1)
        for k in np.nonzero(near_links)[0].tolist():
            link = self._links[rows[k]]
            if closest(held, self.arm.uid, m, linkIndexB=link, physicsClientId=c):
                return f"held {self.attached.body!r} within {m * 1000:.0f} mm of {self.arm.link_names[link]}"
        return ""


def _geometry_depths(arm: PandaArm) -> dict[int, int]:
    """Each arm link that has a collision shape (base: -1) → how many such links lie on its chain to the base.

    Links without geometry (the flange, the grasp target) do not count, so the
    hand is a neighbour of the last arm link and both fingers sit one below the hand.
    """
    c = arm.scene.client
    count = pybullet.getNumJoints(arm.uid, physicsClientId=c)
    parent = {j: int(pybullet.getJointInfo(arm.uid, j, physicsClientId=c)[16]) for j in range(count)}
    has = {link: bool(pybullet.getCollisionShapeData(arm.uid, link, physicsClientId=c)) for link in [-1, *parent]}
    depths: dict[int, int] = {}
    for link in [-1, *parent]:
        if not has[link]:
            continue
        depth, walk = 0, link
        while walk != -1:
            walk = parent[walk]
            depth += has[walk]
        depths[link] = depth
    return depths
