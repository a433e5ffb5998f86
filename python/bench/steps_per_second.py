"""Environment steps per second: nfnav's NavEnv, its VectorNavEnv (64 environments) and IR-SIM's
environment on the same world, in the same run (a benchmark, not a test).

The world: a 10 m x 10 m walled room with 30 cylinders (radius 0.2 m) at seeded places, the robot
at one corner and the target at the other; in IR-SIM the same room, cylinders and a differential
robot of the same radius with a 9-beam lidar over the sonar ring's 160 degrees and 2.55 m range.
Every step is a 0.1 s period under random commands (wheel speeds within +-0.15 m/s; IR-SIM's
(v, omega) equivalents); an episode that ends is reset, and the resets count in the time.

    pip install ./python ir-sim
    python python/bench/steps_per_second.py [--steps 20000] [--envs 64]

Prints one line per environment and the ratios; `--json FILE` writes them too.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import tempfile
import time
from pathlib import Path

# numpy's OpenBLAS threads wait spinning after a call and take cycles from the vector
# environment's rayon threads; nothing here needs BLAS.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

import nfnav  # noqa: E402

ROOM = 10.0
RADIUS = 0.2
START, GOAL = (1.0, 1.0), (9.0, 9.0)


def cylinders(n: int, seed: int = 0) -> list[tuple[float, float]]:
    rng = np.random.default_rng(seed)
    out: list[tuple[float, float]] = []
    while len(out) < n:
        x, y = rng.uniform(0.8, ROOM - 0.8, 2)
        if min(np.hypot(x - px, y - py) for px, py in (START, GOAL)) < 1.0:
            continue
        if any(np.hypot(x - ox, y - oy) < 3 * RADIUS for ox, oy in out):
            continue
        out.append((float(x), float(y)))
    return out


def nfnav_world(obstacles, path: Path) -> Path:
    circles = ",\n        ".join(f"Circle(center: ({x:.4f}, {y:.4f}), radius: {RADIUS})" for x, y in obstacles)
    path.write_text(
        f"""World(
    name: "bench_room",
    robot: (position: {START}, heading_deg: 45.0),
    target: Fixed({GOAL}),
    obstacles: [
        Polyline(points: [(0.0, 0.0), ({ROOM}, 0.0), ({ROOM}, {ROOM}), (0.0, {ROOM}), (0.0, 0.0)], thickness: 0.1),
        {circles},
    ],
    time_limit: 100000.0,
)
"""
    )
    return path


def irsim_world(obstacles, path: Path) -> Path:
    states = ", ".join(f"[{x:.4f}, {y:.4f}, 0]" for x, y in obstacles)
    path.write_text(
        f"""world:
  height: {ROOM}
  width: {ROOM}
  step_time: 0.1
  sample_time: 0.1
  offset: [0, 0]
  collision_mode: 'stop'
  control_mode: 'auto'

robot:
  - kinematics: {{name: 'diff'}}
    shape: {{name: 'circle', radius: 0.125}}
    state: [{START[0]}, {START[1]}, 0.785]
    goal: [{GOAL[0]}, {GOAL[1]}, 0]
    vel_min: [-0.15, -1.67]
    vel_max: [0.15, 1.67]
    sensors:
      - type: 'lidar2d'
        range_min: 0.04
        range_max: 2.55
        angle_range: 2.7925
        number: 9

obstacle:
  - number: {len(obstacles)}
    distribution: {{name: 'manual'}}
    shape:
      - {{name: 'circle', radius: {RADIUS}}}
    state: [{states}]
  - shape: {{name: 'linestring', vertices: [[0, 0], [{ROOM}, 0], [{ROOM}, {ROOM}], [0, {ROOM}], [0, 0]]}}
    state: [0, 0, 0]
    unobstructed: False
"""
    )
    return path


def bench_single(world: Path, steps: int) -> dict:
    env = nfnav.NavEnv(world=world, action="wheel_speeds")
    actions = np.random.default_rng(1).uniform(-0.15, 0.15, (steps, 2))
    env.reset(seed=0)
    resets = 0
    start, cpu = time.perf_counter(), time.process_time()
    for a in actions:
        _, _, terminated, truncated, _ = env.step(a)
        if terminated or truncated:
            env.reset()
            resets += 1
    return result(steps, start, cpu, resets)


def result(steps: int, start: float, cpu: float, resets: int) -> dict:
    """Steps per second of wall-clock time, and per second of this process's CPU time (all its
    threads): the second says what the first would be on idle cores."""
    elapsed, cpu = time.perf_counter() - start, time.process_time() - cpu
    return {"steps": steps, "seconds": elapsed, "cpu_seconds": cpu, "steps_per_s": steps / elapsed,
            "steps_per_cpu_s": steps / cpu, "resets": resets}


def bench_vector(world: Path, steps: int, n: int) -> dict:
    venv = nfnav.VectorNavEnv(n, world=world, action="wheel_speeds")
    calls = max(1, steps // n)
    actions = np.random.default_rng(2).uniform(-0.15, 0.15, (calls, n, 2))
    venv.reset(seed=0)
    start, cpu = time.perf_counter(), time.process_time()
    ends = 0
    for a in actions:
        _, _, terminated, truncated, _ = venv.step(a)
        ends += int(terminated.sum() + truncated.sum())
    return {**result(calls * n, start, cpu, ends), "envs": n}


def bench_irsim(world: Path, steps: int) -> dict | None:
    try:
        import irsim
    except ImportError:
        return None
    env = irsim.make(str(world), display=False, log_level="ERROR")
    rng = np.random.default_rng(3)
    # The same random wheel speeds as (v, omega) of the 0.18 m wheel base.
    wheels = rng.uniform(-0.15, 0.15, (steps, 2))
    v = (wheels[:, 0] + wheels[:, 1]) / 2
    w = (wheels[:, 1] - wheels[:, 0]) / 0.18
    resets = 0
    start, cpu = time.perf_counter(), time.process_time()
    for k in range(steps):
        env.step(np.array([[v[k]], [w[k]]]))
        if env.done():
            env.reset()
            resets += 1
    out = result(steps, start, cpu, resets)
    env.end(0)
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--steps", type=int, default=20000, help="steps per environment kind")
    parser.add_argument("--envs", type=int, default=64, help="environments of the vector environment")
    parser.add_argument("--irsim-steps", type=int, default=3000, help="IR-SIM's steps (it is slower)")
    parser.add_argument("--json", type=Path, help="also write the results here")
    args = parser.parse_args()

    load_before = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    obstacles = cylinders(30)
    with tempfile.TemporaryDirectory() as tmp:
        ron = nfnav_world(obstacles, Path(tmp) / "bench_room.ron")
        yaml = irsim_world(obstacles, Path(tmp) / "bench_room.yaml")
        bench_single(ron, 2000)  # warm-up
        single = bench_single(ron, args.steps)
        vector = bench_vector(ron, args.steps * 4, args.envs)
        irsim = bench_irsim(yaml, args.irsim_steps)

    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, Python {sys.version.split()[0]}")
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"load average before: {load_before:.2f}, after: {load:.2f} (other processes share the cores)")
    line = lambda name, r: print(  # noqa: E731
        f"{name:<22}{r['steps_per_s']:>10.0f} steps/s, {r['steps_per_cpu_s']:>9.0f} per CPU-second"
        f" ({r['steps']} steps, {r['resets']} resets)"
    )
    line("nfnav NavEnv", single)
    line(f"nfnav VectorNavEnv({args.envs})", vector)
    out = {"single": single, "vector": vector, "irsim": irsim, "load_before": load_before, "load_after": load}
    if irsim is None:
        print("IR-SIM: not installed (pip install ir-sim)")
    else:
        line("IR-SIM", irsim)
        print(f"IR-SIM: {1e3 / irsim['steps_per_s']:.3f} ms per step")
        out["ratio_single"] = single["steps_per_s"] / irsim["steps_per_s"]
        out["ratio_vector"] = vector["steps_per_s"] / irsim["steps_per_s"]
        print(f"ratio to IR-SIM: single {out['ratio_single']:.0f} x, vector {out['ratio_vector']:.0f} x")
    if args.json:
        args.json.write_text(json.dumps(out, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
