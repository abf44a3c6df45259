"""``rollmotion reproduce``: the paper's tables, closed forms, HPM errors and figures."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any


def add(sub: Any) -> None:
    """The ``reproduce`` command, added to the subparsers ``sub``."""
    p = sub.add_parser(
        "reproduce",
        help="rebuild the paper's tables (and more) and write them to a folder",
        description="Prints the paper's Tables 1 and 2, rebuilt with rollmotion (with our "
        "exact HPM column), the corrected closed forms of Eqs. (21) and (23) and the HPM error "
        "by order over a whole decay, and writes them as CSV into --out, with the paper's "
        "figures as PNG when matplotlib is installed.",
    )
    p.add_argument("--out", type=Path, default=Path("rollmotion-output"),
                   help="output folder (default: ./rollmotion-output)")  # fmt: skip
    p.set_defaults(run=_reproduce)


def _reproduce(args: argparse.Namespace) -> int:
    from .. import paper

    out: Path = args.out
    out.mkdir(parents=True, exist_ok=True)  # the folder asked for (its files are not created so)
    for name, table in (("table1", paper.table1()), ("table2", paper.table2())):
        print(table.to_text(), end="\n\n")
        table.to_csv(out / f"{name}.csv")
    print(f"wrote {out}/table1.csv, {out}/table2.csv")
    _reproduce_hpm(out)
    return 0


def _reproduce_hpm(out: Path) -> None:
    """The HPM part of ``reproduce``: closed forms, the order table, the figures."""
    from .. import paper
    from ..errors import MissingDependencyError

    for number, equation in ((1, 21), (2, 23)):
        print(f"Eq. ({equation}) corrected, Example {number}, two-term HPM x0 + x1:")
        print(paper.closed_form(number), end="\n\n")  # type: ignore[arg-type]
    orders = paper.order_error_table()
    print(orders.to_text(), end="\n\n")
    orders.to_csv(out / "hpm_order_errors.csv")
    print(f"wrote {out}/hpm_order_errors.csv")
    try:
        written = paper.figures(out)
    except MissingDependencyError:
        print("figures skipped: matplotlib is not installed (pip install 'rollmotion[plot]')")
    else:
        print(f"wrote {len(written)} figures: {', '.join(p.name for p in written)}")
