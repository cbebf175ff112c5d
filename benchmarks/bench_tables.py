"""Start-up cost of the derived tables: the default case's model build with the tables on disk.

    python benchmarks/bench_tables.py [--repeat 3]

Each measurement is a fresh Python process (as `sealehl run` and its stationary child are)
that imports sealehl, loads the default case and builds the transient model and then the
stationary variant's model. Three table caches (``SEALEHL_TABLE_CACHE``, docs/performance.md
"Tables on disk"): cold (an empty folder), warm (the folder the cold process filled) and off
(""). The XLA compile cache is left as it is (warm after the first run). Prints the medians of
``--repeat`` rounds, and the time to build each table in memory against reading it from disk.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

CHILD = r"""
import json, time
t0 = time.perf_counter()
import sealehl
from sealehl.build import build_model
from sealehl.stationary import stationary_variant
case = sealehl.load_case(None, ["output.frames=0"])
t1 = time.perf_counter()
build_model(case)
t2 = time.perf_counter()
build_model(stationary_variant(case))
t3 = time.perf_counter()
print(json.dumps({"import": t1 - t0, "transient": t2 - t1, "stationary": t3 - t2}))
"""

TABLES = r"""
import json, time
import sealehl
from sealehl.build.contact import contact_table_for_case, sliding_contact_for_case
from sealehl.build.film import flow_factors_for_case
from sealehl.build.motion import motion_for_case
from sealehl.contact import persson, sliding, table_arrays
from sealehl.film import effective_medium
case = sealehl.load_case(None)
speed = motion_for_case(case.motion).max_speed
out = {}
for name, call, memos in (
        ("Persson table at rest", lambda: contact_table_for_case(case),
         (table_arrays._MEMO, persson._CACHE)),
        ("sliding-speed table", lambda: sliding_contact_for_case(case, speed), (sliding._CACHE,)),
        ("flow factors (persson)", lambda: flow_factors_for_case(case),
         (effective_medium._MODELS,))):
    call()  # imports, and the tables it stands on
    times = []
    for _ in range(5):
        for memo in memos:
            memo.clear()
        t0 = time.perf_counter()
        call()
        times.append(time.perf_counter() - t0)
    out[name] = sorted(times)[2]
print(json.dumps(out))
"""


def child(code: str, cache: str) -> dict:
    env = dict(os.environ, SEALEHL_TABLE_CACHE=cache)
    done = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                          text=True, check=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    runs: dict[str, list[dict]] = {"cold": [], "warm": [], "off": []}
    for _ in range(args.repeat):
        with tempfile.TemporaryDirectory() as folder:
            runs["cold"].append(child(CHILD, folder))
            runs["warm"].append(child(CHILD, folder))
        runs["off"].append(child(CHILD, ""))
    print(f"default case, fresh process each, medians of {args.repeat} [s]:")
    print(f"{'table cache':<12} {'import+case':>12} {'transient build':>16} "
          f"{'stationary build':>17}")
    for mode, rows in runs.items():
        med = {k: statistics.median(r[k] for r in rows) for k in rows[0]}
        print(f"{mode:<12} {med['import']:>12.2f} {med['transient']:>16.2f} "
              f"{med['stationary']:>17.2f}")
    with tempfile.TemporaryDirectory() as folder:
        off, on = child(TABLES, ""), None
        child(TABLES, folder)  # fills the folder
        on = child(TABLES, folder)
    print("one table (median of 5, in-memory caches cleared): built / read from disk [ms]")
    for name in off:
        print(f"  {name:<24} {off[name] * 1e3:8.1f} / {on[name] * 1e3:6.1f}")


if __name__ == "__main__":
    main()
