"""The README's "Use from Python" example runs as printed (plot written to a scratch folder)."""

import os
import re

import pytest

from conftest import SOURCE_DIR


def readme_example():
    text = (SOURCE_DIR / "README.md").read_text()
    section = text.split("## Use from Python", 1)[1]
    return re.search(r"```python\n(.*?)```", section, re.S).group(1)


def test_readme_example_flies_the_step_and_plots(tmp_path, monkeypatch, capsys):
    pytest.importorskip("matplotlib")
    monkeypatch.setenv("MPLBACKEND", "Agg")
    monkeypatch.chdir(SOURCE_DIR)
    code = readme_example().replace('"step_x.png"', repr(str(tmp_path / "step_x.png")))
    exec(compile(code, "README.md", "exec"), {})
    assert (tmp_path / "step_x.png").stat().st_size > 10000
    printed = capsys.readouterr().out
    assert printed.count("rise time") == 3
