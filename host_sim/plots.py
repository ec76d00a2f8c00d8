#!/usr/bin/python3
"""Plots of one host_sim run (the paper's figures 2 to 5).

    /usr/bin/python3 plots.py DIR

Reads DIR/trajectory.csv, DIR/report.json and DIR/plot_data.json (written by
`host_sim run --plots`) and writes DIR/path.png, DIR/joints.png, DIR/accelerations.png,
DIR/rates.png (joint velocities and accelerations against the drive limits), DIR/deviation.png
and DIR/clearance.png (the tip's and the link capsules' clearance over time against a),
each to a temporary file renamed into place. Needs numpy and matplotlib
(Debian: python3-matplotlib); uses the Agg backend (no display).
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

COLOURS = {"predesigned": "tab:gray", "uniform": "tab:orange", "optimised": "tab:blue"}
LABELS = {"predesigned": "pre-designed", "uniform": "baseline (uniform)",
          "optimised": "optimised"}


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    data = np.array([[float(v) for v in r] for r in rows[1:]], dtype=float)
    return {name: data[:, i] for i, name in enumerate(header)}


def save(fig, directory, name):
    final = os.path.join(directory, name)
    temp = os.path.join(directory, ".%s.tmp.%d" % (name, os.getpid()))
    try:
        fig.savefig(temp, format="png", dpi=110)
        os.replace(temp, final)
    finally:
        plt.close(fig)
        if os.path.exists(temp):
            os.remove(temp)


def shade_windows(ax, windows, label=True):
    for i, w in enumerate(windows):
        ax.axvspan(w["start"], w["start"] + w["duration"], color="tab:green", alpha=0.12,
                   label="window" if (label and i == 0) else None)


def ellipsoid_mesh(centre, rotation, semi, offset=0.0, n=28):
    """Surface at distance `offset` outside the ellipsoid (offset 0: the ellipsoid itself)."""
    u = np.linspace(0.0, 2.0 * np.pi, n)
    v = np.linspace(0.0, np.pi, n // 2 + 1)
    uu, vv = np.meshgrid(u, v)
    unit = np.stack([np.cos(uu) * np.sin(vv), np.sin(uu) * np.sin(vv), np.cos(vv)], axis=-1)
    semi = np.asarray(semi, dtype=float)
    local = unit * semi
    if offset > 0.0:
        normal = local / np.maximum(semi, 1e-12) ** 2
        normal /= np.maximum(np.linalg.norm(normal, axis=-1, keepdims=True), 1e-300)
        local = local + offset * normal
    world = local @ np.asarray(rotation, dtype=float).T + np.asarray(centre, dtype=float)
    return world[..., 0], world[..., 1], world[..., 2]


def trajectories(traj, data, report):
    """(key, tip (N,3), q (N,n), qdd (N,n), clearance or None) of the available trajectories."""
    n = data["joints"]
    out = []
    pre = data["predesigned"]
    out.append(("predesigned", np.array(pre["tip"]), np.array(pre["q"]), np.array(pre["qdd"]),
                pre.get("clearance")))
    if data.get("uniform"):
        u = data["uniform"]
        out.append(("uniform", np.array(u["tip"]), np.array(u["q"]), np.array(u["qdd"]),
                    u.get("clearance")))
    tip = np.stack([traj["x"], traj["y"], traj["z"]], axis=1)
    q = np.stack([traj["q%d" % j] for j in range(1, n + 1)], axis=1)
    qdd = np.stack([traj["qdd%d" % j] for j in range(1, n + 1)], axis=1)
    out.append(("optimised", tip, q, qdd, list(traj["clearance"])))
    return out


def title(report, what):
    return "%s: %s (%s, status %s)" % (report["scenario"], what, report["robot"]["name"],
                                       report["status"])


def plot_path(directory, report, data, series):
    fig = plt.figure(figsize=(8.5, 7.5))
    ax = fig.add_subplot(111, projection="3d")
    points = []
    shell = ""
    for key, tip, _, _, _ in series:
        ls = "--" if key == "predesigned" else "-"
        ax.plot(tip[:, 0], tip[:, 1], tip[:, 2], ls, color=COLOURS[key], lw=1.8,
                label=LABELS[key])
        points.append(tip)
    start, goal = series[0][1][0], series[0][1][-1]
    ax.scatter(*start, color="k", marker="o", s=25, label="start")
    ax.scatter(*goal, color="k", marker="s", s=25, label="goal")
    a = float(data["clearance"])
    bounding = data.get("ellipsoid_model", "bounding_sphere") == "bounding_sphere"
    for i, o in enumerate(data["obstacles"]):
        semi = np.array(o["semi_axes"], dtype=float)
        rot = np.array(o["rotation"], dtype=float)
        x, y, z = ellipsoid_mesh(o["center"], rot, semi)
        ax.plot_surface(x, y, z, color="tab:red", alpha=0.55, linewidth=0)
        if o["type"] == "ellipsoid" and bounding:
            r = float(semi.max())
            x, y, z = ellipsoid_mesh(o["center"], np.eye(3), [r, r, r], offset=a)
            shell = "clearance shell (bounding sphere + a)"
        else:
            x, y, z = ellipsoid_mesh(o["center"], rot, semi, offset=a)
            shell = "clearance shell (a = %g m)" % a
        ax.plot_wireframe(x, y, z, color="tab:red", alpha=0.25, linewidth=0.5)
        points.append(np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1))
    links = data.get("links")
    if links:
        # The arm's capsules at each motion's closest instant: one thick segment per capsule
        # (frame origin to frame origin, the last to the tool point).
        for key, colour, ls in (("predesigned", COLOURS["predesigned"], "--"),
                                ("executed", COLOURS["optimised"], "-")):
            pose = links.get(key) or {}
            if not pose.get("points"):
                continue
            pts = np.array(pose["points"], dtype=float)
            first = True
            for j, r in enumerate(links["radius"]):
                if r is None:
                    continue
                seg = pts[j + 1:j + 3]
                ax.plot(seg[:, 0], seg[:, 1], seg[:, 2], ls, color=colour, lw=5, alpha=0.45,
                        solid_capstyle="round",
                        label=("arm (%s) at t = %.2f s, link clearance %.3f m"
                               % ("pre-designed" if key == "predesigned" else "executed",
                                  pose["t"], pose["clearance"])) if first else None)
                first = False
            ax.plot(pts[:, 0], pts[:, 1], pts[:, 2], ":", color=colour, lw=0.8)
            points.append(pts)
    allp = np.concatenate(points, axis=0)
    lo, hi = allp.min(axis=0), allp.max(axis=0)
    centre, half = 0.5 * (lo + hi), 0.5 * float((hi - lo).max()) * 1.05 + 1e-6
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    pl = report["path_length"]
    lengths = ", ".join("%s %.3f m" % (LABELS[k], pl[k]) for k in COLOURS
                        if pl.get(k) is not None)
    ax.set_title(title(report, "tip paths") + "\n" + lengths, fontsize=9)
    handles, labels = ax.get_legend_handles_labels()
    if data["obstacles"]:  # surfaces cannot stand in a 3-D legend: a proxy patch
        handles.append(Patch(color="tab:red", alpha=0.55))
        labels.append("obstacle")
        handles.append(Line2D([], [], color="tab:red", alpha=0.6, lw=0.8))
        labels.append(shell)
    ax.legend(handles, labels, loc="upper left", fontsize=8)
    fig.tight_layout()
    save(fig, directory, "path.png")


def plot_joints(directory, report, data, series, t, index, name, ylabel, what):
    n = data["joints"]
    cols = 2 if n > 3 else 1
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(11 if cols == 2 else 7, 2.2 * rows + 0.8),
                             sharex=True, squeeze=False)
    for j in range(n):
        ax = axes[j // cols][j % cols]
        shade_windows(ax, data["windows"], label=(j == 0))
        for s in series:
            ls = "--" if s[0] == "predesigned" else "-"
            lw = 1.0 if s[0] == "uniform" else 1.5
            ax.plot(t, s[index][:, j], ls, color=COLOURS[s[0]], lw=lw,
                    zorder=3 if s[0] == "predesigned" else 2,
                    label=LABELS[s[0]] if j == 0 else None)
        ax.set_ylabel(ylabel % (j + 1))
        ax.grid(alpha=0.3)
    for j in range(n, rows * cols):
        axes[j // cols][j % cols].axis("off")
    for c in range(cols):
        axes[rows - 1][c].set_xlabel("t (s)")
        if n % cols and c >= n % cols:
            axes[rows - 2][c].set_xlabel("t (s)")
            axes[rows - 2][c].xaxis.set_tick_params(labelbottom=True)
    fig.legend(loc="upper right", fontsize=8, ncol=4)
    fig.suptitle(title(report, what), fontsize=10, x=0.02, ha="left")
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    save(fig, directory, name)


def plot_rates(directory, report, data, traj, t):
    """Joint velocity (left) and acceleration (right) of the planned and the pre-designed
    motion, with the drive's limits as +-lines where the robot has them."""
    n = data["joints"]
    limits = report.get("rate_limits") or {}
    pre = data["predesigned"]
    fig, axes = plt.subplots(n, 2, figsize=(11, 1.7 * n + 0.9), sharex=True, squeeze=False)
    for j in range(n):
        for c, (kind, key, unit) in enumerate((("velocity", "qd", "rad/s"),
                                               ("acceleration", "qdd", "rad/s$^2$"))):
            ax = axes[j][c]
            shade_windows(ax, data["windows"], label=(j == 0 and c == 0))
            ax.plot(t, np.array(pre[key])[:, j], "--", color=COLOURS["predesigned"], lw=1.0,
                    label=LABELS["predesigned"] if j == 0 and c == 0 else None)
            ax.plot(t, traj["%s%d" % (key, j + 1)], "-", color=COLOURS["optimised"], lw=1.4,
                    label=LABELS["optimised"] if j == 0 and c == 0 else None)
            bound = (limits.get("max_" + kind) or [None] * n)[j]
            if bound is not None:
                for sign in (1.0, -1.0):
                    ax.axhline(sign * bound, color="tab:red", lw=1.0, ls=":",
                               label="limit" if j == 0 and c == 0 and sign > 0 else None)
            ax.set_ylabel("%s%d (%s)" % ("q'" if c == 0 else "q''", j + 1, unit), fontsize=8)
            ax.grid(alpha=0.3)
    for c in range(2):
        axes[n - 1][c].set_xlabel("t (s)")
    motion = report.get("motion") or {}
    what = "joint rates"
    if motion.get("duration_chosen"):
        what += " (T = %.3f s chosen from the limits; %.3f s without avoidance)" % (
            motion["duration"], motion["duration_without_avoidance"])
    fig.legend(loc="upper right", bbox_to_anchor=(1.0, 0.965), fontsize=8, ncol=4)
    fig.suptitle(title(report, what), fontsize=10, x=0.02, ha="left")
    fig.tight_layout(rect=(0, 0, 1, 0.93))
    save(fig, directory, "rates.png")


def plot_deviation(directory, report, data, series, t):
    fig, (ax, bx) = plt.subplots(2, 1, figsize=(9, 6.5), sharex=True)
    pre_tip = series[0][1]
    shade_windows(ax, data["windows"])
    shade_windows(bx, data["windows"], label=False)
    for key, tip, _, _, clearance in series:
        if key != "predesigned":
            d = np.linalg.norm(tip - pre_tip, axis=1)
            ax.plot(t, d * 1000.0, color=COLOURS[key], lw=1.5, label=LABELS[key])
        if clearance is not None and data["obstacles"]:
            c = np.array([np.nan if v is None else v for v in clearance], dtype=float)
            ls = "--" if key == "predesigned" else "-"
            bx.plot(t, c, ls, color=COLOURS[key], lw=1.3, label=LABELS[key])
    ax.set_ylabel("|x - x0| (mm)")
    ax.set_title(title(report, "deviation from the pre-designed tip"), fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    if data["obstacles"]:
        bx.axhline(float(data["clearance"]), color="tab:red", lw=1.0, ls=":",
                   label="required clearance a")
        bx.set_ylabel("tip clearance (m)")
        bx.legend(fontsize=8)
    else:
        bx.text(0.5, 0.5, "no obstacles", transform=bx.transAxes, ha="center")
    bx.set_xlabel("t (s)")
    bx.grid(alpha=0.3)
    fig.tight_layout()
    save(fig, directory, "deviation.png")


def plot_clearance(directory, report, data, traj, series, t):
    """Clearance over time: the tip's and, with link capsules, the links' least, pre-designed
    and executed, against the clearances they must keep."""
    fig, ax = plt.subplots(1, 1, figsize=(9, 4.5))
    shade_windows(ax, data["windows"])
    links = data.get("links")
    if data["obstacles"]:
        for key, _, _, _, clearance in series:
            if key == "uniform" or clearance is None:
                continue
            c = np.array([np.nan if v is None else v for v in clearance], dtype=float)
            ax.plot(t, c, "--" if key == "predesigned" else "-", color=COLOURS[key], lw=1.4,
                    label="tip, " + LABELS[key])
        if links:
            pre = np.array([np.nan if v is None else v for v in links["predesigned_clearance"]],
                           dtype=float)
            ax.plot(t, pre, "--", color="tab:purple", lw=1.2, label="links, " + LABELS["predesigned"])
            ax.plot(t, traj["link_clearance"], "-", color="tab:purple", lw=1.6,
                    label="links, " + LABELS["optimised"])
        a = float(data["clearance"])
        ax.axhline(a, color="tab:red", lw=1.0, ls=":", label="tip clearance a = %g m" % a)
        if links and links["checked"] and float(links["required"]) != a:
            ax.axhline(float(links["required"]), color="tab:purple", lw=1.0, ls=":",
                       label="link clearance %g m" % float(links["required"]))
        top = np.nanpercentile(np.array([v for v in traj["clearance"] if np.isfinite(v)] or [a]), 90)
        ax.set_ylim(min(-0.05, ax.get_ylim()[0]), max(4 * a, top) if a > 0 else None)
        ax.legend(fontsize=8, loc="upper right")
    else:
        ax.text(0.5, 0.5, "no obstacles", transform=ax.transAxes, ha="center")
    what = "clearance over time"
    if links and not links["checked"]:
        what += " (links reported, not kept clear: link_collisions is false)"
    ax.set_title(title(report, what), fontsize=10)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("clearance (m)")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    save(fig, directory, "clearance.png")


def main(argv):
    if len(argv) != 2:
        sys.stderr.write("usage: plots.py DIR\n")
        return 2
    directory = argv[1]
    traj = read_csv(os.path.join(directory, "trajectory.csv"))
    with open(os.path.join(directory, "report.json")) as f:
        report = json.load(f)
    with open(os.path.join(directory, "plot_data.json")) as f:
        data = json.load(f)
    t = traj["t"]
    series = trajectories(traj, data, report)
    plot_path(directory, report, data, series)
    plot_joints(directory, report, data, series, t, 2, "joints.png", "q%d (rad)",
                "joint angles")
    plot_joints(directory, report, data, series, t, 3, "accelerations.png",
                "q''%d (rad/s$^2$)", "joint accelerations")
    plot_rates(directory, report, data, traj, t)
    plot_deviation(directory, report, data, series, t)
    plot_clearance(directory, report, data, traj, series, t)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
