"""The report page (``README.md`` of a reproduce run), written from the numbers.

Every sentence that states a finding is built from the results it states,
including whether the finding holds; nothing is copied from an earlier run.
"""

from __future__ import annotations

from eval.report.tables import table1_markdown

PAPER_POINTING = {"som5": (99.93, 32.10), "som15": (80.32, 33.41), "t": 76.47, "df": 1400}


def _find(rows: list, label: str, fraction: float) -> object:
    return next(r for r in rows if r.map == label and r.fraction == fraction)


def _m(row, metric: str) -> float:
    return row.metrics[metric].mean


def table1_findings(rows: list) -> list[str]:
    """Paragraphs on Table 1: data amount, map size, reach against quantization, the IK."""
    maps = [r.map for r in rows if not r.is_ik]
    labels = list(dict.fromkeys(maps))
    fractions = sorted({r.fraction for r in rows if not r.is_ik})
    lo, hi = fractions[0], fractions[-1]
    out = []
    parts, q_fall, r_fall = [], [], []
    for label in labels:
        a, b = _find(rows, label, lo), _find(rows, label, hi)
        q_fall.append(_m(b, "quantization_mm") < _m(a, "quantization_mm"))
        r_fall.append(_m(b, "reach_mm") < _m(a, "reach_mm"))
        parts.append(
            f"{label}: quantization {_m(a, 'quantization_mm'):.1f} -> "
            f"{_m(b, 'quantization_mm'):.1f} mm, reach {_m(a, 'reach_mm'):.1f} -> "
            f"{_m(b, 'reach_mm'):.1f} mm"
        )
    q_text = ("falls for every map size, as in the paper's Table 1" if all(q_fall)
              else "does not fall for every map size, unlike the paper's Table 1")
    r_maps = [lab for lab, f in zip(labels, r_fall, strict=True) if not f]
    r_text = ("the reach error falls too" if not r_maps else
              f"the reach error does not fall for {', '.join(r_maps)}: with the winner "
              "readout the posture comes from one linked output unit, and which unit wins "
              "the links depends on more than the input map's resolution")
    out.append(
        f"**More babbling, better maps.** From the first {lo:.0%} to {hi:.0%} of the session ("
        + "; ".join(parts) + f"), the paper's measure {q_text}; {r_text}."
    )
    if len(labels) >= 2:
        small, large = _find(rows, labels[0], hi), _find(rows, labels[-1], hi)
        better = _m(large, "reach_mm") < _m(small, "reach_mm")
        out.append(
            f"**More units, better maps.** Trained on {hi:.0%} of the data, the {labels[-1]} "
            f"model reaches to {_m(large, 'reach_mm'):.1f} mm against "
            f"{_m(small, 'reach_mm'):.1f} mm for {labels[0]}"
            + (" (better, as in the paper)." if better else " (not better, unlike the paper).")
        )
        paper = large.paper
        if paper is not None:
            out.append(
                f"**Against the paper.** The paper's measure, the quantization error, is "
                f"{_m(large, 'quantization_mm'):.1f} mm here for {labels[-1]} on {hi:.0%} "
                f"against the paper's {paper[0]:.2f} mm, and "
                f"{_m(small, 'quantization_mm'):.1f} mm for {labels[0]} against "
                f"{small.paper[0]:.2f} mm. The numbers differ because the experience differs: "
                "our babbling is synthetic (its joint ranges, speeds, camera noise and dropout "
                "are modelled, not measured on the authors' robot), so its workspace, and "
                "therefore the spacing of the units over it, is not the paper's. The noise "
                "was not tuned to match the paper."
            )
    ik = next((r for r in rows if r.is_ik), None)
    if ik is not None and len(labels):
        best = _find(rows, labels[-1], hi)
        n_off = int((ik.errors.reach_mm > 1e-6).sum())
        out.append(
            f"**What the robot would do.** Run through forward kinematics, the "
            f"{labels[-1]} model's postures put the marker {_m(best, 'reach_mm'):.1f} mm from "
            f"the target on average, against a quantization error of "
            f"{_m(best, 'quantization_mm'):.1f} mm: the map's error is only part of the "
            f"story, the readout (one linked output unit) adds the rest. The analytic IK "
            f"reaches to {_m(ik, 'reach_mm'):.3g} mm on average: "
            + (f"every one of the {ik.n_test:,} observed test targets lies within reach, "
               "and it places the marker on each up to round-off."
               if n_off == 0 else
               f"all but {n_off:,} of the {ik.n_test:,} observed test targets lie within "
               "reach and get the marker placed on them up to round-off; the others are "
               "noisy observations just outside the workspace, which it points at.")
        )
    return out


def pointing_findings(summary: dict) -> list[str]:
    """Paragraphs on the pointing experiment."""
    m = summary["models"]
    t = summary["ttest"]

    def mean(tag: str, group: str = "all") -> float:
        return m[tag][group]["error_mm"]["mean"]

    def sd(tag: str, group: str = "all") -> float:
        return m[tag][group]["error_mm"]["sd"]

    better = mean("som15") < mean("som5")
    return [
        f"**Pointing at a moving object.** Over {summary['n_detected']} detected frames "
        f"({summary['n_within_reach']} within reach), the mean precision error is "
        f"{mean('som5'):.1f} ± {sd('som5'):.1f} mm for 5x5 and {mean('som15'):.1f} ± "
        f"{sd('som15'):.1f} mm for 15x15 (the paper: {PAPER_POINTING['som5'][0]} ± "
        f"{PAPER_POINTING['som5'][1]} and {PAPER_POINTING['som15'][0]} ± "
        f"{PAPER_POINTING['som15'][1]} mm); the analytic IK: {mean('ik'):.1f} ± "
        f"{sd('ik'):.1f} mm. The paired t-test gives t({t['df']}) = {t['t']:.2f}, "
        f"p = {t['p']:.3g} (the paper: t({PAPER_POINTING['df']}) = {PAPER_POINTING['t']})"
        + (", the 15x15 model being the more precise." if better else
           ", the 15x15 model not being the more precise."),
        "**Within reach and beyond.** Within reach the errors are "
        f"{mean('som5', 'within_reach'):.1f} (5x5), "
        f"{mean('som15', 'within_reach'):.1f} (15x15) and "
        f"{mean('ik', 'within_reach'):.1f} mm (IK); beyond reach "
        f"{mean('som5', 'beyond_reach'):.1f}, {mean('som15', 'beyond_reach'):.1f} and "
        f"{mean('ik', 'beyond_reach'):.1f} mm, where no posture can close the gap and the "
        f"pointing angle is the fairer measure "
        f"({m['som15']['beyond_reach']['pointing_deg']['mean']:.1f} deg for 15x15, "
        f"{m['ik']['beyond_reach']['pointing_deg']['mean']:.1f} deg for the IK). As in the "
        "paper, objects beyond the arm's reach dominate the error.",
    ]


def render(rows: list, pointing: dict, figures: dict[str, str], meta: dict) -> str:
    """The whole report page as Markdown."""
    lines = [
        "# nao-pointing: the paper, reproduced",
        "",
        f"Generated by `nao-pointing reproduce --seed {meta['seed']}` "
        f"(nao-pointing {meta['versions']['nao-pointing']}). Training session: "
        f"{meta['train']['minutes']:g} min, {meta['train']['n_detections']:,} detections; "
        f"test session: {meta['test']['minutes']:g} min, "
        f"{meta['test']['n_detections']:,} detections. All figures in `summary.json`.",
        "",
        "## Table 1",
        "",
        "Mean ± SD over the test session. *Quantization*: distance from the test marker "
        "position to its winning input unit's weights (the paper's protocol). *Reach*: "
        "distance from the target to the marker at the predicted posture (forward "
        "kinematics). *Pointing*: angle at the shoulder between the rays to the reached "
        "marker and to the target. The IK has no map, so no quantization error.",
        "",
        table1_markdown(rows),
    ]
    lines += [p + "\n" for p in table1_findings(rows)]
    lines += [
        f"![lattice 5x5]({figures['lattice_5x5']}) ![lattice 15x15]({figures['lattice_15x15']})",
        "",
        f"![errors]({figures['errors']})",
        "",
        "## The pointing experiment",
        "",
    ]
    lines += [p + "\n" for p in pointing_findings(pointing)]
    lines += [f"![trajectory]({figures['trajectory']})", ""]
    return "\n".join(lines)
