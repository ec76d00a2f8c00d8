#!/usr/bin/env python3
"""Plan the paper-like motion with the sidestep Python module and plot it.

    PYTHONPATH=build/host/python python3 examples/python/plan_and_plot.py --out out/python

Writes OUT/plan_and_plot.png: the joint positions over time (avoidance window shaded), the tip's
clearance to the sphere against a, and the tool path in 3D, pre-designed and optimised.
Non-interactive: the Agg backend unless MPLBACKEND says otherwise.
"""
import argparse
import os
import sys

import matplotlib

if "MPLBACKEND" not in os.environ:
    matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import sidestep  # noqa: E402

START = [1.521, 0.227, 2.3258, 1.6777, -0.2054, 1.0823]
GOAL = [-0.4935, -0.2382, 1.9635, -1.6169, 0.3592, 1.3599]
CENTRE = [0.1957, 0.1401, 0.5738]
RADIUS = 0.0561


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out/python", help="directory for the PNG")
    args = parser.parse_args()

    settings = sidestep.Settings()  # a = 0.1 m, T_w = 4 s, N = 1501
    robot = sidestep.Robot.melfa_rv1a()
    # The pre-designed motion: the same planner with no obstacle plans no window.
    straight = sidestep.Planner(robot, settings)
    straight.plan(START, GOAL, 15.0)
    planner = sidestep.Planner(robot, settings)
    planner.add_obstacle(sidestep.Obstacle.sphere(CENTRE, RADIUS))
    try:
        planner.plan(START, GOAL, 15.0)
    except sidestep.SidestepError as e:
        print(f"plan failed: {e} (status {e.status.name})", file=sys.stderr)
        return 1
    stats = planner.statistics
    print(f"status {planner.status.name}, {stats.windows} window(s), path "
          f"{stats.optimised_length:.6f} m (pre-designed {stats.predesigned_length:.6f} m), "
          f"least clearance {stats.min_clearance:.6f} m")

    before = straight.sample_trajectory(samples=1501)
    after = planner.sample_trajectory(samples=1501)
    fig = plt.figure(figsize=(15, 4.8))
    joints = fig.add_subplot(1, 3, 1)
    for j in range(after["q"].shape[1]):
        joints.plot(after["t"], after["q"][:, j], label=f"q{j + 1}")
        joints.plot(before["t"], before["q"][:, j], color="grey", lw=0.6, ls="--")
    for w in planner.windows:
        joints.axvspan(w["start"], w["start"] + w["duration"], color="orange", alpha=0.15)
    joints.set_xlabel("t (s)")
    joints.set_ylabel("q (rad)")
    joints.set_title("joints (dashed: pre-designed; shaded: window)")
    joints.legend(fontsize="small")

    # The tip's clearance to the sphere's surface over time, against a.
    clear = fig.add_subplot(1, 3, 2)
    for tr, style, label in ((before, "--", "pre-designed"), (after, "-", "optimised")):
        d = np.linalg.norm(tr["tip"] - np.array(CENTRE), axis=1) - RADIUS
        clear.plot(tr["t"], d, style, label=label)
    clear.axhline(settings.clearance, color="red", ls=":", label="a")
    clear.set_xlabel("t (s)")
    clear.set_ylabel("clearance (m)")
    clear.set_title("tip clearance to the sphere")
    clear.legend(fontsize="small")

    path3d = fig.add_subplot(1, 3, 3, projection="3d")
    path3d.plot(*before["tip"].T, "--", color="grey", label="pre-designed")
    path3d.plot(*after["tip"].T, label="optimised")
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 24), np.linspace(0, np.pi, 12))
    sphere = [c + RADIUS * f for c, f in zip(CENTRE, (np.cos(u) * np.sin(v),
                                                      np.sin(u) * np.sin(v), np.cos(v)))]
    path3d.plot_surface(*sphere, color="red", alpha=0.35)
    path3d.set_box_aspect((1, 1, 1))
    path3d.set_xlabel("x (m)")
    path3d.set_ylabel("y (m)")
    path3d.set_zlabel("z (m)")
    path3d.set_title("tool path")
    path3d.legend(fontsize="small")

    os.makedirs(args.out, exist_ok=True)
    path = os.path.join(args.out, "plan_and_plot.png")
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    if not os.path.getsize(path) > 0:
        print(f"{path}: empty", file=sys.stderr)
        return 1
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
