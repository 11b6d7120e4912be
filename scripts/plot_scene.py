#!/usr/bin/python3
"""Draws a scene written by the `scene` program: the walled arena, each robot's body, heading, camera field of
view (full range to 45 deg, falling to the edge range at 75 deg), infrared cone, tail LED and face, and the
battery packs; lines join each robot to what it sees.

Usage: plot_scene.py SCENE.json OUT.png
"""
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Circle, Polygon, Rectangle  # noqa: E402


def to_world(robot, local):
    h = math.radians(robot["heading_deg"])
    c, s = math.cos(h), math.sin(h)
    return (robot["x"] + c * local[0] - s * local[1], robot["y"] + s * local[0] + c * local[1])


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    scene = json.load(open(sys.argv[1]))
    g, v, ir = scene["geometry"], scene["vision"], scene["infrared"]
    fig, ax = plt.subplots(figsize=(7, 7))
    w, h = scene["arena"]["width"], scene["arena"]["height"]
    wall = Rectangle((0, 0), w, h, fill=False, lw=3, color="0.2")
    ax.add_patch(wall)
    for b in scene["batteries"]:
        ax.add_patch(Circle(b, scene["battery_radius"], color="0.6"))
        ax.add_patch(Circle(b, scene["battery_radius"] * 0.4, color="0.25"))
    for i, r in enumerate(scene["robots"]):
        heading = math.radians(r["heading_deg"])
        cam = to_world(r, g["camera"])
        # Field of view: full range within +-45 deg, linear fall to the edge range at +-75 deg.
        pts = [cam]
        for a in range(-int(v["fov_deg"]), int(v["fov_deg"]) + 1, 3):
            ab = abs(a)
            if ab <= v["full_range_deg"]:
                rng = v["battery_range"]
            else:
                f = (ab - v["full_range_deg"]) / (v["fov_deg"] - v["full_range_deg"])
                rng = v["battery_range"] + (v["edge_range"] - v["battery_range"]) * f
            t = heading + math.radians(a)
            pts.append((cam[0] + rng * math.cos(t), cam[1] + rng * math.sin(t)))
        ax.add_patch(Polygon(pts, closed=True, color="tab:blue", alpha=0.06, clip_path=wall))
        port = to_world(r, g["ir_port"])
        cone = [port] + [(port[0] + ir["range"] * math.cos(heading + math.radians(a)),
                          port[1] + ir["range"] * math.sin(heading + math.radians(a)))
                         for a in range(-int(ir["half_angle_deg"]), int(ir["half_angle_deg"]) + 1, 5)]
        ax.add_patch(Polygon(cone, closed=True, fill=False, ls="--", lw=0.8, color="tab:purple", clip_path=wall))
        ax.add_patch(Circle((r["x"], r["y"]), g["body_radius"], color="0.85", ec="black"))
        face = to_world(r, g["face"])
        tail = to_world(r, g["tail_led"])
        ax.plot(*face, marker="s", color="red", ms=7)
        ax.plot(*tail, marker="o", color="limegreen" if r["tail_led_on"] else "0.4", ms=7,
                mec="black")
        ax.annotate("R%d" % i, (r["x"], r["y"]), ha="center", va="center", fontsize=8)
        for kind, colour in (("battery", "tab:blue"), ("tail_led", "green"), ("face", "red")):
            s = r["sees"][kind]
            if s["visible"]:
                t = heading + math.radians(s["angle_deg"])
                ax.plot([cam[0], cam[0] + s["distance"] * math.cos(t)], [cam[1], cam[1] + s["distance"] * math.sin(t)],
                        color=colour, lw=1)
    ax.set_xlim(-0.05, w + 0.05)
    ax.set_ylim(-0.05, h + 0.05)
    ax.set_aspect("equal")
    ax.set_title("Survival arena at step %d: field of view (blue), infrared cone (dashed),\n"
                 "face (red square), tail LED (green: on, grey: off), lines: what each robot sees" % scene["step"],
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
