"""The write-up of ``nao-pointing study``: tables, figures and findings, from the results dict.

The results are those of :func:`eval.experiments.study.run_study`: the
``config`` (its ``robot``, the body of the first three comparisons, and the
other ``bodies``), the readouts' goal (``goal_mm``), the size growth starts
from (``growth_from``), the study body's coverage (``voxels``) and, per map
label, ``maps[label]`` with the comparisons (``bodies[name]`` for each other
body). Every sentence is built from the
numbers it states, including whether the finding holds.
"""

from __future__ import annotations

from pathlib import Path

from eval.report.canvas import new_figure, save_figure
from eval.report.names import body_title, possessive

#: The babbling strategies compared, in table order.
STRATEGIES = ("random_targets", "goal")


def _summary_row(name: str, s: dict) -> str:
    return f"| {name} | {s['mean']:.2f} | {s['sd']:.2f} | {s['n']} |"


def tables_markdown(r: dict) -> str:
    """The four tables per map size, Markdown."""
    lines: list[str] = []
    for label, part in r["maps"].items():
        lines += [f"## {label}: readouts (reach error, mm)", "", "| readout | mean | SD | n |",
                  "| --- | ---: | ---: | ---: |"]
        lines += [_summary_row(k, s) for k, s in part["readouts"]["reach_mm"].items()]
        lines += ["", f"## {label}: growth vs scratch (mean, mm)", "",
                  "| model | reach, winner | reach, local linear | quantization |",
                  "| --- | ---: | ---: | ---: |"]
        for model in ("grown", "scratch"):
            v = part["growth"][model]
            lines.append(f"| {model} | {v['winner']:.2f} | {v['local_linear']:.2f} | "
                         f"{v['quantization_mm']:.2f} |")
        lines += ["", f"## {label}: goal vs random babbling at equal samples", "",
                  "| strategy | samples | voxels (1 cm) | reach, winner (mm) "
                  "| reach, local linear (mm) |",
                  "| --- | ---: | ---: | ---: | ---: |"]
        for name in STRATEGIES:
            for row in part["goal"][name]:
                lines.append(f"| {name} | {row['n']} | {row['voxels']} | {row['winner']:.2f} "
                             f"| {row['local_linear']:.2f} |")
        for name, b in part["bodies"].items():
            lines += ["", f"## {label}: {possessive(name)} arm against its {b['baseline']} "
                      "(reach error, mm)", "",
                      "| method | mean | SD | n |", "| --- | ---: | ---: | ---: |"]
            lines += [_summary_row(k, s) for k, s in b["reach_mm"].items()]
        lines.append("")
    return "\n".join(lines)


def write_figures(r: dict, out: Path) -> dict[str, str]:
    """Per map size: goal vs random (coverage and reach against samples) and the readouts.

    Returns
    -------
    dict
        ``goal_<label>`` and ``readouts_<label>`` -> file name in ``out``.
    """
    names: dict[str, str] = {}
    for label, part in r["maps"].items():
        fig = new_figure((10, 4))
        a, b = fig.subplots(1, 2)
        for name in STRATEGIES:
            rows = part["goal"][name]
            n = [row["n"] for row in rows]
            a.plot(n, [row["voxels"] for row in rows], "o-", label=name)
            b.plot(n, [row["winner"] for row in rows], "o-", label=f"{name}, winner")
            b.plot(n, [row["local_linear"] for row in rows], "s--",
                   label=f"{name}, local linear")
        for ax, ylabel in ((a, "occupied 1 cm voxels"), (b, "reach error (mm)")):
            ax.set_xscale("log")
            ax.set_xlabel("samples")
            ax.set_ylabel(ylabel)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8)
        b.set_yscale("log")
        fig.suptitle(f"Goal vs random babbling at equal numbers of samples, {label} maps")
        names[f"goal_{label}"] = save_figure(fig, out / f"goal_vs_random_{label}.png").name
        fig = new_figure((6, 3.5))
        ax = fig.subplots()
        reach = part["readouts"]["reach_mm"]
        ax.bar(list(reach), [s["mean"] for s in reach.values()], color="tab:blue")
        ax.axhline(r["goal_mm"], color="tab:red", ls="--", label=f"{r['goal_mm']:g} mm goal")
        ax.set_ylabel("mean reach error (mm)")
        ax.set_title(f"Readouts of one trained {label} pair, same test targets")
        ax.legend()
        names[f"readouts_{label}"] = save_figure(fig, out / f"readouts_{label}.png").name
    return names


def _readout_finding(r: dict, label: str, ro: dict) -> str:
    m = {k: s["mean"] for k, s in ro["reach_mm"].items()}
    best = min(m, key=m.get)
    goal = r["goal_mm"]
    return (
        f"**Readouts, {label}.** One {label} pair trained on {r['config']['train_minutes']:g} "
        f"minutes of {possessive(r['config']['robot'])} random-targets babbling reaches the "
        f"test targets to {m['winner']:.1f} mm "
        f"with the paper's winner readout, {m['weighted']:.1f} mm weighted, {m['body']:.1f} mm "
        f"body-aware and {m['local_linear']:.1f} mm with local linear maps "
        f"(quantization error {ro['quantization_mm']['mean']:.1f} mm). The best is "
        f"{best}; the {goal:g} mm goal is "
        + ("met." if m["local_linear"] <= goal else "not met.")
        + (" Most of the winner's error is the readout, not the map: the same map and links "
           "read out continuously do "
           f"{m['winner'] / max(m['local_linear'], 1e-9):.0f} times better."
           if m["local_linear"] < m["winner"] else "")
    )


def _growth_finding(r: dict, label: str, g: dict) -> str:
    gw, sw = g["grown"]["winner"], g["scratch"]["winner"]
    gl, sl = g["grown"]["local_linear"], g["scratch"]["local_linear"]
    return (
        f"**Growth, {label}.** Grown from {r['growth_from']} (half of the "
        f"{r['config']['n_iterations']:,} iterations at each size), the {label} pair reaches "
        f"to {gw:.1f} mm (winner) and {gl:.2f} mm (local linear), against {sw:.1f} and "
        f"{sl:.2f} mm from scratch with all iterations: growth "
        + ("helps" if gw < sw and gl < sl else
           "does not help" if gw >= sw and gl >= sl else "is mixed")
        + " at equal iterations and samples."
    )


def _goal_finding(label: str, gr: dict) -> str:
    rv, gv = gr["random_targets"][-1], gr["goal"][-1]
    more = sum(gg["voxels"] > rr["voxels"]
               for gg, rr in zip(gr["goal"], gr["random_targets"], strict=True))
    return (
        f"**Goal babbling, {label}.** At {rv['n']:,} samples, goal babbling covers "
        f"{gv['voxels']:,} voxels of 1 cm against {rv['voxels']:,} for random targets (more "
        f"at {more} of {len(gr['n_samples'])} sample counts), and a {label} pair trained on "
        f"it reaches uniform test targets to {gv['winner']:.1f} mm (winner) / "
        f"{gv['local_linear']:.2f} mm (local linear), against {rv['winner']:.1f} / "
        f"{rv['local_linear']:.2f} mm: goal babbling "
        + ("explores more" if gv["voxels"] > rv["voxels"] else "does not explore more")
        + " and its pair reaches "
        + _better_worse(gv["winner"] < rv["winner"], gv["local_linear"] < rv["local_linear"])
        + ". Its inverse estimate learns from the kinematic outcome, not the camera's "
          "(docs/beyond.md)."
    )


def _body_finding(r: dict, label: str, name: str, part: dict) -> str:
    b = part["bodies"][name]
    reach, ik = b["reach_mm"], b["reach_mm"][b["baseline"]]
    robot = r["config"]["robot"]
    ratio = b["n_voxels"] / max(r["voxels"], 1)
    here, there = reach["winner"]["mean"], part["readouts"]["reach_mm"]["winner"]["mean"]
    return (
        f"**Other body: {body_title(name)}, {label}.** On {possessive(name)} arm "
        f"({b['n_train']:,} detections, {b['n_voxels']:,} voxels, {ratio:.2g} times "
        f"{possessive(robot)} {r['voxels']:,} in as long a session), the {label} pair reaches "
        f"to {here:.1f} mm (winner), {reach['body']['mean']:.1f} mm (body-aware) and "
        f"{reach['local_linear']['mean']:.1f} mm (local linear); the {b['baseline']} baseline "
        f"to {ik['mean']:.3f} mm on {ik['n']} targets. The same map size spreads its units "
        f"over {'more' if ratio > 1 else 'no more'} space than on {body_title(robot)}, and "
        f"the winner readout's error is {'larger' if here > there else 'not larger'} than "
        f"there ({there:.1f} mm)."
    )


def findings(r: dict) -> list[str]:
    """Paragraphs stating each finding from the numbers, per map size."""
    out = []
    for label, part in r["maps"].items():
        out += [_readout_finding(r, label, part["readouts"]),
                _growth_finding(r, label, part["growth"]),
                _goal_finding(label, part["goal"])]
        out += [_body_finding(r, label, name, part) for name in part["bodies"]]
    return out


def _better_worse(winner: bool, local_linear: bool) -> str:
    if winner and local_linear:
        return "better with both readouts"
    if not (winner or local_linear):
        return "no better with either readout"
    return "better with the " + ("winner" if winner else "local linear") + " readout only"


def render(r: dict, figures: dict[str, str]) -> str:
    """The README page."""
    c = r["config"]
    pictures = []
    for label in r["maps"]:
        pictures += [f"![readouts {label}]({figures[f'readouts_{label}']})", "",
                     f"![goal vs random {label}]({figures[f'goal_{label}']})", ""]
    others = ", ".join(c["bodies"]) or "none"
    parts = [
        "# Beyond the paper: readouts, growth, goal babbling, other bodies", "",
        f"Generated by `nao-pointing study --robot {c['robot']}` (other bodies: {others}; "
        f"seed {c['seed']}, {c['train_minutes']:g}-minute "
        f"training sessions, maps {', '.join(c['maps'])}, {c['n_iterations']:,} iterations). "
        "Every sentence below is built from the numbers of this run. What each comparison "
        "does: docs/beyond.md.", "",
        "## Findings", "", *[p + "\n" for p in findings(r)], *pictures,
        tables_markdown(r),
    ]
    return "\n".join(parts)


__all__ = ["findings", "render", "tables_markdown", "write_figures"]
