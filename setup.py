"""Build hook: ship the paper's scenarios and the validation cases inside the package.

``railexu figures`` and ``railexu validate`` read ``models/paper_fig*.toml`` (the validation cases
also ``models/track_continuous.toml``) and ``validation/case_*.py``. They stay where they are in
the source tree (one copy, edited there); building a wheel copies them to
``railexu/shipped/models/`` and ``railexu/shipped/validation/``, where :mod:`railexu.shipped`
finds them through :mod:`importlib.resources` in an installed package.
Everything else is in pyproject.toml.
"""
import shutil
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

#: Source-tree folder -> the files of it the package ships: the scenario files (the paper's, and the
#: continuous track the validation cases read) with the tables they name, and the cases.
SHIPPED = {"models": ("*.toml", "data/*.csv"), "validation": ("case_*.py",)}


class BuildWithShippedFiles(build_py):
    """build_py, plus the copies of :data:`SHIPPED` (not in an editable install: it reads the tree)."""

    def run(self):
        super().run()
        if getattr(self, "editable_mode", False):
            return
        root = Path(__file__).resolve().parent
        for folder, patterns in SHIPPED.items():
            target = Path(self.build_lib) / "railexu" / "shipped" / folder
            target.mkdir(parents=True, exist_ok=True)
            for pattern in patterns:
                for path in sorted((root / folder).glob(pattern)):
                    (target / path.relative_to(root / folder)).parent.mkdir(parents=True, exist_ok=True)
                    shutil.copy2(path, target / path.relative_to(root / folder))


setup(cmdclass={"build_py": BuildWithShippedFiles})
