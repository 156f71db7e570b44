"""Typed input values from plain data: one declaration gives the parser, the JSON Schema and the
reference tables.

A *schema* is a frozen dataclass. Its fields carry a type annotation and metadata made by
:func:`key` (documentation, unit, default, bounds, accepted aliases); nothing else describes
the input. From that one declaration

* :func:`parse` turns a mapping read from YAML or JSON into the dataclass, checking every value
  on the way and raising one error whose message names the key path, what is wrong and the fix
  (``rod.elements must be an integer >= 1, got 1.5``);
* :func:`json_schema` writes the JSON Schema (draft 2020-12) of the same input, so that editors
  and other tools validate files without running us;
* :func:`markdown_table` writes the reference table of the keys, so that docs cannot drift.

Both packages use it: :mod:`crosssections` for section specs and its JSON output, :mod:`rodfem`
for scenes and OUT (``crosssections`` is the lower layer; the toolkit has no physics in it).

Types understood (the annotation of a field):

==================================  ===============================================================
annotation                          input accepted
==================================  ===============================================================
``bool``                            a YAML/JSON boolean only (``'false'`` is refused)
``int``                             an integral number (``8`` or ``8.0``; not ``8.5``, not ``'8'``)
``float``                           a finite number (int or float; NaN and infinities refused)
``str``                             a string
``Literal['a', 'b']``               one of the strings (or numbers) listed
``tuple[float, float, float]``      a list of exactly that many values of the item types
``tuple[T, ...]``                   a list of any length of T (``min_items`` in :func:`key`)
``dict[str, T]``                    a mapping of names to T (kept as a read-only mapping;
                                    ``min_items`` bounds its number of entries)
``T | None``                        T, or null (absent keys take the default)
``A | B`` of schemas                discriminated: by a ``kind: Literal`` field, or by the
                                    presence of a marker key (:attr:`__schema_select__`)
``A | float | str ...``             alternatives tried by the input's JSON type
another schema                      a nested mapping
``Any``                             any value, unchecked (free text, opaque data)
``Annotated[T, constrain(...)]``    T with its own bounds (:func:`constrain`: e.g. a
                                    list that is never empty, wherever it is used)
==================================  ===============================================================

``dict[int, T]`` also takes integer strings as keys (JSON object keys are strings). A field
named like a Python keyword with a trailing underscore (``from_``) is the key ``from``.

Class attributes that shape how a schema is read (all optional):

* ``__schema_select__``: a marker key (or a tuple of them) whose presence selects this member of
  a union; ``None`` marks the fallback member (taken when no other member is selected).
* ``__schema_when__``: a tuple of keys; among members of a union that share one ``kind``/
  ``shape`` value, this one is taken when one of these keys is present (the member without
  ``__schema_when__`` is the default for that value). E.g. ``shape: box`` with ``layup``.
* ``__schema_hints__``: ``{key: fix}`` -- the fix named when that key is given but unknown
  (``{"layup": "a layup goes with the shapes box, ..."}``).
* ``__schema_requires__``: ``{key: (other, ...)}`` -- giving ``key`` needs the others too
  (JSON Schema ``dependentRequired``).
* ``__schema_extra__``: the name of a field that takes unknown keys (the object stays open).
* ``__schema_root__``, ``__schema_name__``: names used in messages and tables.

Cross-field rules live in a method ``__check__(self)`` of the schema, which raises
:class:`Invalid` (a key relative to the object, and a message); :func:`parse` adds the path.
Derived values may be set in ``__post_init__`` (``object.__setattr__``).
"""

from __future__ import annotations

import dataclasses
import importlib
import keyword
import math
import re
import types
import typing
from collections.abc import Callable, Mapping
from typing import Any, Literal, Union

from crosssections.lean import dataclass as lean_dataclass

__all__ = ["Schema", "SchemaError", "Invalid", "key", "constrain", "parse", "json_schema",
           "markdown_table", "describe_type", "to_data", "given", "fields_of", "input_name",
           "FieldInfo", "Path"]

_MISSING = dataclasses.MISSING


class SchemaError(ValueError):
    """An input does not match its schema. ``path`` is the key path (``rod.centerline.start``),
    ``problem`` what is wrong, ``fix`` what to write instead (may be empty); ``at`` is the path
    of the object the problem is in (``path``, except for unknown keys, whose message names the
    object itself: ``unknown key(s) ['colour'] in materials.m``)."""

    def __init__(self, path: str, problem: str, fix: str = "", *, at: str | None = None):
        self.path, self.problem, self.fix = path, problem, fix
        self.at = path if at is None else at
        text = f"{path} {problem}" if path else problem
        super().__init__(text + (f"; {fix}" if fix else ""))


class Invalid(Exception):  # raised by __check__ methods, converted by parse
    """Raised by a schema's ``__check__``: ``key`` relative to the object ('' for the object
    itself), and the message (which may name the fix)."""

    def __init__(self, key: str, message: str, fix: str = ""):
        super().__init__(message)
        self.key, self.message, self.fix = key, message, fix


@dataclasses.dataclass(frozen=True)
class FieldInfo:
    """Metadata of one key (made by :func:`key`)."""

    doc: str = ""
    unit: str | None = None
    gt: float | None = None
    ge: float | None = None
    lt: float | None = None
    le: float | None = None
    min_items: int | None = None
    max_items: int | None = None
    shape: tuple[int, ...] | None = None
    aliases: tuple[str, ...] = ()
    default_doc: str | None = None
    example: Any = None
    #: a regular expression a string must match (``re.search``, as JSON Schema's ``pattern``)
    pattern: str | None = None
    #: a key the JSON Schema and the tables describe but the parser leaves to ``__check__``
    hidden: bool = False


def key(default: Any = _MISSING, *, doc: str = "", unit: str | None = None,
        gt: float | None = None, ge: float | None = None, lt: float | None = None,
        le: float | None = None, min_items: int | None = None, max_items: int | None = None,
        shape: tuple[int, ...] | None = None, aliases: tuple[str, ...] = (),
        default_doc: str | None = None, example: Any = None, pattern: str | None = None,
        default_factory: Callable[[], Any] | None = None) -> Any:
    """A schema field: its default (absent: required), documentation and checks.

    ``gt/ge/lt/le`` bound numbers (and every entry of number lists); ``min_items``/``max_items``
    bound list lengths; ``shape`` fixes a nested list's shape (e.g. ``(6, 6)``); ``aliases`` are
    other accepted names of the key (documented, e.g. older names); ``default_doc`` says in
    words what an absent key means when the default is computed (``None`` = derived);
    ``pattern`` is a regular expression that strings must match (searched, as in JSON Schema:
    anchor it with ``^...$``).
    """
    info = FieldInfo(doc=doc, unit=unit, gt=gt, ge=ge, lt=lt, le=le, min_items=min_items,
                     max_items=max_items, shape=shape, aliases=tuple(aliases),
                     default_doc=default_doc, example=example, pattern=pattern)
    kw: dict[str, Any] = {"metadata": {"schema": info}}
    if default_factory is not None:
        kw["default_factory"] = default_factory
    elif default is not _MISSING:
        kw["default"] = default
    return dataclasses.field(**kw)


def constrain(tp: Any, *, gt: float | None = None, ge: float | None = None,
              lt: float | None = None, le: float | None = None, min_items: int | None = None,
              max_items: int | None = None, pattern: str | None = None) -> Any:
    """``tp`` with bounds of its own, kept wherever the type is used (inside lists, mappings and
    unions, where a field's :func:`key` bounds do not reach): ``Plies = constrain(tuple[Ply,
    ...], min_items=1)`` is a list of plies that is never empty."""
    return typing.Annotated[tp, FieldInfo(gt=gt, ge=ge, lt=lt, le=le, min_items=min_items,
                                          max_items=max_items, pattern=pattern)]


_BOUNDS = ("gt", "ge", "lt", "le", "min_items", "max_items", "shape", "pattern")


def _unwrap(tp: Any, info: FieldInfo) -> tuple[Any, FieldInfo]:
    """``Annotated[T, FieldInfo]`` -> (T, the bounds merged over ``info``)."""
    while typing.get_origin(tp) is typing.Annotated:
        metas = [m for m in tp.__metadata__ if isinstance(m, FieldInfo)]
        if not metas:
            break
        for m in metas:
            info = dataclasses.replace(info, **{b: getattr(m, b) for b in _BOUNDS
                                                if getattr(m, b) is not None})
        tp = typing.get_args(tp)[0]
    return tp, info


def input_name(f: dataclasses.Field) -> str:
    """The key of a field in the input: its name, without the trailing underscore of a name
    that would be a Python keyword (``from_`` -> ``from``)."""
    n = f.name
    return n[:-1] if n.endswith("_") and keyword.iskeyword(n[:-1]) else n


class Schema:
    """Optional base of schema dataclasses: read-only ``obj[key]`` and ``key in obj`` for code
    that reads inputs like mappings (and ``replace(**changes)``, a new value)."""

    __slots__ = ()

    def __getitem__(self, name: str) -> Any:
        if name in self:
            return getattr(self, name)
        raise KeyError(name)

    def __contains__(self, name: object) -> bool:
        fields = dataclasses.fields(self)  # type: ignore[arg-type]  # subclasses are dataclasses
        return isinstance(name, str) and any(f.name == name for f in fields)

    def replace(self, **changes: Any) -> Any:
        return dataclasses.replace(self, **changes)  # type: ignore[type-var]


# -- schema classes ------------------------------------------------------------------------------
_SchemaT = typing.TypeVar("_SchemaT", bound=type)


@typing.overload
def schema_class(cls: _SchemaT, /) -> _SchemaT: ...
@typing.overload
def schema_class(*, kw_only: bool = False) -> Callable[[_SchemaT], _SchemaT]: ...


@typing.dataclass_transform(frozen_default=True)
def schema_class(cls: Any = None, /, *, kw_only: bool = False) -> Any:
    """``@dataclasses.dataclass(frozen=True[, kw_only=True])`` for schema classes, made by
    :func:`crosssections.lean.dataclass` (the same class, without compiling code per class)."""
    wrap = lean_dataclass(frozen=True, kw_only=kw_only)
    return wrap if cls is None else wrap(cls)


# -- introspection ------------------------------------------------------------------------------
_HINTS: dict[type, dict[str, Any]] = {}


class _LazyNames(dict):
    """Names an annotation may use that are imported on first lookup: a schema's
    ``__schema_lazy__ = {"Spec": "crosssections.schema.spec:Spec"}`` keeps a large nested schema
    out of the import of the one that embeds it until a value or the JSON Schema needs it (the
    calculator's spec schema inside every scene schema: about 40 ms of each rod run)."""

    def __init__(self, cls: type):
        super().__init__()
        self._where: dict[str, str] = {}
        for base in reversed(cls.__mro__):
            self._where.update(getattr(base, "__schema_lazy__", {}))

    def __missing__(self, name: str) -> Any:
        if name not in self._where:
            raise KeyError(name)
        module, _, attr = self._where[name].partition(":")
        value = getattr(importlib.import_module(module), attr)
        self[name] = value
        return value


def _hints(cls: type) -> dict[str, Any]:
    if cls not in _HINTS:
        lazy = any("__schema_lazy__" in vars(b) for b in cls.__mro__)
        _HINTS[cls] = typing.get_type_hints(cls, localns=_LazyNames(cls) if lazy else None,
                                            include_extras=True)
    return _HINTS[cls]


def fields_of(cls: type) -> list[tuple[dataclasses.Field, Any, FieldInfo]]:
    """(field, resolved annotation, :class:`FieldInfo`) of a schema's input keys, in order."""
    hints = _hints(cls)
    out = []
    for f in dataclasses.fields(cls):
        if not f.init or f.name.startswith("_"):
            continue
        out.append((f, hints[f.name], f.metadata.get("schema", FieldInfo())))
    return out


def _is_schema(tp: Any) -> bool:
    return isinstance(tp, type) and dataclasses.is_dataclass(tp)


def _origin(tp: Any) -> Any:
    o = typing.get_origin(tp)
    return Union if o is types.UnionType else o


def _members(tp: Any) -> tuple[Any, ...]:
    return typing.get_args(tp)


def _optional(tp: Any) -> tuple[Any, bool]:
    """(T, True) for ``T | None``; (tp, False) otherwise."""
    if _origin(tp) is Union:
        args = [a for a in _members(tp) if a is not type(None)]
        if len(args) < len(_members(tp)):
            return (args[0] if len(args) == 1 else Union[tuple(args)]), True  # noqa: UP007
    return tp, False


def _has_default(f: dataclasses.Field) -> bool:
    return f.default is not _MISSING or f.default_factory is not _MISSING


def _default(f: dataclasses.Field) -> Any:
    if f.default is not _MISSING:
        return f.default
    if f.default_factory is not _MISSING:
        return f.default_factory()
    return _MISSING


# -- paths --------------------------------------------------------------------------------------
class Path(str):
    """A key path, displayed as ``rod.centerline.start`` or ``loads[2].force``."""

    def child(self, name: str | int) -> Path:
        if isinstance(name, int):
            return Path(f"{self}[{name}]")
        return Path(f"{self}.{name}" if self else name)


def _show(v: Any) -> str:
    if isinstance(v, bool) or v is None:
        return {True: "true", False: "false", None: "null"}[v]
    r = repr(v)
    return r if len(r) <= 60 else r[:57] + "..."


def _jtype(v: Any) -> str:
    """The JSON type name of a parsed YAML/JSON value, for messages."""
    if v is None:
        return "null"
    if isinstance(v, bool):
        return "a boolean"
    if isinstance(v, int | float):
        return "a number"
    if isinstance(v, str):
        return "a string"
    if isinstance(v, list | tuple):
        return "a list"
    if isinstance(v, Mapping):
        return "a mapping"
    return type(v).__name__


# -- parsing ------------------------------------------------------------------------------------
def parse(cls: Any, data: Any, path: str = "", *,
          error: Callable[[str, str, str], Exception] | None = None) -> Any:
    """Parse ``data`` (plain YAML/JSON values) into ``cls`` (a schema, or any supported type).

    Raises ``error`` (a :class:`SchemaError` subclass; default :class:`SchemaError`) naming the
    key path of the first problem found.
    """
    try:
        return _parse(cls, data, Path(path), FieldInfo())
    except SchemaError as e:
        if error is None or (isinstance(error, type) and isinstance(e, error)):
            raise
        raise error(e.path, e.problem, e.fix) from None


def _range_text(info: FieldInfo) -> str:
    parts = []
    if info.gt is not None:
        parts.append(f"> {info.gt:g}")
    if info.ge is not None:
        parts.append(f">= {info.ge:g}")
    if info.lt is not None:
        parts.append(f"< {info.lt:g}")
    if info.le is not None:
        parts.append(f"<= {info.le:g}")
    return " and ".join(parts)


def _check_range(x: float, path: Path, info: FieldInfo, shown: Any) -> None:
    bad = ((info.gt is not None and not x > info.gt)
           or (info.ge is not None and not x >= info.ge)
           or (info.lt is not None and not x < info.lt)
           or (info.le is not None and not x <= info.le))
    if bad:
        if info.gt == 0 and info.ge is None and info.lt is None and info.le is None:
            raise SchemaError(path, f"= {shown!r} must be positive")
        if info.ge == 0 and info.gt is None and info.lt is None and info.le is None:
            raise SchemaError(path, f"= {shown!r} must not be negative")
        raise SchemaError(path, f"= {shown!r} must be {_range_text(info)}")


#: numbers that YAML 1.2 reads as floats but PyYAML (YAML 1.1: the exponent needs a sign and
#: the mantissa a dot) reads as strings, e.g. 1.0e7, 2e5: data loaded with yaml.safe_load
#: elsewhere must mean what the same file means to us (crosssections.schema.documents)
_YAML11_GAP = re.compile(r"[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9_]+)[eE][-+]?[0-9]+")


def _plain(v: Any) -> Any:
    """numpy values as plain Python ones (arrays as lists, numpy scalars as int/float/bool),
    so that data built in Python (a section's matrices) parses like data read from a file."""
    if type(v).__module__ == "numpy":
        return v.tolist() if hasattr(v, "tolist") else v
    return v


def _parse_number(v: Any, path: Path, info: FieldInfo, integer: bool) -> Any:
    what = "an integer" if integer else "a number"
    if isinstance(v, str) and _YAML11_GAP.fullmatch(v.strip()):
        v = float(v.replace("_", ""))
    if isinstance(v, bool) or not isinstance(v, int | float):
        hint = ""
        if isinstance(v, str):
            try:
                float(v)
                hint = "write the number without quotes"
            except ValueError:
                pass
        raise SchemaError(path, f"must be {what}, got {_show(v)} ({_jtype(v)})", hint)
    if not math.isfinite(v):
        raise SchemaError(path, f"must be a finite number, got {v!r}")
    if integer:
        if v != int(v):
            raise SchemaError(path, f"must be an integer, got {v!r}")
        x: Any = int(v)
    else:
        x = float(v)
    _check_range(x, path, info, x)
    return x


def _resolve(tp: Any) -> Any:
    """``Annotated[X, registry]`` -> the type the registry gives now (a registry has
    ``__schema_type__()``: e.g. the union of the analysis kinds or the Literal of the model
    names registered at run time)."""
    if typing.get_origin(tp) is typing.Annotated:
        for meta in tp.__metadata__:
            if hasattr(meta, "__schema_type__"):
                return meta.__schema_type__()
        return _resolve(typing.get_args(tp)[0])
    return tp


def _parse(tp: Any, v: Any, path: Path, info: FieldInfo) -> Any:
    tp, info = _unwrap(tp, info)
    tp, optional = _optional(_resolve(tp))
    v = _plain(v)
    tp, info = _unwrap(tp, info)
    if v is None:
        if optional or tp is Any:
            return None
        raise SchemaError(path, "must not be null", "give a value or leave the key out")
    if tp is Any:
        return v
    if _is_schema(tp):
        return _parse_object(tp, v, path)
    origin = _origin(tp)
    if tp is bool:
        if not isinstance(v, bool):
            fix = ""
            if isinstance(v, str) and v.strip().lower() in ("true", "false", "yes", "no", "on",
                                                            "off", "1", "0"):
                fix = f"write {path.rsplit('.', 1)[-1]}: true or false without quotes"
            raise SchemaError(path, f"must be true or false (a YAML boolean), got {_show(v)} "
                              f"({_jtype(v)})", fix)
        return v
    if tp is int or tp is float:
        return _parse_number(v, path, info, tp is int)
    if tp is str:
        if not isinstance(v, str):
            raise SchemaError(path, f"must be a string, got {_show(v)} ({_jtype(v)})")
        if info.pattern is not None and not re.search(info.pattern, v):
            raise SchemaError(path, f"= {v!r} does not have the expected form (the pattern "
                              f"{info.pattern})")
        return v
    if origin is Literal:
        choices = _members(tp)
        for c in choices:
            if _same_literal(c, v):
                return c
        raise SchemaError(path, f"must be one of {_choices(choices)}, got {_show(v)}")
    if origin is tuple:
        return _parse_tuple(tp, v, path, info)
    if origin is dict or origin is Mapping:
        kt, vt = _members(tp)
        if not isinstance(v, Mapping):
            raise SchemaError(path, f"must be a mapping, got {_jtype(v)}")
        if info.min_items is not None and len(v) < info.min_items:
            raise SchemaError(path, f"needs at least {_entries(info.min_items)}, got {len(v)}")
        if info.max_items is not None and len(v) > info.max_items:
            raise SchemaError(path, f"takes at most {_entries(info.max_items)}, got {len(v)}")
        info = dataclasses.replace(info, min_items=None, max_items=None)
        out = {}
        for k, item in v.items():
            if kt is int and isinstance(k, str) and _INT_KEY.fullmatch(k.strip()):
                k = int(k)  # JSON object keys are strings
            kk = _parse(kt, k, path.child(str(k)), FieldInfo()) if kt is not str else str(k)
            out[kk] = _parse(vt, item, path.child(str(k)), info)
        return types.MappingProxyType(out)
    if origin is Union:
        return _parse_union(tp, v, path, info)
    if isinstance(tp, type) and isinstance(v, tp):
        return v
    raise TypeError(f"schema: unsupported annotation {tp!r} at {path}")  # pragma: no cover


_INT_KEY = re.compile(r"[-+]?[0-9]+")


def _entries(n: int) -> str:
    return f"{n} entry" if n == 1 else f"{n} entries"


def _choices(choices: tuple) -> str:
    """Literal choices as a list, booleans written as in YAML/JSON."""
    return "[" + ", ".join(("true" if c else "false") if isinstance(c, bool) else repr(c)
                           for c in choices) + "]"


def _same_literal(choice: Any, v: Any) -> bool:
    """``v`` is the Literal choice: equal, and a boolean only for a boolean (1 is not true)."""
    if isinstance(choice, bool) or isinstance(v, bool):
        return isinstance(choice, bool) and isinstance(v, bool) and choice is v
    if isinstance(choice, str) != isinstance(v, str):
        return False
    return isinstance(v, str | int | float) and choice == v


def _parse_tuple(tp: Any, v: Any, path: Path, info: FieldInfo) -> tuple:
    args = _members(tp)
    if isinstance(v, str | bytes) or not isinstance(v, list | tuple):
        want = (f"a list of {len(args)} values" if args and args[-1] is not Ellipsis
                else "a list")
        if args and args[-1] is not Ellipsis and all(a is float for a in args):
            want = f"a list of {len(args)} numbers"
        raise SchemaError(path, f"must be {want}, got {_show(v)} ({_jtype(v)})")
    if args and args[-1] is Ellipsis:
        item = args[0]
        if info.shape is not None:
            _check_shape(v, info.shape, path)
        if info.min_items is not None and len(v) < info.min_items:
            raise SchemaError(path, f"needs at least {_entries(info.min_items)}, got {len(v)}")
        if info.max_items is not None and len(v) > info.max_items:
            raise SchemaError(path, f"takes at most {_entries(info.max_items)}, got {len(v)}")
        sub = dataclasses.replace(info, shape=info.shape[1:] if info.shape else None,
                                  min_items=None, max_items=None)
        return tuple(_parse(item, x, path.child(i), sub) for i, x in enumerate(v))
    if len(v) != len(args):
        what = "numbers" if all(a is float for a in args) else "values"
        raise SchemaError(path, f"must be a list of {len(args)} {what}, got {len(v)}: {_show(v)}")
    sub = dataclasses.replace(info, shape=None, min_items=None, max_items=None)
    return tuple(_parse(a, x, path.child(i), sub) for i, (a, x) in enumerate(zip(args, v)))


def _check_shape(v: Any, shape: tuple[int, ...], path: Path) -> None:
    def dims(x: Any, depth: int) -> bool:
        if depth == len(shape):
            return True
        return (isinstance(x, list | tuple) and len(x) == shape[depth]
                and all(dims(y, depth + 1) for y in x))
    if not dims(v, 0):
        raise SchemaError(path, f"must be a {'x'.join(map(str, shape))} list of numbers")


def _kind_of(cls: type) -> tuple[str, tuple[Any, ...]] | None:
    """("kind", values) when ``cls`` has a ``kind`` (or ``shape``) field typed as a Literal."""
    hints = _hints(cls)
    for name in ("kind", "shape"):
        if name in hints and _origin(_optional(hints[name])[0]) is Literal:
            return (name, _members(_optional(hints[name])[0]))
    return None


def _selector(cls: type) -> tuple[str, tuple[Any, ...]] | None:
    """How a union picks ``cls``: ("kind", values) for a ``kind: Literal`` field, ("key",
    names) for marker keys (:attr:`__schema_select__`), None for the fallback member
    (``__schema_select__ = None``: taken when no other member is selected)."""
    sel = getattr(cls, "__schema_select__", _MISSING)
    if sel is not _MISSING:
        if sel is None:
            return None
        return ("key", (sel,) if isinstance(sel, str) else tuple(sel))
    return _kind_of(cls)


def _parse_union(tp: Any, v: Any, path: Path, info: FieldInfo) -> Any:
    members = _members(tp)
    schemas = [m for m in members if _is_schema(m)]
    if schemas and isinstance(v, Mapping):
        return _parse_object(_pick(schemas, v, path), v, path)
    if schemas and len(schemas) == len(members):
        names = " | ".join(getattr(m, "__schema_name__", m.__name__) for m in schemas)
        raise SchemaError(path, f"must be a mapping ({names}), got {_show(v)} ({_jtype(v)})")
    # scalar / list alternatives: by the input's JSON type
    errors = []
    for m in members:
        if _is_schema(m):
            continue
        if not _accepts_jtype(m, v):
            continue
        try:
            return _parse(m, v, path, info)
        except SchemaError as e:
            errors.append(e)
    if len(errors) == 1:
        raise errors[0]
    kinds = " or ".join(describe_type(m).replace("\\|", "or") for m in members)
    fix = next((e.fix for e in errors if e.fix), "")
    raise SchemaError(path, f"must be {kinds}, got {_show(v)} ({_jtype(v)})", fix)


def _pick(schemas: list[type], v: Mapping, path: Path) -> type:
    by_kind: dict[Any, list[type]] = {}
    kind_key = None
    markers = []
    fallback = None
    for s in schemas:
        sel = _selector(s)
        if sel is None:
            fallback = s
            kd = _kind_of(s)
            if kd is not None:
                kind_key = kd[0]
                for val in kd[1]:
                    by_kind.setdefault(val, []).append(s)
        elif sel[0] == "key":
            markers.append((sel[1], s))
        else:
            kind_key = sel[0]
            for val in sel[1]:
                by_kind.setdefault(val, []).append(s)
    for names, s in markers:
        if any(n in v for n in names):
            return s
    if kind_key is not None:
        if kind_key in v:
            k = v[kind_key]
            for val, members in by_kind.items():
                if _same_literal(val, k):
                    return _variant(members, v)
            raise SchemaError(path.child(kind_key), f"must be one of {sorted(map(str, by_kind))},"
                              f" got {_show(k)}")
        if fallback is None:
            also = "".join(f", or the key {' or '.join(n)}" for n, _ in markers)
            raise SchemaError(path, f"needs {kind_key}: one of {sorted(map(str, by_kind))}{also}")
    if fallback is not None:
        return fallback
    options = [" or ".join(n) for n, _ in markers]
    raise SchemaError(path, f"needs one of the keys {options}")


def _variant(members: list[type], v: Mapping) -> type:
    """Among union members sharing one kind value: the one whose ``__schema_when__`` keys are
    present, else the one without ``__schema_when__``."""
    default = members[0]
    for m in members:
        when = getattr(m, "__schema_when__", None)
        if when is None:
            default = m
        elif any(n in v for n in when):
            return m
    return default


def _accepts_jtype(tp: Any, v: Any) -> bool:
    tp, _ = _optional(_resolve(tp))
    tp, _ = _unwrap(tp, FieldInfo())
    o = _origin(tp)
    if tp is Any:
        return True
    if tp is bool:
        return isinstance(v, bool | str)
    if tp in (int, float):
        return isinstance(v, int | float) and not isinstance(v, bool)
    if tp is str:
        return isinstance(v, str)
    if o is Literal:
        return any(type(c) is type(v) or (isinstance(c, int | float) and not isinstance(c, bool)
                                           and isinstance(v, int | float)
                                           and not isinstance(v, bool)) for c in _members(tp))
    if o is tuple:
        return isinstance(v, list | tuple)
    if o in (dict, Mapping) or _is_schema(tp):
        return isinstance(v, Mapping)
    if o is Union:
        return any(_accepts_jtype(m, v) for m in _members(tp))
    return True


def _parse_object(cls: type, v: Any, path: Path) -> Any:
    where: str = str(path) or getattr(cls, "__schema_root__", "input")
    if not isinstance(v, Mapping):
        raise SchemaError(path, f"must be a mapping, got {_show(v)} ({_jtype(v)})")
    fields = fields_of(cls)
    names: dict[str, str] = {}  # input key -> field name
    keys: dict[str, str] = {}  # field name -> input key
    for f, _, fi in fields:
        keys[f.name] = input_name(f)
        names[keys[f.name]] = f.name
        for a in fi.aliases:
            names[a] = f.name
    extra = getattr(cls, "__schema_extra__", None)  # name of a field taking unknown keys
    unknown = sorted(str(k) for k in v if k not in names)
    if unknown and extra is None:
        allowed = sorted(keys[f.name] for f, _, _ in fields)
        hints = getattr(cls, "__schema_hints__", {})
        fix = next((hints[k] for k in unknown if k in hints), "")
        raise SchemaError("", f"unknown key(s) {unknown} in {where}; allowed: {allowed}", fix,
                          at=path)
    kwargs: dict[str, Any] = {}
    written: dict[str, str] = {}  # field name -> the key as the input wrote it (an alias?)
    for k, item in v.items():
        if k not in names:
            continue
        name = names[k]
        if name in kwargs:
            raise SchemaError(path.child(str(k)), f"repeats {keys[name]!r} (an alias of the same "
                              "key)", "give it once")
        kwargs[name] = item
        written[name] = str(k)
    out: dict[str, Any] = {}
    for f, tp, fi in fields:
        p = path.child(written.get(f.name, keys[f.name]))  # errors name the key as written
        if f.name in kwargs:
            out[f.name] = _parse(tp, kwargs[f.name], p, fi)
        elif not _has_default(f):
            raise SchemaError(path or where, f"needs {keys[f.name]}"
                              + (f" ({fi.doc})" if fi.doc else ""))
    for k, needed in getattr(cls, "__schema_requires__", {}).items():
        missing = [n for n in needed if names.get(n) not in kwargs]
        if names.get(k) in kwargs and missing:
            docs = {keys[f.name]: fi.doc for f, _, fi in fields}
            raise SchemaError(path, f"gives {k} without {' and '.join(missing)}",
                              "; ".join(f"add {n}" + (f" ({docs[n]})" if docs.get(n) else "")
                                        for n in missing))
    if unknown and extra is not None:
        out[extra] = types.MappingProxyType({k: v[k] for k in v if k not in names})
    try:
        obj = cls(**out)
    except Invalid as e:
        raise SchemaError(path.child(e.key) if e.key else path, e.message, e.fix) from None
    object.__setattr__(obj, "_schema_given", frozenset(kwargs))
    check = getattr(obj, "__check__", None)
    if check is not None:
        try:
            check()
        except Invalid as e:
            raise SchemaError(path.child(e.key) if e.key else path, e.message, e.fix) from None
    return obj


def given(obj: Any) -> frozenset[str]:
    """The keys the input gave explicitly for a parsed schema value (the others took their
    defaults); every field for a value made in code."""
    g = getattr(obj, "_schema_given", None)
    if g is None:
        return frozenset(f.name for f in dataclasses.fields(obj))
    return g


# -- back to plain data ---------------------------------------------------------------------------
def to_data(obj: Any, *, drop_none: bool = False) -> Any:
    """A schema value back to plain JSON data (tuples as lists, mappings as dicts)."""
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        out = {}
        for f in dataclasses.fields(obj):
            if f.name.startswith("_") or f.metadata.get("skip"):
                continue
            val = getattr(obj, f.name)
            if drop_none and val is None:
                continue
            out[input_name(f)] = to_data(val, drop_none=drop_none)
        return out
    if isinstance(obj, Mapping):
        return {str(k): to_data(x, drop_none=drop_none) for k, x in obj.items()}
    if isinstance(obj, list | tuple):
        return [to_data(x, drop_none=drop_none) for x in obj]
    if hasattr(obj, "tolist"):  # numpy arrays and scalars
        return obj.tolist()
    return obj


# -- JSON Schema ----------------------------------------------------------------------------------
def json_schema(cls: type, *, title: str = "", id_: str = "") -> dict:
    """The JSON Schema (draft 2020-12) of a schema dataclass, with every nested schema in
    ``$defs``."""
    defs: dict[str, dict] = {}
    root = _js(cls, FieldInfo(), defs)
    defs.pop("\0owners", None)
    out: dict[str, Any] = {"$schema": "https://json-schema.org/draft/2020-12/schema"}
    if id_:
        out["$id"] = id_
    if title:
        out["title"] = title
    out.update(defs.pop(root["$ref"].rsplit("/", 1)[1]) if "$ref" in root else root)
    if defs:
        out["$defs"] = dict(sorted(defs.items()))
    return out


def _num_schema(tp: Any, info: FieldInfo) -> dict:
    s: dict[str, Any] = {"type": "integer" if tp is int else "number"}
    if info.gt is not None:
        s["exclusiveMinimum"] = info.gt
    if info.ge is not None:
        s["minimum"] = info.ge
    if info.lt is not None:
        s["exclusiveMaximum"] = info.lt
    if info.le is not None:
        s["maximum"] = info.le
    return s


def _js(tp: Any, info: FieldInfo, defs: dict) -> dict:
    tp, info = _unwrap(tp, info)
    tp, optional = _optional(_resolve(tp))
    tp, info = _unwrap(tp, info)
    s = _js_inner(tp, info, defs)
    if optional:
        return {"anyOf": [s, {"type": "null"}]}
    return s


def _js_inner(tp: Any, info: FieldInfo, defs: dict) -> dict:
    if tp is Any:
        return {}
    if _is_schema(tp):
        owners = defs.setdefault("\0owners", {})  # def name -> class (dropped at the end)
        name = tp.__name__
        if owners.get(name, tp) is not tp:  # two schemas of one name: qualify the second
            name = f"{tp.__module__}.{tp.__qualname__}".replace(".", "_")
        if name not in defs:
            owners[name] = tp
            defs[name] = {}  # placeholder against recursion
            defs[name] = _js_object(tp, defs)
        return {"$ref": f"#/$defs/{name}"}
    o = _origin(tp)
    if tp is bool:
        return {"type": "boolean"}
    if tp in (int, float):
        return _num_schema(tp, info)
    if tp is str:
        return {"type": "string"} | ({"pattern": info.pattern} if info.pattern else {})
    if o is Literal:
        return {"enum": list(_members(tp))}
    if o is tuple:
        args = _members(tp)
        if args and args[-1] is Ellipsis:
            sub = dataclasses.replace(info, shape=info.shape[1:] if info.shape else None,
                                      min_items=None, max_items=None)
            s: dict[str, Any] = {"type": "array", "items": _js(args[0], sub, defs)}
            n_min = info.shape[0] if info.shape else info.min_items
            n_max = info.shape[0] if info.shape else info.max_items
            if n_min is not None:
                s["minItems"] = n_min
            if n_max is not None:
                s["maxItems"] = n_max
            return s
        sub = dataclasses.replace(info, shape=None)
        items = [_js(a, sub, defs) for a in args]
        if all(i == items[0] for i in items):
            return {"type": "array", "items": items[0], "minItems": len(args),
                    "maxItems": len(args)}
        return {"type": "array", "prefixItems": items, "items": False, "minItems": len(args)}
    if o in (dict, Mapping):
        kt, vt = _members(tp)
        sub = dataclasses.replace(info, min_items=None, max_items=None)
        out: dict[str, Any] = {"type": "object", "additionalProperties": _js(vt, sub, defs)}
        if info.min_items is not None:
            out["minProperties"] = info.min_items
        if info.max_items is not None:
            out["maxProperties"] = info.max_items
        if kt is int:
            out["propertyNames"] = {"pattern": "^[-+]?[0-9]+$"}
        return out
    if tp is dict:
        return {"type": "object"}
    if tp is list:
        return {"type": "array"}
    if o is Union:
        return {"anyOf": [_js(m, info, defs) for m in _members(tp)]}
    return {}  # pragma: no cover


def _js_object(cls: type, defs: dict) -> dict:
    props: dict[str, Any] = {}
    required = []
    alternatives: list[list[str]] = []  # at least one of each list (a required key's aliases)
    extra = getattr(cls, "__schema_extra__", None)
    for f, tp, fi in fields_of(cls):
        if f.name == extra:
            continue
        name = input_name(f)
        s = dict(_js(tp, fi, defs))
        desc = fi.doc
        if fi.unit:
            s["x-unit"] = fi.unit
        if _has_default(f):
            d = _default(f)
            if d is not None and not callable(d):
                try:
                    s["default"] = to_data(d)
                except TypeError:  # pragma: no cover
                    pass
            if fi.default_doc:
                desc = f"{desc} (default: {fi.default_doc})" if desc else fi.default_doc
        elif fi.aliases:
            alternatives.append([name, *fi.aliases])
        else:
            required.append(name)
        if desc:
            s["description"] = desc
        props[name] = s
        for a in fi.aliases:
            props[a] = dict(s, description=f"accepted alias of {name}")
    out: dict[str, Any] = {"type": "object", "properties": props}
    doc = (cls.__doc__ or "").strip().split("\n\n")[0].replace("\n", " ")
    if doc and not doc.startswith(cls.__name__ + "("):  # not the dataclass's own signature
        out["description"] = doc
    if getattr(cls, "__schema_extra__", None) is None:
        out["additionalProperties"] = False
    sel = _selector(cls)
    # a marker key must be present to select this member of a union
    need = list(required)
    markers = list(sel[1]) if sel is not None and sel[0] == "key" else []
    when = getattr(cls, "__schema_when__", None)
    markers = markers or list(when or ())
    if len(markers) == 1 and markers[0] not in need:
        need.append(markers[0])
    elif len(markers) > 1:
        alternatives.append(markers)
    if need:
        out["required"] = need
    if len(alternatives) == 1:
        out["anyOf"] = [{"required": [n]} for n in alternatives[0]]
    elif alternatives:
        out["allOf"] = [{"anyOf": [{"required": [n]} for n in alt]} for alt in alternatives]
    requires = getattr(cls, "__schema_requires__", None)
    if requires:
        out["dependentRequired"] = {k: list(v) for k, v in requires.items()}
    return out


# -- reference tables ---------------------------------------------------------------------------
def describe_type(tp: Any, info: FieldInfo | None = None) -> str:
    """A short human description of an annotation (for tables and messages)."""
    info = info or FieldInfo()
    tp, info = _unwrap(tp, info)
    tp, optional = _optional(_resolve(tp))
    tp, info = _unwrap(tp, info)
    o = _origin(tp)
    if tp is Any:
        s = "any"
    elif _is_schema(tp):
        s = getattr(tp, "__schema_name__", tp.__name__)
    elif tp is bool:
        s = "boolean"
    elif tp is int:
        s = "integer"
    elif tp is float:
        s = "number"
    elif tp is str:
        s = "string"
    elif o is Literal:
        s = " \\| ".join(f"`{m}`" for m in _members(tp))
    elif o is tuple:
        args = _members(tp)
        if args and args[-1] is Ellipsis:
            if info.shape:
                s = f"{'x'.join(map(str, info.shape))} matrix"
            else:
                s = f"list of {describe_type(args[0])}"
        elif all(a is float for a in args):
            s = f"{len(args)} numbers"
        else:
            s = "[" + ", ".join(describe_type(a) for a in args) + "]"
    elif o in (dict, Mapping):
        s = f"mapping of {describe_type(_members(tp)[1])}"
    elif o is Union:
        s = " or ".join(describe_type(m) for m in _members(tp))
    else:  # pragma: no cover
        s = str(tp)
    rng = _range_text(info)
    if rng and tp in (int, float):
        s += f" ({rng})"
    return s + (" or null" if optional else "")


def markdown_table(cls: type) -> str:
    """The reference table of a schema's keys: key, type, default, meaning (and unit)."""
    rows = ["| key | type | default | meaning |", "|---|---|---|---|"]
    for f, tp, fi in fields_of(cls):
        if f.name == getattr(cls, "__schema_extra__", None):
            continue
        if _has_default(f):
            d = _default(f)
            if fi.default_doc:
                dflt = fi.default_doc
            elif d is None:
                dflt = "none"
            else:
                dflt = f"`{_fmt(to_data(d))}`"
        else:
            dflt = "required"
        name = f"`{input_name(f)}`" + "".join(f" (alias `{a}`)" for a in fi.aliases)
        meaning = fi.doc.replace("|", "\\|")
        if fi.unit:
            meaning += f" [{fi.unit}]"
        rows.append(f"| {name} | {describe_type(tp, fi)} | {dflt} | {meaning} |")
    return "\n".join(rows)


def _fmt(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, list):
        return "[" + ", ".join(_fmt(x) for x in v) + "]"
    if isinstance(v, float):
        return f"{v:g}"
    return str(v)
