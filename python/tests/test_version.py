import re

import cairn
from conftest import SOURCE_DIR


def test_version_is_the_projects():
    cmake = (SOURCE_DIR / "CMakeLists.txt").read_text()
    version = re.search(r"project\(cairn VERSION ([0-9.]+)", cmake).group(1)
    assert cairn.__version__ == version
