"""Playing task plans out in physics: the one executor of plans.

The plans' action sequences form a **prefix tree** (:class:`PrefixTree`):
plans that begin with the same actions share the nodes of that prefix, and
each node (one action, from the end state of its parent) is simulated once.
The outcome of a node depends only on its start state, its action and its
position in the plan (the action's seed is :func:`action_seed` of the run's
seed and that position), so sharing a prefix gives exactly what executing each
plan alone would. ``physplan execute`` is the same machinery on a tree of one
plan.

For every action the core resolves the schema's role bindings into a
:class:`~physplan.MotionRequest` (:func:`~physplan.actions.requests.motion_request`);
in the worker, the action's kind poses the motion problem, the core builds a
fresh propagator and motion planner by name, **resets the propagator with the
world, sets it to the request's state** and makes the problem's attachments,
and only then calls the motion planner; the kind checks the outcome and
measures its cost terms (:func:`evaluate_action`). A node whose action fails is the end of its branch:
every action below it is :attr:`~physplan.ActionStatus.SKIPPED`.

Nodes are independent tasks of plain data once their parent is done; they go
to an executor (any :class:`concurrent.futures.Executor`-like object, see the
``executor`` component kind), and the results do not depend on which worker
ran what, nor in which order.
"""

from __future__ import annotations

import dataclasses
import hashlib
import heapq
import inspect
import math
import signal
import threading
import time
import traceback
from collections.abc import Callable, Iterator, Mapping, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, wait
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any, TypeVar

from physplan.actions.requests import motion_request, resolve_roles, scenario_world
from physplan.errors import ComponentError, PhysplanError, PlanningError
from physplan.interrupts import between_propagations, checkpoint, interrupt
from physplan.models import (
    ActionOutcome,
    ActionStatus,
    Constraint,
    ControlProblem,
    Grip,
    GroundAction,
    MeasuredTerm,
    MotionProblem,
    MotionRequest,
    Refusal,
    Scenario,
    Scene,
    TaskPlan,
)
from physplan.physics.clock import measure, timed_propagator
from physplan.plugin.protocols import ActionKind, Attaching, Closeable, Executor, Grasping, MotionPlanner, Propagator
from physplan.plugin.registry import Component

T = TypeVar("T")

__all__ = [
    "ActionTask",
    "PrefixTree",
    "Progress",
    "ProgressEvent",
    "action_seed",
    "evaluate_action",
    "execute_plan",
    "execute_tree",
    "play_action",
    "with_terms",
]


@dataclass(frozen=True)
class ProgressEvent:
    """What a run is doing, for a progress display.

    ``stage`` is one of ``"setup"``, ``"knowledge"``, ``"task planning"``,
    ``"motion planning"``, ``"costs"``. During motion planning ``done`` of
    ``total`` actions (over all plans' distinct prefixes) are settled,
    ``running`` names the actions being simulated now, and ``finished`` is the
    action that settled with this event (``position`` its 0-based place in its plan).
    A best-first search also reports ``"search"`` events: ``done`` of ``total``
    plans decided, the best complete plan so far (``best``, its ``score``) and
    the lowest ``bound`` of the plans still open (anytime).
    """

    stage: str
    done: int = 0
    total: int | None = None
    running: tuple[str, ...] = ()
    finished: ActionOutcome | None = None
    position: int | None = None
    best: int | None = None
    score: float | None = None
    bound: float | None = None


Progress = Callable[[ProgressEvent], None]
"""A progress callback: called with a :class:`ProgressEvent` whenever the run moves on."""


def action_seed(seed: int, position: int) -> int:
    """The seed of the action at 0-based ``position`` in a plan run with ``seed``.

    A pure function of the two, so a shared prefix is reproducible and any
    worker computes the same; hashed so that neighbouring seeds do not give
    shifted copies of each other's action seeds. Always in [1, 2³¹ − 1).
    """
    digest = hashlib.blake2b(f"physplan:{seed}:{position}".encode(), digest_size=8).digest()
    return int.from_bytes(digest, "big") % (2**31 - 2) + 1


@dataclass(frozen=True)
class ActionTask:
    """One action to play out, as plain data a worker process can rebuild everything from.

    The propagator and the motion planner are named (with their options), never
    sent: OMPL and physics objects cannot be pickled, and a fresh simulator per
    action keeps the outcome independent of whatever the worker simulated before.
    """

    request: MotionRequest
    physics: str
    motion: str
    physics_options: Mapping[str, Any] = field(default_factory=dict)
    motion_options: Mapping[str, Any] = field(default_factory=dict)


def evaluate_action(task: ActionTask) -> ActionOutcome:
    """Play one action out with fresh components built by name (this runs in a worker).

    The action's kind poses the motion problem (or refuses it: too heavy); the
    propagator is reset with the request's world, set to its state and given the
    problem's attachments before the motion planner sees it; the kind then
    checks a solved outcome and measures its cost terms. An action without a
    kind (task level only) is solved without simulation. The planner's outcome
    is checked: it must be an :class:`~physplan.ActionOutcome` of the requested
    action with a state vector of the world's size.

    :raises ComponentError: naming the component that raised or returned something wrong.
    """
    request = task.request
    if request.kind is None:
        # A task-level action without motion changes nothing physical.
        return ActionOutcome(action=request.action, kind=None, status=ActionStatus.SOLVED, end_state=request.state)
    from physplan.plugin.manager import get_plugin_manager

    manager = get_plugin_manager()
    kind_component = manager.component("action", request.kind)
    return play_action(
        kind_component.create(),
        request,
        physics=manager.component("propagator", task.physics),
        motion=manager.component("motion", task.motion),
        physics_options=task.physics_options,
        motion_options=task.motion_options,
        kind_label=kind_component.label,
    )


def play_action(
    kind: ActionKind,
    request: MotionRequest,
    *,
    physics: Component[Propagator],
    motion: Component[MotionPlanner],
    physics_options: Mapping[str, Any] | None = None,
    motion_options: Mapping[str, Any] | None = None,
    kind_label: str = "the action kind",
) -> ActionOutcome:
    """Play ``request`` out as ``kind`` with fresh components: what :func:`evaluate_action` does once it
    has looked the components up (the action-kind conformance kit calls it with a kind not registered).

    :raises ComponentError: naming the component that raised or returned something wrong.
    """
    problem = _guarded(kind_label, f"posing the problem of {request.action}", lambda: kind.problem(request))
    if isinstance(problem, Refusal):
        return with_terms(kind, _refused(request, problem), request, kind_label)
    if not isinstance(problem, MotionProblem):
        raise ComponentError(f"{kind_label} posed a {type(problem).__name__} for {request.action}, not a MotionProblem")
    problem = _with_held(request, problem)
    with measure() as simulated:
        outcome = _play(
            kind, request, problem, physics=physics, motion=motion, physics_options=physics_options,
            motion_options=motion_options, kind_label=kind_label,
        )  # fmt: skip
    outcome = outcome.model_copy(update={"physics_time": simulated.seconds, "planner_called": True})
    return with_terms(kind, outcome, request, kind_label)


def _play(
    kind: ActionKind,
    request: MotionRequest,
    problem: MotionProblem,
    *,
    physics: Component[Propagator],
    motion: Component[MotionPlanner],
    physics_options: Mapping[str, Any] | None,
    motion_options: Mapping[str, Any] | None,
    kind_label: str,
) -> ActionOutcome:
    """Prepare a fresh propagator (its calls timed as physics), let the planner solve, let the kind check."""
    propagator = timed_propagator(physics.create(**dict(physics_options or {})))
    planner = motion.create(**dict(motion_options or {}))
    try:
        _prepare(propagator, physics.label, request, problem)
        try:
            with between_propagations(propagator) as guarded:  # a signal waits for the next propagation
                outcome = planner.solve(request, problem, guarded)
        except PhysplanError:
            raise
        except Exception as exc:
            if _raised_in(exc, propagator, planner):
                raise ComponentError(
                    f"{physics.label} raised while {motion.name!r} planned {request.action}: "
                    f"{type(exc).__name__}: {exc}"
                ) from exc
            raise ComponentError(
                f"{motion.label} raised on {request.action}: {type(exc).__name__}: {exc} (physics {physics.name!r})"
            ) from exc
        outcome = _slip(
            request, _checked_outcome(outcome, request, motion.label).model_copy(update={"held": request.held})
        )
        if outcome.status is ActionStatus.SOLVED:
            # The kind checks the outcome in the world as it is: nothing frozen, at the end state.
            propagator.freeze([])
            propagator.set_state(outcome.end_state)
            solved = outcome
            checked = _guarded(
                kind_label, f"checking the outcome of {request.action}", lambda: kind.check(request, solved, propagator)
            )
            outcome = _checked_outcome(checked, request, kind_label)
    finally:
        if isinstance(propagator, Closeable):
            propagator.close()
    return outcome


def _guarded(label: str, doing: str, call: Callable[[], T]) -> T:
    """``call()``; a component's own exception (not a physplan error) becomes a ComponentError naming it."""
    try:
        return call()
    except PhysplanError:
        raise
    except Exception as exc:  # a third-party kind's bug, reported as such
        raise ComponentError(f"{label} raised {doing}: {type(exc).__name__}: {exc}") from exc


def _prepare(propagator: Propagator, label: str, request: MotionRequest, problem: MotionProblem) -> None:
    """Reset ``propagator`` with the request's world and state, and make the problem's attachments."""
    try:
        propagator.reset(request.world)
        propagator.set_state(request.state)
    except PhysplanError:
        raise
    except Exception as exc:
        raise ComponentError(f"{label} failed to build the world: {type(exc).__name__}: {exc}") from exc
    attachments = problem.attach if isinstance(problem, ControlProblem) else ()
    if attachments:
        if not isinstance(propagator, Attaching):
            raise ComponentError(f"{label} declares attach but has no attach(name, max_force)")
        for attachment in attachments:
            propagator.attach(attachment.object, attachment.max_force)
    if request.held:
        if not isinstance(propagator, Grasping):
            raise ComponentError(f"{label} was given held objects but has no grasp(name, max_force)")
        for grip in request.held:
            propagator.grasp(grip.object, grip.max_force)


def _with_held(request: MotionRequest, problem: MotionProblem) -> MotionProblem:
    """``problem`` with the objects the robot holds moving, each constrained to stay in the grip."""
    if not request.held or not isinstance(problem, ControlProblem):
        return problem
    moving = problem.moving + tuple(g.object for g in request.held if g.object not in problem.moving)
    constraints = problem.constraints + tuple(
        Constraint(name=f"{g.object} slipped out of the grip", valid=_in_grip(request, g), status=ActionStatus.SLIPPED)
        for g in request.held
    )
    return dataclasses.replace(problem, moving=moving, constraints=constraints)


def _in_grip(request: MotionRequest, grip: Grip) -> Callable[[Sequence[float]], bool]:
    """Whether a state has the held object within ``grip.tolerance`` of where it was grasped, relative to the robot."""
    offset = request.world.object_offset(grip.object)
    dx, dy = grip.offset[0], grip.offset[1]
    limit = grip.tolerance

    def valid(state: Sequence[float]) -> bool:
        return math.hypot(state[offset] - state[0] - dx, state[offset + 1] - state[1] - dy) <= limit

    return valid


def _slip(request: MotionRequest, outcome: ActionOutcome) -> ActionOutcome:
    """``outcome`` failed as slipped when a held object left the grip in any of its states (whatever the planner).

    In a scene in space where the object sits in the hand takes the arm's
    kinematics, which only the propagator has: there the planner and the kind
    decide (a slip is a failure of the play-out).
    """
    if not request.held or outcome.status is not ActionStatus.SOLVED or isinstance(request.world, Scene):
        return outcome
    states = outcome.trajectory.states or (outcome.end_state,)
    for grip in request.held:
        valid = _in_grip(request, grip)
        for k, state in enumerate(states):
            if not valid(state):
                return outcome.model_copy(
                    update={
                        "status": ActionStatus.SLIPPED,
                        "message": f"{grip.object} slipped out of the grip ({grip.max_force:g} N) while carried, "
                        f"at state {k} of {len(states)}",
                    }
                )
    return outcome


def _refused(request: MotionRequest, refusal: Refusal) -> ActionOutcome:
    """The outcome of an action its kind decided without planning."""
    index = None
    if refusal.subject is not None:
        try:
            index = request.world.movable_index(refusal.subject)
        except KeyError:
            index = None
    return ActionOutcome(
        action=request.action,
        kind=request.kind,
        status=refusal.status,
        end_state=request.state,
        object=refusal.subject,
        object_index=index,
        message=refusal.message,
        held=request.held,
    )


def with_terms(
    kind: ActionKind,
    outcome: ActionOutcome,
    request: MotionRequest | None = None,
    label: str = "the action kind",
    *,
    spatial: bool | None = None,
) -> ActionOutcome:
    """``outcome`` with every cost term ``kind`` declares: measured when solved, None (infinite) otherwise.

    What the core does with every played-out action (in the worker); a cost
    model prices the result. The terms are those the kind declares for the
    world: in space (``spatial``, or a request whose world is a scene) those of
    its ``in_space`` declaration.

    :raises ComponentError: for a kind that measures a term it does not declare, or a value that is not finite.
    """
    spec = kind.spec
    if spatial is None:
        spatial = request is not None and isinstance(request.world, Scene)
    if spatial and spec.in_space is not None:
        spec = spec.in_space
    values: dict[str, float] = {}
    if outcome.status is ActionStatus.SOLVED:
        raw = _guarded(label, f"measuring {outcome.action}", lambda: kind.measure(request, outcome))
        if not isinstance(raw, Mapping):
            raise ComponentError(f"{label} measured {outcome.action} as a {type(raw).__name__}, not a mapping")
        declared = {term.name for term in spec.terms}
        for name, value in raw.items():
            if name not in declared:
                raise ComponentError(
                    f"{label} measured {name!r} on {outcome.action}, a term it does not declare "
                    f"({', '.join(sorted(declared)) or 'none'})"
                )
            number = float(value)
            if not math.isfinite(number):
                raise ComponentError(f"{label} measured {name} = {value!r} on {outcome.action}, not a finite number")
            values[name] = number
    terms = tuple(
        MeasuredTerm(name=term.name, quantity=term.quantity, unit=term.unit, value=values.get(term.name))
        for term in spec.terms
    )
    return outcome.model_copy(update={"terms": terms})


def _raised_in(exc: BaseException, suspect: object, other: object) -> bool:
    """Whether ``exc`` came from ``suspect``'s code rather than ``other``'s: whose module the innermost
    frame of either belongs to (a propagator's exception surfaces through the motion planner's solve)."""

    def module_file(obj: object) -> str | None:
        try:
            return inspect.getfile(type(obj))
        except (TypeError, OSError):  # a class without a file (built in, or made in a REPL)
            return None

    mine, theirs = module_file(suspect), module_file(other)
    for frame in reversed(traceback.extract_tb(exc.__traceback__)):
        if frame.filename == mine:
            return True
        if frame.filename == theirs:
            return False
    return False


def _checked_outcome(outcome: object, request: MotionRequest, label: str) -> ActionOutcome:
    if not isinstance(outcome, ActionOutcome):
        raise ComponentError(f"{label} returned a {type(outcome).__name__} for {request.action}, not an ActionOutcome")
    if outcome.action != request.action:
        raise ComponentError(f"{label} returned the outcome of {outcome.action} for {request.action}")
    if len(outcome.end_state) != request.world.state_size:
        raise ComponentError(
            f"{label} returned an end state of {len(outcome.end_state)} values for {request.action}; "
            f"the world has {request.world.state_size}"
        )
    if outcome.object_index is None and outcome.object is not None:
        try:
            index = request.world.movable_index(outcome.object)
        except KeyError:
            raise ComponentError(f"{label} moved {outcome.object!r}, which is not a movable object") from None
        outcome = outcome.model_copy(update={"object_index": index})
    return outcome


@dataclass
class _Node:
    """One distinct prefix: its last action, its parent, and what happened."""

    index: int
    parent: int | None
    position: int
    action: GroundAction
    children: list[int] = field(default_factory=list)
    outcome: ActionOutcome | None = None
    height: int = 1
    """Longest chain of actions from this node down (itself included); run deep branches first."""


class PrefixTree:
    """The distinct action prefixes of a set of plans.

    ``leaves[i]`` is the node of plan ``i``'s last action; ``path(leaf)`` the
    nodes from the root down to it; :meth:`outcomes` plan ``i``'s outcomes once
    the tree has been executed.
    """

    def __init__(self, plans: Sequence[TaskPlan] | Sequence[Sequence[GroundAction]]) -> None:
        self.nodes: list[_Node] = []
        self.roots: list[int] = []
        self.leaves: list[int | None] = []
        by_prefix: dict[tuple[str, ...], int] = {}
        for plan in plans:
            actions = plan.actions if isinstance(plan, TaskPlan) else tuple(plan)
            parent: int | None = None
            prefix: tuple[str, ...] = ()
            for position, action in enumerate(actions):
                prefix = (*prefix, str(action))
                index = by_prefix.get(prefix)
                if index is None:
                    index = len(self.nodes)
                    self.nodes.append(_Node(index=index, parent=parent, position=position, action=action))
                    by_prefix[prefix] = index
                    (self.roots if parent is None else self.nodes[parent].children).append(index)
                parent = index
            self.leaves.append(parent)
        for node in reversed(self.nodes):  # children always come after their parent
            if node.children:
                node.height = 1 + max(self.nodes[c].height for c in node.children)

    def __len__(self) -> int:
        return len(self.nodes)

    def path(self, leaf: int | None) -> list[int]:
        """Node indices from the root to ``leaf`` (empty for an empty plan)."""
        out: list[int] = []
        while leaf is not None:
            out.append(leaf)
            leaf = self.nodes[leaf].parent
        return out[::-1]

    def outcomes(self, plan: int) -> tuple[ActionOutcome, ...]:
        """The outcomes of plan ``plan`` (0-based, in the order the tree was built from).

        :raises PlanningError: if the tree has not been executed.
        """
        found = [self.nodes[i].outcome for i in self.path(self.leaves[plan])]
        if any(o is None for o in found):
            raise PlanningError("the prefix tree has not been executed")
        return tuple(o for o in found if o is not None)


def _skipped(action: GroundAction, kind: str | None, state: tuple[float, ...], failed: ActionOutcome) -> ActionOutcome:
    return ActionOutcome(
        action=action,
        kind=kind,
        status=ActionStatus.SKIPPED,
        end_state=state,
        held=failed.held,
        message=f"not attempted: {failed.action} ended {failed.status.value}",
    )


@dataclass(frozen=True)
class _Components:
    physics: str
    motion: str
    physics_options: Mapping[str, Any]
    motion_options: Mapping[str, Any]


def execute_tree(
    scenario: Scenario,
    tree: PrefixTree,
    *,
    physics: str,
    motion: str,
    seed: int,
    budget: int | None = None,
    executor: Executor,
    slots: int = 1,
    physics_options: Mapping[str, Any] | None = None,
    motion_options: Mapping[str, Any] | None = None,
    guard: float | None = None,
    progress: Progress | None = None,
) -> None:
    """Simulate every node of ``tree`` once, filling in each node's outcome.

    At most ``slots`` actions are in the executor at a time (its number of
    workers); when a slot frees, the ready node (parent solved) with the
    longest chain of actions below it goes next, so the critical path of the
    tree starts first and no worker idles while another holds a long branch
    back. Which worker runs what does not change any outcome.

    :param guard: wall-clock limit [s] per action on top of the propagation
        budget; an action that exceeds it raises :class:`ComponentError`.
    :raises ComponentError: for a component that raised, returned nonsense or hung.
    """
    world = scenario_world(scenario)
    components = _Components(physics, motion, dict(physics_options or {}), dict(motion_options or {}))
    total = len(tree)
    done = 0
    pending: dict[Future[ActionOutcome], tuple[int, float]] = {}
    ready: list[tuple[int, int]] = []  # heap of (-height, node index)
    starts: dict[int, tuple[tuple[float, ...], tuple[Grip, ...]]] = {}

    def running() -> tuple[str, ...]:
        return tuple(str(tree.nodes[i].action) for i, _ in sorted(pending.values()))

    def settle(node: _Node) -> None:
        nonlocal done
        done += 1
        if progress is not None:
            progress(
                ProgressEvent("motion planning", done, total, running(), finished=node.outcome, position=node.position)
            )

    kinds: dict[str, ActionKind] = {}

    def _kind(name: str) -> ActionKind:
        """The action kind ``name``, built once per tree (a skipped action still lists its kind's terms)."""
        if name not in kinds:
            from physplan.plugin.manager import get_plugin_manager

            kinds[name] = get_plugin_manager().component("action", name).create()
        return kinds[name]

    def skip_below(index: int, failed: ActionOutcome) -> None:
        stack = list(reversed(tree.nodes[index].children))
        while stack:
            node = tree.nodes[stack.pop()]
            kind, _ = resolve_roles(scenario, node.action)
            skipped = _skipped(node.action, kind, failed.end_state, failed)
            node.outcome = (
                skipped if kind is None else with_terms(_kind(kind), skipped, spatial=isinstance(world, Scene))
            )
            settle(node)
            stack.extend(reversed(node.children))

    def make_ready(indices: Sequence[int], state: tuple[float, ...], held: tuple[Grip, ...] = ()) -> None:
        for index in indices:
            starts[index] = (state, held)
            heapq.heappush(ready, (-tree.nodes[index].height, index))

    def fill_slots() -> None:
        while ready and len(pending) < max(1, slots):
            _, index = heapq.heappop(ready)
            node = tree.nodes[index]
            state, held = starts.pop(index)
            request = motion_request(
                scenario, node.action, state, seed=action_seed(seed, node.position), budget=budget, held=held
            )
            task = ActionTask(
                request, components.physics, components.motion, components.physics_options, components.motion_options
            )
            if progress is not None:  # before submit: an in-process executor runs the call inside it
                progress(ProgressEvent("motion planning", done, total, (*running(), str(node.action))))
            with _alarm(guard, f"{node.action}"):
                future = executor.submit(evaluate_action, task)
            pending[future] = (index, time.monotonic())

    make_ready(tree.roots, world.initial_state())
    fill_slots()
    while pending:
        checkpoint()  # an interruption swallowed outside physics is raised between actions
        finished, _ = wait(list(pending), timeout=_next_deadline(pending, guard), return_when=FIRST_COMPLETED)
        if not finished:
            index, began = min(pending.values(), key=lambda item: item[1])
            action = tree.nodes[index].action
            raise ComponentError(
                f"{action}: motion planner {motion!r} with propagator {physics!r} did not finish within "
                f"{guard:g} s (the per-action guard; --action-timeout); {time.monotonic() - began:.0f} s so far"
            )
        for future in sorted(finished, key=lambda f: pending[f][0]):
            index, _ = pending.pop(future)
            node = tree.nodes[index]
            node.outcome = _result(future, node.action)
            settle(node)
            if node.outcome.status is ActionStatus.SOLVED:
                make_ready(node.children, node.outcome.end_state, node.outcome.held)
            else:
                skip_below(index, node.outcome)
        fill_slots()


def _next_deadline(pending: Mapping[Future[ActionOutcome], tuple[int, float]], guard: float | None) -> float | None:
    if guard is None or not pending:
        return None
    oldest = min(began for _, began in pending.values())
    return max(0.0, oldest + guard - time.monotonic())


def _result(future: Future[ActionOutcome], action: GroundAction) -> ActionOutcome:
    """The future's outcome; a worker that died is one clear :class:`ComponentError`."""
    from concurrent.futures.process import BrokenProcessPool

    try:
        return future.result()
    except BrokenProcessPool:
        raise ComponentError(
            f"{action}: the worker process simulating it died (killed, or crashed inside a physics engine)"
        ) from None


@contextmanager
def _alarm(seconds: float | None, what: str) -> Iterator[None]:
    """In the main thread, interrupt a call that runs longer than ``seconds`` (an in-process executor's guard).

    A pool's worker is guarded by waiting on its future instead; this covers
    executors that run the call inside ``submit``. Python-level stalls are
    interrupted; code stuck inside a C extension is not (the physics bounds of
    ``physplan validate`` keep the bundled engines out of those). The expiry is
    delivered as a signal is (:func:`physplan.interrupts.interrupt`): at the
    next propagation, or, if none comes within a second, at once.
    """
    if seconds is None or threading.current_thread() is not threading.main_thread() or not hasattr(signal, "SIGALRM"):
        yield
        return

    def expired(_signum: int, _frame: object) -> None:
        signal.setitimer(signal.ITIMER_REAL, 1.0)  # again in a second: a component that never steps is stopped too
        interrupt(ComponentError(f"{what}: the action did not finish within {seconds:g} s (--action-timeout)"))

    previous = signal.signal(signal.SIGALRM, expired)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def execute_plan(
    scenario: Scenario,
    actions: Sequence[GroundAction],
    *,
    physics: str,
    motion: str,
    seed: int = 1,
    budget: int | None = None,
    executor: Executor | None = None,
    physics_options: Mapping[str, Any] | None = None,
    motion_options: Mapping[str, Any] | None = None,
    guard: float | None = None,
    progress: Progress | None = None,
) -> tuple[ActionOutcome, ...]:
    """Play ``actions`` out one after the other: :func:`execute_tree` on a tree of one plan.

    Each action starts from the previous action's end state; after an action
    that is not solved every later action is
    :attr:`~physplan.ActionStatus.SKIPPED`. Action ``i`` uses
    ``action_seed(seed, i)``, as in ``physplan.run``, so the outcomes are those
    of the same plan in a run with the same seed.
    """
    from physplan.physics.executors import InProcessExecutor

    tree = PrefixTree([tuple(actions)])
    execute_tree(
        scenario,
        tree,
        physics=physics,
        motion=motion,
        seed=seed,
        budget=budget,
        executor=executor or InProcessExecutor(),
        physics_options=physics_options,
        motion_options=motion_options,
        guard=guard,
        progress=progress,
    )
    return tree.outcomes(0) if actions else ()
