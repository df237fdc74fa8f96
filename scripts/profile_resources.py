#!/usr/bin/env python3
"""Per-rule cluster resources from the measured Snakemake ``benchmark:`` files of a full run.

    python scripts/profile_resources.py results/benchmarks/rules [--runtime-factor 3]
        [--memory-factor 2] > set-resources.yaml

Each heavy rule writes ``results/benchmarks/rules/<rule>.tsv`` or
``results/benchmarks/rules/<rule>/<wildcards>.tsv`` (columns ``s`` wall seconds and
``max_rss`` MB, as Snakemake writes them). For each rule this prints, as the ``set-resources``
block of a Snakemake profile (profiles/slurm/config.yaml), the largest measured run time and
resident memory over its jobs times a safety factor (a cluster's cores may be slower, and a
sweep point beyond the measured ones may run longer): ``runtime`` in whole minutes (at least
``--min-runtime``), ``mem_mb`` rounded up to 100 MB (at least ``--min-memory``). A rule's
``cpus_per_task`` is its thread count, which the SLURM executor takes by itself.
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
from collections.abc import Iterable, Mapping
from pathlib import Path


def measured(folder: Path) -> dict[str, tuple[float, float, int]]:
    """{rule: (largest wall time s, largest max_rss MB, number of jobs)} of the benchmark
    files under ``folder``; the rule is the file's stem or, for files in a subfolder, the
    subfolder's name. Raises ValueError naming the file for a file without ``s``/``max_rss``."""
    found: dict[str, list[tuple[float, float]]] = {}
    for path in sorted(folder.rglob("*.tsv")):
        rule = path.stem if path.parent == folder else path.relative_to(folder).parts[0]
        with path.open(newline="") as stream:
            rows = list(csv.DictReader(stream, delimiter="\t"))
        for line, row in enumerate(rows, start=2):
            try:
                seconds, memory = float(row["s"]), float(row["max_rss"])
            except (KeyError, TypeError, ValueError) as exc:
                raise ValueError(f"{path}: line {line}: no numeric s and max_rss ({exc})") from exc
            found.setdefault(rule, []).append((seconds, 0.0 if math.isnan(memory) else memory))
    return {
        rule: (max(s for s, _ in runs), max(m for _, m in runs), len(runs))
        for rule, runs in found.items()
    }


def resources(
    measurements: Mapping[str, tuple[float, float, int]],
    *,
    runtime_factor: float,
    memory_factor: float,
    min_runtime: int,
    min_memory: int,
) -> dict[str, dict[str, int]]:
    """{rule: {"runtime": minutes, "mem_mb": MB}} with the safety factors applied."""
    return {
        rule: {
            "runtime": max(min_runtime, math.ceil(seconds * runtime_factor / 60.0)),
            "mem_mb": max(min_memory, 100 * math.ceil(memory * memory_factor / 100.0)),
        }
        for rule, (seconds, memory, _) in sorted(measurements.items())
    }


def as_yaml(
    chosen: Mapping[str, Mapping[str, int]],
    measurements: Mapping[str, tuple[float, float, int]],
) -> Iterable[str]:
    """The ``set-resources`` block, each rule with a comment of what was measured."""
    yield "set-resources:"
    for rule, values in chosen.items():
        seconds, memory, jobs = measurements[rule]
        yield f"  {rule}:  # measured: {jobs} job(s), at most {seconds:.0f} s, {memory:.0f} MB"
        for key, value in values.items():
            yield f"    {key}: {value}"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("folder", type=Path, help="results/benchmarks/rules of a full run")
    parser.add_argument("--runtime-factor", type=float, default=3.0)
    parser.add_argument("--memory-factor", type=float, default=2.0)
    parser.add_argument("--min-runtime", type=int, default=5, help="minutes")
    parser.add_argument("--min-memory", type=int, default=1000, help="MB")
    args = parser.parse_args(argv)
    if not args.folder.is_dir():
        print(f"profile_resources: {args.folder}: no such folder", file=sys.stderr)
        return 2
    try:
        found = measured(args.folder)
    except ValueError as exc:
        print(f"profile_resources: {exc}", file=sys.stderr)
        return 2
    if not found:
        print(f"profile_resources: {args.folder}: no benchmark files", file=sys.stderr)
        return 2
    chosen = resources(
        found,
        runtime_factor=args.runtime_factor,
        memory_factor=args.memory_factor,
        min_runtime=args.min_runtime,
        min_memory=args.min_memory,
    )
    print("\n".join(as_yaml(chosen, found)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
