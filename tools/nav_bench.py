#!/usr/bin/python3
"""The navigation benchmark (issues 6 and 8): b21r-sim over the scenario suite,
seeded cluttered rooms and cellular-automaton fields, with each method, side
by side.

Every run is a real `b21r-sim WORLD --known-start --method M` process (two at a
time by default: the machine's cores); worlds come from `b21r-worldgen set`,
the shortest collision-free path from `b21r-worldgen shortest`. Prints one
table and writes every run's JSON line and the table to --out.

Usage: tools/nav_bench.py [--bin DIR] [--out DIR] [--rooms N] [--caves N]
                          [--methods seed,best] [--jobs N] [--max-time S]
                          [--no-suite] [--first-seed S] [--options a,b,...]

--options runs the seed method once more per option, with that option alone
on (the configuration's nav.opt.NAME = true, README "Navigation"), so each
is measured against the thesis' method side by side.
"""
import argparse
import concurrent.futures
import glob
import json
import os
import statistics
import subprocess
import sys
import time

SUITE_GLOB = "tools/worlds/scenarios/*.world"


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--bin", default="build/bin", help="where b21r-sim and b21r-worldgen are (default build/bin)")
    p.add_argument("--out", default="build/bench/nav", help="results directory (default build/bench/nav)")
    p.add_argument("--rooms", type=int, default=200, help="seeded cluttered rooms (default 200)")
    p.add_argument("--caves", type=int, default=100, help="seeded cellular-automaton fields (default 100)")
    p.add_argument("--first-seed", type=int, default=1, help="seed of the first room and field (default 1)")
    p.add_argument("--methods", default="seed,best", help="comma-separated b21r-sim methods (default seed,best)")
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="runs at a time (default: the cores)")
    p.add_argument("--max-time", type=float, default=None,
                   help="virtual seconds per run (default 200 in the suite and rooms, 100 in the fields)")
    p.add_argument("--no-suite", action="store_true", help="skip the scenario suite")
    p.add_argument("--extra", default="", help="more b21r-sim flags for every run, one string")
    p.add_argument("--options", default="", help="comma-separated nav.opt names: seed plus each alone")
    args = p.parse_args()
    for name in ("rooms", "caves", "jobs"):
        if getattr(args, name) < (1 if name == "jobs" else 0):
            p.error(f"--{name} must be {'positive' if name == 'jobs' else 'non-negative'}")
    return args


def run(cmd):
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} exited {proc.returncode}: {proc.stderr.strip()[-300:]}")
    return proc.stdout


def last_json(text):
    lines = [line for line in text.strip().splitlines() if line.startswith("{")]
    return json.loads(lines[-1])


def summarize(rows):
    n = len(rows)
    goals = [r for r in rows if r["result"] == "goal"]
    out = {
        "runs": n,
        "success_pct": 100.0 * len(goals) / n if n else 0.0,
        "collisions": sum(1 for r in rows if r["collisions"] > 0),
        # Runs in which a mover ran into the robot standing still (b21r-sim's
        # "struck": not the robot's collision, but not a clean run either).
        "struck": sum(1 for r in rows if r.get("struck", 0) > 0),
        "timeouts": sum(1 for r in rows if r["result"] == "timeout"),
        "stuck": sum(1 for r in rows if r["result"] == "stuck"),
        "min_clearance_m": min((r["min_clearance_m"] for r in rows), default=0.0),
    }
    if goals:
        out["mean_speed_mps"] = statistics.mean(r["path_m"] / r["time_s"] for r in goals if r["time_s"] > 0)
        ratios = [r["time_s"] / r["shortest_m"] for r in goals if r.get("shortest_m")]
        out["time_vs_shortest_at_1mps"] = statistics.median(ratios) if ratios else None
        paths = [r["path_m"] / r["shortest_m"] for r in goals if r.get("shortest_m")]
        out["path_vs_shortest"] = statistics.median(paths) if paths else None
        out["median_min_clearance_m"] = statistics.median(r["min_clearance_m"] for r in goals)
    return out


def main():
    args = parse_args()
    sim = os.path.join(args.bin, "b21r-sim")
    gen = os.path.join(args.bin, "b21r-worldgen")
    for tool in (sim, gen):
        if not os.access(tool, os.X_OK):
            sys.exit(f"nav_bench: {tool}: not built (run make first, or pass --bin)")
    os.makedirs(args.out, exist_ok=True)
    worlds_dir = os.path.join(args.out, "worlds")
    run([gen, "set", worlds_dir, "--rooms", str(args.rooms), "--caves", str(args.caves),
         "--first-seed", str(args.first_seed)])
    worlds = []
    if not args.no_suite:
        worlds += [("suite", w) for w in sorted(glob.glob(SUITE_GLOB))]
    worlds += [("rooms", w) for w in sorted(glob.glob(os.path.join(worlds_dir, "room-*.world")))]
    worlds += [("caves", w) for w in sorted(glob.glob(os.path.join(worlds_dir, "cave-*.world")))]
    shortest = {}
    for _, w in worlds:
        s = last_json(run([gen, "shortest", w]))
        shortest[w] = s["length_m"] if s["found"] else None

    # A variant is a label, the b21r-sim method and extra flags.
    variants = [(m, m, []) for m in args.methods.split(",") if m]
    for option in [o for o in args.options.split(",") if o]:
        conf = os.path.join(args.out, f"opt-{option}.conf")
        with open(conf, "w") as f:
            f.write(f"nav.opt.{option} = true\n")
        variants.append((f"seed+{option}", "seed", ["--config", conf]))
    methods = [label for label, _, _ in variants]
    # Runs side by side fill the cores already: the camera's second render
    # thread would only take a share of another run's.
    threads = ["--render-threads", "1"] if args.jobs > 1 else []
    jobs = []
    for label, method, flags in variants:
        for family, w in worlds:
            max_time = args.max_time if args.max_time is not None else (100.0 if family == "caves" else 200.0)
            cmd = ([sim, w, "--known-start", "--method", method, "--max-time", str(max_time)] + threads + flags +
                   args.extra.split())
            jobs.append((label, family, w, cmd))

    rows = []
    started = time.monotonic()
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = {pool.submit(run, cmd): (method, family, w) for method, family, w, cmd in jobs}
        for k, future in enumerate(concurrent.futures.as_completed(futures), 1):
            method, family, w = futures[future]
            row = last_json(future.result())
            row.update(method=method, family=family, path=w, shortest_m=shortest[w])
            rows.append(row)
            if k % 20 == 0 or k == len(jobs):
                print(f"nav_bench: {k}/{len(jobs)} runs, {time.monotonic() - started:.0f} s", file=sys.stderr)

    with open(os.path.join(args.out, "runs.jsonl"), "w") as f:
        for row in sorted(rows, key=lambda r: (r["method"], r["family"], r["path"])):
            f.write(json.dumps(row) + "\n")
    table = {}
    for method in methods:
        for family in ("suite", "rooms", "caves"):
            subset = [r for r in rows if r["method"] == method and r["family"] == family]
            if subset:
                table[f"{family}/{method}"] = summarize(subset)
    with open(os.path.join(args.out, "summary.json"), "w") as f:
        json.dump(table, f, indent=1)

    def fmt(v, spec):
        return format(v, spec) if isinstance(v, (int, float)) else "-"

    print(f"{'set/method':<24} {'runs':>5} {'success':>8} {'collide':>8} {'struck':>7} {'timeout':>8} {'stuck':>6} "
          f"{'speed':>6} {'t/t*@1':>7} {'path/L*':>8} {'min clr':>8}")
    for key, s in table.items():
        print(f"{key:<24} {s['runs']:>5} {s['success_pct']:>7.1f}% {s['collisions']:>8} {s['struck']:>7} {s['timeouts']:>8} "
              f"{s['stuck']:>6} {fmt(s.get('mean_speed_mps'), '6.2f')} {fmt(s.get('time_vs_shortest_at_1mps'), '7.1f')} "
              f"{fmt(s.get('path_vs_shortest'), '8.2f')} {s['min_clearance_m']:>8.3f}")
    failures = [r for r in rows if r["result"] != "goal" and r["family"] == "suite"]
    for r in sorted(failures, key=lambda r: (r["method"], r["path"])):
        print(f"  suite {r['method']}: {os.path.basename(r['path'])}: {r['result']}")


if __name__ == "__main__":
    main()
