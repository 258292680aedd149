"""Which kind of action plays each benchmark action out, read from its effects, and which parameter plays which role.

The benchmark's domains name no kinds; their effects say what an action does
with the hand and with what rests on what (a *support* predicate: ``on``,
``on-surface``, ``on-*``, see :func:`~physplan_tamp.facts.support_word`):

``pick``
    it adds ``(holding ?x)``: the arm takes ``?x`` (role ``object``) off the
    support its deleted support atom names (role ``from``, if there is one);
    Blocksworld's ``pickup`` and ``unstack``.
``place``
    it deletes ``(holding ?x)`` and adds a binary support atom ``(on ?x ?y)``:
    the arm sets ``?x`` down on ``?y`` (role ``to``); Blocksworld's
    ``putdown`` and ``stack``.
``transfer``
    it holds nothing but moves a support atom, deleting ``(on ?x ?from)`` and
    adding ``(on ?x ?to)``: a pick then a place in one action (Hanoi's ``move``).

Any other action is task level only (kind ``None``) and a note says so.
"""

from __future__ import annotations

from physplan.models import ActionSchema, Atom, Domain, RoleBinding

from physplan_tamp.facts import support_word

__all__ = ["HOLDING", "with_kinds"]

HOLDING = frozenset({"holding", "holds", "in-hand", "inhand", "grasped"})
"""Predicates that say the hand holds an object (their last argument)."""


def _support(atom: Atom) -> bool:
    return support_word(atom.predicate) is not None and len(atom.args) == 2


def _held(atoms: tuple[Atom, ...]) -> list[str]:
    return [a.args[-1] for a in atoms if a.predicate in HOLDING and a.args]


def _kind(schema: ActionSchema) -> tuple[str | None, tuple[RoleBinding, ...], str]:
    """The kind of ``schema``, its role bindings, and how it was read (one sentence)."""
    params = {p.name for p in schema.parameters}
    taken = [x for x in _held(schema.add) if x in params]
    if taken:
        obj = taken[0]
        taking = [RoleBinding(role="object", parameter=obj)]
        source = next((a.args[1] for a in schema.delete if _support(a) and a.args[0] == obj), None)
        if source is not None and source in params:
            taking.append(RoleBinding(role="from", parameter=source))
        return "pick", tuple(taking), f"adds (holding {obj}): a pick"
    released = [x for x in _held(schema.delete) if x in params]
    if released:
        obj = released[0]
        target = next((a.args[1] for a in schema.add if _support(a) and a.args[0] == obj), None)
        if target is None or target not in params:
            return None, (), f"releases {obj} onto nothing its parameters name: task level only"
        placing = (RoleBinding(role="object", parameter=obj), RoleBinding(role="to", parameter=target))
        return "place", placing, f"deletes (holding {obj}) and adds a support atom: a place on {target}"
    for added in (a for a in schema.add if _support(a)):
        obj, target = added.args
        source = next((a.args[1] for a in schema.delete if _support(a) and a.args[0] == obj), None)
        if source is not None and {obj, target, source} <= params:
            roles = (
                RoleBinding(role="object", parameter=obj),
                RoleBinding(role="from", parameter=source),
                RoleBinding(role="to", parameter=target),
            )
            return "transfer", roles, f"moves {obj} from {source} to {target} without a hand predicate: a transfer"
    return None, (), "neither takes, releases nor moves an object: task level only"


def with_kinds(domain: Domain) -> tuple[Domain, tuple[str, ...]]:
    """``domain`` with each action's kind and roles read from its effects, and one note per action."""
    actions = []
    notes = []
    for schema in domain.actions:
        kind, roles, how = _kind(schema)
        actions.append(schema.model_copy(update={"kind": kind, "roles": roles}))
        notes.append(f"action {schema.name!r} {how}")
    return domain.model_copy(update={"actions": tuple(actions)}), tuple(notes)
