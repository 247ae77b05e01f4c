"""``reproduce --seed 0`` at the paper's settings writes the numbers the old code wrote.

The digests below were computed once from the reference output of the code
before the layout change (``/work/ref_report/``, commit 406f75d). They hash
the *numbers* of each result file, not its bytes, so that renamed labels or
columns do not break the test while any changed value does:

- CSV (``table1.csv``, ``pointing.csv``): the data rows' cells in column
  order, the header skipped; a cell that is not a number (a label such as
  ``5x5``) is skipped, an empty cell (NaN) counts as ``nan``;
- Markdown (``table1.md``): the sequence of numeric tokens (thousands
  separators dropped, so ``6,767`` is 6767);
- JSON (``summary.json``): the numeric leaves (and nulls) in document order,
  one digest per top-level block holding numbers, the ``versions`` block
  (package versions) excluded; a block added later is not compared.

Each number is written as ``repr(float(x))``: the same value always gives the
same token. The figures and ``README.md`` are not compared.
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
import re
from pathlib import Path

import pytest

#: Digest of each file's numbers (or of each top-level JSON block's), from /work/ref_report/.
REFERENCE = {
    "table1.csv": "2962bf61060bd0da69aed6dd677ce973fc0f8e327019ae8356f471e1d81a66cd",
    "table1.md": "9aded682a0ca59a14b699ed260ca901480a96e2f1ebd53ea74b0beb97835b69b",
    "pointing.csv": "bd1ebf4590c17b06f955dfa68c7d9461080c4e1e568d2f9cf4c383dc4df4516a",
    "summary.json": {
        "seed": "8aed642bf5118b9d3c859bd4be35ecac75b6e873cce34e7b6f554b06f75550d7",
        "child_seeds": "c532e9da1420aea3cdd02384c33540828ad167882a315270f95b490022670be3",
        "config": "5331038c332e317b221801174d7b812d78dd278c3714b66770a7d07d86f943ee",
        "train": "3118a0b79bb79a0f3d58e89e4a55e2893e975e18cfa89e17cddbbf9cfcf66dd4",
        "test": "99f63537a8785e8888a7da4911d83142a5ec56a4e7dba91bd23fd68b684bb704",
        "table1": "9aa098482d1b77142db27ea36c003a0708686d5a63cce58d9110a70b766e0d71",
        "pointing": "a5eb9348c7c03143e58f177845b5b3f0af09df5eeef12f287ac5072f87466b5d",
    },
}
#: The numbers compared, as ``(file, JSON block or None)``.
CHECKS = [(name, None) for name in REFERENCE if name != "summary.json"] + [
    ("summary.json", block) for block in REFERENCE["summary.json"]]
_NUMBER = re.compile(r"[-+]?\d[\d,]*(?:\.\d+)?(?:[eE][-+]?\d+)?")


def _token(value: object) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return str(value)
    return repr(float(value))


def _digest(tokens: list[str]) -> str:
    return hashlib.sha256("\n".join(tokens).encode("ascii")).hexdigest()


def csv_numbers(text: str) -> list[str]:
    """The data rows' numeric cells in column order (empty cells as ``nan``)."""
    rows = list(csv.reader(io.StringIO(text)))
    out = []
    for row in rows[1:]:
        for cell in row:
            if cell == "":
                out.append("nan")
                continue
            try:
                out.append(_token(float(cell)))
            except ValueError:
                continue  # a label, e.g. "5x5" or "ik"
    return out


def markdown_numbers(text: str) -> list[str]:
    """Every numeric token of the text, in order."""
    return [_token(m.group(0).replace(",", "")) for m in _NUMBER.finditer(text)]


def json_numbers(value: object) -> list[str]:
    """The numeric leaves (and nulls) of a JSON document, in document order."""
    if isinstance(value, dict):
        return [t for v in value.values() for t in json_numbers(v)]
    if isinstance(value, list):
        return [t for v in value for t in json_numbers(v)]
    if value is None or isinstance(value, (int, float)):
        return [_token(value)]
    return []


def digests(folder: Path) -> dict:
    """The digests of the numbers of a reproduce run's result files, as :data:`REFERENCE`."""
    read = {name: (folder / name).read_text(encoding="utf-8") for name in REFERENCE}
    summary = json.loads(read["summary.json"])
    return {
        "table1.csv": _digest(csv_numbers(read["table1.csv"])),
        "table1.md": _digest(markdown_numbers(read["table1.md"])),
        "pointing.csv": _digest(csv_numbers(read["pointing.csv"])),
        "summary.json": {key: _digest(json_numbers(block)) for key, block in summary.items()
                         if key != "versions"},
    }


@pytest.fixture(scope="module")
def paper_run(tmp_path_factory) -> Path:
    """``nao-pointing reproduce --seed 0`` with every other setting at its default (~20 s)."""
    from eval.cli import main

    out = tmp_path_factory.mktemp("reproduce-seed0")
    assert main(["reproduce", "--seed", "0", "--out", str(out), "--quiet"]) == 0
    return out


@pytest.fixture(scope="module")
def paper_digests(paper_run) -> dict:
    return digests(paper_run)


@pytest.mark.parametrize(("name", "block"), CHECKS,
                         ids=[n if b is None else f"{n}:{b}" for n, b in CHECKS])
def test_numbers_are_the_old_codes(paper_digests, name, block):
    got, want = paper_digests[name], REFERENCE[name]
    if block is not None:
        got, want = got.get(block), want[block]
    assert got == want, (f"{name}{'' if block is None else ' ' + block}: the numbers of "
                         "`reproduce --seed 0` changed from the reference output")


def test_a_changed_number_changes_the_digest(paper_run):
    """The digests see one changed digit in any file (and only the numbers: not a label)."""
    text = (paper_run / "table1.csv").read_text()
    relabelled = text.replace("15x15,", "big,").replace("map,", "model,")
    assert _digest(csv_numbers(relabelled)) == _digest(csv_numbers(text))
    changed = text.replace(",677,", ",678,", 1)
    assert changed != text and _digest(csv_numbers(changed)) != _digest(csv_numbers(text))
    md = (paper_run / "table1.md").read_text()
    assert _digest(markdown_numbers(md.replace("22.28", "22.29"))) != _digest(
        markdown_numbers(md))
    summary = json.loads((paper_run / "summary.json").read_text())
    before = _digest(json_numbers(summary["pointing"]))
    summary["pointing"]["ttest"]["df"] += 1
    assert _digest(json_numbers(summary["pointing"])) != before


def test_reference_digests_come_from_the_reference_output():
    """Where the old code's output is at hand, the constants above are its digests."""
    ref = Path("/work/ref_report")
    if not (ref / "summary.json").is_file():
        pytest.skip("the reference output /work/ref_report/ is not on this machine")
    got = digests(ref)
    assert {k: v for k, v in got.items() if k != "summary.json"} == {
        k: v for k, v in REFERENCE.items() if k != "summary.json"}
    assert {k: got["summary.json"][k] for k in REFERENCE["summary.json"]} == REFERENCE[
        "summary.json"]
