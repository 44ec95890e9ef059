"""The examples in the docstrings run: those of the extension (written in the Rust binding,
shown by help()) and of the Python modules."""

import doctest
import importlib
import sys

import pytest

import alloc


@pytest.mark.parametrize("module", ["alloc._alloc", "alloc", "alloc.sim"])
def test_docstring_examples(module):
    mod = importlib.import_module(module)
    result = doctest.testmod(mod, extraglobs=vars(alloc), optionflags=doctest.ELLIPSIS)
    assert result.attempted > 0, f"no examples found in {module}"
    assert result.failed == 0


def test_every_public_name_has_a_docstring():
    missing = []
    for name in alloc.__all__:
        obj = getattr(alloc, name)
        if name.startswith("__") or isinstance(obj, (int, str)):
            continue
        if not (obj.__doc__ or "").strip():
            missing.append(name)
        for attr, member in vars(obj).items() if isinstance(obj, type) else ():
            if not attr.startswith("_") and not (getattr(member, "__doc__", "") or "").strip():
                missing.append(f"{name}.{attr}")
    assert missing == []


def test_help_shows_signatures():
    # A class's signature reaches an abi3 extension's type only from CPython 3.10.
    if sys.version_info >= (3, 10):
        assert "yaw_reserve=None" in str(alloc.WCA.__text_signature__)
    text = alloc.TiltAllocator.__doc__ or ""
    assert "Problem 2" in text
    assert alloc.WCA.allocate_batch.__text_signature__ == "($self, commands, out=None, fields=None)"
