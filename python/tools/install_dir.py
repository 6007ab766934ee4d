#!/usr/bin/env python3
"""Prints where `cmake --install` puts the package `cairn`, relative to the prefix given: the
first of lib/python3.X/dist-packages, lib/python3/dist-packages (Debian's) and
lib/python3.X/site-packages that this interpreter searches below the prefix, else the last."""

import os
import sys

prefix = os.path.abspath(sys.argv[1])
version = "python%d.%d" % sys.version_info[:2]
candidates = [f"lib/{version}/dist-packages", "lib/python3/dist-packages",
              f"lib/{version}/site-packages"]
searched = {os.path.abspath(path) for path in sys.path if path}
print(next((c for c in candidates if os.path.join(prefix, c) in searched), candidates[-1]))
