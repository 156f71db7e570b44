"""Dataclasses without generated code: the same classes as ``dataclasses.dataclass`` makes,
faster to define.

``dataclasses.dataclass`` writes the source of ``__init__``, ``__repr__``, ``__eq__``,
``__hash__`` (and, frozen, ``__setattr__`` and ``__delattr__``) for every class and compiles
it with ``exec``: about 0.8 ms a class. The scene, spec and OUT schemas and the modules a rod
run imports define some 200 of them, which made every run of ``python -m rodfem run`` about
0.1 s slower than before the schemas were typed. :func:`dataclass` lets ``dataclasses`` make
the fields (so ``dataclasses.fields``, ``replace``, ``asdict`` and ``is_dataclass`` see a
dataclass) and attaches shared functions for the methods: about 5 times faster to define,
a few microseconds slower to construct (the schemas and results make hundreds of objects per
run, not millions).

Behaviour kept: positional and keyword arguments (``kw_only`` fields keyword only), defaults
and default factories, ``init=False`` fields with defaults, ``__post_init__``, frozen
instances (``dataclasses.FrozenInstanceError``), comparison and hashing by the fields'
values (``compare``, ``hash`` and ``repr`` of each field honoured; a mutable class with
``eq`` is unhashable, as with ``dataclasses``), and methods a class defines itself.
Not supported (refused): ``order``, ``slots``, ``InitVar``.
"""

from __future__ import annotations

import dataclasses
import inspect
import typing
from collections.abc import Callable
from typing import Any

__all__ = ["dataclass"]

_T = typing.TypeVar("_T", bound=type)


class _InitSpec(typing.NamedTuple):
    names: tuple[str, ...]  # every init field, in order
    positional: int  # how many of the first may be given by position
    defaults: dict[str, Any]  # init field -> default value
    factories: dict[str, Callable[[], Any]]  # init field -> default factory
    later: tuple[tuple[str, Any, Any], ...]  # init=False fields: (name, default, factory)


def _init_spec(cls: type) -> _InitSpec:
    spec = cls.__dict__.get("__lean_init__")
    if spec is None:
        fs = dataclasses.fields(cls)  # type: ignore[arg-type]  # cls is a dataclass
        init = [f for f in fs if f.init]
        positional = 0
        for f in init:
            if f.kw_only:
                break
            positional += 1
        spec = _InitSpec(
            tuple(f.name for f in init), positional,
            {f.name: f.default for f in init if f.default is not dataclasses.MISSING},
            {f.name: f.default_factory for f in init
             if f.default_factory is not dataclasses.MISSING},
            tuple((f.name, f.default, f.default_factory) for f in fs if not f.init))
        type.__setattr__(cls, "__lean_init__", spec)
    return spec


def _init(self: Any, *args: Any, **kwargs: Any) -> None:
    cls = type(self)
    spec = _init_spec(cls)
    if len(args) > spec.positional:
        raise TypeError(f"{cls.__name__}() takes {spec.positional} positional arguments but "
                        f"{len(args)} were given")
    values = dict(zip(spec.names, args))
    for k, v in kwargs.items():
        if k in values:
            raise TypeError(f"{cls.__name__}() got multiple values for argument {k!r}")
        values[k] = v
    if len(values) > len(args):
        unknown = set(values) - set(spec.names)
        if unknown:
            raise TypeError(f"{cls.__name__}() got an unexpected keyword argument "
                            f"{sorted(unknown)[0]!r}")
    set_ = object.__setattr__
    for name in spec.names:
        if name in values:
            set_(self, name, values[name])
        elif name in spec.defaults:
            set_(self, name, spec.defaults[name])
        elif name in spec.factories:
            set_(self, name, spec.factories[name]())
        else:
            raise TypeError(f"{cls.__name__}() missing required argument {name!r}")
    for name, default, factory in spec.later:
        if default is not dataclasses.MISSING:
            set_(self, name, default)
        elif factory is not dataclasses.MISSING:
            set_(self, name, factory())
    post = getattr(self, "__post_init__", None)
    if post is not None:
        post()


def _compared(self: Any) -> tuple:
    return tuple(getattr(self, f.name) for f in dataclasses.fields(self) if f.compare)


def _eq(self: Any, other: Any) -> Any:
    if other.__class__ is not self.__class__:
        return NotImplemented
    return _compared(self) == _compared(other)


def _hash(self: Any) -> int:
    return hash(tuple(getattr(self, f.name) for f in dataclasses.fields(self)
                      if (f.compare if f.hash is None else f.hash)))


def _repr(self: Any) -> str:
    inner = ", ".join(f"{f.name}={getattr(self, f.name)!r}" for f in dataclasses.fields(self)
                      if f.repr)
    return f"{type(self).__qualname__}({inner})"


def _frozen(c: type) -> tuple[Callable, Callable]:
    """``__setattr__`` and ``__delattr__`` of a frozen class, as ``dataclasses`` makes them: an
    instance of the class itself refuses every attribute, one of a subclass its fields."""
    names = frozenset(f.name for f in dataclasses.fields(c))  # type: ignore[arg-type]

    def __setattr__(self: Any, name: str, value: Any) -> None:
        if type(self) is c or name in names:
            raise dataclasses.FrozenInstanceError(f"cannot assign to field {name!r}")
        super(c, self).__setattr__(name, value)

    def __delattr__(self: Any, name: str) -> None:
        if type(self) is c or name in names:
            raise dataclasses.FrozenInstanceError(f"cannot delete field {name!r}")
        super(c, self).__delattr__(name)

    return __setattr__, __delattr__


def _make(cls: type, *, frozen: bool, eq: bool, repr: bool, kw_only: bool) -> type:
    if any(isinstance(v, dataclasses.InitVar) or "InitVar" in str(v)
           for v in inspect.get_annotations(cls).values()):
        raise TypeError(f"{cls.__name__}: InitVar is not supported by crosssections.lean")
    c = dataclasses.dataclass(init=False, repr=False, eq=False, match_args=False,
                              kw_only=kw_only)(cls)
    own = c.__dict__

    def put(name: str, fn: Any) -> None:
        if name not in own:
            type.__setattr__(c, name, fn)

    put("__init__", _init)
    if repr:
        put("__repr__", _repr)
    if eq:
        put("__eq__", _eq)
        # as dataclasses: frozen + eq hashes by value; mutable + eq is unhashable
        if "__hash__" not in own or own["__hash__"] is None:
            type.__setattr__(c, "__hash__", _hash if frozen else None)
    if frozen:
        setattr_, delattr_ = _frozen(c)
        put("__setattr__", setattr_)
        put("__delattr__", delattr_)
    return c


@typing.overload
def dataclass(cls: _T, /) -> _T: ...
@typing.overload
def dataclass(*, frozen: bool = False, eq: bool = True, repr: bool = True,
              kw_only: bool = False) -> Callable[[_T], _T]: ...


@typing.dataclass_transform()
def dataclass(cls: Any = None, /, *, frozen: bool = False, eq: bool = True, repr: bool = True,
              kw_only: bool = False) -> Any:
    """``@dataclasses.dataclass(frozen=..., eq=..., repr=..., kw_only=...)`` without generated
    code (module docstring)."""

    def wrap(c: type) -> type:
        return _make(c, frozen=frozen, eq=eq, repr=repr, kw_only=kw_only)

    return wrap if cls is None else wrap(cls)
