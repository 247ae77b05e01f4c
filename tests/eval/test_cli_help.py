"""The help texts: the body-generic commands speak of a body, and offer the registry's bodies."""

import argparse

import pytest

from eval.cli import build_parser, main
from nao_kin.bodies import available_bodies

BODY_COMMANDS = ("babble", "evaluate", "train", "view")


def help_text(argv, capsys) -> str:
    with pytest.raises(SystemExit) as info:
        main([*argv, "--help"])
    assert info.value.code == 0
    return " ".join(capsys.readouterr().out.split())  # argparse wraps lines


def test_the_overview_speaks_of_a_body(capsys):
    assert "on a body with an arm and a head camera" in help_text([], capsys)
    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    helps = {a.dest: a.help for a in sub._choices_actions}
    for command in BODY_COMMANDS:
        assert "Nao" not in helps[command], command
    assert "body" in helps["babble"] and "body" in helps["view"]


@pytest.mark.parametrize("command", BODY_COMMANDS)
def test_robot_offers_the_registry(command, capsys):
    text = help_text([command], capsys)
    assert "--robot NAME" in text and "body" in text
    assert f"one of {', '.join(available_bodies())}" in text
