"""crosssections.lean.dataclass against the standard library's dataclasses.dataclass.

Reference: the same class body decorated by ``dataclasses.dataclass`` with the same options, in
the same test: every construction, comparison, hash, repr, error and ``dataclasses`` helper must
behave alike (the error messages may differ; the exception types may not).
"""

from __future__ import annotations

import dataclasses
import pickle

import pytest

from crosssections import lean


def _pair(body: dict, **options):
    """The class made from ``body`` by both decorators."""
    def make(deco):
        ns = dict(body)
        cls = type("Point", (), ns)
        return deco(**options)(cls)
    return make(dataclasses.dataclass), make(lean.dataclass)


def _body():
    return {"__annotations__": {"x": "float", "y": "float", "tags": "list", "label": "str"},
            "y": 2.0, "tags": dataclasses.field(default_factory=list),
            "label": dataclasses.field(default="p", compare=False, repr=False)}


def _outcome(fn, *args):
    try:
        return ("ok", fn(*args))
    except Exception as e:  # the type is the contract, not the message
        return ("error", type(e))


@pytest.mark.parametrize("options", [{}, {"frozen": True}, {"eq": False},
                                     {"frozen": True, "eq": False}, {"kw_only": True},
                                     {"frozen": True, "kw_only": True}])
def test_lean_dataclass_behaves_as_the_standard_one(options):
    std, ours = _pair(_body(), **options)
    calls = [lambda C: C(1.0), lambda C: C(1.0, 3.0), lambda C: C(x=1.0, y=3.0, tags=[1]),
             lambda C: C(), lambda C: C(1.0, x=2.0), lambda C: C(1.0, 2.0, [], "q", 5),
             lambda C: C(x=1.0, z=0)]
    for call in calls:
        a, b = _outcome(call, std), _outcome(call, ours)
        assert a[0] == b[0], (options, a, b)
        if a[0] == "error":
            assert a[1] is b[1]
            continue
        p, q = a[1], b[1]
        assert dataclasses.asdict(p) == dataclasses.asdict(q)
        assert repr(p).replace("Point", "") == repr(q).replace("Point", "")
        twin_p, twin_q = call(std), call(ours)
        assert (p == twin_p) == (q == twin_q)
        assert (p == dataclasses.replace(p, label="other")) == (
            q == dataclasses.replace(q, label="other"))  # label: compare=False
        assert (p == dataclasses.replace(p, x=9.0)) == (q == dataclasses.replace(q, x=9.0))
        hp, hq = (_outcome(hash, dataclasses.replace(v, tags=())) for v in (p, q))
        assert hp[0] == hq[0]  # frozen + eq hashes, mutable + eq does not, eq=False by id
        if hp[0] == "ok" and options.get("eq", True):
            assert hp[1] == hq[1]  # by value: the same tuple hashed
        sp, sq = (_outcome(setattr, v, "x", 5.0) for v in (p, q))
        assert sp[0] == sq[0] and (sp[0] == "ok" or sp[1] is sq[1])
        assert dataclasses.is_dataclass(q) and [f.name for f in dataclasses.fields(q)] == [
            "x", "y", "tags", "label"]


def test_post_init_and_fields_outside_init():
    log = []

    def post(self):
        log.append(self.x)
        object.__setattr__(self, "square", self.x ** 2)

    body = {"__annotations__": {"x": "float", "square": "float", "seen": "list"},
            "square": dataclasses.field(init=False, default=0.0),
            "seen": dataclasses.field(init=False, default_factory=list),
            "__post_init__": post}
    std, ours = _pair(body, frozen=True)
    p, q = std(3.0), ours(3.0)
    assert (p.square, p.seen) == (q.square, q.seen) == (9.0, [])
    assert log == [3.0, 3.0]
    assert _outcome(std, 1.0, 2.0)[1] is _outcome(ours, 1.0, 2.0)[1] is TypeError


def test_a_class_keeps_its_own_methods():
    body = {"__annotations__": {"x": "float"}, "__repr__": lambda self: "mine"}
    std, ours = _pair(body, frozen=True)
    assert repr(std(2.0)) == repr(ours(2.0)) == "mine"
    assert ours(2.0) == ours(2.0) and hash(ours(2.0)) == hash(std(2.0))


@lean.dataclass(frozen=True)
class _Module:
    a: int
    b: tuple = ()


def test_pickle_and_copy_of_a_module_level_class():
    import copy
    v = _Module(1, (2,))
    assert pickle.loads(pickle.dumps(v)) == v
    assert copy.copy(v) == v and copy.deepcopy(v) == v
    with pytest.raises(dataclasses.FrozenInstanceError):
        v.a = 2


def test_a_plain_subclass_of_a_frozen_class_may_add_attributes():
    """As with dataclasses: a frozen class's own instances refuse every attribute; an instance
    of a plain subclass refuses the fields only."""
    std, ours = _pair({"__annotations__": {"x": "float"}}, frozen=True)
    for base in (std, ours):
        sub = type("Sub", (base,), {})
        v = sub(1.0)
        v.extra = 2.0
        assert v.extra == 2.0
        with pytest.raises(dataclasses.FrozenInstanceError):
            v.x = 3.0
        with pytest.raises(dataclasses.FrozenInstanceError):
            base(1.0).extra = 2.0
