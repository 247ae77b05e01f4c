"""The report page (``README.md`` of a reproduce run), written from the numbers.

Every sentence that states a finding is built from the results it states,
including whether the finding holds; nothing is copied from an earlier run.
Models are named by their map sizes' labels as the results carry them, the
IK by its label (``"analytic IK"``, ``"numerical IK"``); the paper's figures
come with the rows (Table 1) or as an argument (the pointing experiment), and
a size the paper did not use is said to be "not in the paper". On a body
other than the Nao there are no paper figures, and the page says so.
"""

from __future__ import annotations

from eval.report.names import body_title, is_paper_robot, no_paper_figures, possessive
from eval.report.tables import table1_markdown

#: An IK reach error below this (mm) counts as placing the marker on the target.
PLACED_MM = 1e-3


def _find(rows: list, label: str, fraction: float) -> object:
    return next(r for r in rows if r.map == label and r.fraction == fraction)


def _m(row, metric: str) -> float:
    return row.metrics[metric].mean


def _sentence(text: str) -> str:
    return text[:1].upper() + text[1:]


def table1_findings(rows: list, robot: str) -> list[str]:
    """Paragraphs on Table 1: data amount, map size, reach against quantization, the IK.

    ``robot`` is the body's registry name: the paper's figures are compared
    only on the Nao.
    """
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
        out.append(_against_the_paper(large, small, hi) if is_paper_robot(robot) else
                   f"**Against the paper.** {_sentence(no_paper_figures(robot))}.")
    ik = next((r for r in rows if r.is_ik), None)
    if ik is not None and len(labels):
        best = _find(rows, labels[-1], hi)
        n_off = int((ik.errors.reach_mm > PLACED_MM).sum())
        out.append(
            f"**What the robot would do.** Run through forward kinematics, the "
            f"{labels[-1]} model's postures put the marker {_m(best, 'reach_mm'):.1f} mm from "
            f"the target on average, against a quantization error of "
            f"{_m(best, 'quantization_mm'):.1f} mm: the map's error is only part of the "
            f"story, the readout (one linked output unit) adds the rest. The {ik.name} "
            f"reaches to {_m(ik, 'reach_mm'):.3g} mm on average: "
            + (f"every one of the {ik.n_test:,} observed test targets lies within reach, "
               f"and it places the marker on each to within {PLACED_MM * 1000:g} µm."
               if n_off == 0 else
               f"all but {n_off:,} of the {ik.n_test:,} observed test targets lie within "
               f"reach and get the marker placed on them to within {PLACED_MM * 1000:g} µm; "
               "the others are noisy observations just outside the workspace, which it "
               "points at.")
        )
    return out


def _against_the_paper(large, small, fraction: float) -> str:
    """The paragraph comparing the quantization errors with the paper's, where it has them."""
    known = [r for r in (large, small) if r.paper is not None]
    unknown = [r.map for r in (large, small) if r.paper is None]
    if not known:
        return (f"**Against the paper.** {large.map} and {small.map} on {fraction:.0%} of the "
                "session are not in the paper, so there is no figure to compare with.")
    first, *rest = known
    text = (f"**Against the paper.** The paper's measure, the quantization error, is "
            f"{_m(first, 'quantization_mm'):.1f} mm here for {first.map} on {fraction:.0%} "
            f"against the paper's {first.paper[0]:.2f} mm")
    for r in rest:
        text += f", and {_m(r, 'quantization_mm'):.1f} mm for {r.map} against {r.paper[0]:.2f} mm"
    if unknown:
        text += f" ({' and '.join(unknown)}: not in the paper)"
    return text + (
        ". The numbers differ because the experience differs: "
        "our babbling is synthetic (its joint ranges, speeds, camera noise and dropout "
        "are modelled, not measured on the authors' robot), so its workspace, and "
        "therefore the spacing of the units over it, is not the paper's. The noise "
        "was not tuned to match the paper."
    )


def _paper_errors(paper: dict, small: str, large: str) -> str:
    """``(the paper: 99.93 ± 32.1 and 80.32 ± 33.41 mm)``, or which sizes it lacks."""
    if paper is None:
        return ""
    given = {tag: paper["models"].get(tag) for tag in (small, large)}
    if all(v is not None for v in given.values()):
        return "(the paper: " + " and ".join(f"{v[0]} ± {v[1]}" for v in given.values()) + " mm)"
    parts = [f"{v[0]} ± {v[1]} mm for {tag}" for tag, v in given.items() if v is not None]
    missing = " and ".join(tag for tag, v in given.items() if v is None)
    return "(" + "".join(f"the paper: {p}; " for p in parts) + f"{missing}: not in the paper)"


def pointing_findings(summary: dict, paper: dict) -> list[str]:
    """Paragraphs on the pointing experiment.

    Parameters
    ----------
    summary : dict
        :meth:`eval.experiments.pointing.PointingResult.summary`: the models
        by tag, the IK's tag (``baseline``) and the t-test between the
        smaller map (``a``) and the larger (``b``).
        Its ``robot`` names the body and ``baseline_label`` the IK.
    paper : dict or None
        The paper's figures: ``models`` (label -> (mean, SD) mm), ``t``, ``df``;
        None on a body other than the Nao.
    """
    m = summary["models"]
    t = summary["ttest"]
    small, large, ik = t["a"], t["b"], summary["baseline"]
    name = summary["baseline_label"]
    if paper is None:
        against = f" ({no_paper_figures(summary['robot'])})"
        t_paper = ""
    else:
        against = " " + _paper_errors(paper, small, large)
        t_paper = (f" (the paper: t({paper['df']}) = {paper['t']})"
                   if small in paper["models"] and large in paper["models"] else
                   f" (the paper's t-test compared other sizes than {small} and {large})")

    def mean(tag: str, group: str = "all") -> float:
        return m[tag][group]["error_mm"]["mean"]

    def sd(tag: str, group: str = "all") -> float:
        return m[tag][group]["error_mm"]["sd"]

    better = mean(large) < mean(small)
    beyond = mean(large, "beyond_reach") > mean(large, "within_reach")
    return [
        f"**Pointing at a moving object.** Over {summary['n_detected']} detected frames "
        f"({summary['n_within_reach']} within reach), the mean precision error is "
        f"{mean(small):.1f} ± {sd(small):.1f} mm for {small} and {mean(large):.1f} ± "
        f"{sd(large):.1f} mm for {large}{against}; the {name}: {mean(ik):.1f} ± "
        f"{sd(ik):.1f} mm. The paired t-test gives t({t['df']}) = {t['t']:.2f}, "
        f"p = {t['p']:.3g}{t_paper}"
        + (f", the {large} model being the more precise." if better else
           f", the {large} model not being the more precise."),
        "**Within reach and beyond.** Within reach the errors are "
        f"{mean(small, 'within_reach'):.1f} ({small}), "
        f"{mean(large, 'within_reach'):.1f} ({large}) and "
        f"{mean(ik, 'within_reach'):.1f} mm (IK); beyond reach "
        f"{mean(small, 'beyond_reach'):.1f}, {mean(large, 'beyond_reach'):.1f} and "
        f"{mean(ik, 'beyond_reach'):.1f} mm, where no posture can close the gap and the "
        f"pointing angle is the fairer measure "
        f"({m[large]['beyond_reach']['pointing_deg']['mean']:.1f} deg for {large}, "
        f"{m[ik]['beyond_reach']['pointing_deg']['mean']:.1f} deg for the IK). "
        + ("As in the paper, objects beyond the arm's reach dominate the error." if beyond
           else "Unlike the paper, objects beyond the arm's reach do not dominate the error."),
    ]


def _body_paragraph(body: dict) -> str:
    """Which body ran, its baseline, and how far the person moved the object."""
    robot = body["robot"]
    r_lo, r_hi = body["person"]["radius_m"]
    text = (f"Body: {body_title(robot)}; baseline: its {body['baseline']}. The "
            f"marker gets up to {body['arm_reach_m']:.3f} m from the shoulder; in the pointing "
            f"experiment the person moves the object {r_lo:.2f} to {r_hi:.2f} m from "
            f"{possessive(robot)} shoulder")
    if is_paper_robot(robot):
        return text + "."
    return (text + f" (the Nao's distances scaled by {body['person_scale']:.2f}, the ratio of "
            f"the arms' reach, and so are the object's tag, "
            f"{1000 * body['object']['marker_side_m']:.0f} mm, and the detector's farthest "
            f"depth, {body['object']['depth_max_m']:.2f} m). "
            f"{_sentence(no_paper_figures(robot))}.")


def render(rows: list, pointing: dict, figures: dict[str, str], meta: dict, paper: dict,
           command: str) -> str:
    """The whole report page as Markdown.

    Parameters
    ----------
    rows : list of eval.experiments.table1.Table1Row
    pointing : dict
        The pointing summary (see :func:`pointing_findings`).
    figures : dict
        Figure key -> file name: ``lattice_<label>`` per map size,
        ``errors``, ``trajectory``.
    meta : dict
        ``seed``, ``versions``, ``train`` and ``test`` (minutes, detections),
        ``body`` (``robot``, ``baseline``, ``arm_reach_m``, ``person_scale``, ``person``).
    paper : dict or None
        The paper's pointing figures (see :func:`pointing_findings`).
    command : str
        The command line that made the run.
    """
    lattices = " ".join(f"![lattice {key.removeprefix('lattice_')}]({name})"
                        for key, name in figures.items() if key.startswith("lattice_"))
    body = meta["body"]
    robot = body["robot"]
    lines = [
        "# nao-pointing: the paper, reproduced" if is_paper_robot(robot) else
        f"# nao-pointing: the paper's protocol on {robot}",
        "",
        f"Generated by `{command}` "
        f"(nao-pointing {meta['versions']['nao-pointing']}). Training session: "
        f"{meta['train']['minutes']:g} min, {meta['train']['n_detections']:,} detections; "
        f"test session: {meta['test']['minutes']:g} min, "
        f"{meta['test']['n_detections']:,} detections. All figures in `summary.json`.",
        "",
        _body_paragraph(body),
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
    lines += [p + "\n" for p in table1_findings(rows, robot)]
    lines += [
        lattices,
        "",
        f"![errors]({figures['errors']})",
        "",
        "## The pointing experiment",
        "",
    ]
    lines += [p + "\n" for p in pointing_findings(pointing, paper)]
    lines += [f"![trajectory]({figures['trajectory']})", ""]
    return "\n".join(lines)
