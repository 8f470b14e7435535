"""The shipped suites (``configs/``) go into the wheel as ``ttcbench/_suites``.

Everything else about the build is in ``pyproject.toml``; this only copies the suites, so
that ``ttcbench run paper`` works from a wheel as from a checkout (which reads ``configs/``).
"""

import shutil
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

CONFIGS = Path(__file__).resolve().parent / "configs"


class BuildWithSuites(build_py):
    """``build_py`` plus a copy of ``configs/`` (YAML files and the profiles they name)."""

    def run(self) -> None:
        super().run()
        if getattr(self, "editable_mode", False) or not CONFIGS.is_dir():
            return  # an editable install reads configs/ where it is
        target = Path(self.build_lib) / "ttcbench" / "_suites"
        shutil.rmtree(target, ignore_errors=True)
        shutil.copytree(CONFIGS, target, ignore=shutil.ignore_patterns("*~", ".*"))


setup(cmdclass={"build_py": BuildWithSuites})
