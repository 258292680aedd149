"""What it means for a move or a push to be done, as a distance to go [m].

Both goals are real distances (0 exactly when reached), so a control planner
(KPIECE1) can rank its closest samples and OMPL's goal region test
``d < threshold`` with a small positive threshold decides success.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from physplan.models import ConvexShape, Disc, Region, World, penetration_depth, point_polygon_distance, shape_at

__all__ = ["MoveGoal", "PushGoal"]


class MoveGoal:
    """The robot's centre inside the target region.

    :param region: the region to enter.
    """

    def __init__(self, region: Region) -> None:
        self.region = region
        self._disc = region.shape if isinstance(region.shape, Disc) else None
        self._polygon = shape_at(region.shape, region.pose)

    def distance(self, x: float, y: float) -> float:
        """Distance [m] from the robot's centre (x, y) to the region; 0 inside."""
        if self._disc is not None:
            return max(0.0, math.hypot(x - self.region.pose.x, y - self.region.pose.y) - self._disc.radius)
        return point_polygon_distance(x, y, self._polygon)


class PushGoal:
    """The pushed object's footprint overlaps none of the critical regions.

    :param world: the world (for the object's shape).
    :param obj: name of the pushed object.
    :param critical: the regions it must leave.
    """

    def __init__(self, world: World, obj: str, critical: Sequence[str]) -> None:
        self.object = world.movable[world.movable_index(obj)]
        self._shape = ConvexShape(self.object.shape)
        self._regions = tuple(shape_at(world.region(name).shape, world.region(name).pose) for name in critical)

    def distance(self, x: float, y: float, yaw: float) -> float:
        """Sum over the critical regions of the penetration depth [m] of the object at (x, y, yaw)."""
        body = self._shape.placed(x, y, yaw)
        return sum(penetration_depth(body, region) for region in self._regions)
