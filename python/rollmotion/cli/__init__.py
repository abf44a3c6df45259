"""The command line: ``rollmotion <command> ...`` (also ``python -m rollmotion``).

Each command is a module of this package with ``add(subparsers)``, which builds its parser and
sets ``run`` to the function that executes it; :func:`main` turns every expected error into one
line on stderr and a non-zero exit. A new command is a new module and one line in ``_COMMANDS``.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import warnings
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from ..errors import RollMotionError
from . import basin, chart, fit, ikeda, parametric, reproduce, response, sea, simulate, sweep
from ._common import CommandError, Parser

__all__ = ["CommandError", "build_parser", "main"]

_COMMANDS: tuple[Callable[[Any], None], ...] = (
    reproduce.add,
    simulate.add,
    fit.add,
    sweep.add,
    basin.add,
    ikeda.add,
    response.add,
    sea.add,
    chart.add,
    parametric.add,
)


def build_parser() -> argparse.ArgumentParser:
    """The ``rollmotion`` parser with every command."""
    from .._rollcore import __version__

    parser = Parser(
        prog="rollmotion",
        description="Nonlinear ship roll motion: RK4, HPM series, sweeps, decay analysis.",
    )
    parser.add_argument("--version", action="version", version=f"rollmotion {__version__}")
    sub = parser.add_subparsers(title="commands", metavar="COMMAND", parser_class=Parser,
                                dest="command")  # fmt: skip
    sub.required = True
    for add in _COMMANDS:
        add(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Runs the command line; returns the exit status (0 on success, 1 on a bad value or a
    failed run, 2 on a usage error, 130 on Ctrl-C, 141 when the reader of its output went away:
    ``| head``).

    Parameters
    ----------
    argv : sequence of str, optional
        The arguments after ``rollmotion``; by default ``sys.argv[1:]``.

    Returns
    -------
    int
        The exit status.

    Raises
    ------
    SystemExit
        From argparse, for ``--help``, ``--version`` and usage errors (status 0 or 2).
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    shown_as = warnings.formatwarning
    warnings.formatwarning = _one_line_warning
    try:
        _check_files(args)
        status: int = args.run(args)
    except (RollMotionError, ValueError) as err:
        _say(f"rollmotion: error: {err}")
        return 1
    except BrokenPipeError:  # `rollmotion simulate ... | head`: the reader has all it wants
        _quiet_stdout()
        return 141  # 128 + SIGPIPE, as a shell reports a command the pipe ended
    except OSError as err:
        _say(f"rollmotion: error: {_os_error(args, err)}")
        return 1
    except MemoryError as err:  # a last resort: sizes are checked before allocating
        _say(f"rollmotion: error: out of memory ({err or 'allocation failed'})")
        return 1
    except KeyboardInterrupt:
        _say("rollmotion: interrupted")
        return 130
    finally:
        warnings.formatwarning = shown_as
    return status


#: Options naming a file a command writes, and a file it reads, by destination; a command's own
#: exceptions: fit's positional ``csv`` is the record it reads, reproduce's ``--out`` a folder.
_OUTPUT_FILES = ("out", "plot", "sweep_out", "csv")
_INPUT_FILES = ("config", "initial", "decay", "spectrum_file", "csv")
_NOT_OUTPUT = {"fit": frozenset({"csv"}), "reproduce": frozenset({"out"})}


def _check_files(args: argparse.Namespace) -> None:
    """Refuses, before the command runs, an output file that cannot be written where it is
    named (its folder missing, a folder in its place, a folder that cannot be written), or that
    is one of the command's inputs or another of its outputs: the run's results, or the input,
    would be lost (they were, after the whole run: ``sweep --out /typo/x.csv`` computed
    everything, then failed; ``sweep --initial s.csv --out s.csv`` replaced the states and
    their coefficients with the summaries). The inputs include the files the ``--config``
    TOML names (``--out tables/gz.csv`` replaced the ship's GZ table); a ``--plot`` whose
    suffix is no figure format is refused too (``basin.jpg`` got PNG data after the run), and
    one without matplotlib installed.

    Raises
    ------
    CommandError
        Naming the option and the file.
    """
    command = getattr(args, "command", None)
    skip = _NOT_OUTPUT.get(str(command), frozenset())
    outputs = [(_flag(command, d), p) for d in _OUTPUT_FILES if d not in skip
               and isinstance(p := getattr(args, d, None), Path)]  # fmt: skip
    inputs = [(_flag(command, d), p) for d in _INPUT_FILES if d in skip or d not in _OUTPUT_FILES
              if isinstance(p := getattr(args, d, None), Path)]  # fmt: skip
    inputs += _named_by_config(args)
    for k, (flag, path) in enumerate(outputs):
        for other, given in (*inputs, *outputs[:k]):
            if os.path.realpath(path) == os.path.realpath(given):
                role = "an input" if (other, given) in inputs else "another output"
                raise CommandError(
                    f"{flag} {path}: is also {other} ({role}): writing it would replace that file; "
                    "give another file"
                )
        store = getattr(args, "store", None)
        if isinstance(store, Path):  # the folder of finished blocks, made by the run
            real, folder = os.path.realpath(path), os.path.realpath(store)
            if real == folder or folder.startswith(real.rstrip(os.sep) + os.sep):
                where = "is also" if real == folder else "would hold"
                raise CommandError(f"{flag} {path}: {where} --store {store} (the folder "
                                   "of finished blocks, which the run makes); give another "
                                   "file")  # fmt: skip
        if flag == "--plot":  # a suffix that is no figure format, refused before the run
            _check_figure(path)
        _check_writable(flag, path)


def _named_by_config(args: argparse.Namespace) -> list[tuple[str, Path]]:
    """The files the ``--config`` TOML names (``[restoring] gz_table``, ``[model_test] decay``),
    relative to it, as the commands read them; none when the file cannot be read (the command
    itself then says why).
    """
    import tomllib

    config = getattr(args, "config", None)
    if not isinstance(config, Path):
        return []
    try:
        with config.open("rb") as handle:
            data = tomllib.load(handle)
    except (OSError, ValueError):  # TOMLDecodeError and UnicodeDecodeError are ValueErrors
        return []
    named = []
    for table, key in (("restoring", "gz_table"), ("model_test", "decay")):
        section = data.get(table)
        value = section.get(key) if isinstance(section, dict) else None
        if isinstance(value, str) and value.strip():
            named.append((f"[{table}] {key} of --config", config.parent / value))
    return named


def _check_figure(path: Path) -> None:
    import importlib.util

    from ..errors import InvalidArgumentError
    from ..plotting._base import figure_format

    try:
        figure_format(path)
    except InvalidArgumentError:
        raise CommandError(f"--plot {path}: {path.suffix} is not a figure format rollmotion "
                           "writes; name the file .png, .pdf or .svg") from None  # fmt: skip
    # found, not imported (the run stays light): without it the whole run went first and the
    # figure failed at the end
    if importlib.util.find_spec("matplotlib") is None:
        raise CommandError(f"--plot {path}: matplotlib is needed for figures: "
                           "pip install 'rollmotion[plot]'")  # fmt: skip


def _os_error(args: argparse.Namespace, err: OSError) -> str:
    """An OSError as 'OPTION FILE: reason', naming the option that gave the file where one
    did ('CSV decay.csv: No such file or directory', not '[Errno 2] ...').
    """
    if err.filename is None:
        return str(err)
    name = os.fspath(err.filename)
    reason = err.strerror or str(err)
    command = getattr(args, "command", None)
    for dest, value in vars(args).items():
        if isinstance(value, Path) and os.fspath(value) == name:
            return f"{_flag(command, dest)} {name}: {reason}"
    return f"{name}: {reason}"


def _flag(command: Any, dest: str) -> str:
    return "CSV" if (command, dest) == ("fit", "csv") else "--" + dest.replace("_", "-")


def _check_writable(flag: str, path: Path) -> None:
    from .._files import check_replaceable, is_stream

    if path.is_dir():
        raise CommandError(f"{flag} {path}: is a folder; give a file's name in it")
    if is_stream(path):  # /dev/stdout, a pipe: written through, not replaced
        if not os.access(path, os.W_OK):
            raise CommandError(f"{flag} {path}: cannot be written (permission denied)")
        return
    # a link's file is the one replaced, in its own folder
    folder = Path(os.path.realpath(path)).parent if path.is_symlink() else path.parent
    try:
        check_replaceable(Path(os.path.realpath(path)), str(path))
    except PermissionError as err:
        raise CommandError(f"{flag} {path}: {err.strerror}") from None
    if not folder.is_dir():
        what = "is not a folder" if folder.exists() else "does not exist"
        raise CommandError(f"{flag} {path}: its folder {folder} {what} (create it first)")
    try:
        fd, tmp = tempfile.mkstemp(dir=folder, prefix=f".{path.name}.", suffix=".tmp")
    except OSError as err:
        raise CommandError(f"{flag} {path}: cannot be written ({err.strerror or err})") from None
    os.close(fd)
    os.unlink(tmp)


def _quiet_stdout() -> None:
    """Points stdout at the null device, so that flushing it at exit raises no second
    BrokenPipeError (Python's documented handling of SIGPIPE).
    """
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):  # stdout without a file descriptor (captured in tests)
        pass


def _say(text: str) -> None:
    """One line on stderr, whatever line breaks the message holds."""
    print(" ".join(text.split()), file=sys.stderr)


def _one_line_warning(
    message: Warning | str,
    category: type[Warning],
    filename: str,
    lineno: int,
    line: str | None = None,
) -> str:
    """A warning as one line, 'rollmotion: warning: ...', without the source line."""
    del filename, lineno, line  # the user runs a command, not our source
    kind = "" if issubclass(category, UserWarning) else f" ({category.__name__})"
    return f"rollmotion: warning: {' '.join(str(message).split())}{kind}\n"


if __name__ == "__main__":
    sys.exit(main())
