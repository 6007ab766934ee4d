import ast
import inspect
import os
import subprocess
import sys

import cairn._cairn
from conftest import SOURCE_DIR

STUBS = SOURCE_DIR / "python" / "cairn" / "_cairn.pyi"
GENERATOR = SOURCE_DIR / "python" / "tools" / "generate_stubs.py"


def test_checked_in_stubs_match_the_built_module():
    generated = subprocess.run([sys.executable, str(GENERATOR)], check=True, capture_output=True,
                               text=True, env=dict(os.environ)).stdout
    assert generated == STUBS.read_text(), (
        "python/cairn/_cairn.pyi is stale: regenerate it with python/tools/generate_stubs.py")


def test_stubs_declare_every_public_name():
    tree = ast.parse(STUBS.read_text())
    declared = {node.name for node in tree.body if isinstance(node, (ast.ClassDef, ast.FunctionDef))}
    public = {name for name in vars(cairn._cairn) if not name.startswith("_")}
    assert public == declared


def has_docstring(function):
    """pybind11 puts the signature first; a docstring is anything after it."""
    return len([line for line in (function.__doc__ or "").splitlines() if line.strip()]) >= 2


def test_every_public_class_function_and_method_is_documented():
    undocumented = []
    for name, value in vars(cairn._cairn).items():
        if name.startswith("_"):
            continue
        if not inspect.isclass(value):
            if not has_docstring(value):
                undocumented.append(name)
            continue
        if not (value.__doc__ or "").strip():
            undocumented.append(name)
        for member_name, member in vars(value).items():
            if member_name.startswith("_") or isinstance(member, property):
                continue
            if callable(member) and not has_docstring(member):
                undocumented.append(f"{name}.{member_name}")
    assert undocumented == []
