#!/usr/bin/env python3
"""Issue 7 speed target, timed in one run on one machine: gaitlab's humanoid3d control step
(`cargo bench --bench stepping`: telemetry, controller, pads, Rapier) against MuJoCo's
gymnasium humanoid.xml (23 dof) at the same 1 ms step.

Order: build the bench (untimed), MuJoCo, the Rust benchmarks, MuJoCo again (so a change
of machine load between the two shows), then step rates and ratios.

    pip install mujoco gymnasium
    python3 scripts/bench_humanoid_vs_mujoco.py [--steps 20000] [--measurement-time 3]
        [--filter 'stepping/(stand|swing|crowd/)']

MuJoCo is timed with humanoid.xml as shipped (RK4, PGS, 50 iterations) with only the
timestep set to 1 ms, and once more with the Euler integrator (gaitlab's Rapier step is one
symplectic-Euler substep). The humanoid has no controller in MuJoCo: it falls in the 1 s of
settling and is timed lying on the floor.
"""
import argparse
import json
import os
import subprocess
import sys

import gymnasium

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_mujoco import rate  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TAG = "stepping-summary-json:"


def load() -> str:
    return " ".join(f"{x:.2f}" for x in os.getloadavg())


def mujoco_rates(xml: str, steps: int) -> dict:
    return {"as shipped (RK4)": rate(xml, steps), "Euler": rate(xml, steps, integrator="Euler")}


def gaitlab(args) -> dict:
    cmd = ["cargo", "bench", "--bench", "stepping", "--"]
    if args.filter:
        cmd.append(args.filter)
    cmd += ["--warm-up-time", str(args.warm_up_time), "--measurement-time", str(args.measurement_time)]
    print("$ " + " ".join(cmd), flush=True)
    p = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    summary = None
    for line in p.stdout:
        if line.startswith(TAG):
            summary = json.loads(line[len(TAG):])
        elif line.strip() and not line.startswith("Benchmarking "):
            print("  " + line.rstrip(), flush=True)
    if p.wait() != 0 or summary is None:
        sys.exit(f"cargo bench failed (exit {p.returncode}) or printed no summary")
    return summary


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--steps", type=int, default=20000, help="MuJoCo steps per timed repeat")
    p.add_argument("--filter", default="", help="criterion filter (regex) for the stepping bench")
    p.add_argument("--warm-up-time", type=float, default=1.0)
    p.add_argument("--measurement-time", type=float, default=3.0)
    a = p.parse_args()
    xml = os.path.join(os.path.dirname(gymnasium.__file__), "envs", "mujoco", "assets", "humanoid.xml")

    print(f"load average {load()}; building the bench (untimed)", flush=True)
    subprocess.run(["cargo", "bench", "--bench", "stepping", "--no-run"], cwd=ROOT, check=True)

    print(f"load average {load()}; MuJoCo humanoid.xml, dt = 1 ms, best of 3 x {a.steps}", flush=True)
    before = mujoco_rates(xml, a.steps)
    print(f"load average {load()}; gaitlab", flush=True)
    g = gaitlab(a)
    print(f"load average {load()}; MuJoCo again", flush=True)
    after = mujoco_rates(xml, a.steps)
    print(f"load average {load()}\n")

    print("MuJoCo humanoid.xml (23 dof), steps/s: before / after the Rust run")
    for k in before:
        print(f"  {k:<17} {before[k]:>9,.0f} / {after[k]:>9,.0f}  ({1e6 / before[k]:.1f} / {1e6 / after[k]:.1f} µs)")
    ref = {k: (before[k] + after[k]) / 2 for k in before}
    rows = [("stand", "standing", 1), ("swing", "during a swing", 1)]
    rows += [(f"crowd_{n}", f"{n} in one world, per humanoid", n) for n in (1, 4, 16)]
    print("\ngaitlab humanoid3d (23 dof), steps/s per humanoid; ratio to MuJoCo (mean of before and after), > 1 is faster")
    print(f"  {'':<34} {'steps/s':>9}  " + "  ".join(f"{k:>17}" for k in ref))
    for key, what, n in rows:
        t = g.get(f"{key}_s")
        if t is None:
            continue
        r = n / t
        print(f"  {what:<34} {r:>9,.0f}  " + "  ".join(f"{r / v:>17.3f}" for v in ref.values()))
    if "crowd_1_s" in g:
        for n in (4, 16):
            if f"crowd_{n}_s" in g:
                print(f"  crowd time per humanoid, N={n} / N=1: {g[f'crowd_{n}_s'] / (n * g['crowd_1_s']):.3f}")


if __name__ == "__main__":
    main()
