"""Each ``ladar`` command's ``--help`` ends with examples, and every example is a command line
the parser takes."""

from __future__ import annotations

import shlex

import pytest

from ladar_core.cli import EXAMPLES, _parser, main


@pytest.mark.parametrize("command", ["simulate", "odometry", "evaluate"])
def test_each_command_help_ends_with_its_examples(command, capsys):
    with pytest.raises(SystemExit) as exit_:
        main([command, "--help"])
    assert exit_.value.code == 0
    text = capsys.readouterr().out.rstrip()
    head, examples = text.rsplit("\nexamples:\n", 1)
    assert examples == EXAMPLES[command]  # kept as written, not rewrapped
    lines = examples.splitlines()
    assert len(lines) >= 2 and all(line.startswith(f"  ladar {command} ") for line in lines)
    assert f"usage: ladar {command}" in head


def test_the_top_level_help_ends_with_examples(capsys):
    with pytest.raises(SystemExit):
        main(["--help"])
    assert capsys.readouterr().out.rstrip().endswith(EXAMPLES["ladar"])


@pytest.mark.parametrize("line", [line for text in EXAMPLES.values() for line in text.splitlines()])
def test_every_example_parses(line):
    argv = shlex.split(line)
    assert argv[0] == "ladar"
    if argv[1:] and argv[-1] == "--help":
        return
    args = _parser().parse_args(argv[1:])
    assert args.command == argv[1]


def test_the_descriptions_are_wrapped_for_a_terminal(capsys):
    for command in ("simulate", "odometry", "evaluate"):
        with pytest.raises(SystemExit):
            main([command, "--help"])
        head = capsys.readouterr().out.split("\nexamples:\n")[0]
        assert max(len(line) for line in head.splitlines()) <= 100
