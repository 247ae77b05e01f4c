"""``nao-pointing study``: the comparisons beyond the paper, measured and written up.

Four comparisons, each from the one seed (child seeds by numpy's SeedSequence):

- **readouts**: one pair trained on a random-targets session, every readout
  of :mod:`eval.readouts` on the same test targets (a separate session);
- **growth**: a 5x5 pair trained for half the iterations, grown to the large
  size (:mod:`som.growth`) and trained for the other half, against the large
  pair from scratch with all iterations, same training samples;
- **goal vs random babbling**: at equal numbers of samples (the first ``n``
  detections of each session), coverage (occupied 1 cm voxels) and the reach
  error of a pair trained on them, on a test session of ``uniform`` postures
  (neutral between the two);
- **other bodies**: Romeo's left arm (:mod:`eval.bodies`), readouts against
  the numerical IK.

The comparisons run directly here, not through the sweep machinery
(:mod:`eval.sweep`), whose cells vary map size, data and readout of the
``som`` package but not growth, equal-sample strategy comparisons or bodies.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from babbling import babble, occupied_voxels
from eval.bodies import IK_LABEL, body_comparison
from eval.errors import EvalInputError
from eval.io import write_json, write_text
from eval.progress import Progress
from eval.readouts import readout_errors
from eval.stats import Summary
from eval.training import child_seeds, train_pair
from nao_kin import NaoModel
from nao_kin.bodies import romeo_left_arm
from som.growth import grow_association
from som.readouts import READOUTS

#: The 5 mm goal of the readout comparison (issue 9).
GOAL_MM = 5.0


@dataclass(frozen=True)
class StudyConfig:
    """Sizes of the study; the defaults finish in a few minutes on 2 cores.

    Attributes
    ----------
    seed : int
    train_minutes, test_minutes : float
        Sessions (training: readouts, growth, goal vs random, Romeo; test).
    size : int
        The large maps are ``size x size``; growth starts from 5x5.
    n_iterations : int
        Online iterations per model (growth: half small, half grown).
    sample_counts : tuple of int
        Goal vs random: numbers of samples compared.
    n_test : int
        Test targets used (the first of the test session).
    n_ik : int
        Test targets given to Romeo's numerical IK.
    """

    seed: int = 0
    train_minutes: float = 40.0
    test_minutes: float = 10.0
    size: int = 15
    n_iterations: int = 20000
    sample_counts: tuple[int, ...] = (1000, 3000, 10000, 30000)
    n_test: int = 10000
    n_ik: int = 200

    def __post_init__(self) -> None:
        for name in ("seed",):
            if int(getattr(self, name)) < 0:
                raise EvalInputError(f"{name} must be >= 0")
        for name in ("train_minutes", "test_minutes"):
            if not float(getattr(self, name)) > 0:
                raise EvalInputError(f"{name} must be > 0, got {getattr(self, name)!r}")
        for name in ("size", "n_iterations", "n_test", "n_ik"):
            if int(getattr(self, name)) < 2:
                raise EvalInputError(f"{name} must be an integer >= 2, got {getattr(self, name)}")
        if self.size < 5:
            raise EvalInputError(f"size must be >= 5 (growth starts from 5x5), got {self.size}")
        counts = tuple(int(n) for n in self.sample_counts)
        if not counts or min(counts) < 10 or list(counts) != sorted(set(counts)):
            raise EvalInputError(f"sample_counts must increase and be >= 10, got {counts}")
        object.__setattr__(self, "sample_counts", counts)


def _mean(values: np.ndarray) -> float:
    return float(np.mean(values))


def compare_readouts(nao, train, X_test, cfg: StudyConfig, seed: int) -> dict:
    """Reach error (mm) of every readout of one large pair on the same targets."""
    model = train_pair(train.X, train.Y, cfg.size, cfg.size, seed=seed,
                       n_iterations=cfg.n_iterations)
    errors = readout_errors(nao, model, X_test, train.X, train.Y)
    out = {k: Summary.of(v.reach_mm).to_dict() for k, v in errors.items()}
    out["quantization_mm"] = Summary.of(errors["winner"].quantization_mm).to_dict()
    return out


def compare_growth(nao, train, X_test, cfg: StudyConfig, seed: int) -> dict:
    """Grown (5x5 for half the iterations, then large) against the large pair from scratch."""
    s_scratch, s_small, s_draws = child_seeds(seed, 3)
    half = cfg.n_iterations // 2
    scratch = train_pair(train.X, train.Y, cfg.size, cfg.size, seed=s_scratch,
                         n_iterations=cfg.n_iterations)
    small = train_pair(train.X, train.Y, 5, 5, seed=s_small, n_iterations=half)
    grown = grow_association(small, cfg.size, cfg.size, n_iterations=cfg.n_iterations - half)
    idx = np.random.default_rng(s_draws).integers(0, train.X.shape[0], cfg.n_iterations - half)
    grown.partial_fit(train.X[idx], train.Y[idx])
    out = {}
    for label, model in (("grown", grown), ("scratch", scratch)):
        e = readout_errors(nao, model, X_test, train.X, train.Y,
                           readouts=("winner", "local_linear"))
        out[label] = {"winner": _mean(e["winner"].reach_mm),
                      "local_linear": _mean(e["local_linear"].reach_mm),
                      "quantization_mm": _mean(e["winner"].quantization_mm)}
    return out


def compare_goal(nao, sessions: dict, X_test, cfg: StudyConfig, seed: int) -> dict:
    """Coverage and reach error against the number of samples, per babbling strategy."""
    n_max = min(s.X.shape[0] for s in sessions.values())
    counts = [n for n in cfg.sample_counts if n <= n_max] or [n_max]
    out: dict = {"n_samples": counts}
    for name, s in sessions.items():
        rows = []
        for n in counts:
            X, Y = s.X[:n], s.Y[:n]
            model = train_pair(X, Y, cfg.size, cfg.size, seed=seed, n_iterations=cfg.n_iterations)
            e = readout_errors(nao, model, X_test, X, Y, readouts=("winner", "local_linear"))
            rows.append({"n": n, "voxels": occupied_voxels(X),
                         "winner": _mean(e["winner"].reach_mm),
                         "local_linear": _mean(e["local_linear"].reach_mm)})
        out[name] = rows
    return out


def run_study(cfg: StudyConfig, out_dir: str | Path, progress: bool = True) -> dict:
    """Run every comparison, write tables, figures and ``README.md`` to ``out_dir``.

    Returns
    -------
    dict
        The results (also written to ``results.json``).
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    s_train, s_goal, s_test, s_uniform, s_models, s_romeo = child_seeds(cfg.seed, 6)
    nao = NaoModel.load()
    results: dict = {"config": asdict(cfg)}
    with Progress(6, "study", enabled=progress) as bar:
        bar.label = "study: babbling   "
        train = babble(cfg.train_minutes, s_train, "random_targets")
        results["nao_voxels"] = occupied_voxels(train.X)
        X_test = babble(cfg.test_minutes, s_test, "random_targets").X[:cfg.n_test]
        bar.update(1)
        bar.label = "study: readouts   "
        results["readouts"] = compare_readouts(nao, train, X_test, cfg, s_models)
        bar.update(1)
        bar.label = "study: growth     "
        results["growth"] = compare_growth(nao, train, X_test, cfg, s_models)
        bar.update(1)
        bar.label = "study: goal       "
        sessions = {"random_targets": train,
                    "goal": babble(cfg.train_minutes, s_goal, "goal")}
        X_uniform = babble(cfg.test_minutes, s_uniform, "uniform").X[:cfg.n_test]
        bar.update(1)
        results["goal"] = compare_goal(nao, sessions, X_uniform, cfg, s_models)
        bar.update(1)
        bar.label = "study: romeo      "
        romeo = body_comparison(romeo_left_arm(), train_minutes=cfg.train_minutes,
                                test_minutes=cfg.test_minutes, size=cfg.size,
                                n_iterations=cfg.n_iterations, seed=s_romeo,
                                n_test=cfg.n_test, n_ik=cfg.n_ik)
        results["romeo"] = {"n_train": romeo.n_train, "n_voxels": romeo.n_voxels,
                            **{k: v.to_dict() for k, v in romeo.summaries().items()}}
        bar.update(1)
    figures = write_figures(results, out)
    write_json(out / "results.json", results)
    write_text(out / "tables.md", tables_markdown(results))
    write_text(out / "README.md", render(results, figures))
    return results


# ------------------------------------------------------------------- writing
def tables_markdown(r: dict) -> str:
    """The four tables, markdown."""
    ro = r["readouts"]
    lines = ["## Readouts (reach error, mm)", "", "| readout | mean | SD | n |",
             "| --- | ---: | ---: | ---: |"]
    for name in READOUTS:
        s = ro[name]
        lines.append(f"| {name} | {s['mean']:.2f} | {s['sd']:.2f} | {s['n']} |")
    g = r["growth"]
    lines += ["", "## Growth vs scratch (mean, mm)", "",
              "| model | reach, winner | reach, local linear | quantization |",
              "| --- | ---: | ---: | ---: |"]
    for label in ("grown", "scratch"):
        v = g[label]
        lines.append(f"| {label} | {v['winner']:.2f} | {v['local_linear']:.2f} | "
                     f"{v['quantization_mm']:.2f} |")
    lines += ["", "## Goal vs random babbling at equal samples", "",
              "| strategy | samples | voxels (1 cm) | reach, winner (mm) "
              "| reach, local linear (mm) |",
              "| --- | ---: | ---: | ---: | ---: |"]
    for name in ("random_targets", "goal"):
        for row in r["goal"][name]:
            lines.append(f"| {name} | {row['n']} | {row['voxels']} | {row['winner']:.2f} | "
                         f"{row['local_linear']:.2f} |")
    ro = r["romeo"]
    lines += ["", "## Romeo's left arm (reach error, mm)", "", "| method | mean | SD | n |",
              "| --- | ---: | ---: | ---: |"]
    for name in ("winner", "body", "local_linear", IK_LABEL):
        s = ro[name]
        lines.append(f"| {name} | {s['mean']:.2f} | {s['sd']:.2f} | {s['n']} |")
    return "\n".join(lines) + "\n"


def write_figures(r: dict, out: Path) -> dict[str, str]:
    """Goal vs random (coverage and reach against samples) and the readouts; file names."""
    from eval.figures import pyplot, save_figure

    plt = pyplot()
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    for name in ("random_targets", "goal"):
        rows = r["goal"][name]
        n = [row["n"] for row in rows]
        a.plot(n, [row["voxels"] for row in rows], "o-", label=name)
        b.plot(n, [row["winner"] for row in rows], "o-", label=f"{name}, winner")
        b.plot(n, [row["local_linear"] for row in rows], "s--", label=f"{name}, local linear")
    for ax, ylabel in ((a, "occupied 1 cm voxels"), (b, "reach error (mm)")):
        ax.set_xscale("log")
        ax.set_xlabel("samples")
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    b.set_yscale("log")
    fig.suptitle("Goal vs random babbling at equal numbers of samples")
    save_figure(fig, out / "goal_vs_random.png")
    fig, ax = plt.subplots(figsize=(6, 3.5))
    means = [r["readouts"][k]["mean"] for k in READOUTS]
    ax.bar(READOUTS, means, color="tab:blue")
    ax.axhline(GOAL_MM, color="tab:red", ls="--", label=f"{GOAL_MM:g} mm goal")
    ax.set_ylabel("mean reach error (mm)")
    ax.set_title("Readouts of one trained pair, same test targets")
    ax.legend()
    save_figure(fig, out / "readouts.png")
    return {"goal": "goal_vs_random.png", "readouts": "readouts.png"}


def findings(r: dict) -> list[str]:
    """Paragraphs stating each finding from the numbers, including whether it holds."""
    c = r["config"]
    ro = r["readouts"]
    m = {k: ro[k]["mean"] for k in READOUTS}
    best = min(m, key=m.get)
    size = f"{c['size']}x{c['size']}"
    out = [
        f"**Readouts.** One {size} pair trained on {c['train_minutes']:g} minutes of "
        f"random-targets babbling reaches the test targets to {m['winner']:.1f} mm with the "
        f"paper's winner readout, {m['weighted']:.1f} mm weighted, {m['body']:.1f} mm "
        f"body-aware and {m['local_linear']:.1f} mm with local linear maps "
        f"(quantization error {ro['quantization_mm']['mean']:.1f} mm). The best is "
        f"{best}; the {GOAL_MM:g} mm goal is "
        + ("met." if m["local_linear"] <= GOAL_MM else "not met.")
        + (" Most of the winner's error is the readout, not the map: the same map and links "
           "read out continuously do "
           f"{m['winner'] / max(m['local_linear'], 1e-9):.0f} times better."
           if m["local_linear"] < m["winner"] else "")
    ]
    g = r["growth"]
    gw, sw = g["grown"]["winner"], g["scratch"]["winner"]
    gl, sl = g["grown"]["local_linear"], g["scratch"]["local_linear"]
    out.append(
        f"**Growth.** Grown from 5x5 (half of the {c['n_iterations']:,} iterations at each "
        f"size), the {size} pair reaches to {gw:.1f} mm (winner) and {gl:.2f} mm (local "
        f"linear), against {sw:.1f} and {sl:.2f} mm from scratch with all iterations: growth "
        + ("helps" if gw < sw and gl < sl else
           "does not help" if gw >= sw and gl >= sl else "is mixed")
        + " at equal iterations and samples."
    )
    gr = r["goal"]
    last = -1
    rv, gv = gr["random_targets"][last], gr["goal"][last]
    more = sum(gg["voxels"] > rr["voxels"] for gg, rr in zip(gr["goal"], gr["random_targets"],
                                                           strict=True))
    out.append(
        f"**Goal babbling.** At {rv['n']:,} samples, goal babbling covers {gv['voxels']:,} "
        f"voxels of 1 cm against {rv['voxels']:,} for random targets (more at {more} of "
        f"{len(gr['n_samples'])} sample counts), and a pair trained on it reaches uniform "
        f"test targets to {gv['winner']:.1f} mm (winner) / {gv['local_linear']:.2f} mm (local "
        f"linear), against {rv['winner']:.1f} / {rv['local_linear']:.2f} mm: goal babbling "
        + ("explores more" if gv["voxels"] > rv["voxels"] else "does not explore more")
        + " and its pair reaches "
        + _better_worse(gv["winner"] < rv["winner"], gv["local_linear"] < rv["local_linear"])
        + ". Its inverse estimate learns from the kinematic outcome, not the camera's "
          "(docs/beyond.md)."
    )
    rr = r["romeo"]
    out.append(
        f"**Romeo.** On Romeo's left arm ({rr['n_train']:,} detections, {rr['n_voxels']:,} "
        f"voxels, {rr['n_voxels'] / max(r['nao_voxels'], 1):.0f} times the Nao's "
        f"{r['nao_voxels']:,} in as long a session), the {size} pair reaches to "
        f"{rr['winner']['mean']:.1f} mm (winner), {rr['body']['mean']:.1f} mm (body-aware) "
        f"and {rr['local_linear']['mean']:.1f} mm (local linear); the numerical IK baseline "
        f"to {rr[IK_LABEL]['mean']:.3f} mm on {rr[IK_LABEL]['n']} targets. The same map size "
        "spreads its units over a larger space, so the errors grow with the body."
    )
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
    parts = [
        "# Beyond the paper: readouts, growth, goal babbling, another body", "",
        f"Generated by `nao-pointing study` (seed {c['seed']}, {c['train_minutes']:g}-minute "
        f"training sessions, {c['size']}x{c['size']} maps, {c['n_iterations']:,} iterations). "
        "Every sentence below is built from the numbers of this run. What each comparison "
        "does: docs/beyond.md.", "",
        "## Findings", "", *[p + "\n" for p in findings(r)],
        f"![readouts]({figures['readouts']})", "", f"![goal vs random]({figures['goal']})", "",
        tables_markdown(r),
    ]
    return "\n".join(parts)


def stdout_text(r: dict) -> str:
    """What the command prints: the findings, one paragraph each."""
    return "\n\n".join(findings(r)) + "\n"


__all__ = ["GOAL_MM", "StudyConfig", "run_study", "stdout_text"]
