"""Run every benchmark module and print one table: ``python -m tests.benchmarks``."""

import importlib
import pkgutil
import sys
import time

import tests.benchmarks as pkg


def main(names=None):
    modules = sorted(m.name for m in pkgutil.iter_modules(pkg.__path__) if m.name.startswith("bench_"))
    if names:
        modules = [m for m in modules if any(n in m for n in names)]
    print(f"{'benchmark':48s} {'figure':>18s}  {'ratio / detail':28s} target")
    print("-" * 110)
    for name in modules:
        start = time.perf_counter()
        rows = importlib.import_module(f"tests.benchmarks.{name}").run()
        for label, figure, detail, target in rows:
            print(f"{label:48s} {figure:>18s}  {detail:28s} {target}")
        print(f"{'':48s} ({name}: {time.perf_counter() - start:.1f} s)")


if __name__ == "__main__":
    main(sys.argv[1:])
