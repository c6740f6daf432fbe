#!/usr/bin/python3
"""The crossing sweep (issue 8, obstacles that move): b21r-sim in an empty
8 x 6 m room while a person-sized cylinder crosses the straight line from
the start (1, 3) to the goal (7, 3), at each speed, place, mode and moment
of setting off, from either side. Prints a table of goals and collisions
per group and writes every run's JSON line to --out.

Every run is a real `b21r-sim WORLD --known-start --method M` process; the
worlds are written to --out/worlds (format v1 with the `mover` item, README
"World files"). The groups are the README's sweep ("Obstacles that move,
measured"):
  x4-bounce       at x = 4, back and forth, 0.3 / 0.5 / 0.8 m/s, setting
                  off 0-5 s after the robot, from either side (36 runs)
  x4-bounce-fast  the same at 1.2 m/s, setting off 0-3 s after (8)
  x4.5-once       at x = 4.5, once, 0.3-0.6 m/s, on the line 3-6 s after
                  the start (16)
  x4.5-bounce     at x = 4.5, back and forth at 0.5 m/s (4)

Usage: tools/mover_sweep.py [--bin DIR] [--out DIR] [--methods best]
                            [--jobs N] [--max-time S] [--extra "FLAGS"]
"""
import argparse
import concurrent.futures
import json
import os
import subprocess
import sys

ROOM = "bounds 0 0 8 6\nstart 1.0 3.0 0\ngoal 7.0 3.0\n"
SOUTH_Y, NORTH_Y, LINE_Y = 1.0, 5.4, 3.0  # the mover's ends and the robot's line


def crossings():
    """(group, name, mover line) for every run of the sweep."""
    out = []
    for speed in (0.3, 0.5, 0.8):
        for delay in range(6):
            for side in ("south", "north"):
                out.append(("x4-bounce", f"x4-b-{speed}-{delay}-{side}", mover(4.0, side, speed, "bounce", delay)))
    for delay in range(4):
        for side in ("south", "north"):
            out.append(("x4-bounce-fast", f"x4-b-1.2-{delay}-{side}", mover(4.0, side, 1.2, "bounce", delay)))
    for speed in (0.3, 0.4, 0.5, 0.6):
        for on_line_s in (3, 4, 5, 6):
            # From the south, on the line at on_line_s: setting off at once
            # from nearer the line where it could not get there from the end.
            start_y = max(SOUTH_Y, LINE_Y - speed * on_line_s)
            delay = on_line_s - (LINE_Y - start_y) / speed
            out.append(("x4.5-once", f"x4.5-o-{speed}-{on_line_s}",
                        mover(4.5, "south", speed, "once", delay, start_y)))
    for delay in range(2):
        for side in ("south", "north"):
            out.append(("x4.5-bounce", f"x4.5-b-0.5-{delay}-{side}", mover(4.5, side, 0.5, "bounce", delay)))
    return out


def mover(x_m, side, speed_mps, mode, delay_s, start_y=None):
    y0, y1 = (SOUTH_Y, NORTH_Y) if side == "south" else (NORTH_Y, SOUTH_Y)
    if start_y is not None:
        y0 = start_y
    return (f"mover circle 0.25 path {x_m} {y0:g} {x_m} {y1} speed={speed_mps} mode={mode} "
            f"delay={delay_s:.3f} height=1.0 base=blue\n")


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--bin", default="build/bin", help="where b21r-sim is (default build/bin)")
    p.add_argument("--out", default="build/bench/movers", help="results directory (default build/bench/movers)")
    p.add_argument("--methods", default="best", help="comma-separated b21r-sim methods (default best)")
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="runs at a time (default: the cores)")
    p.add_argument("--max-time", type=float, default=60.0, help="virtual seconds per run (default 60)")
    p.add_argument("--extra", default="", help="more b21r-sim flags for every run, one string")
    args = p.parse_args()
    if args.jobs < 1:
        p.error("--jobs must be positive")
    if args.max_time <= 0:
        p.error("--max-time must be positive")
    sim = os.path.join(args.bin, "b21r-sim")
    if not os.access(sim, os.X_OK):
        p.error(f"--bin {args.bin}: no executable b21r-sim there (build it with make)")
    return args


def run_one(cmd):
    proc = subprocess.run(cmd, capture_output=True, text=True)
    for line in reversed(proc.stdout.splitlines()):
        if line.startswith("{"):
            return json.loads(line)
    raise RuntimeError(f"{' '.join(cmd)} exited {proc.returncode} without a JSON line: {proc.stderr.strip()[-300:]}")


def main():
    args = parse_args()
    worlds_dir = os.path.join(args.out, "worlds")
    os.makedirs(worlds_dir, exist_ok=True)
    # Runs side by side fill the cores already: the camera's second render
    # thread would only take a share of another run's.
    threads = ["--render-threads", "1"] if args.jobs > 1 else []
    runs = []
    for group, name, line in crossings():
        path = os.path.join(worlds_dir, name + ".world")
        with open(path, "w") as f:
            f.write("world v1\n# tools/mover_sweep.py: " + group + "\n" + ROOM + line)
        for method in args.methods.split(","):
            cmd = [os.path.join(args.bin, "b21r-sim"), path, "--known-start", "--method", method,
                   "--max-time", str(args.max_time)] + threads + args.extra.split()
            runs.append((group, name, method, cmd))
    results = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = {pool.submit(run_one, cmd): (group, name, method) for group, name, method, cmd in runs}
        for done, future in enumerate(concurrent.futures.as_completed(futures), 1):
            group, name, method = futures[future]
            r = future.result()
            r.update({"group": group, "run": name, "method": method})
            results.append(r)
            if done % 16 == 0 or done == len(runs):
                print(f"mover_sweep: {done}/{len(runs)} runs", file=sys.stderr)
    results.sort(key=lambda r: (r["method"], r["group"], r["run"]))
    with open(os.path.join(args.out, "runs.jsonl"), "w") as f:
        for r in results:
            f.write(json.dumps(r) + "\n")
    print(f"{'group/method':28} {'runs':>5} {'goal':>5} {'collide':>8} {'struck':>7} {'other':>6}")
    groups = []
    for r in results:
        key = (r["group"], r["method"])
        if key not in groups:
            groups.append(key)
    for group, method in groups:
        rs = [r for r in results if r["group"] == group and r["method"] == method]
        goal = sum(r["result"] == "goal" for r in rs)
        collide = sum(r["result"] == "collision" for r in rs)
        struck = sum(1 for r in rs if r.get("struck", 0) > 0)
        print(f"{group + '/' + method:28} {len(rs):5} {goal:5} {collide:8} {struck:7} {len(rs) - goal - collide:6}")


if __name__ == "__main__":
    main()
