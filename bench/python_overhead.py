#!/usr/bin/python3
"""What the Python route costs against the CLI and against C++: the same plans, their times.

Each route plans the chair (target one regrasp) and Stairs-9 (target zero) with the same seed in
a process of its own, one thread building the domains, and writes the plan file:
  cli     tenon plan ... --quiet --out FILE
  cpp     build/bench/bench_route: direct library calls (bench/bench_route.cpp)
  python  this script's `route` command: tenon.load_problem, build_domains, plan, write
The runs stop on their target, never on time, so each route must give the same plan; the script
fails when one differs. It prints, per instance and route, the median over the repeats of the
process's wall time and of the steps each route times itself.

Usage: /usr/bin/python3 bench/python_overhead.py [--build build] [--repeats 5] [--out FILE.json]
"""

import argparse
import json
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
INSTANCES = [("chair", "examples/chair.yaml", 1, 1), ("stairs-9", "examples/stairs-9.yaml", 1, 0)]
THREADS = 1
TIME_LIMIT = 600  # a net: the target stops every run


def route(problem_file, seed, target, out):
    """The Python route, timed step by step like bench_route."""
    start = time.perf_counter()
    import tenon  # counted: importing the module is part of the route
    problem = tenon.load_problem(problem_file)
    loaded = time.perf_counter()
    domains = problem.build_domains(threads=THREADS)
    built = time.perf_counter()
    plan = tenon.plan(problem, domains=domains, seed=seed, target_regrasps=target,
                      time_limit=TIME_LIMIT)
    planned = time.perf_counter()
    plan.write(out)
    written = time.perf_counter()
    print(json.dumps({"load": loaded - start, "domains": built - loaded, "plan": planned - built,
                      "write": written - planned}))


def command(name, build, problem_file, seed, target, out):
    if name == "cli":
        return [str(build / "tenon"), "plan", problem_file, "--seed", str(seed),
                "--target-regrasps", str(target), "--time-limit", str(TIME_LIMIT), "--threads",
                str(THREADS), "--quiet", "--out", out]
    if name == "cpp":
        return [str(build / "bench" / "bench_route"), problem_file, str(seed), str(target), str(THREADS), out]
    return [sys.executable, __file__, "route", problem_file, str(seed), str(target), out]


def comparable(path):
    """A plan file without its timings, which are not behaviour."""
    document = json.loads(pathlib.Path(path).read_text())
    del document["seconds"]
    document["trace"] = [{k: v for k, v in p.items() if k != "t"} for p in document["trace"]]
    return document


def run_once(name, build, instance, folder, repeat):
    label, problem_file, seed, target = instance
    out = str(folder / f"{label}-{name}-{repeat}.json")
    environment = dict(os.environ, PYTHONPATH=str(build / "python"))
    start = time.perf_counter()
    done = subprocess.run(command(name, build, problem_file, seed, target, out), cwd=ROOT,
                          env=environment, capture_output=True, text=True, check=True)
    wall = time.perf_counter() - start
    steps = json.loads(done.stdout) if name != "cli" else {}
    return dict(steps, wall=wall), comparable(out)


def measure(build, repeats, folder):
    rows = []
    for instance in INSTANCES:
        times = {name: [] for name in ("cli", "cpp", "python")}
        plans = {}
        for repeat in range(repeats):
            for name in times:  # interleaved, so that a busy moment hurts every route alike
                steps, plan = run_once(name, build, instance, folder, repeat)
                times[name].append(steps)
                plans.setdefault(name, plan)
                if plan != plans["cli"]:  # the CLI runs first
                    sys.exit(f"{instance[0]}: the {name} route's plan differs from the CLI's")
        for name, runs in times.items():
            row = {"instance": instance[0], "route": name,
                   "regrasps": plans[name]["regrasps"]}
            for key in runs[0]:
                row[key] = statistics.median(run[key] for run in runs)
            rows.append(row)
    return rows


def table(rows):
    lines = ["| instance | route | regrasps | wall (s) | load (s) | domains (s) | plan (s) | "
             "vs cli | vs cpp |", "|---|---|---|---|---|---|---|---|---|"]
    for row in rows:
        cli = next(r for r in rows if r["instance"] == row["instance"] and r["route"] == "cli")
        cpp = next(r for r in rows if r["instance"] == row["instance"] and r["route"] == "cpp")
        cells = [f"{row.get(key, float('nan')):.3f}" if key in row else "-"
                 for key in ("wall", "load", "domains", "plan")]
        lines.append(f"| {row['instance']} | {row['route']} | {row['regrasps']} | "
                     + " | ".join(cells)
                     + f" | {100 * (row['wall'] / cli['wall'] - 1):+.1f}% | "
                     + f"{100 * (row['wall'] / cpp['wall'] - 1):+.1f}% |")
    return "\n".join(lines)


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "route":
        route(sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), sys.argv[5])
        return
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default="build", help="the build folder")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--out", help="also write the rows as JSON here")
    arguments = parser.parse_args()
    build = (ROOT / arguments.build).resolve()
    with tempfile.TemporaryDirectory() as folder:
        rows = measure(build, arguments.repeats, pathlib.Path(folder))
    print("every route made the same plan on each instance")
    print(table(rows))
    if arguments.out:
        pathlib.Path(arguments.out).write_text(json.dumps(rows, indent=2) + "\n")


if __name__ == "__main__":
    main()
