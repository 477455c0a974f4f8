#!/usr/bin/env python3
"""Baseline step rates of MuJoCo's walker2d (9 dof) and humanoid (23 dof) at a 1 ms step,
the references of issues 6 and 7. Run beside `cargo bench --bench humanoid` on the same
machine and compare rates measured in the same session.

    pip install mujoco gymnasium
    python3 scripts/bench_mujoco.py [--steps 20000]
"""
import argparse
import os
import time

import gymnasium
import mujoco


def rate(xml: str, steps: int, integrator: str | None = None) -> float:
    """Best-of-3 step rate at dt = 1 ms after 1 s of settling; `integrator` ("Euler",
    "RK4", "implicit", "implicitfast") overrides the file's."""
    model = mujoco.MjModel.from_xml_path(xml)
    model.opt.timestep = 0.001
    if integrator is not None:
        model.opt.integrator = getattr(mujoco.mjtIntegrator, f"mjINT_{integrator.upper()}")
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    for _ in range(1000):  # settle onto the floor, warm caches
        mujoco.mj_step(model, data)
    best = 0.0
    for _ in range(3):
        t = time.perf_counter()
        for _ in range(steps):
            mujoco.mj_step(model, data)
        best = max(best, steps / (time.perf_counter() - t))
    return best


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--steps", type=int, default=20000)
    a = p.parse_args()
    assets = os.path.join(os.path.dirname(gymnasium.__file__), "envs", "mujoco", "assets")
    for name in ["walker2d.xml", "humanoid.xml"]:
        r = rate(os.path.join(assets, name), a.steps)
        print(f"{name}: {r:,.0f} steps/s ({1e6 / r:.1f} µs/step) at dt = 1 ms, best of 3 x {a.steps}")


if __name__ == "__main__":
    main()
