#!/usr/bin/env python3
"""Run a gaitlab sweep on a Ray cluster: one Ray task per point, each running the gaitlab
binary on the point's scenario, the results collected into the same files a local
`gaitlab sweep` writes (DIR/points.jsonl, then DIR/results.csv).

    python3 scripts/ray_sweep.py scenarios/sweep-walk-speeds.toml --out runs/speeds
    python3 scripts/ray_sweep.py SPEC.toml --out DIR --address ray://head-node:10001

Without --address a local Ray instance is started on this machine's cores. On a
multi-node cluster every node needs the gaitlab binary at --gaitlab (the default is this
checkout's target/release/gaitlab) and the files the scenario names (a URDF, a .sto),
at the same paths: a shared file system, or the same checkout on every node. Points
already in DIR/points.jsonl are not run again, as with the local sweep.
"""

import argparse
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_BINARY = os.path.join(os.path.dirname(HERE), "target", "release", "gaitlab")


def run_point(binary, base, cwd, point):
    """One point: `gaitlab run base --set k=v ... --json` -> its points.jsonl line."""
    cmd = [binary, "run", base, "--json"]
    for s in point["set"]:
        cmd += ["--set", s]
    out = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    line = {"index": point["index"], "point": point["point"]}
    if out.returncode == 0:
        report = json.loads(out.stdout)
        line["scenario"] = report.pop("scenario")
        line["summary"] = report
    else:
        err = out.stderr.strip().splitlines()
        line["error"] = (err[-1] if err else f"exit {out.returncode}").removeprefix("gaitlab: error: ")
    return line


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("spec")
    p.add_argument("--out", required=True)
    p.add_argument("--address", help="a Ray cluster's address (default: start one here)")
    p.add_argument("--gaitlab", default=DEFAULT_BINARY, help="the gaitlab binary on every node")
    p.add_argument("--num-cpus", type=int, default=None, help="cores of the local instance (default: all)")
    a = p.parse_args()

    import ray

    binary = os.path.abspath(a.gaitlab)
    cwd = os.getcwd()
    listed = subprocess.run([binary, "sweep", a.spec, "--out", a.out, "--list"], capture_output=True, text=True)
    if listed.returncode != 0:
        sys.exit(listed.stderr.strip())
    points = [json.loads(l) for l in listed.stdout.splitlines() if l.strip()]
    base = os.path.abspath(os.path.join(a.out, "base.toml"))

    started = time.time()
    if a.address:
        ray.init(address=a.address)
    else:
        ray.init(num_cpus=a.num_cpus, include_dashboard=False)
    ready = time.time()
    task = ray.remote(num_cpus=1)(run_point)
    pending = [task.remote(binary, base, cwd, pt) for pt in points]
    done = 0
    with open(os.path.join(a.out, "points.jsonl"), "a") as f:
        while pending:
            finished, pending = ray.wait(pending, num_returns=1)
            for line in ray.get(finished):
                f.write(json.dumps(line) + "\n")
                f.flush()
                done += 1
                print(f"\r{done}/{len(points)} points", end="", file=sys.stderr)
    print(file=sys.stderr)
    ended = time.time()
    ray.shutdown()

    # The local sweep finds every point done and writes results.csv from the lines.
    table = subprocess.run([binary, "sweep", a.spec, "--out", a.out, "--json"], capture_output=True, text=True)
    if table.returncode != 0:
        sys.exit(table.stderr.strip())
    summary = json.loads(table.stdout)
    summary.update({
        "ran": len(points),
        # The local sweep saw every point done; those done before this run were resumed.
        "resumed": summary["points"] - len(points),
        "ray_start_s": ready - started,
        "wall_s": ended - ready,
        "points_per_second": len(points) / max(ended - ready, 1e-9),
    })
    print(json.dumps(summary, indent=2))


if __name__ == "__main__":
    main()
