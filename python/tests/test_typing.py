"""mypy with the package's stubs: the examples and the README's Python code type-check, and code
with type errors that only the stubs can see is reported. (test_stubs.py checks the stubs against
the module; mypy's stubtest would add little for pybind11, whose field types it cannot see, and
takes 15 s.)"""

import os
import pathlib
import re
import subprocess
import sys

import pytest

import mavmpc
from conftest import SOURCE_DIR

# Each line is wrong in a way only the stubs tell: mypy must flag each (line numbers 1..).
WRONG = '''import mavmpc
mavmpc.LinearMpcSettings().horizon_steps = "30"
mavmpc.data_path("scenarios/step_x.yaml").read_text() + 1
mavmpc.MultirotorSim(mavmpc.VehicleParams()).step("10")
mavmpc.load_scenario(mavmpc.data_path("scenarios/step_x.yaml")).duration_s.upper()
mavmpc.run(mavmpc.data_path("scenarios/step_x.yaml"), "nmpc", out=3)
'''


def readme_python_blocks():
    text = (SOURCE_DIR / "README.md").read_text()
    return re.findall(r"```python\n(.*?)```", text, re.S)


CONFIG = str(SOURCE_DIR / "pyproject.toml")  # [tool.mypy]


@pytest.fixture(scope="module")
def mypy_env(tmp_path_factory):
    # CTest and scripts/test.sh give one cache to every run (mypy checks it against the files).
    cache = os.environ.get("MYPY_CACHE_DIR") or str(tmp_path_factory.mktemp("mypy_cache"))
    env = dict(os.environ, MYPY_CACHE_DIR=cache)
    package_parent = pathlib.Path(mavmpc.__file__).resolve().parents[1]
    if "-packages" not in package_parent.name:
        env["MYPYPATH"] = str(package_parent)  # the build tree's package (PYTHONPATH)
    return env


def mypy(args, env, cwd):
    done = subprocess.run([sys.executable, "-m", *args], env=env, cwd=cwd, capture_output=True,
                          text=True, timeout=300)
    return done.returncode, done.stdout, done.stderr


def test_examples_and_readme_type_check_and_errors_are_caught(mypy_env, tmp_path):
    examples = sorted((SOURCE_DIR / "examples" / "python").glob("*.py"))
    assert examples
    snippets = []
    for i, block in enumerate(readme_python_blocks()):
        snippets.append(tmp_path / f"readme_block_{i}.py")
        # A block may continue an earlier one (e.g. uses `mavmpc` imported there).
        snippets[-1].write_text("import mavmpc\n" + block)
    assert snippets
    wrong = tmp_path / "wrong.py"
    wrong.write_text(WRONG)
    code, out, err = mypy(["mypy", "--config-file", CONFIG,
                           "--no-error-summary", "--show-error-codes",
                           *map(str, [*examples, *snippets, wrong])], mypy_env, tmp_path)
    assert err == "", err
    lines = [l for l in out.splitlines() if l.strip()]
    flagged = {int(m.group(1)) for l in lines if (m := re.match(r".*wrong\.py:(\d+): error", l))}
    others = [l for l in lines if "wrong.py" not in l and ": note:" not in l]
    assert others == [], out
    assert flagged == set(range(2, len(WRONG.splitlines()) + 1)), out
    assert code == 1
