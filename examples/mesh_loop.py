"""A mesh in a notebook-style loop: step, look at the metrics, change a rule, look again.

    python3 examples/mesh_loop.py [MESH] [--out DIR] [--quick]

MESH is a mesh file (OBJ, PLY, STL, ...) or a builtin such as "torus?R=1&r=0.4" (the default).
Writes DIR/before.png and DIR/after.png (a frame with the default and the stronger PCD rule).
"""

import argparse
import os

import kinvis


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("mesh", nargs="?", default="torus?R=1&r=0.4")
    parser.add_argument("--out", default=".")
    parser.add_argument("--quick", action="store_true", help="small sizes (the test suite)")
    args = parser.parse_args()

    mesh = kinvis.Mesh.load(args.mesh) if os.path.exists(args.mesh) else kinvis.builtin(args.mesh)
    print(mesh)
    particles, steps = (2000, 20) if args.quick else (20000, 200)
    sim = kinvis.Simulation(mesh, particles=particles, seed=1)
    for block in range(3):
        sim.step(steps)
        m = sim.metrics()
        print(f"step {sim.step_count:5d}: pcd_alignment {m['pcd_alignment']:.3f}  "
              f"direction_consistency {m['direction_consistency']:.3f}  nn_distance_cv {m['nn_distance_cv']:.3f}")

    # The same in pictures: the default rules, then a stronger pull along the curvature lines.
    size = dict(width=320, height=240) if args.quick else dict(width=1024, height=768)
    frames = dict(particles=particles, warmup=steps, color="direction", **size)
    kinvis.render_video(mesh, os.path.join(args.out, "before.png"), frames=1, **frames)
    sim.rules["pcd"].k = 0.6
    kinvis.render_video(mesh, os.path.join(args.out, "after.png"), frames=1, parameters={"pcd.k": 0.6}, **frames)
    sim.step(steps)
    print(f"with pcd.k = 0.6: pcd_alignment {sim.metrics()['pcd_alignment']:.3f}")


if __name__ == "__main__":
    main()
