"""A small PDDL reader: STRIPS with typing, negative preconditions and ``or`` goals.

It is written for clear errors rather than breadth: every element remembers the
line it starts on, so a mistake is reported as ``FILE: line N: cause``.
PDDL is case-insensitive; every name is lower-cased.

Supported: ``:strips``, ``:typing`` (``either`` types are not), ``:negative-preconditions``,
0-ary predicates and actions, ``:constants``, and a goal that is an atom, a
conjunction, or an ``(or ...)`` of atoms/conjunctions (the goal alternatives).
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path

from physplan.errors import DomainError, ScenarioError
from physplan.files import check_input
from physplan.models import ActionSchema, Atom, Domain, Parameter, Problem
from physplan.models.tasks import Predicate, TypeDeclaration, TypedObject
from pydantic import ValidationError

__all__ = ["SExpr", "Symbol", "parse_domain", "parse_problem", "read_sexpr"]


class Symbol(str):
    """A lower-cased token with the line it was read on."""

    line: int

    def __new__(cls, text: str, line: int) -> Symbol:
        obj = super().__new__(cls, text)
        obj.line = line
        return obj


class SExpr(list):  # type: ignore[type-arg]
    """A parenthesised list of :class:`Symbol` and :class:`SExpr`, with its opening line."""

    def __init__(self, line: int) -> None:
        super().__init__()
        self.line = line


@dataclass
class _Where:
    source: str

    def error(self, line: int, message: str) -> ScenarioError:
        return ScenarioError(message, source=self.source, element=f"line {line}")


_SECTIONS = {
    ":requirements",
    ":types",
    ":constants",
    ":predicates",
    ":action",
    ":functions",
    ":domain",
    ":objects",
    ":init",
    ":goal",
    ":metric",
}


def _tokens(text: str) -> Iterator[tuple[str, int]]:
    line = 1
    i = 0
    n = len(text)
    while i < n:
        c = text[i]
        if c == "\n":
            line += 1
            i += 1
        elif c.isspace():
            i += 1
        elif c == ";":
            while i < n and text[i] != "\n":
                i += 1
        elif c in "()":
            yield c, line
            i += 1
        else:
            # like Fast Downward's reader, a '?' always starts a new token: '(aircraft?a)' is '(aircraft ?a)'
            j = i + 1
            while j < n and not text[j].isspace() and text[j] not in "();?":
                j += 1
            yield text[i:j], line
            i = j


def read_sexpr(text: str, source: str) -> SExpr:
    """Read the single top-level list of ``text``.

    :raises ScenarioError: for unbalanced parentheses or trailing text, naming the line.
    """
    where = _Where(source)
    stack: list[SExpr] = []
    top: SExpr | None = None
    # a section keyword inside another section usually means a ')' is missing there
    misplaced: int | None = None
    for token, line in _tokens(text):
        if top is not None:
            raise where.error(line, f"unexpected {token!r} after the end of the definition (one ')' too many before?)")
        if token == "(":
            stack.append(SExpr(line))
        elif token == ")":
            if not stack:
                raise where.error(line, "unbalanced ')'")
            done = stack.pop()
            if stack:
                stack[-1].append(done)
            else:
                top = done
        else:
            if not stack:
                raise where.error(line, f"unexpected {token!r} outside of '(define ...)'")
            word = token.lower()
            if misplaced is None and len(stack) >= 3 and not stack[-1] and word in _SECTIONS:
                misplaced = stack[1].line
            stack[-1].append(Symbol(word, line))
    if stack:
        line = misplaced if misplaced is not None else stack[-1].line
        raise where.error(line, "'(' is never closed")
    if top is None:
        raise ScenarioError("empty file, expected '(define ...)'", source=source)
    return top


def _line(node: object, default: int) -> int:
    return int(getattr(node, "line", default))


def _symbol(node: object, where: _Where, line: int, what: str) -> Symbol:
    if not isinstance(node, Symbol):
        raise where.error(_line(node, line), f"expected {what}, found a list")
    return node


def _typed_list(items: Iterable[object], where: _Where, line: int, what: str) -> list[tuple[Symbol, str]]:
    """``a b - t c`` → [(a, t), (b, t), (c, object)]."""
    result: list[tuple[Symbol, str]] = []
    pending: list[Symbol] = []
    seq = list(items)
    i = 0
    while i < len(seq):
        item = _symbol(seq[i], where, line, what)
        if item == "-":
            if i + 1 >= len(seq):
                raise where.error(item.line, f"'-' without a type in the {what} list")
            kind = seq[i + 1]
            if isinstance(kind, SExpr):
                head = kind[0] if kind else ""
                if head == "either":
                    raise where.error(kind.line, "'either' types are not supported")
                raise where.error(kind.line, f"expected a type name after '-' in the {what} list")
            if not pending:
                raise where.error(item.line, f"type {kind!s} names no {what}")
            result.extend((p, str(kind)) for p in pending)
            pending = []
            i += 2
            continue
        pending.append(item)
        i += 1
    result.extend((p, "object") for p in pending)
    return result


def _sections(top: SExpr, where: _Where, kind: str) -> tuple[Symbol, list[SExpr]]:
    if not top or top[0] != "define":
        raise where.error(top.line, "expected '(define ...)'")
    if len(top) < 2 or not isinstance(top[1], SExpr) or len(top[1]) != 2 or top[1][0] != kind:
        raise where.error(top.line, f"expected '(define ({kind} NAME) ...)'")
    name = _symbol(top[1][1], where, top.line, f"a {kind} name")
    sections: list[SExpr] = []
    for node in top[2:]:
        if not isinstance(node, SExpr) or not node or not isinstance(node[0], Symbol) or not node[0].startswith(":"):
            raise where.error(_line(node, top.line), f"expected a section like '(:keyword ...)' in the {kind}")
        sections.append(node)
    return name, sections


_SUPPORTED_REQUIREMENTS = {
    ":strips",
    ":typing",
    ":negative-preconditions",
    ":disjunctive-preconditions",
    ":equality",
    ":adl",
    ":action-costs",
}


@dataclass
class _Literal:
    atom: Atom
    positive: bool
    line: int


class _DomainReader:
    def __init__(self, top: SExpr, source: str) -> None:
        self.where = _Where(source)
        self.source = source
        self.top = top
        self.types: dict[str, str | None] = {"object": None}
        self.type_lines: dict[str, int] = {}
        self.predicates: dict[str, tuple[str, ...]] = {}
        self.constants: dict[str, str] = {}
        self.requirements: list[str] = []

    def read(self) -> Domain:
        name, sections = _sections(self.top, self.where, "domain")
        actions: list[ActionSchema] = []
        seen_actions: dict[str, int] = {}
        for section in sections:
            key = section[0]
            if key == ":requirements":
                for node in section[1:]:
                    req = _symbol(node, self.where, section.line, "a requirement")
                    if req not in _SUPPORTED_REQUIREMENTS:
                        raise self.where.error(req.line, f"requirement {req} is not supported")
                    self.requirements.append(str(req))
            elif key == ":types":
                self._types(section)
            elif key == ":constants":
                for obj, kind in _typed_list(section[1:], self.where, section.line, "constant"):
                    self.constants[str(obj)] = kind
            elif key == ":predicates":
                self._predicates(section)
            elif key == ":action":
                action = self._action(section)
                if action.name in seen_actions:
                    raise self.where.error(section.line, f"action {action.name} is defined twice")
                seen_actions[action.name] = section.line
                actions.append(action)
            elif key in (":functions", ":derived", ":durative-action", ":constraints"):
                raise self.where.error(section.line, f"section {key} is not supported (STRIPS only)")
            else:
                raise self.where.error(section.line, f"unknown domain section {key}")
        for cname, ctype in self.constants.items():
            if ctype not in self.types:
                raise self.where.error(self.top.line, f"constant {cname} has unknown type {ctype}")
        try:
            return Domain(
                name=str(name),
                types=tuple(TypeDeclaration(name=t, parent=p) for t, p in self.types.items() if t != "object"),
                constants=tuple(TypedObject(name=c, type=t) for c, t in self.constants.items()),
                predicates=tuple(Predicate(name=p, types=ts) for p, ts in self.predicates.items()),
                actions=tuple(actions),
                requirements=tuple(self.requirements),
            )
        except ValidationError as exc:
            raise DomainError(f"{self.source}: {_first_error(exc)}") from None

    def _types(self, section: SExpr) -> None:
        for tname, parent in _typed_list(section[1:], self.where, section.line, "type"):
            if tname == "object":
                continue
            self.types[str(tname)] = parent
            self.type_lines[str(tname)] = tname.line
        # a parent type that is never listed itself is implicitly a subtype of object
        for declared in list(self.types.values()):
            if declared is not None and declared not in self.types:
                self.types[declared] = "object"

    def _predicates(self, section: SExpr) -> None:
        for node in section[1:]:
            if not isinstance(node, SExpr) or not node:
                raise self.where.error(_line(node, section.line), "expected a predicate like '(name ?x ...)'")
            pname = _symbol(node[0], self.where, node.line, "a predicate name")
            if pname in self.predicates:
                raise self.where.error(node.line, f"predicate {pname} is declared twice")
            args = _typed_list(node[1:], self.where, node.line, "argument")
            for arg, kind in args:
                if not arg.startswith("?"):
                    raise self.where.error(arg.line, f"predicate {pname}: argument {arg} must start with '?'")
                self._check_type(kind, arg.line)
            self.predicates[str(pname)] = tuple(kind for _, kind in args)

    def _check_type(self, kind: str, line: int) -> None:
        if kind not in self.types and kind != "object":
            raise self.where.error(line, f"unknown type {kind}")

    def _action(self, section: SExpr) -> ActionSchema:
        if len(section) < 2:
            raise self.where.error(section.line, "action without a name")
        aname = _symbol(section[1], self.where, section.line, "an action name")
        fields: dict[str, object] = {}
        rest = section[2:]
        if len(rest) % 2:
            raise self.where.error(section.line, f"action {aname}: expected ':keyword value' pairs")
        for key_node, value in zip(rest[::2], rest[1::2], strict=True):
            key = _symbol(key_node, self.where, section.line, "a keyword")
            if key not in (":parameters", ":precondition", ":effect"):
                raise self.where.error(key.line, f"action {aname}: unknown keyword {key}")
            fields[str(key)] = value
        params: list[Parameter] = []
        declared: dict[str, str] = {}
        plist = fields.get(":parameters", SExpr(section.line))
        if not isinstance(plist, SExpr):
            raise self.where.error(_line(plist, section.line), f"action {aname}: :parameters must be a list")
        for pname, kind in _typed_list(plist, self.where, plist.line, "parameter"):
            if not pname.startswith("?"):
                raise self.where.error(pname.line, f"action {aname}: parameter {pname} must start with '?'")
            if pname in declared:
                raise self.where.error(pname.line, f"action {aname}: parameter {pname} is declared twice")
            self._check_type(kind, pname.line)
            declared[str(pname)] = kind
            params.append(Parameter(name=str(pname), type=kind))
        pre = self._conjunction(fields.get(":precondition"), aname, declared, "precondition", allow_negative=True)
        eff = self._conjunction(fields.get(":effect"), aname, declared, "effect", allow_negative=True)
        if any(not lit.positive for lit in pre) and ":negative-preconditions" not in self.requirements:
            # accepted anyway (many files forget the requirement), but recorded so planners can check
            self.requirements.append(":negative-preconditions")
        add = [lit.atom for lit in eff if lit.positive]
        delete = [lit.atom for lit in eff if not lit.positive]
        try:
            return ActionSchema(
                name=str(aname),
                parameters=tuple(params),
                preconditions=tuple(_unique(lit.atom for lit in pre if lit.positive)),
                negative_preconditions=tuple(_unique(lit.atom for lit in pre if not lit.positive)),
                add=tuple(_unique(add)),
                delete=tuple(_unique(delete)),
            )
        except ValidationError as exc:
            raise self.where.error(section.line, f"action {aname}: {_first_error(exc)}") from None

    def _conjunction(
        self, node: object, aname: str, declared: dict[str, str], what: str, *, allow_negative: bool
    ) -> list[_Literal]:
        if node is None:
            return []
        if not isinstance(node, SExpr):
            raise self.where.error(_line(node, self.top.line), f"action {aname}: {what} must be a list")
        result: list[_Literal] = []
        for part in _conjuncts(node, self.where, f"action {aname}: {what}"):
            result.append(self._literal(part, aname, declared, what, allow_negative=allow_negative))
        return result

    def _literal(
        self, node: SExpr, aname: str, declared: dict[str, str], what: str, *, allow_negative: bool
    ) -> _Literal:
        head = node[0]
        if head == "not":
            if not allow_negative or len(node) != 2 or not isinstance(node[1], SExpr):
                raise self.where.error(node.line, f"action {aname}: malformed (not ...) in the {what}")
            inner = self._literal(node[1], aname, declared, what, allow_negative=False)
            return _Literal(inner.atom, False, node.line)
        if head in ("or", "imply", "exists", "forall", "when", "="):
            raise self.where.error(node.line, f"action {aname}: '{head}' in the {what} is not supported (STRIPS only)")
        pname = _symbol(head, self.where, node.line, "a predicate name")
        args = [_symbol(a, self.where, node.line, "an argument") for a in node[1:]]
        self._check_atom(pname, args, node.line, f"action {aname}", declared)
        return _Literal(Atom(predicate=str(pname), args=tuple(str(a) for a in args)), True, node.line)

    def _check_atom(self, pname: str, args: list[Symbol], line: int, where: str, declared: dict[str, str]) -> None:
        if pname not in self.predicates:
            raise self.where.error(line, f"{where}: unknown predicate {pname}")
        arity = len(self.predicates[pname])
        if len(args) != arity:
            raise self.where.error(line, f"{where}: ({pname} ...) has {len(args)} arguments, {pname} takes {arity}")
        for arg in args:
            if arg.startswith("?"):
                if arg not in declared:
                    raise self.where.error(arg.line, f"{where}: undeclared parameter {arg}")
            elif arg not in self.constants:
                raise self.where.error(arg.line, f"{where}: {arg} is neither a parameter nor a constant")


def _conjuncts(node: SExpr, where: _Where, context: str) -> list[SExpr]:
    """The conjuncts of ``node`` with nested ``(and ...)`` flattened, in order (iteratively: any depth).

    :raises ScenarioError: for a conjunct that is not a list.
    """
    result: list[SExpr] = []
    stack: list[object] = [node]
    while stack:
        item = stack.pop()
        if not isinstance(item, SExpr):
            raise where.error(_line(item, node.line), f"{context}: expected a list like '(pred ...)', found {item}")
        if not item:
            continue
        if item[0] == "and":
            stack.extend(reversed(item[1:]))
        else:
            result.append(item)
    return result


def _unique(atoms: Iterable[Atom]) -> list[Atom]:
    seen: dict[Atom, None] = {}
    for atom in atoms:
        seen.setdefault(atom, None)
    return list(seen)


def _first_error(exc: ValidationError) -> str:
    errors = exc.errors()
    if not errors:
        return str(exc)
    msg = str(errors[0].get("msg", exc))
    return msg.removeprefix("Value error, ")


def parse_domain(text: str, source: str) -> Domain:
    """Read a PDDL domain.

    :param text: the file's content.
    :param source: the file name, quoted in errors.
    :raises ScenarioError: ``SOURCE: line N: cause`` for syntax and consistency errors.
    :raises DomainError: if the result violates the model's invariants.
    """
    return _DomainReader(read_sexpr(text, source), source).read()


def domain_name(text: str, source: str) -> str | None:
    """The name in ``(define (domain NAME) ...)``, or None if ``text`` is not a domain."""
    top = read_sexpr(text, source)
    head = top[1] if len(top) >= 2 and top[0] == "define" else None
    if isinstance(head, SExpr) and len(head) == 2 and head[0] == "domain":
        return str(head[1])
    return None


def problem_domain_name(text: str, source: str) -> str | None:
    """The ``(:domain NAME)`` of a problem, or None if ``text`` is not a problem."""
    top = read_sexpr(text, source)
    if len(top) < 2 or top[0] != "define" or not isinstance(top[1], SExpr) or not top[1] or top[1][0] != "problem":
        return None
    for node in top[2:]:
        if isinstance(node, SExpr) and len(node) == 2 and node[0] == ":domain":
            return str(node[1])
    return None


def parse_problem(text: str, source: str, domain: Domain) -> Problem:
    """Read a PDDL problem of ``domain``.

    The goal becomes alternatives: an atom or a conjunction is one alternative,
    ``(or A B ...)`` gives one per disjunct (each an atom or a conjunction).

    :raises ScenarioError: ``SOURCE: line N: cause``.
    """
    where = _Where(source)
    top = read_sexpr(text, source)
    name, sections = _sections(top, where, "problem")
    types = {t.name: t.parent for t in domain.types}
    types.setdefault("object", None)
    predicates = {p.name: p.arity for p in domain.predicates}
    signatures = {p.name: p.types for p in domain.predicates}
    objects: dict[str, str] = {c.name: c.type for c in domain.constants}
    # every object's type is declared (checked below) or a constant's
    supertypes = domain.supertypes(objects.values())

    init: list[Atom] = []
    goal: tuple[tuple[Atom, ...], ...] | None = None
    domain_ref: str | None = None

    def atom(node: object, context: str) -> Atom:
        if not isinstance(node, SExpr) or not node:
            raise where.error(_line(node, top.line), f"{context}: expected an atom like '(pred obj ...)'")
        head = node[0]
        if head == "not":
            raise where.error(node.line, f"{context}: negative literals are not supported here")
        if head in ("or", "and", "imply", "exists", "forall", "="):
            raise where.error(node.line, f"{context}: '{head}' is not allowed here")
        pname = _symbol(head, where, node.line, "a predicate name")
        args = [_symbol(a, where, node.line, "an object") for a in node[1:]]
        if pname not in predicates:
            raise where.error(node.line, f"{context}: unknown predicate {pname}")
        if len(args) != predicates[pname]:
            raise where.error(
                node.line, f"{context}: ({pname} ...) has {len(args)} arguments, {pname} takes {predicates[pname]}"
            )
        for position, (arg, wanted) in enumerate(zip(args, signatures[pname], strict=True), start=1):
            if arg not in objects:
                raise where.error(arg.line, f"{context}: unknown object {arg}")
            if wanted not in supertypes[objects[arg]]:
                raise where.error(
                    arg.line,
                    f"{context}: ({pname} ...) argument {position} must be of type {wanted}, "
                    f"but {arg} is a {objects[arg]}",
                )
        return Atom(predicate=str(pname), args=tuple(str(a) for a in args))

    def conjunction(node: object) -> tuple[Atom, ...]:
        if isinstance(node, SExpr) and node and node[0] == "and":
            return tuple(_unique(atom(child, "goal") for child in _conjuncts(node, where, "goal")))
        return (atom(node, "goal"),)

    goal_line = top.line
    for section in sections:
        key = section[0]
        if key == ":domain":
            if len(section) != 2:
                raise where.error(section.line, "expected '(:domain NAME)'")
            domain_ref = str(_symbol(section[1], where, section.line, "a domain name"))
        elif key == ":requirements":
            continue
        elif key == ":objects":
            for obj, kind in _typed_list(section[1:], where, section.line, "object"):
                if kind not in types:
                    raise where.error(obj.line, f"object {obj} has unknown type {kind}")
                if obj in objects and objects[obj] != kind:
                    raise where.error(obj.line, f"object {obj} is declared twice with different types")
                objects[str(obj)] = kind
        elif key == ":init":
            init.extend(atom(node, "init") for node in section[1:])
        elif key == ":goal":
            goal_line = section.line
            if len(section) != 2:
                raise where.error(section.line, "expected '(:goal FORMULA)'")
            formula = section[1]
            if isinstance(formula, SExpr) and formula and formula[0] == "or":
                if len(formula) < 2:
                    raise where.error(formula.line, "goal: empty (or)")
                goal = tuple(conjunction(child) for child in formula[1:])
            else:
                goal = (conjunction(formula),)
        elif key in (":metric", ":constraints"):
            raise where.error(section.line, f"section {key} is not supported (STRIPS only)")
        else:
            raise where.error(section.line, f"unknown problem section {key}")
    if domain_ref is not None and domain_ref != domain.name:
        raise where.error(top.line, f"problem is for domain {domain_ref}, but the domain file defines {domain.name}")
    if goal is None:
        raise where.error(goal_line, "problem has no (:goal ...)")
    constant_names = {c.name for c in domain.constants}
    try:
        return Problem(
            name=str(name),
            domain=domain.name,
            objects=tuple(TypedObject(name=o, type=t) for o, t in objects.items() if o not in constant_names),
            init=tuple(_unique(init)),
            goal=goal,
        )
    except ValidationError as exc:
        raise DomainError(f"{source}: {_first_error(exc)}") from None


def read_file(path: Path) -> str:
    """The text of ``path``, once :func:`physplan.files.check_input` lets it through (a regular file, at most 64 MiB).

    :raises ScenarioError: if it is refused or cannot be read.
    """
    check_input(path, what="PDDL file")
    try:
        return path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ScenarioError(f"cannot read: {exc.__class__.__name__}: {exc}", source=str(path)) from None
