"""The report page (``README.md`` of a reproduce run), written from the numbers.

Every sentence that states a finding is built from the results it states;
the findings on Table 1 and the paper's claims come from the claims'
verdicts alone (:mod:`eval.report.claims_text`); nothing is copied from an
earlier run. The pointing experiment's paragraphs describe the first seed's run.
Models are named by their map sizes' labels as the results carry them, the
IK by its label (``"analytic IK"``, ``"numerical IK"``); the paper's figures
come with the rows (Table 1) or as an argument (the pointing experiment), and
a size the paper did not use is said to be "not in the paper". On a body
other than the Nao there are no paper figures, and the page says so.
"""

from __future__ import annotations

from eval.report.claims_text import (
    against_the_paper,
    control_paragraph,
    ik_paragraph,
    table1_paragraphs,
)
from eval.report.names import body_title, is_paper_robot, no_paper_figures, possessive
from eval.report.tables import claims_markdown, table1_markdown


def _sentence(text: str) -> str:
    return text[:1].upper() + text[1:]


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


def _sessions(meta: dict) -> str:
    """``Training sessions: 40 min, 67,674 detections on average over 10 seeds; ...``."""
    sessions = list(meta["sessions"].values())
    n = len(sessions)

    def mean(which: str) -> float:
        return sum(s[which]["n_detections"] for s in sessions) / n

    return (f"Training sessions: {sessions[0]['train']['minutes']:g} min, "
            f"{mean('train'):,.0f} detections on average over {n} seed(s); test sessions: "
            f"{sessions[0]['test']['minutes']:g} min, {mean('test'):,.0f} detections.")


def render(cells: list, claims: list, pointing: dict, figures: dict[str, str], meta: dict,
           paper: dict, command: str) -> str:
    """The whole report page as Markdown.

    Parameters
    ----------
    cells : list of eval.experiments.over_seeds.Table1Cell
        Table 1 over seeds.
    claims : list of eval.experiments.claims.Claim
        The paper's claims with their verdicts.
    pointing : dict
        The first seed's pointing summary (see :func:`pointing_findings`), with its ``seed``.
    figures : dict
        Figure key -> file name: ``lattice_<label>`` per map size,
        ``errors``, ``table1``, ``trajectory``.
    meta : dict
        ``seeds``, ``versions``, ``sessions`` (per seed: ``train`` and
        ``test`` minutes and detections), ``body`` (``robot``, ``baseline``,
        ``arm_reach_m``, ``person_scale``, ``person``), ``unstated`` (the
        settings the paper leaves unstated: ``parameter``, ``value``, ``source``),
        ``rules`` (the claims' rules: ``test``, ``alpha``, ``min_seeds``).
    paper : dict or None
        The paper's pointing figures (see :func:`pointing_findings`).
    command : str
        The command line that made the run.
    """
    rules = meta["rules"]
    lattices = " ".join(f"![lattice {key.removeprefix('lattice_')}]({name})"
                        for key, name in figures.items() if key.startswith("lattice_"))
    body = meta["body"]
    robot = body["robot"]
    n = len(meta["seeds"])
    lines = [
        "# nao-pointing: the paper, reproduced" if is_paper_robot(robot) else
        f"# nao-pointing: the paper's protocol on {robot}",
        "",
        f"Generated by `{command}` (nao-pointing {meta['versions']['nao-pointing']}), "
        f"{n} seed(s), each with its own training and test sessions and models. "
        + _sessions(meta) + " All figures in `summary.json`.",
        "",
        _body_paragraph(body),
        "",
        "## Table 1",
        "",
        "Per metric: the mean over seeds of the per-seed means with its 95% confidence "
        "interval (t over seeds; none with one seed), and the pooled per-sample mean ± SD "
        "(every seed's test samples together: the paper's form). *Quantization*: distance "
        "from the test marker position to its winning input unit's weights (the paper's "
        "protocol). *Reach*: distance from the target to the marker at the predicted posture "
        "(forward kinematics). *Pointing*: angle at the shoulder between the rays to the "
        "reached marker and to the target. *random*: the map trained on a random subsample "
        "of the whole training session as large as the first share (a control for time "
        "order). The IK has no map and no training data.",
        "",
        table1_markdown(cells),
        f"![Table 1 over seeds]({figures['table1']})",
        "",
        "## The paper's claims, tested over seeds",
        "",
        f"Each claim on each measure: {rules['test']}; *reproduced* when p < "
        f"{rules['alpha']:g} in the paper's direction, *refuted* when p < {rules['alpha']:g} "
        f"against it, *not significant* otherwise, *not testable* with fewer than "
        f"{rules['min_seeds']} seeds "
        "(docs/reproduce.md).",
        "",
        claims_markdown(claims),
    ]
    lines += [p + "\n" for p in table1_paragraphs(claims, rules['alpha'])]
    control = control_paragraph(cells)
    lines += [control + "\n"] if control else []
    lines += [against_the_paper(cells, meta["unstated"], robot) + "\n"]
    ik = ik_paragraph(cells)
    lines += [ik + "\n"] if ik else []
    lines += [
        lattices,
        "",
        f"![errors]({figures['errors']})",
        "",
        "## The pointing experiment",
        "",
        f"Seed {pointing['seed']}'s run (its claim over seeds is tested above).",
        "",
    ]
    lines += [p + "\n" for p in pointing_findings(pointing, paper)]
    lines += [f"![trajectory]({figures['trajectory']})", ""]
    return "\n".join(lines)
