"""``python -m spp_bench.sweep GRID.toml --out DIR``: run a sweep on Ray (local or a cluster),
print progress, then the summary table and the report's path. ``--resume DIR`` continues a
stopped sweep (its grid is read from ``DIR/sweep.json``)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from spp_bench.sweep.grid import GridError, expand, load
from spp_bench.sweep.runner import run_sweep
from spp_bench.sweep.state import SweepState
from spp_bench.sweep.summary import write_summary


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m spp_bench.sweep",
        description="Run a grid of spp-bench training runs as Ray Tune trials.",
    )
    p.add_argument("grid", nargs="?", help="the grid file (TOML); not needed with --resume")
    p.add_argument("--out", help="the sweep directory (default: sweeps/<grid name>)")
    p.add_argument("--resume", metavar="DIR", help="continue the sweep in DIR")
    p.add_argument("--address", help="a Ray cluster to join (auto, ray://host:10001)")
    p.add_argument("--max-concurrent", type=int, help="at most N trials at once")
    p.add_argument("--max-failures", type=int, default=2, help="retries per failed trial")
    p.add_argument("--num-cpus", type=int, help="CPUs of a local Ray (default: all)")
    p.add_argument("--no-report", action="store_true", help="skip the report's plots")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    return p


def main(argv: list[str] | None = None) -> int:
    """The command line; returns the exit status (0: every trial complete)."""
    args = _parser().parse_args(argv)
    try:
        if args.resume:
            if args.out and Path(args.out).resolve() != Path(args.resume).resolve():
                raise GridError("--resume DIR is the sweep directory; give no other --out")
            out = Path(args.resume)
            saved = SweepState.load(out)
            grid = (
                load(args.grid)
                if args.grid
                else expand(saved.data["grid"], base=Path(saved.data["grid_base"]))
            )
        elif args.grid:
            grid = load(args.grid)
            out = Path(args.out or Path("sweeps") / grid.name)
        else:
            raise GridError("give a grid file, or --resume DIR")
        if args.max_concurrent is not None and args.max_concurrent < 1:
            raise GridError(f"--max-concurrent {args.max_concurrent}; accepted: at least 1")
        result = run_sweep(
            grid,
            out,
            address=args.address,
            max_concurrent=args.max_concurrent,
            max_failures=args.max_failures,
            resume=bool(args.resume),
            num_cpus=args.num_cpus,
            printer=None if args.quiet else print,
            command_line=["python", "-m", "spp_bench.sweep", *(argv or sys.argv[1:])],
        )
    except GridError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    table, index = write_summary(SweepState.load(result.root), report=not args.no_report)
    print(table)
    print(f"sweep: {result.root} ({result.wall_s:.0f} s)")
    if index is not None:
        print(f"report: {index}")
    if not result.ok:
        failed = [rid for rid, t in result.trials.items() if t["state"] != "TERMINATED"]
        print(
            f"{len(failed)} trials did not complete: {', '.join(failed)}; continue with "
            f"python -m spp_bench.sweep --resume {result.root}",
            file=sys.stderr,
        )
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
