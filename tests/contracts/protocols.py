"""What the contract suites check of every implementation: that it has its protocol's shape."""

from __future__ import annotations

import inspect

_VARIADIC = (inspect.Parameter.VAR_POSITIONAL, inspect.Parameter.VAR_KEYWORD)


def assert_implements(impl: object, protocol: type) -> None:
    """Assert that ``impl`` has every attribute and method of ``protocol``, each method taking
    what the protocol's takes: the same positional parameters in order, the same keywords, a
    default wherever the protocol has one, and a default for any parameter the protocol lacks.
    """
    assert isinstance(impl, protocol), f"{type(impl).__name__} is not a {protocol.__name__}"
    owner = type(impl).__name__
    for name in getattr(protocol, "__annotations__", {}):
        assert hasattr(impl, name), f"{owner} lacks the attribute {name!r}"
    for name, member in vars(protocol).items():
        if name.startswith("_") or not inspect.isfunction(member):
            continue
        want = list(inspect.signature(member).parameters.values())[1:]  # without self
        have = inspect.signature(getattr(impl, name)).parameters
        where = f"{owner}.{name}{inspect.signature(getattr(impl, name))}"
        positional = [p.name for p in want if p.kind is p.POSITIONAL_OR_KEYWORD]
        its_positional = [p.name for p in have.values() if p.kind is p.POSITIONAL_OR_KEYWORD]
        assert its_positional[: len(positional)] == positional, (where, positional)
        for p in want:
            q = have.get(p.name)
            assert q is not None, f"{where} lacks the parameter {p.name!r}"
            if p.kind is p.KEYWORD_ONLY:
                assert q.kind in (q.KEYWORD_ONLY, q.POSITIONAL_OR_KEYWORD), (where, p.name)
            if p.default is not p.empty:
                assert q.default is not q.empty, f"{where}: {p.name!r} needs a default"
        wanted = {p.name for p in want}
        for q in have.values():
            if q.name not in wanted and q.kind not in _VARIADIC:
                assert q.default is not q.empty, f"{where}: {q.name!r} is not in the protocol"
