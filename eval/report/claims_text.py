"""The report's findings on Table 1 and the paper's claims, built from the verdicts alone.

Every sentence that says a trend holds is built from a claim whose verdict
is ``reproduced`` (:mod:`eval.experiments.claims`); a claim that is ``not
significant``, ``refuted`` or ``not testable`` is named as such, with its
effect and p. Where the robot's real reach error gets another verdict than
the paper's measure (the quantization error) on the same claim, the page
says so. Against the paper it states numbers and which settings the paper
leaves unstated, with our defaults, and points at ``nao-pointing
sensitivity`` for the measurements; it claims no cause.
"""

from __future__ import annotations

from eval.report.names import is_paper_robot, no_paper_figures

MEASURE_NAMES = {"quantization_mm": "the paper's measure, the quantization error",
                 "reach_mm": "the robot's reach error (the marker at the chosen posture)",
                 "pointing_deg": "the pointing angle"}
VERDICT_ORDER = ("reproduced", "not significant", "refuted", "not testable")


def _and(items: list[str]) -> str:
    if len(items) <= 2:
        return " and ".join(items)
    return ", ".join(items[:-1]) + ", and " + items[-1]


def _case(claim) -> str:
    """``5x5 first 1% -> first 10% (effect 6.10 mm, p = 0.001)``."""
    r = claim.result
    test = "" if r.p is None else f", p = {r.p:.2g}"
    return f"{claim.worse} -> {claim.better} ({r.effect:+.2f} {claim.unit}{test})"


def verdict_sentence(claims: list, what: str) -> str:
    """One sentence on ``claims`` of one kind and measure, grouped by verdict.

    ``what`` is the claim in words (``"more data lowers the error"``).
    """
    groups = {v: [c for c in claims if c.verdict == v] for v in VERDICT_ORDER}
    parts = []
    if groups["reproduced"]:
        parts.append(f"{what} is reproduced for {_and([_case(c) for c in groups['reproduced']])}")
    if groups["not significant"]:
        parts.append("not significant for " + _and([_case(c) for c in groups["not significant"]]))
    if groups["refuted"]:
        parts.append("refuted (significant against the paper) for "
                     + _and([_case(c) for c in groups["refuted"]]))
    if groups["not testable"]:
        parts.append("not testable for " + _and([_case(c) for c in groups["not testable"]])
                     + " (too few seeds)")
    if not groups["reproduced"]:
        parts[0] = f"{what} is " + parts[0]
    return "; ".join(parts)


def _by_measure(claims: list, kind: str, what: str) -> str:
    out = []
    for measure, name in MEASURE_NAMES.items():
        mine = [c for c in claims if c.kind == kind and c.measure == measure]
        if mine:
            out.append(f"On {name}, {verdict_sentence(mine, what)}.")
    return " ".join(out)


def departures(claims: list) -> list[tuple]:
    """The claims whose reach verdict differs from their quantization verdict.

    Returns ``(quantization claim, reach claim)`` pairs, matched by their cases.
    """
    quant = {(c.kind, c.worse, c.better): c for c in claims if c.measure == "quantization_mm"}
    return [(quant[(c.kind, c.worse, c.better)], c) for c in claims
            if c.measure == "reach_mm" and (c.kind, c.worse, c.better) in quant
            and quant[(c.kind, c.worse, c.better)].verdict != c.verdict]


def reach_paragraph(claims: list) -> str:
    """Where the robot's real reach error departs from the paper's measure (from the verdicts)."""
    pairs = [(q, r) for q, r in departures(claims) if q.kind in ("data", "size")]
    if not pairs:
        return ("**The robot's reach against the paper's measure.** On every Table 1 claim "
                "the reach error gets the same verdict as the quantization error.")
    cases = [f"{r.worse} -> {r.better}: quantization {q.verdict} ({q.result.effect:+.2f} mm), "
             f"reach {r.verdict} ({r.result.effect:+.2f} mm"
             + ("" if r.result.p is None else f", p = {r.result.p:.2g}") + ")"
             for q, r in pairs]
    return ("**The robot's reach departs from the paper's measure.** What the robot would "
            "really do, the marker at the posture the maps choose, does not follow the paper's "
            f"measure on {len(pairs)} of the Table 1 claims: " + "; ".join(cases) + ".")


def table1_paragraphs(claims: list, alpha: float) -> list[str]:
    """The paragraphs on the claims of Table 1 and of the pointing experiment."""
    note = (f"(paired t-test over seeds on the per-seed means, two-sided, alpha {alpha:g}; the "
            "effect is the mean over seeds of the paper's worse case minus its better case, "
            "positive in the paper's direction)")
    return [
        f"**More babbling, better maps?** {note} "
        + _by_measure(claims, "data", "that more data lowers the error"),
        "**More units, better maps?** " + _by_measure(claims, "size",
                                                      "that the larger map has the lower error"),
        reach_paragraph(claims),
        "**Pointing at a moving object, over seeds.** " + _by_measure(
            claims, "pointing", "that the larger map points better"),
    ]


def against_the_paper(cells: list, unstated: list[dict], robot: str) -> str:
    """Our quantization cells beside the paper's, the settings it leaves unstated, ours.

    No cause is claimed: ``nao-pointing sensitivity`` measures the settings.
    """
    if not is_paper_robot(robot):
        return f"**Against the paper.** {no_paper_figures(robot)[:1].upper()}" \
               f"{no_paper_figures(robot)[1:]}."
    known = [c for c in cells if c.paper is not None and c.seed_means["quantization_mm"]]
    parts = []
    for c in known:
        s, p = c.seed_means["quantization_mm"], c.pooled["quantization_mm"]
        ci = "" if not s.has_ci else (
            f" [95% CI {s.ci_low:.1f}, {s.ci_high:.1f}]; the paper's mean is "
            + ("inside" if s.ci_low <= c.paper[0] <= s.ci_high else "outside") + " it")
        parts.append(f"{c.map} first {100 * c.fraction:g}%: {s.mean:.1f} mm over "
                     f"{s.n} seed(s){ci}; pooled {p.mean:.1f} ± {p.sd:.1f} mm (SD/mean "
                     f"{p.sd / p.mean:.2f}) against the paper's {c.paper[0]:.2f} ± "
                     f"{c.paper[1]:.2f} mm ({c.paper[1] / c.paper[0]:.2f})")
    missing = list(dict.fromkeys(c.map for c in cells if not c.is_ik and c.sample == "first"
                                 and c.paper is None))
    text = "**Against the paper.** "
    if parts:
        text += "The quantization error, the paper's measure: " + "; ".join(parts) + ". "
    if missing:
        text += f"{_and(missing)}: not in the paper, so there is no figure to compare with. "
    settings = _and([f"{u['parameter']} ({u['value']}; `{u['source']}`)" for u in unstated])
    return (text + "The paper leaves settings unstated that our synthetic experience needs; "
            f"the values this run used for them (our defaults, or its preset's where the source "
            f"says so) are choices, not the paper's: {settings}. This page does "
            "not say which of them explains a difference from the paper: "
            "`nao-pointing sensitivity` measures how each moves Table 1 "
            "([docs/sensitivity.md](../docs/sensitivity.md)).")


def control_paragraph(cells: list) -> str:
    """The random control beside the first share, in numbers (no test is claimed)."""
    pairs = []
    for c in cells:
        if c.sample != "random":
            continue
        first = next(f for f in cells if f.map == c.map and f.fraction == c.fraction
                     and f.sample == "first")
        for m in ("quantization_mm", "reach_mm"):
            a, b = first.seed_means[m], c.seed_means[m]
            pairs.append(f"{c.map} {m.removesuffix('_mm')} {a.mean:.1f} mm (first) against "
                         f"{b.mean:.1f} mm (random)")
    if not pairs:
        return ""
    share = next(c.fraction for c in cells if c.sample == "random")
    return (f"**Time order.** Trained on a random {100 * share:g}% of the whole session "
            f"instead of its first {100 * share:g}% (as many samples; means over seeds, CIs in "
            "Table 1): " + "; ".join(pairs) + ".")


def ik_paragraph(cells: list) -> str:
    """What the robot would do: the largest map on all the data against the IK (pooled)."""
    ik = next((c for c in cells if c.is_ik), None)
    maps = [c for c in cells if not c.is_ik and c.sample == "first"]
    if ik is None or not maps:
        return ""
    best = max(maps, key=lambda c: (c.fraction, maps.index(c)))
    q, r = best.seed_means["quantization_mm"], best.seed_means["reach_mm"]
    p = ik.pooled["reach_mm"]
    return (f"**What the robot would do.** Run through forward kinematics, the {best.map} "
            f"model's postures (first {100 * best.fraction:g}%) put the marker {r.mean:.1f} mm "
            f"from the target (mean over {r.n} seed(s)), against a quantization error of "
            f"{q.mean:.1f} mm. The {ik.name} reaches to {p.mean:.3g} ± {p.sd:.3g} mm over the "
            f"{ik.n_test_pooled:,} pooled test targets.")


__all__ = ["against_the_paper", "control_paragraph", "departures", "ik_paragraph",
           "reach_paragraph", "table1_paragraphs", "verdict_sentence"]
