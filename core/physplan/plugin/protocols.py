"""What each kind of component must do. Plugins implement these structurally.

The main protocol of each kind is what :meth:`physplan.Component.create` checks
the built object against. The small optional protocols (:class:`PairLoader`,
:class:`GraphPlanner`, :class:`CountingPlanner`, :class:`Closeable`,
:class:`SizedExecutor`) are extra
abilities the core uses when a component has them; a component that declares
the matching capability must implement the matching protocol.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator, Sequence
from concurrent.futures import Future
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol, TypeVar, runtime_checkable

if TYPE_CHECKING:
    import numpy as np
    import numpy.typing as npt

    from physplan.models import (
        ActionOutcome,
        CostSchema,
        Domain,
        KindSpec,
        MotionRequest,
        Override,
        PlanEvaluation,
        PlanLimits,
        PlanStatus,
        Problem,
        Ranking,
        Scenario,
        Scene,
        StepLog,
        TaskPlan,
        World,
    )
    from physplan.models.costs import CostBreakdown, LinearScore
    from physplan.models.floors import Floor, StartEstimate
    from physplan.models.problems import MotionProblem, Refusal

__all__ = [
    "ActionKind",
    "Attaching",
    "BoundedRanking",
    "Closeable",
    "CostFloors",
    "CostModel",
    "CountingPlanner",
    "Executor",
    "GraphPlanner",
    "Grasping",
    "KnowledgeSource",
    "MotionPlanner",
    "PairLoader",
    "PlanCount",
    "PlanStream",
    "Propagator",
    "Rendering",
    "ScenarioFamily",
    "ScenarioFile",
    "SizedExecutor",
    "TaskFileLoader",
    "TaskPlanner",
    "protocol_for",
]

T = TypeVar("T")


@runtime_checkable
class KnowledgeSource(Protocol):
    """Reads scenario files into a :class:`~physplan.Scenario`."""

    def can_load(self, path: Path) -> bool:
        """Whether this source reads ``path`` (usually by suffix)."""

    def load(self, path: Path, overrides: Sequence[Override] = ()) -> Scenario:
        """Read ``path``, with ``overrides`` applied to it as written (before any check).

        Only a source that declares the capability ``overrides`` is given any;
        the scenario records the overrides it applied.

        :raises ScenarioError: naming the file and element (an unknown entity or
            property of an override, or a value out of range, included).
        """

    def validate(self, path: Path, overrides: Sequence[Override] = ()) -> list[str]:
        """Every problem of ``path`` (with ``overrides`` applied), one human line each; empty when clean."""


@runtime_checkable
class PairLoader(Protocol):
    """A knowledge source that reads a domain file and a problem file (capability ``domain-problem``)."""

    def load_pair(self, domain: Path, problem: Path) -> Scenario:
        """Read the pair. :raises ScenarioError: naming the file and element."""


@runtime_checkable
class TaskFileLoader(Protocol):
    """A knowledge source that reads a scene file with task files given apart (capability ``task-files``):
    ``physplan run SCENE.xml --pddl DOMAIN.pddl --pddl PROBLEM.pddl --meshes DIR``."""

    def load_files(
        self,
        path: Path,
        *,
        pddl: Sequence[Path] | None = None,
        meshes: Path | None = None,
        overrides: Sequence[Override] = (),
    ) -> Scenario:
        """Read ``path`` with the PDDL domain and problem ``pddl`` (either order) and the meshes in ``meshes``
        (None: where the source finds them itself). :raises ScenarioError: naming the file and element."""


@runtime_checkable
class PlanStream(Protocol):
    """The lazy result of :meth:`TaskPlanner.plans`.

    ``horizon`` and ``status`` are final once the stream is exhausted.
    """

    horizon: int | None
    status: PlanStatus

    def __iter__(self) -> Iterator[TaskPlan]: ...


@runtime_checkable
class TaskPlanner(Protocol):
    """Enumerates task plans, lazily, in a deterministic order."""

    def plans(self, domain: Domain, problem: Problem, limits: PlanLimits) -> PlanStream:
        """Every plan within ``limits``; an unsolvable problem yields none with status unsolvable."""


@runtime_checkable
class GraphPlanner(Protocol):
    """A task planner that draws its planning graph (capability ``graph``)."""

    def graph_dot(self, domain: Domain, problem: Problem, limits: PlanLimits, *, noops: bool, mutexes: bool) -> str:
        """The planning graph up to the horizon of ``limits`` as Graphviz DOT."""


class PlanCount(Protocol):
    """What a counting planner returns: how many plans, without the plans."""

    horizon: int | None
    status: PlanStatus
    classes: int
    """Plan classes (the plans :meth:`TaskPlanner.plans` would yield)."""
    linearisations: int
    """Sequential plans: the linearisations of every class together."""


@runtime_checkable
class CountingPlanner(Protocol):
    """A task planner that counts its plans without listing them (capability ``count``)."""

    def count(self, domain: Domain, problem: Problem, limits: PlanLimits) -> PlanCount:
        """How many plans :meth:`TaskPlanner.plans` would yield for ``limits`` (``max_plans`` ignored)."""


@runtime_checkable
class Propagator(Protocol):
    """A physics simulator behind one float state vector.

    In the plane (a :class:`~physplan.World`, capability ``planar``) the state
    is robot ``(x, y, vx, vy)`` then each movable object ``(x, y, yaw, vx, vy,
    wz)`` in scenario order, in SI units (see :meth:`physplan.World.object_slice`),
    and a control is a force on the robot.

    In space (a :class:`~physplan.Scene`, capabilities ``3d`` and
    ``articulated``) the state is the arm's joint positions, then their
    velocities, then each dynamic body ``(x, y, z, qx, qy, qz, qw, vx, vy, vz,
    wx, wy, wz)`` (its link frame's pose and velocity) in :attr:`Scene.movable`
    order (:meth:`physplan.Scene.object_slice`); a control is the arm's *joint
    position targets* (one per joint of :attr:`Arm.home`, fingers included
    [rad, m]), which the joint motors drive towards within the URDF's effort
    limits for the step's duration: the articulated reading of "apply a
    control". A step's log then has each dynamic body's displacement and the
    impulse the arm gave it (contacts and the grip), and ``robot_distance`` is
    the path length of the hand's tool frame.

    The core calls :meth:`reset` and :meth:`set_state` before it hands a
    propagator to a motion planner.
    """

    def reset(self, world: World | Scene) -> None:
        """Build the simulation of ``world`` at its start state (a propagator that cannot simulate it raises)."""

    def get_state(self) -> npt.NDArray[np.float64]:
        """The current state vector."""

    def set_state(self, state: Sequence[float] | npt.NDArray[np.float64]) -> None:
        """Write a state; a step from it does not depend on what was simulated before."""

    def step(self, control: Sequence[float], duration: float) -> StepLog:
        """Apply force ``control`` = (fx, fy) [N] to the robot for ``duration`` [s] (in space: drive the arm's
        joint motors towards the joint position targets ``control`` [rad, m] for ``duration``)."""

    def freeze(self, names: Iterable[str]) -> None:
        """Hold the named movable objects still (they cost nothing to simulate); others move."""


@runtime_checkable
class Attaching(Protocol):
    """A propagator that holds joints between the robot and objects (capability ``attach``).

    A joint keeps the distance between the robot's centre and the object's
    centre it had when attached (a tow bar), transmits at most ``max_force``,
    and lasts until :meth:`detach` or :meth:`Propagator.reset`. The force it
    transmits counts in the step logs' ``impulses``, as contact does.
    """

    def attach(self, name: str, max_force: float) -> None:
        """Join movable object ``name`` to the robot, as they stand now, with a force limit [N]."""

    def detach(self, name: str) -> None:
        """Remove the joint to ``name`` (nothing if there is none)."""


@runtime_checkable
class Grasping(Protocol):
    """A propagator whose robot holds objects in a grip (capability ``grasp``).

    A held object is carried with the robot: in the plane it is lifted off the
    floor (no floor friction) and joined to the robot by a joint that transmits
    what the grip's friction holds, ``max_force`` less the share the object's
    weight takes; an object too heavy for the grip stays on the floor. In
    space the object is fixed to the hand where it sits between the fingers
    by a constraint that transmits at most ``max_force`` (and as many N·m): a
    load beyond it (its weight, or what a fast motion asks) pulls it out of
    the hand. The grip lasts until :meth:`release` or
    :meth:`Propagator.reset`, survives ``set_state``, and its force counts in
    the step logs' ``impulses``.
    """

    def grasp(self, name: str, max_force: float) -> None:
        """Take movable object ``name`` into the robot's grip, as they stand now, with a force limit [N]."""

    def release(self, name: str) -> None:
        """Put object ``name`` down where it is (floor friction back); nothing if it is not held."""


@runtime_checkable
class Rendering(Protocol):
    """A propagator that draws the world as it stands: the pictures of a scene in space (``--plot``, ``--html``)."""

    def render(self, width: int, height: int, *, highlight: Sequence[str] = ()) -> npt.NDArray[np.uint8]:
        """An RGB image (``height`` × ``width`` × 3, 0–255) of the world now; the bodies in ``highlight``
        (what the hand carries, what an action moved) stand out."""


@runtime_checkable
class Closeable(Protocol):
    """A component holding resources (an engine connection) to release when done."""

    def close(self) -> None:
        """Release them; the component is not used afterwards."""


@runtime_checkable
class MotionPlanner(Protocol):
    """Plays out one ground action in physics: solves the motion problem its kind posed."""

    def solve(self, request: MotionRequest, problem: MotionProblem, propagator: Propagator) -> ActionOutcome:
        """Plan the action from ``request.state``; never raises for a failed search (that is a status).

        ``problem`` is what the action's kind asks (a family the planner
        declared, or a kind it declared by name). The caller has reset
        ``propagator`` with ``request.world``, set it to ``request.state`` and
        made the problem's attachments.
        """


@runtime_checkable
class CostFloors(Protocol):
    """A motion planner that bounds what its actions cost before it plays them (used by the best-first search).

    Its floors must be *admissible*: for every state ``start`` allows, the
    outcome it would give measures each term at least at its floor; and the
    end estimate must allow the state the action ends in. The core checks both
    on every action it plays and reports a violation (the verdict is then not
    proven). A planner without this protocol has floor 0 for every term and
    says nothing about the end state.
    """

    def floor(self, request: MotionRequest, start: StartEstimate) -> Floor:
        """The floor of ``request``'s action from any state ``start`` allows (``request.state`` is
        ``start.state``); terms of its kind not named have floor 0."""


@runtime_checkable
class ActionKind(Protocol):
    """A kind of action: what a ground action of it means in physics, and what it costs.

    ``spec`` declares its roles, needs, problem family and cost terms
    (:class:`~physplan.KindSpec`). The core calls :meth:`problem` in the worker
    that plays the action out, hands the problem to the motion planner, then
    :meth:`check` on a solved outcome and :meth:`measure` on a checked solved one.
    """

    @property
    def spec(self) -> KindSpec:
        """What the kind declares."""

    def problem(self, request: MotionRequest) -> MotionProblem | Refusal:
        """The motion problem of ``request``, or why the action is decided without planning (too heavy).

        :raises PlanningError: for roles the request does not bind as the kind needs.
        """

    def check(self, request: MotionRequest, outcome: ActionOutcome, propagator: Propagator) -> ActionOutcome:
        """``outcome`` (solved), or the same with a failure status and a message when physics did not do
        what the kind means. ``propagator`` stands at the outcome's end state."""

    def measure(self, request: MotionRequest | None, outcome: ActionOutcome) -> dict[str, float]:
        """Each declared cost term's value for a solved ``outcome`` (term name → value in its unit).

        ``request`` is the request it played out (its world holds masses and
        grippers); ``None`` when an outcome is measured without one (a report
        read back): a kind whose terms need the world raises then.
        """


@runtime_checkable
class CostModel(Protocol):
    """Prices actions in named components and ranks plans.

    ``schema`` declares the components (names and units), the score the model
    ranks by (or none) and the options the verdict states; the core, the
    report, the tables and the plots show what it declares.
    """

    @property
    def schema(self) -> CostSchema:
        """What this model charges and how it ranks."""

    def action_cost(self, outcome: ActionOutcome) -> dict[str, float]:
        """Component → cost of one executed action; ``math.inf`` for an action that failed.

        Components that do not apply to the action are left out (a move has no push cost).
        """

    def rank(self, evaluations: Sequence[PlanEvaluation]) -> Ranking:
        """Order the plans (best first), score them if the model has a score, and say why each other one lost.

        ``evaluations`` holds every plan of the run: those the search pruned
        too (``pruned`` set; not feasible), so that a score normalised over the
        plans sees all of them.
        """


@runtime_checkable
class BoundedRanking(Protocol):
    """A cost model whose ranking a search can bound (the best-first search prunes by it).

    The model promises: :meth:`CostModel.action_cost` is non-decreasing in the
    value of every cost term it prices, every term it prices is never negative,
    and :meth:`CostModel.rank` chooses, among the feasible plans, the one with
    the lowest ``(round(score / tie), len(plan.actions), plan's actions)``
    where ``score`` is the :class:`~physplan.LinearScore` returned here. The
    score may depend on the plans' floors (known before any physics), never on
    their played-out costs; so a plan whose bound already loses cannot win.
    """

    def linear_score(self, floors: Sequence[CostBreakdown]) -> LinearScore | None:
        """The score the ranking orders by, given every plan's floor (a lower bound on its totals before
        any physics); None when this model's ranking cannot be bounded (it depends on the other plans'
        played-out costs, as the paper's α does through its maxima)."""


@runtime_checkable
class Executor(Protocol):
    """Where work runs: a :class:`concurrent.futures.Executor` or anything with the same two methods.

    Work items are plain, picklable data and module-level functions; every task
    builds its engines itself, so nothing engine-made crosses the boundary.
    """

    def submit(self, fn: Callable[..., T], /, *args: Any, **kwargs: Any) -> Future[T]:
        """Schedule ``fn(*args, **kwargs)``."""

    def shutdown(self, wait: bool = True, *, cancel_futures: bool = False) -> None:
        """Release the workers."""


@runtime_checkable
class SizedExecutor(Protocol):
    """An executor that says how many calls it runs at once."""

    @property
    def max_workers(self) -> int:
        """Number of calls that run in parallel."""


@runtime_checkable
class ScenarioFile(Protocol):
    """A scenario file a plugin ships (component kind ``scenario``): anything with a file-system path."""

    def __fspath__(self) -> str:
        """The file's path, read by the knowledge source for its suffix."""


@runtime_checkable
class ScenarioFamily(Protocol):
    """A family of scenarios with parameters (component kind ``family``): ``generate(seed)`` writes one file.

    The component's options model holds the parameters (``--rooms 3
    --corridors 8`` are the ``corridors`` family's); the factory builds the
    family with them.
    """

    @property
    def suffix(self) -> str:
        """The suffix of the files it writes, e.g. ``.ttl`` (a knowledge source reads it)."""

    def generate(self, seed: int) -> str:
        """The scenario file's text for ``seed`` (≥ 1): a pure function of the parameters and the seed."""


_PROTOCOLS: dict[str, type] = {
    "knowledge": KnowledgeSource,
    "planner": TaskPlanner,
    "propagator": Propagator,
    "motion": MotionPlanner,
    "cost": CostModel,
    "executor": Executor,
    "action": ActionKind,
    "scenario": ScenarioFile,
    "family": ScenarioFamily,
}


def protocol_for(kind: str) -> type:
    """The protocol that components of ``kind`` implement."""
    return _PROTOCOLS[kind]
