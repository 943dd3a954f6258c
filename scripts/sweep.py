"""Run a list of crater parameter files, one run per core, and collect a table.

    scripts/sweep --out DIR [--jobs N] [--set "Sub/Entry=value"]... FILE.prm...

Each FILE.prm runs as `build/crater FILE.prm --output DIR/<stem> --set ...`
with OMP_NUM_THREADS = cores / jobs (default: one job per core), so a sweep
on 2 cores runs two impacts side by side. Resumable: a run whose
DIR/<stem>/summary.json exists and was made with the same file and --set
list is skipped, so an interrupted sweep picks up where it stopped. At the
end DIR/sweep.csv holds one row per run (the name, the file, the --set list
and every key of summary.json; unit in each key), sorted by name.
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run_one(prm, out, sets, threads, binary, name=None,
            say=lambda m: print(m, flush=True)):
    """Run prm into out/<name> (default: the file's stem) with the --set
    list sets; skipped if that folder holds a summary of the same command.
    say prints the run's progress lines (a caller with its own passes a
    function that drops them). Returns (name, command, wall time in s, or -1 if the run failed)."""
    stem = name or os.path.splitext(os.path.basename(prm))[0]
    target = os.path.join(out, stem)
    stamp = os.path.join(target, "sweep_command.json")
    command = {"file": os.path.relpath(os.path.abspath(prm), ROOT), "set": sets}
    if os.path.exists(os.path.join(target, "summary.json")) and \
            os.path.exists(stamp) and json.load(open(stamp)) == command:
        say(f"sweep: {stem}: done before, skipped")
        return stem, command, 0.0
    os.makedirs(target, exist_ok=True)
    args = [binary, prm, "--output", target, "--set", "Run/Output interval=0"]
    for s in sets:
        args += ["--set", s]
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    start = time.time()
    say(f"sweep: {stem}: running ({threads} thread(s))")
    with open(os.path.join(target, "log.txt"), "w") as log:
        rc = subprocess.call(args, stdout=log, stderr=subprocess.STDOUT, env=env)
    wall = time.time() - start
    if rc != 0:
        print(f"sweep: {stem}: FAILED (exit {rc}), see {target}/log.txt",
              flush=True)
        return stem, command, -1.0
    json.dump(command, open(stamp, "w"))
    say(f"sweep: {stem}: finished in {wall:.0f} s")
    return stem, command, wall


def study_options(parser, name, jobs=1):
    """The options every study shares (--jobs, default @p jobs, --set,
    --binary) after its own; parses them, checks the binary, makes --out,
    and returns (options, threads per run)."""
    parser.add_argument("--jobs", type=int, default=jobs,
                        help="runs side by side (each gets cores / jobs threads)")
    parser.add_argument("--set", action="append", default=[],
                        help='override for every run, "Sub/Entry=value"')
    parser.add_argument("--binary", default=os.path.join(ROOT, "build", "crater"))
    a = parser.parse_args()
    if not os.path.exists(a.binary):
        sys.exit(f"{name}: {a.binary} not found: build first (scripts/setup)")
    os.makedirs(a.out, exist_ok=True)
    return a, max(1, (os.cpu_count() or 1) // max(1, a.jobs))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("files", nargs="+", help="parameter files")
    parser.add_argument("--out", required=True, help="output directory")
    a, _ = study_options(parser, "sweep", jobs=os.cpu_count() or 1)
    for f in a.files:
        if not os.path.exists(f):
            sys.exit(f"sweep: parameter file {f} not found")
    jobs = max(1, min(a.jobs, len(a.files)))
    threads = max(1, (os.cpu_count() or 1) // jobs)
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        results = list(pool.map(
            lambda f: run_one(f, a.out, a.set, threads, a.binary), a.files))
    rows, keys = [], []
    for stem, command, wall in sorted(results):
        summary = os.path.join(a.out, stem, "summary.json")
        if wall < 0 or not os.path.exists(summary):
            continue
        row = {"name": stem, "file": command["file"], "set": "; ".join(command["set"])}
        row.update(json.load(open(summary)))
        rows.append(row)
        keys += [k for k in row if k not in keys]
    with open(os.path.join(a.out, "sweep.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    failed = sum(1 for r in results if r[2] < 0)
    print(f"sweep: {len(rows)} runs in {a.out}/sweep.csv"
          + (f", {failed} FAILED" if failed else ""))
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
