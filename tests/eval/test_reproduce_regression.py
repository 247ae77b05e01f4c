"""``reproduce --seeds 0`` at the paper's settings: seed 0's numbers are the old code's.

Issue 13 made ``reproduce`` a run over seeds (``table1.csv`` over seeds,
``table1_seeds.csv`` per seed, a random-1% control row per map, the IK's
fraction not applicable) and changes the pointing experiment's design
(detections until 1,401, two readings). What must stay the same is what
seed 0 computes for Table 1: its sessions, its child seeds, its models and
their errors. So the guard compares seed 0's rows of ``table1_seeds.csv``
and of ``summary.json`` (the random control left out, the IK's fraction,
now not applicable, put back as the 1 the old code wrote) with the
reference output of the code before (``/work/ref_report/``, commit 406f75d),
and seed 0's child seeds and session sizes. The pointing experiment's
numbers are *not* compared: its design changes on purpose (the digests of
the old ``pointing.csv`` and ``summary.json`` ``pointing`` block stay below,
as a record checked against the reference output, not against new runs);
neither are ``table1.md`` and the ``config`` block, whose form changed.

The digests hash the *numbers*, not the bytes, so that renamed labels or
columns do not break the test while any changed value does:

- CSV: the data rows' cells in column order, the header skipped; a cell
  that is not a number (a label such as ``5x5``) is skipped, an empty cell
  (NaN) counts as ``nan``;
- Markdown: the sequence of numeric tokens (thousands separators dropped);
- JSON: the numeric leaves (and nulls) in document order, one digest per
  top-level block, the ``versions`` block excluded.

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
#: The old files and blocks that seed 0 of the new run must reproduce, and what holds them now.
COMPARED = {"table1.csv": "table1_seeds.csv, seed 0", "summary.json:seed": "seeds",
            "summary.json:child_seeds": "child_seeds['0'] but the control's",
            "summary.json:train": "sessions['0']['train']",
            "summary.json:test": "sessions['0']['test']",
            "summary.json:table1": "table1_seeds, seed 0"}
#: The old columns of table1.csv, in order.
OLD_COLUMNS = ["map", "fraction", "n_train", "n_test", "quantization_mm_mean",
               "quantization_mm_sd", "reach_mm_mean", "reach_mm_sd", "pointing_deg_mean",
               "pointing_deg_sd", "paper_mm_mean", "paper_mm_sd"]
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
    """The digests of the numbers of an old (single-seed) reproduce run's files, as REFERENCE."""
    read = {name: (folder / name).read_text(encoding="utf-8") for name in REFERENCE}
    summary = json.loads(read["summary.json"])
    return {
        "table1.csv": _digest(csv_numbers(read["table1.csv"])),
        "table1.md": _digest(markdown_numbers(read["table1.md"])),
        "pointing.csv": _digest(csv_numbers(read["pointing.csv"])),
        "summary.json": {key: _digest(json_numbers(block)) for key, block in summary.items()
                         if key != "versions"},
    }


def _old_record(record: dict) -> dict:
    """A new per-seed Table 1 record in the old form: old columns, the IK's fraction 1."""
    old = {k: record[k] for k in OLD_COLUMNS}
    if record["sample"] == "none":
        old["fraction"] = 1.0  # the old code's value for the IK; now not applicable
    return old


def seed0_digests(folder: Path) -> dict:
    """The digests of seed 0's numbers of a new run, keyed as :data:`COMPARED`."""
    with open(folder / "table1_seeds.csv", newline="") as f:
        records = [r for r in csv.DictReader(f) if r["seed"] == "0" and r["sample"] != "random"]
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=OLD_COLUMNS, lineterminator="\n")
    writer.writeheader()
    for r in records:
        writer.writerow(_old_record(r))
    summary = json.loads((folder / "summary.json").read_text(encoding="utf-8"))
    seeds = {k: v for k, v in summary["child_seeds"]["0"].items() if k != "control"}
    rows = [_old_record(r) for r in summary["table1_seeds"]
            if r["seed"] == 0 and r["sample"] != "random"]
    return {
        "table1.csv": _digest(csv_numbers(buf.getvalue())),
        "summary.json:seed": _digest(json_numbers(summary["seeds"])),
        "summary.json:child_seeds": _digest(json_numbers(seeds)),
        "summary.json:train": _digest(json_numbers(summary["sessions"]["0"]["train"])),
        "summary.json:test": _digest(json_numbers(summary["sessions"]["0"]["test"])),
        "summary.json:table1": _digest(json_numbers(rows)),
    }


@pytest.fixture(scope="module")
def paper_run(tmp_path_factory) -> Path:
    """``nao-pointing reproduce --seeds 0`` with every other setting at its default (~20 s)."""
    from eval.cli import main

    out = tmp_path_factory.mktemp("reproduce-seed0")
    assert main(["reproduce", "--seeds", "0", "--out", str(out), "--quiet"]) == 0
    return out


@pytest.fixture(scope="module")
def paper_digests(paper_run) -> dict:
    return seed0_digests(paper_run)


def _reference(key: str) -> str:
    name, _, block = key.partition(":")
    return REFERENCE[name] if not block else REFERENCE[name][block]


@pytest.mark.parametrize("key", list(COMPARED))
def test_seed0_numbers_are_the_old_codes(paper_digests, key):
    assert paper_digests[key] == _reference(key), (
        f"{key} (now {COMPARED[key]}): seed 0's numbers changed from the reference output")


def test_a_changed_number_changes_the_digest(paper_run):
    """The digests see one changed digit (and only the numbers: not a label)."""
    text = (paper_run / "table1_seeds.csv").read_text()
    relabelled = text.replace("15x15,", "big,").replace("map,", "model,")
    assert _digest(csv_numbers(relabelled)) == _digest(csv_numbers(text))
    changed = text.replace(",677,", ",678,", 1)
    assert changed != text and _digest(csv_numbers(changed)) != _digest(csv_numbers(text))
    summary = json.loads((paper_run / "summary.json").read_text())
    before = _digest(json_numbers(summary["sessions"]))
    summary["sessions"]["0"]["train"]["n_detections"] += 1
    assert _digest(json_numbers(summary["sessions"])) != before


def test_the_random_control_leaves_the_first_shares_alone(paper_run):
    """Seed 0's control rows are extra rows: the rows the old code had are all there, in order."""
    with open(paper_run / "table1_seeds.csv", newline="") as f:
        records = [r for r in csv.DictReader(f) if r["seed"] == "0"]
    kept = [(r["map"], r["fraction"]) for r in records if r["sample"] != "random"]
    assert kept == [(m, f) for m in ("5x5", "15x15") for f in ("0.01", "0.1", "1")] + [
        ("ik", "")]
    controls = [r for r in records if r["sample"] == "random"]
    assert [(r["map"], r["fraction"]) for r in controls] == [("5x5", "0.01"), ("15x15", "0.01")]
    first = {r["map"]: r["n_train"] for r in records if r["fraction"] == "0.01"
             and r["sample"] == "first"}
    assert all(r["n_train"] == first[r["map"]] for r in controls)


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
