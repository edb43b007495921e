"""A copied or moved checkout (issue 13, point 5): the set-up notices a build folder, a
.venv and an editable install made for another path and makes them again, instead of
saying "ready" while the harness imports the old checkout's code.

Rebuilding the real checkout's extension takes minutes, so these run the real
scripts (scripts/setup.sh, scripts/fresh_build_dir.sh) on a small fixture checkout
of the same shape: a pyproject.toml built by scikit-build-core (as ours is), a
CMakeLists.txt with nothing to compile, and the two Python packages."""
import os
import shutil
import subprocess

import pytest

from conftest import REPO

PYPROJECT = """
[build-system]
requires = ["scikit-build-core>=0.10"]
build-backend = "scikit_build_core.build"

[project]
name = "fixture-checkout"
version = "0.1"

[project.optional-dependencies]
test = []

[tool.scikit-build]
build-dir = "build-python/{wheel_tag}"
wheel.packages = ["python/primservo", "python/primservo_harness"]
"""


def _fixture_checkout(root):
    (root / "scripts").mkdir(parents=True)
    for script in ("setup.sh", "fresh_build_dir.sh"):
        shutil.copy2(REPO / "scripts" / script, root / "scripts" / script)
    (root / "pyproject.toml").write_text(PYPROJECT)
    (root / "CMakeLists.txt").write_text("cmake_minimum_required(VERSION 3.18)\nproject(fixture LANGUAGES NONE)\n"
                                         "install(CODE \"message(STATUS nothing)\")\n")
    for pkg in ("primservo", "primservo_harness"):
        (root / "python" / pkg).mkdir(parents=True)
        (root / "python" / pkg / "__init__.py").write_text("")
    return root


def _setup(root):
    env = {k: v for k, v in os.environ.items() if k not in ("VIRTUAL_ENV", "PYTHONPATH")}
    env["JOBS"] = "1"
    return subprocess.run(["bash", "scripts/setup.sh"], cwd=root, capture_output=True, text=True, env=env,
                          timeout=600)


def _harness_file(root):
    res = subprocess.run([str(root / ".venv" / "bin" / "python"), "-c",
                          "import primservo_harness; print(primservo_harness.__file__)"],
                         capture_output=True, text=True, cwd="/", timeout=60)
    assert res.returncode == 0, res.stderr
    return os.path.realpath(res.stdout.strip())


def test_cmake_build_folder_of_a_copied_checkout_is_configured_afresh(tmp_path):
    a = tmp_path / "a"
    a.mkdir()
    (a / "CMakeLists.txt").write_text("cmake_minimum_required(VERSION 3.18)\nproject(fixture LANGUAGES NONE)\n")
    assert subprocess.run(["cmake", "-S", str(a), "-B", str(a / "build")], capture_output=True).returncode == 0
    b = tmp_path / "b"
    shutil.copytree(a, b, symlinks=True)
    # what happened before: CMake stops on the copied cache
    stale = subprocess.run(["cmake", "-S", str(b), "-B", str(b / "build")], capture_output=True, text=True)
    assert stale.returncode != 0 and "different" in stale.stderr
    res = subprocess.run(["bash", str(REPO / "scripts" / "fresh_build_dir.sh"), str(b), str(b / "build")],
                         capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    assert "configured for" in res.stdout and str(a) in res.stdout
    assert not (b / "build").exists()
    assert subprocess.run(["cmake", "-S", str(b), "-B", str(b / "build")], capture_output=True).returncode == 0
    # the original is left alone, and a folder configured for its own path is kept
    res = subprocess.run(["bash", str(REPO / "scripts" / "fresh_build_dir.sh"), str(a), str(a / "build")],
                         capture_output=True, text=True)
    assert res.stdout == "" and (a / "build" / "CMakeCache.txt").exists()


@pytest.mark.skipif(shutil.which("cmake") is None, reason="cmake is not installed")
def test_setup_of_a_copied_checkout_makes_its_venv_again_and_imports_the_copy(tmp_path):
    a = _fixture_checkout(tmp_path / "a")
    first = _setup(a)
    assert first.returncode == 0, first.stdout + first.stderr
    assert _harness_file(a).startswith(str(a.resolve()))
    b = tmp_path / "b"
    subprocess.run(["cp", "-a", str(a), str(b)], check=True)  # what a user does: the folder with its .venv
    second = _setup(b)
    assert second.returncode == 0, second.stdout + second.stderr
    assert "was made for" in second.stdout, second.stdout  # it noticed, it did not just say "ready"
    assert _harness_file(b).startswith(str(b.resolve())), second.stdout
    with open(b / ".venv" / "bin" / "pip") as fh:
        assert str(b.resolve()) in fh.readline()
    # the copy, set up again, is ready without rebuilding anything
    third = _setup(b)
    assert third.returncode == 0 and "building" not in third.stdout and "ready" in third.stdout, third.stdout
    # another checkout installed editable into this .venv (pip install -e ../a): the stamp
    # alone would say "up to date"
    pip = [str(b / ".venv" / "bin" / "python"), "-m", "pip", "install", "-q", "--no-build-isolation", "-e", str(a)]
    assert subprocess.run(pip, capture_output=True, cwd=a).returncode == 0
    assert _harness_file(b).startswith(str(a.resolve()))
    fourth = _setup(b)
    assert fourth.returncode == 0, fourth.stdout + fourth.stderr
    assert "imports the harness from" in fourth.stdout, fourth.stdout
    assert _harness_file(b).startswith(str(b.resolve()))
