"""railexu figures and railexu validate from an installed package, not from a checkout.

The package is built as a wheel would be (setup.py's build_py, whose build folder is what
bdist_wheel packs) into a folder outside the checkout, and run from another folder with only that
on its path: the paper's scenarios and the validation cases must come from inside it, through
importlib.resources, and be the checkout's files.
"""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

PROBE = """
import json
from railexu.export.paper import PANELS, default_models_folder
from railexu.scenario import load_scenario
from railexu.validation import case_modules, default_case_folder
models = default_models_folder()
for name in PANELS.values():
    load_scenario(models / name)
print(json.dumps({"models": str(models), "cases": str(default_case_folder()),
                  "case_files": [m.__file__ for m in case_modules(fast_only=False)]}))
"""


@pytest.fixture(scope="module")
def built_package(tmp_path_factory) -> Path:
    source = tmp_path_factory.mktemp("source")
    for name in ("railexu", "models", "validation"):
        shutil.copytree(ROOT / name, source / name, ignore=shutil.ignore_patterns("__pycache__"))
    for name in ("pyproject.toml", "setup.py", "MANIFEST.in", "README.md"):
        shutil.copy2(ROOT / name, source / name)
    lib = tmp_path_factory.mktemp("site") / "lib"
    done = subprocess.run([sys.executable, "setup.py", "-q", "build_py", "--build-lib", str(lib)], cwd=source,
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    return lib


def test_figures_and_validate_read_the_files_shipped_inside_the_package(built_package, tmp_path):
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    env = {**os.environ, "PYTHONPATH": str(built_package), "MPLBACKEND": "Agg"}
    done = subprocess.run([sys.executable, "-c", PROBE], cwd=elsewhere, env=env, capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, done.stderr
    found = json.loads(done.stdout.strip().splitlines()[-1])
    shipped = built_package / "railexu" / "shipped"
    assert Path(found["models"]) == shipped / "models"
    assert Path(found["cases"]) == shipped / "validation"
    checkout_cases = sorted(p.name for p in (ROOT / "validation").glob("case_*.py"))
    assert sorted(Path(f).name for f in found["case_files"]) == checkout_cases
    assert all(Path(f).parent == shipped / "validation" for f in found["case_files"])
    for name in [*checkout_cases]:
        assert (shipped / "validation" / name).read_bytes() == (ROOT / "validation" / name).read_bytes()
    for path in (ROOT / "models").glob("*.toml"):
        assert (shipped / "models" / path.name).read_bytes() == path.read_bytes()


def test_a_checkout_reads_its_own_folders():
    from railexu.export.paper import default_models_folder
    from railexu.validation import default_case_folder

    assert default_models_folder() == ROOT / "models"
    assert default_case_folder() == ROOT / "validation"
