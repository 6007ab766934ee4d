"""Runs the Python snippets of the README and docs/python.md, in order, as a reader would."""

import re

import pytest

from conftest import BINARY_DIR, SOURCE_DIR

PLUGIN = BINARY_DIR / "examples" / "custom_factor" / "planar_motion_plugin.so"


def snippets(path):
    return re.findall(r"```python\n(.*?)```", path.read_text(), re.S)


@pytest.mark.parametrize("document", ["README.md", "docs/python.md"])
def test_snippets_run(document, monkeypatch):
    path = SOURCE_DIR / document
    blocks = snippets(path)
    assert blocks, f"{document} has no Python snippet"
    monkeypatch.chdir(SOURCE_DIR)
    # The docs name build/ paths; a build elsewhere stands in for it.
    namespace = {}
    for block in blocks:
        if "load_plugin" in block and not PLUGIN.is_file():
            continue  # CAIRN_SHARED_LIBS=OFF: no plugins
        block = block.replace('"build/', f'"{BINARY_DIR}/')
        exec(compile(block, str(path), "exec"), namespace)  # a failing snippet raises
