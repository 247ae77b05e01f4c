"""Start-up: building the parser and every ``--help`` import no heavy module; lazy exports.

The light defaults the help prints are the heavy configs' and registries' own.
"""

from __future__ import annotations

import importlib
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
HEAVY = ("numpy", "numba", "pinocchio", "pyarrow", "scipy", "matplotlib", "meshcat", "joblib",
         "dask", "tqdm")
PACKAGES = ("nao_kin", "nao_kin.bodies", "babbling", "som", "eval", "eval.experiments",
            "eval.report", "eval.sweep", "eval.bench")
#: Builds the parser, prints every --help (top level and each command) into a sink, and
#: prints the heavy modules imported by then, as JSON.
_PROBE = f"""
import contextlib, io, json, sys
from eval.cli import build_parser, command_names, main
build_parser()
after_build = sorted(m for m in sys.modules if m.split('.')[0] in {HEAVY!r})
commands = [c.replace('_', '-') for c in command_names()]
for argv in ([], *([c] for c in commands)):
    with contextlib.redirect_stdout(io.StringIO()), contextlib.suppress(SystemExit):
        main([*argv, '--help'])
after_help = sorted(m for m in sys.modules if m.split('.')[0] in {HEAVY!r})
print(json.dumps({{"build": after_build, "help": after_help, "commands": commands}}))
"""


@pytest.fixture(scope="module")
def probe() -> dict:
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    out = subprocess.run([sys.executable, "-c", _PROBE], env=env, cwd=ROOT, check=True,
                         capture_output=True, text=True).stdout
    return json.loads(out.splitlines()[-1])


def test_building_the_parser_imports_no_heavy_module(probe):
    assert probe["build"] == []


def test_every_help_imports_no_heavy_module(probe):
    assert len(probe["commands"]) >= 10
    assert probe["help"] == []


def test_help_exits_zero_in_a_new_process():
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    done = subprocess.run([sys.executable, "-m", "eval.cli", "--help"], env=env, cwd=ROOT,
                          capture_output=True, text=True)
    assert done.returncode == 0 and "COMMAND" in done.stdout


@pytest.mark.parametrize("package", PACKAGES)
def test_every_export_resolves_to_its_defining_modules_object(package):
    module = importlib.import_module(package)
    for name in module.__all__:
        value = getattr(module, name)
        assert name in dir(module)
        where = getattr(value, "__module__", None)
        if isinstance(where, str) and where.startswith(package.split(".")[0]):
            defining = importlib.import_module(where)
            assert getattr(defining, name, value) is value, f"{package}.{name}"


@pytest.mark.parametrize("package", PACKAGES)
def test_an_unknown_name_is_an_attribute_error(package):
    module = importlib.import_module(package)
    with pytest.raises(AttributeError, match="no_such_name"):
        module.no_such_name  # noqa: B018


def test_the_registry_names_its_bodies_and_their_specs():
    from nao_kin.bodies import available_bodies
    from nao_kin.bodies.registry import NAO, SPEC_PLACES, SPECS

    assert available_bodies() == (NAO, *sorted(SPECS))
    assert all(spec.name == name for name, spec in SPECS.items())
    assert list(SPECS) == list(SPEC_PLACES)


def test_the_light_defaults_are_the_configs_and_registries_own():
    from babbling import ObservationConfig, strategy_names
    from babbling import defaults as babbling_defaults
    from babbling.person import PersonConfig
    from babbling.strategies import RandomTargets, RandomWalk, Uniform
    from eval.experiments import defaults
    from eval.experiments.paper_fit import FIT_GRID
    from eval.experiments.presets import preset_names
    from eval.experiments.reproduce import ReproduceConfig
    from eval.experiments.sensitivity import axis_names
    from eval.experiments.sensitivity_pointing import PERSON_AXES
    from eval.experiments.study import StudyConfig
    from som import PAPER_TRAINING
    from som import defaults as som_defaults
    from som.readouts import MODEL_READOUTS

    builtin = sorted(c.name for c in (RandomTargets, RandomWalk, Uniform))
    assert tuple(builtin) == babbling_defaults.STRATEGIES
    assert set(babbling_defaults.STRATEGIES) <= set(strategy_names())
    assert RandomTargets.name == babbling_defaults.PAPER_STRATEGY
    assert PersonConfig().duration_s == babbling_defaults.PERSON_DURATION_S
    assert ObservationConfig().corner_noise_px == babbling_defaults.CORNER_NOISE_PX
    assert PAPER_TRAINING.n_iterations == som_defaults.PAPER_ITERATIONS
    assert MODEL_READOUTS == som_defaults.MODEL_READOUTS
    assert som_defaults.PAPER_READOUT in MODEL_READOUTS
    assert preset_names() == defaults.PRESETS
    assert tuple(FIT_GRID) == defaults.FIT_SETTINGS
    assert axis_names() == defaults.TABLE1_AXES
    assert tuple(a.name for a in PERSON_AXES) == defaults.POINTING_AXES
    assert StudyConfig().seed == defaults.STUDY_SEED
    assert ReproduceConfig().preset == defaults.DEFAULT_PRESET


def test_the_parsers_defaults_are_the_configs_defaults():
    from eval.cli import build_parser
    from eval.experiments.reproduce import ReproduceConfig
    from eval.experiments.study import StudyConfig
    from eval.sweep.grid import SweepGrid
    from eval.sweep.plan import grid_from_sources

    parser = build_parser()
    rep, cfg = parser.parse_args(["reproduce"]), ReproduceConfig()
    assert (rep.seeds, rep.map, rep.train_minutes, rep.test_minutes, rep.iterations,
            rep.pointing_frames, rep.preset) == (
        cfg.seeds, cfg.maps, cfg.train_minutes, cfg.test_minutes, cfg.n_iterations,
        cfg.person.n_frames, cfg.preset)
    st, scfg = parser.parse_args(["study"]), StudyConfig()
    assert (st.seed, st.map, st.minutes, st.iterations) == (
        scfg.seed, scfg.maps, scfg.train_minutes, scfg.n_iterations)
    sw = parser.parse_args(["sweep"])
    assert sw.map is None  # unset: the grid's own default, which the help printed
    assert grid_from_sources(None, {}, force=False) == SweepGrid()
