#!/usr/bin/env python3
"""Writes the type stubs of the extension cairn._cairn (python/cairn/_cairn.pyi) from the
signatures pybind11 puts in its docstrings:

    PYTHONPATH=build/python python3 python/tools/generate_stubs.py > python/cairn/_cairn.pyi

python/tests/test_stubs.py runs it and fails when the checked-in stubs differ, so a binding
changed without its stubs does not pass the tests. (pybind11-stubgen is not packaged in Debian
12; this covers what the module uses: classes, properties, methods, overloads, functions.)
"""

import inspect
import re
import sys

import cairn._cairn as module

HEADER = '''\
# Type stubs of cairn._cairn, written by python/tools/generate_stubs.py: do not edit by hand.
from typing import Any, Callable, overload

import numpy
import numpy.typing

ArrayLike = numpy.typing.ArrayLike
NDArray = numpy.typing.NDArray[numpy.float64]

__version__: str
'''

# Functions whose py::handle parameters take a trajectory or a graph (elsewhere: array-likes).
TRAJECTORY_FUNCTIONS = ("ate", "rpe", "write_tum")


def python_type(text):
    text = text.replace("cairn._cairn.", "")
    text = re.sub(r"numpy\.ndarray\[numpy\.float64(\[[^\]]*\])*\]", "NDArray", text)
    text = re.sub(r"\b(List|Dict|Tuple)\[", lambda m: m.group(1).lower() + "[", text)
    text = re.sub(r"\bOptional\[(\w+)\]", r"\1 | None", text)
    text = text.replace("Callable[[IncrementalIteration], object]",
                        "Callable[[IncrementalIteration], object] | None")
    return text


def signature(text, handle_type):
    text = python_type(text)
    text = re.sub(r"\bself: \w+", "self", text)
    text = text.replace(": handle", f": {handle_type}")
    text = text.replace("registry: Registry = None", "registry: Registry | None = None")
    return text.replace("**kwargs", "**kwargs: Any")


def signatures(function, handle_type="ArrayLike"):
    found = []
    for line in (function.__doc__ or "").splitlines():
        match = re.match(r"^(?:\d+\. )?\w+(\(.*\) -> .*)$", line.strip())
        if match:
            found.append(signature(match.group(1), handle_type))
    return found


def property_type(prop):
    first = (prop.fget.__doc__ or "").splitlines()
    match = re.search(r"-> (.*)$", first[0]) if first else None
    return python_type(match.group(1)) if match else "Any"


def class_stub(name, cls):
    bases = [b.__name__ for b in cls.__bases__ if b.__name__ != "pybind11_object"]
    lines = [f"class {name}({', '.join(bases)}):" if bases else f"class {name}:"]
    for member_name, member in sorted(vars(cls).items()):
        special = member_name in ("__init__", "__len__", "__copy__", "__deepcopy__")
        if member_name.startswith("_") and not special:
            continue
        if isinstance(member, property):
            kind = property_type(member)
            if member.fset is not None:
                lines.append(f"    {member_name}: {kind}")
            else:
                lines += ["    @property", f"    def {member_name}(self) -> {kind}: ..."]
        elif isinstance(member, staticmethod):
            for text in signatures(member.__func__):
                lines += ["    @staticmethod", f"    def {member_name}{text}: ..."]
        elif callable(member):
            found = signatures(member)
            for text in found:
                if len(found) > 1:
                    lines.append("    @overload")
                lines.append(f"    def {member_name}{text}: ...")
    if len(lines) == 1:
        lines.append("    ...")
    return lines


def main():
    lines = [HEADER]
    for name, value in sorted(vars(module).items()):
        if name.startswith("_"):
            continue
        if inspect.isclass(value) and issubclass(value, BaseException):
            bases = ", ".join(b.__name__ for b in value.__bases__)
            lines += [f"class {name}({bases}): ...", ""]
        elif inspect.isclass(value):
            lines += class_stub(name, value) + [""]
        elif callable(value):
            handle_type = "Trajectory | PoseGraph" if name in TRAJECTORY_FUNCTIONS else "ArrayLike"
            lines += [f"def {name}{text}: ..." for text in signatures(value, handle_type)]
    sys.stdout.write("\n".join(lines).rstrip() + "\n")


if __name__ == "__main__":
    main()
