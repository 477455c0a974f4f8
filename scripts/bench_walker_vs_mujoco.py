#!/usr/bin/env python3
"""Issue 6 speed target, timed in one run on one machine: gaitlab's planar walker
(sagittal11 with the torso-tracking controller and four volumetric pads, `gaitlab walk
--steps N`, walking on the SLIP) against MuJoCo's gymnasium walker2d.xml (9 dof) at the
same 1 ms step. The target is twice walker2d's step rate.

Interleaved rounds: a MuJoCo chunk, then one `gaitlab walk --json` run, whose
`realtime_factor` (simulated over wall time of the stepping loop, model load excluded)
times 1000 is its step rate; the ratio is taken per round and the median reported, so a
change of machine load hits both alike. The same runs' `engine_realtime_factor` (Rapier's
steps alone, without even the pads' force passes) bounds the rate any controller can
reach: the ceiling this engine sets on the ratio.

    pip install mujoco gymnasium
    python3 scripts/bench_walker_vs_mujoco.py [--rounds 8] [--steps 6]

MuJoCo is timed with walker2d.xml as shipped (its integrator) with only the timestep set
to 1 ms. walker2d has no controller; it falls during the 1 s of settling and is timed
lying on the floor.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys

import gymnasium

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_mujoco import rate  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--rounds", type=int, default=8)
    p.add_argument("--steps", type=int, default=6, help="walking steps per gaitlab run")
    p.add_argument("--mujoco-steps", type=int, default=20000)
    a = p.parse_args()
    print(f"load average {' '.join(f'{x:.2f}' for x in os.getloadavg())}; building gaitlab (untimed)", flush=True)
    subprocess.run(["cargo", "build", "--release", "--bin", "gaitlab"], cwd=ROOT, check=True)
    exe = os.path.join(ROOT, "target", "release", "gaitlab")
    xml = os.path.join(os.path.dirname(gymnasium.__file__), "envs", "mujoco", "assets", "walker2d.xml")
    mj, gl, ratios, engine, engine_ratios = [], [], [], [], []
    for _ in range(a.rounds):
        m = rate(xml, a.mujoco_steps)
        out = subprocess.run([exe, "walk", "--json", "--steps", str(a.steps)], capture_output=True, text=True, check=True)
        s = json.loads(out.stdout)
        if s["fell"] or s["stop_reason"] is not None:
            sys.exit(f"the gaitlab run failed: {s['stop_reason']}")
        g = 1000.0 * s["realtime_factor"]
        e = 1000.0 * s["engine_realtime_factor"]
        mj.append(m)
        gl.append(g)
        ratios.append(g / m)
        engine.append(e)
        engine_ratios.append(e / m)
    q = lambda xs: f"{statistics.median(xs):,.0f} ({min(xs):,.0f}-{max(xs):,.0f})"
    print(f"\n{a.rounds} interleaved rounds (load average now {' '.join(f'{x:.2f}' for x in os.getloadavg())}); steps/s, median (range)")
    print(f"  MuJoCo walker2d.xml, 1 ms          {q(mj)}")
    print(f"  gaitlab sagittal11 + controller    {q(gl)}")
    print(f"  ratio gaitlab / MuJoCo             {statistics.median(ratios):.3f} ({min(ratios):.3f}-{max(ratios):.3f}); target 2")
    # The same runs' Rapier steps alone: no controller takes the walk past this rate.
    print(f"  gaitlab's Rapier steps alone       {q(engine)}")
    print(f"  ratio Rapier alone / MuJoCo        {statistics.median(engine_ratios):.3f} ({min(engine_ratios):.3f}-{max(engine_ratios):.3f})")


if __name__ == "__main__":
    main()
