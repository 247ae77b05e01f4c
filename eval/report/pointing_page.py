"""The pointing experiment's section of the report page, and its figures, written from the numbers.

:func:`pointing_section` takes the summary of
:meth:`eval.experiments.pointing.PointingResult.summary` (as stored in
``summary.json``) and the figures' file names, and returns the section as
Markdown: how many frames were logged and lost and why, the object's
distances against the arm's reach, both readings of the paper's "hand
positions determined by the SOMs" with their paired t-tests, which reading
the paper most likely means, and within reach against beyond.
:func:`pointing_figures` draws the figures from the result. Every number
comes from the summary; the paper's figures come with it (``paper``).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from eval.report.canvas import new_figure, save_figure
from eval.report.figures import BASELINE_COLOR, MAP_COLORS
from eval.report.names import is_paper_robot, no_paper_figures, possessive

#: A t-test at or below this p counts as showing a difference.
ALPHA = 0.05
#: The figures :func:`pointing_figures` writes: key -> file name.
FIGURES = {"distance": "fig_pointing_distance.png", "readings": "fig_pointing_readings.png"}
#: What each reading means, in the words of the section.
READING_TEXT = {
    "winner": "the weights of the input map's winning unit, a hand position the map holds "
              "and Table 1's measure",
    "posture": "the marker at the posture the maps choose, by forward kinematics, where the "
               "hand would really go",
}
#: Why the ``winner`` reading is the likelier one, and what speaks for the other.
WHICH_READING = (
    "**Which reading the paper means.** The paper defines the precision error as \"the "
    "Euclidean distance between the 3D position of a marker and the 3D hand position\" and "
    "plots the marker \"against reached hand positions determined by the SOMs\"; the arm was "
    "moved by \"weight values of neurons [...] used to issue a motor command\". It does not "
    "say how the hand position was obtained. The `winner` reading is the likelier one, though "
    "nothing in the paper settles it: the 5x5 model's configurations \"were not used to set "
    "robot's joints\", only saved, so its hand was never in the camera's view, and its hand "
    "position could come only from the maps or from a kinematic model the paper never "
    "mentions; \"determined by the SOMs\" names positions the maps give, and the input map's "
    "weights are hand positions; and the paper explains why its pointing errors differ from "
    "Table 1 by the test data alone (an object often out of reach), as if the measure were "
    "the same. For the `posture` reading speak the words \"reached hand positions\" and the "
    "motor command, which describe a posture the robot took. Both are reported; "
    "`summary.json`'s `ttest` and `models` hold the `posture` reading (`ttest_reading`)."
)


def _ms(s: dict) -> str:
    return f"{s['mean']:.1f} ± {s['sd']:.1f}"


def _verdict(t: dict) -> str:
    """What a paired t-test (a: smaller map, b: larger) showed, in words."""
    if not t["p"] <= ALPHA:
        return f"no significant difference between {t['a']} and {t['b']}"
    lower = t["b"] if t["mean_difference"] > 0 else t["a"]
    return f"a significantly lower error for {lower}"


def _ttest(t: dict) -> str:
    p = f"p = {t['p']:.3g}" if t["p"] > 0 else "p < 1e-300"
    return f"t({t['df']}) = {t['t']:.2f}, {p}"


def frames_paragraph(summary: dict) -> str:
    """How many frames were logged, how many detected and lost, and why."""
    stop, lost = summary.get("stop"), summary.get("lost") or {}
    causes = {"out_of_image": "outside the image", "depth": "outside the detector's depth range",
              "grazing": "seen at too grazing an angle", "dropout": "missed (dropout, blur)",
              "unknown": "for an unrecorded reason"}
    why = ", ".join(f"{n:,} {causes.get(k, k)}" for k, n in lost.items() if n) or "none"
    rate = f" at {stop['rate_hz']:.2f} Hz" if stop else ""
    if stop and stop["rule"] == "n_detected":
        rule = (f"Frames were logged{rate} until {stop['n_detected']:,} were detected (so that "
                f"the paired t-test has df {stop['n_detected'] - 1:,}, as the paper's t(1400) "
                f"needs 1,401 pairs; at most {stop['max_frames']:,} frames)")
    else:
        rule = f"A fixed number of frames was logged{rate}, detected or not"
    return (f"**Frames.** {rule}: that took {summary['n_frames']:,} frames "
            f"({summary['duration_s']:.0f} s), {summary['n_detected']:,} detected and "
            f"{summary['n_lost']:,} lost ({why}). Errors are taken over the detected frames.")


def distance_paragraph(summary: dict, person: dict | None, figures: dict) -> str:
    """The object's distances from the shoulder against the arm's reach, and the share in reach."""
    dist = summary.get("distance_m")
    text = "**The object's distances.** "
    if person is not None:
        r_lo, r_hi = person["radius_m"]
        text += (f"The person moved the object through waypoints {r_lo:.2f} to {r_hi:.2f} m "
                 f"from {possessive(summary['robot'])} shoulder, in random directions, at "
                 "random speeds: our guess, since the paper says only that the movements "
                 "\"covered the space within and beyond the reach of the robot's hand\" "
                 "(docs/pointing.md). ")
    if dist is not None:
        mm = {k: 1000.0 * dist["all"][k] for k in ("mean", "sd")}
        text += (f"Over the logged frames the object was {_ms(mm)} mm "
                 f"from the shoulder; the marker gets at most {1000 * dist['arm_reach_m']:.0f} mm "
                 f"from it, and {dist['within_arm_reach_share']:.0%} of the frames lie within "
                 "that distance. ")
    text += (f"The IK reaches {summary['within_reach_share']:.0%} of the detected object "
             f"positions ({summary['n_within_reach']:,} of {summary['n_detected']:,}).")
    if "distance" in figures:
        text += f"\n\n![distance from the shoulder]({figures['distance']})"
    return text


def readings_table(summary: dict) -> list[str]:
    """Both readings as a Markdown table: per map mean ± SD (mm), the t-test, the paper."""
    readings = summary["readings"]
    t0 = readings["posture"]["ttest"]
    small, large = t0["a"], t0["b"]
    paper = summary.get("paper")
    lines = [f"| reading | {small} (mm) | {large} (mm) | {summary['baseline_label']} (mm) | "
             "paired t-test |", "| --- | ---: | ---: | ---: | --- |"]
    for name in ("winner", "posture"):
        if name not in readings:
            continue
        r = readings[name]
        cells = [_ms(r["models"][tag]["all"]) for tag in (small, large)]
        ik = r["models"].get(summary["baseline"])
        cells.append(_ms(ik["all"]) if ik else "n/a (no map)")
        lines.append(f"| `{name}` | " + " | ".join(cells) + f" | {_ttest(r['ttest'])} |")
    if paper is not None:
        given = [paper["models"].get(tag) for tag in (small, large)]
        cells = [f"{v[0]} ± {v[1]}" if v else "not in the paper" for v in given]
        t_text = f"t({paper['df']}) = {paper['t']}" if "t" in paper else "n/a"
        lines.append("| the paper | " + " | ".join(cells) + f" | | {t_text} |")
    return lines


def readings_paragraph(summary: dict, figures: dict) -> str:
    """What each reading's t-test showed, and which is nearer the paper's t."""
    readings = summary["readings"]
    parts = [f"under `{name}` ({READING_TEXT[name]}) the paired t-test shows "
             f"{_verdict(r['ttest'])} ({_ttest(r['ttest'])})" for name, r in readings.items()]
    joined = "; ".join(parts)
    text = ("**Two readings of \"hand positions determined by the SOMs\".** "
            + joined[:1].upper() + joined[1:] + ".")
    paper = summary.get("paper")
    if paper is not None and "t" in paper and len(readings) == len(READING_TEXT):
        gap = {name: abs(r["ttest"]["t"] - paper["t"]) for name, r in readings.items()}
        near = min(gap, key=gap.get)
        text += (f" The `{near}` reading's t is the nearer to the paper's {paper['t']} "
                 f"(a comparison of two numbers, not a test).")
    elif paper is None:
        robot = summary["robot"]
        text += (f" (The paper ran other map sizes than {readings['posture']['ttest']['a']} and "
                 f"{readings['posture']['ttest']['b']}.)" if is_paper_robot(robot) else
                 f" ({no_paper_figures(robot)[:1].upper()}{no_paper_figures(robot)[1:]}.)")
    if "readings" in figures:
        text += f"\n\n![errors of both readings]({figures['readings']})"
    return text


def reach_paragraph(summary: dict) -> str:
    """Within reach against beyond, in the ``posture`` reading (the robot's pointing)."""
    m = summary["models"]
    t = summary["ttest"]
    small, large, ik = t["a"], t["b"], summary["baseline"]

    def mean(tag: str, group: str) -> float:
        return m[tag][group]["error_mm"]["mean"]

    beyond = mean(large, "beyond_reach") > mean(large, "within_reach")
    return (
        "**Within reach and beyond** (`posture` reading). Within reach the errors are "
        f"{mean(small, 'within_reach'):.1f} ({small}), {mean(large, 'within_reach'):.1f} "
        f"({large}) and {mean(ik, 'within_reach'):.1f} mm ({summary['baseline_label']}); "
        f"beyond reach {mean(small, 'beyond_reach'):.1f}, {mean(large, 'beyond_reach'):.1f} "
        f"and {mean(ik, 'beyond_reach'):.1f} mm, where no posture can close the gap and the "
        "pointing angle is the fairer measure "
        f"({m[large]['beyond_reach']['pointing_deg']['mean']:.1f} deg for {large}, "
        f"{m[ik]['beyond_reach']['pointing_deg']['mean']:.1f} deg for the IK). "
        + ("As in the paper, objects beyond the arm's reach dominate the error." if beyond
           else "Unlike the paper, objects beyond the arm's reach do not dominate the error.")
    )


def pointing_section(summary: dict, figures: dict) -> str:
    """The report's pointing section as Markdown, with its heading.

    Parameters
    ----------
    summary : dict
        :meth:`eval.experiments.pointing.PointingResult.summary` (with
        ``readings``, ``lost``, ``stop``, ``distance_m``, ``paper``), and
        optionally ``person``: the person's config as run (its ``radius_m``).
    figures : dict
        Figure key -> file name: those of :func:`pointing_figures`
        (``distance``, ``readings``) and ``trajectory`` if drawn; a missing
        key leaves its figure out.
    """
    person = summary.get("person")
    parts = ["## The pointing experiment", frames_paragraph(summary),
             distance_paragraph(summary, person, figures), "\n".join(readings_table(summary)),
             readings_paragraph(summary, figures), WHICH_READING, reach_paragraph(summary)]
    if "trajectory" in figures:
        parts.append(f"![trajectory]({figures['trajectory']})")
    return "\n\n".join(parts) + "\n"


def distance_figure(result, path: Path) -> Path:
    """Histogram of the object's distance from the shoulder (detected and lost), reach marked."""
    fig = new_figure((7, 4))
    ax = fig.subplots()
    r_mm = 1000.0 * result.distance_m
    bins = np.linspace(r_mm.min(), r_mm.max(), 41) if r_mm.size else 10
    ax.hist([r_mm[result.detected], r_mm[~result.detected]], bins=bins, stacked=True,
            color=["tab:blue", "tab:gray"], label=["detected", "lost"])
    ax.axvline(1000.0 * result.arm_reach_m, color="red", lw=1.5,
               label=f"arm's reach ({1000.0 * result.arm_reach_m:.0f} mm)")
    ax.set_xlabel("object's distance from the shoulder (mm)")
    ax.set_ylabel("logged frames")
    ax.set_title(f"Pointing experiment on {result.robot}: where the person held the object")
    ax.legend()
    ax.grid(alpha=0.3)
    return save_figure(fig, path)


def readings_figure(result, path: Path) -> Path:
    """Box plots of each model's error under both readings, detected frames (mm)."""
    fig = new_figure((8, 4.5))
    ax = fig.subplots()
    names, data, colors = [], [], []
    for reading, errors in (("winner", result.reading_errors("winner")),
                            ("posture", result.reading_errors("posture"))):
        for tag, e in errors.items():
            names.append(f"{tag}\n{reading}")
            data.append(e[result.detected])
            k = result.maps.index(tag) if tag in result.maps else None
            colors.append(BASELINE_COLOR if k is None else MAP_COLORS[k % len(MAP_COLORS)])
    box = ax.boxplot(data, showfliers=False, patch_artist=True)
    for patch, color in zip(box["boxes"], colors, strict=True):
        patch.set_facecolor(color)
        patch.set_alpha(0.5)
    ax.set_xticks(range(1, len(names) + 1), names)
    ax.set_ylabel("error vs observed object (mm)")
    ax.set_title("Pointing experiment: the two readings of the SOMs' hand position")
    ax.grid(axis="y", alpha=0.3)
    return save_figure(fig, path)


def pointing_figures(result, out_dir: str | Path) -> dict[str, str]:
    """Draw the pointing section's figures into ``out_dir``; returns key -> file name.

    Parameters
    ----------
    result : eval.experiments.pointing.PointingResult
    out_dir : str or Path
        An existing folder.
    """
    out = Path(out_dir)
    distance_figure(result, out / FIGURES["distance"])
    readings_figure(result, out / FIGURES["readings"])
    return dict(FIGURES)


__all__ = ["FIGURES", "pointing_figures", "pointing_section"]
