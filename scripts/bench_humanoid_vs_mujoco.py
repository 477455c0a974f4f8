#!/usr/bin/env python3
"""Issue 7 speed target, timed in one run on one machine: gaitlab's humanoid3d control step
(benches/stepping.rs: telemetry, controller, pads, Rapier) against MuJoCo's gymnasium
humanoid.xml (23 dof) at the same 1 ms step.

1. Build the bench (untimed).
2. Interleaved rounds: MuJoCo and gaitlab chunks of about 0.2 s alternate (the bench binary
   in its serve mode, `GAITLAB_STEPPING_SERVE=1`, kept running), and the ratio of step rates
   is taken per round; the median over rounds is reported. A change of machine load then hits
   both engines alike.
3. Unless `--no-criterion`: MuJoCo, `cargo bench --bench stepping` (criterion, all stepping
   benchmarks), MuJoCo again, and the criterion figures against the mean of the two.

    pip install mujoco gymnasium
    python3 scripts/bench_humanoid_vs_mujoco.py [--rounds 8] [--no-criterion] [--walk]
        [--steps 10000] [--filter REGEX] [--warm-up-time 1] [--measurement-time 3]

`--walk` adds humanoid3d walking at 1.0 m/s (benches/walk3d.rs in its serve mode,
`GAITLAB_WALK3D_SERVE=1`: capture-point placement, stance and swing control, pads, Rapier),
one walker and 16 in one world, to the interleaved rounds.

MuJoCo is timed with humanoid.xml as shipped (RK4, PGS, 50 iterations) with only the
timestep set to 1 ms, and also with the Euler integrator (gaitlab's Rapier step is one
symplectic-Euler substep). MuJoCo's humanoid has no controller: it falls during the 1 s of
settling and is timed lying on the floor.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import gymnasium
import mujoco

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_mujoco import rate  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TAG = "stepping-summary-json:"
INTEGRATORS = {"as shipped (RK4)": None, "Euler": "Euler"}


def load() -> str:
    return " ".join(f"{x:.2f}" for x in os.getloadavg())


def build(bench: str = "stepping") -> str:
    """Builds a bench with cargo (bench profile = release) and returns its executable."""
    cmd = ["cargo", "bench", "--bench", bench, "--no-run", "--message-format=json-render-diagnostics"]
    out = subprocess.run(cmd, cwd=ROOT, check=True, stdout=subprocess.PIPE, text=True).stdout
    for line in out.splitlines():
        msg = json.loads(line)
        if msg.get("reason") == "compiler-artifact" and msg["target"]["name"] == bench and msg.get("executable"):
            return msg["executable"]
    sys.exit(f"cargo built no '{bench}' bench executable")


class MuJoCo:
    """humanoid.xml at dt = 1 ms after 1 s of settling, stepped in timed chunks."""

    def __init__(self, xml: str, integrator):
        self.model = mujoco.MjModel.from_xml_path(xml)
        self.model.opt.timestep = 0.001
        if integrator is not None:
            self.model.opt.integrator = getattr(mujoco.mjtIntegrator, f"mjINT_{integrator.upper()}")
        self.data = mujoco.MjData(self.model)
        mujoco.mj_forward(self.model, self.data)
        self.chunk(1000)

    def chunk(self, steps: int) -> float:
        m, d = self.model, self.data
        t = time.perf_counter()
        for _ in range(steps):
            mujoco.mj_step(m, d)
        return time.perf_counter() - t


class Gaitlab:
    """The bench binary in serve mode."""

    def __init__(self, exe: str, serve: str = "GAITLAB_STEPPING_SERVE"):
        env = dict(os.environ, **{serve: "1"})
        self.log = tempfile.TemporaryFile(mode="w+")
        self.p = subprocess.Popen([exe], cwd=ROOT, env=env, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=self.log, text=True)

    def chunk(self, what: str, steps: int) -> float:
        self.p.stdin.write(f"{what} {steps}\n")
        self.p.stdin.flush()
        line = self.p.stdout.readline().strip()
        if not line or line.startswith("error"):
            self.log.seek(0)
            sys.exit(f"gaitlab serve: {line or 'no answer'}\n{self.log.read()[-2000:]}")
        return float(line)

    def close(self):
        self.p.stdin.close()
        self.p.wait()


def interleaved(exe: str, xml: str, rounds: int, walk_exe=None) -> None:
    # (name, humanoids per step, steps per chunk): chunks of roughly 0.2 s.
    ours = [("crowd1", "standing", 1, 600), ("swing", "during a swing", 1, 600), ("crowd16", "16 in one world", 16, 40)]
    theirs = {name: (MuJoCo(xml, integ), steps) for (name, integ), steps in zip(INTEGRATORS.items(), (1000, 3000))}
    g = Gaitlab(exe)
    walk = Gaitlab(walk_exe, "GAITLAB_WALK3D_SERVE") if walk_exe else None
    if walk:
        ours += [("walk1", "walking at 1.0 m/s", 1, 1500), ("walk16", "16 walking in one world", 16, 100)]
    server = {o[0]: (walk if o[0].startswith("walk") else g) for o in ours}
    for what, _, _, _ in ours:  # set up (settle, first push, 3 s of walking) untimed
        server[what].chunk(what, 1)
    rates = {k: [] for k in list(theirs) + [o[0] for o in ours]}
    for r in range(rounds):
        jobs = [("mj", k) for k in theirs] + [("gl", o) for o in ours]
        jobs = jobs[r % len(jobs):] + jobs[: r % len(jobs)]  # rotate the order each round
        for kind, job in jobs:
            if kind == "mj":
                sim, steps = theirs[job]
                rates[job].append(steps / sim.chunk(steps))
            else:
                what, _, n, steps = job
                rates[what].append(n * steps / server[what].chunk(what, steps))
    g.close()
    if walk:
        walk.close()
    med = statistics.median
    print(f"\ninterleaved, {rounds} rounds (load average now {load()}); steps/s per humanoid, median over rounds")
    for k in theirs:
        print(f"  MuJoCo humanoid.xml, {k:<22} {med(rates[k]):>9,.0f}  ({1e6 / med(rates[k]):.1f} µs)")
    print(f"  {'gaitlab humanoid3d':<42} {'steps/s':>9}  " + "  ".join(f"{'/ MuJoCo ' + k:>26}" for k in theirs))
    for what, label, _, _ in ours:
        cells = []
        for k in theirs:
            ratios = [a / b for a, b in zip(rates[what], rates[k])]
            cells.append(f"{med(ratios):>12.3f} ({min(ratios):.3f}-{max(ratios):.3f})")
        print(f"  {label:<42} {med(rates[what]):>9,.0f}  " + "  ".join(f"{c:>26}" for c in cells))


def criterion_run(a, xml: str) -> None:
    print(f"\nload average {load()}; MuJoCo, best of 3 x {a.steps}", flush=True)
    before = {k: rate(xml, a.steps, integrator=v) for k, v in INTEGRATORS.items()}
    cmd = ["cargo", "bench", "--bench", "stepping", "--"]
    if a.filter:
        cmd.append(a.filter)
    cmd += ["--warm-up-time", str(a.warm_up_time), "--measurement-time", str(a.measurement_time)]
    print(f"load average {load()}; $ {' '.join(cmd)}", flush=True)
    p = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    g = None
    for line in p.stdout:
        if line.startswith(TAG):
            g = json.loads(line[len(TAG):])
        elif line.strip() and not line.startswith("Benchmarking "):
            print("  " + line.rstrip(), flush=True)
    if p.wait() != 0 or g is None:
        sys.exit(f"cargo bench failed (exit {p.returncode}) or printed no summary")
    print(f"load average {load()}; MuJoCo again", flush=True)
    after = {k: rate(xml, a.steps, integrator=v) for k, v in INTEGRATORS.items()}
    print(f"load average {load()}\n\nMuJoCo humanoid.xml (23 dof), steps/s before / after the criterion run")
    for k in before:
        print(f"  {k:<17} {before[k]:>9,.0f} / {after[k]:>9,.0f}  ({1e6 / before[k]:.1f} / {1e6 / after[k]:.1f} µs)")
    ref = {k: (before[k] + after[k]) / 2 for k in before}
    rows = [("stand", "standing", 1), ("swing", "during a swing", 1)]
    rows += [(f"crowd_{n}", f"{n} in one world, per humanoid", n) for n in (1, 4, 16)]
    print("criterion: gaitlab humanoid3d steps/s per humanoid; / MuJoCo (mean of before and after)")
    print(f"  {'':<34} {'steps/s':>9}  " + "  ".join(f"{k:>17}" for k in ref))
    for key, what, n in rows:
        t = g.get(f"{key}_s")
        if t is not None:
            print(f"  {what:<34} {n / t:>9,.0f}  " + "  ".join(f"{n / t / v:>17.3f}" for v in ref.values()))


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--rounds", type=int, default=8, help="interleaved rounds")
    p.add_argument("--no-criterion", action="store_true", help="skip the criterion run")
    p.add_argument("--walk", action="store_true", help="add humanoid3d walking (benches/walk3d.rs) to the interleaved rounds")
    p.add_argument("--steps", type=int, default=10000, help="MuJoCo steps per timed repeat around the criterion run")
    p.add_argument("--filter", default="", help="criterion filter (regex) for the stepping bench")
    p.add_argument("--warm-up-time", type=float, default=1.0)
    p.add_argument("--measurement-time", type=float, default=3.0)
    a = p.parse_args()
    xml = os.path.join(os.path.dirname(gymnasium.__file__), "envs", "mujoco", "assets", "humanoid.xml")
    print(f"load average {load()}; building the bench (untimed)", flush=True)
    exe = build()
    walk_exe = build("walk3d") if a.walk else None
    interleaved(exe, xml, a.rounds, walk_exe)
    if not a.no_criterion:
        criterion_run(a, xml)


if __name__ == "__main__":
    main()
