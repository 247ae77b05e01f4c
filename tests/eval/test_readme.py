"""The README's Python example runs as written."""

import re
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[2] / "README.md"


def test_first_python_example_runs(capsys):
    if not README.is_file():
        pytest.skip("README.md is not beside the tests (installed elsewhere)")
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), re.S)
    assert blocks, "the README has a Python example"
    namespace: dict = {}
    exec(compile(blocks[0], "README.md", "exec"), namespace)  # noqa: S102
    out = capsys.readouterr().out
    assert "reach_mm" in out and "reached" in out


def _quick_start() -> list[str]:
    text = README.read_text()
    section = text.split("## Quick start", 1)[1]
    block = re.search(r"```bash\n(.*?)```", section, re.S).group(1)
    return [line for line in block.splitlines() if line.strip()]


def test_quick_start_is_two_commands_each_in_its_own_environment():
    if not README.is_file():
        pytest.skip("README.md is not beside the tests (installed elsewhere)")
    lines = _quick_start()
    assert len(lines) == 2
    venvs = [re.match(r"python3 -m venv (\S+) && \. \1/bin/activate && pip install ", line)
             for line in lines]
    assert all(venvs), lines
    assert venvs[0].group(1) != venvs[1].group(1)
    assert "each line makes its own virtual environment" in " ".join(README.read_text().split())
    ci = README.parent / ".ci" / "run"
    if ci.is_file():  # CI runs the second line's command after its own environment
        assert lines[1].split(" && ", 2)[2] in ci.read_text()


def test_what_the_readme_reads_parquet_with_is_a_dependency_or_an_extra():
    if not README.is_file():
        pytest.skip("README.md is not beside the tests (installed elsewhere)")
    try:
        import tomllib
    except ModuleNotFoundError:  # Python 3.10
        import tomli as tomllib
    project = tomllib.loads((README.parent / "pyproject.toml").read_text())["project"]
    text = README.read_text()
    assert "pyarrow.parquet.read_table(" in text
    assert any(d.startswith("pyarrow") for d in project["dependencies"])
    if "pandas" in text:
        assert "pandas" in project["optional-dependencies"]
        assert 'pip install ".[pandas]"' in text
