"""What driving a simulation from Python costs against the command line (docs/PERFORMANCE.md).

    PYTHONPATH=build/python /usr/bin/python3 bench/python_overhead.py [--particles N] [--steps S] [--runs R]

Runs the same simulation (builtin sphere, all default rules, seed 1) R times each way, alternating:
`kinvis simulate` (its metrics' "seconds": stepping only, no loading), Python's sim.step(S) in one
call, and Python's sim.step(1) S times reading sim.positions after each (the notebook loop).
Prints the medians and the ratios to the command line.
"""

import argparse
import json
import os
import statistics
import subprocess
import tempfile
import time

import kinvis


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--particles", type=int, default=100000)
    parser.add_argument("--steps", type=int, default=100)
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--input", default="builtin:sphere")
    parser.add_argument("--exe", default=os.path.join("build", "apps", "kinvis", "kinvis"))
    args = parser.parse_args()

    cli, one_call, loop = [], [], []
    mesh = kinvis.builtin(args.input)
    with tempfile.TemporaryDirectory() as tmp:
        metrics = os.path.join(tmp, "m.json")
        for _ in range(args.runs):
            subprocess.run([args.exe, "simulate", args.input, "--particles", str(args.particles), "--steps",
                            str(args.steps), "--metrics", metrics], check=True, capture_output=True)
            with open(metrics) as f:
                cli.append(json.load(f)["seconds"])

            sim = kinvis.Simulation(mesh, particles=args.particles, seed=1)
            start = time.perf_counter()
            sim.step(args.steps)
            one_call.append(time.perf_counter() - start)

            sim = kinvis.Simulation(mesh, particles=args.particles, seed=1)
            start = time.perf_counter()
            for _ in range(args.steps):
                sim.step(1)
                sim.positions
            loop.append(time.perf_counter() - start)

    base = statistics.median(cli)
    print(f"{args.particles} particles x {args.steps} steps on {args.input}, medians of {args.runs}:")
    for name, runs in (("kinvis simulate", cli), ("Python sim.step(S)", one_call),
                       ("Python sim.step(1) x S + positions", loop)):
        m = statistics.median(runs)
        print(f"  {name:38s} {m * 1000:8.1f} ms  {args.particles * args.steps / m / 1e6:6.2f} M particle-steps/s"
              f"  ratio {m / base:.3f}")


if __name__ == "__main__":
    main()
