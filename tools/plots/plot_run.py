#!/usr/bin/python3
"""Plots of one B21r run, after the thesis' Figures 5.16-5.18.

    plot_run.py RUN [--trace CSV] [--world FILE] [--grid PREFIX] [--out DIR] [--quiet]

RUN is a b21r-sim --out directory (its trace.csv or telemetry.csv, its
grid_sonar/grid_vision .pgm/.yaml), or one CSV file: a b21r-sim --trace or a
b21r-fw --telemetry record. Writes three PNG files into --out (default: RUN's
directory):

    trajectory.png      Figure 5.16: top view of the room, the tapes, the
                        obstacles, the start, the goal and the trajectory
    navigation.png      Figure 5.17: the navigation parameters over time: x, y,
                        the heading and the target direction, the speeds, the
                        sonar and vision theta_Steer deviations and which VFH
                        controller steered
    histogram_grid.png  Figure 5.18: the histogram grids' certainty values

Run it with Debian's /usr/bin/python3 (numpy and matplotlib come from the
python3-numpy and python3-matplotlib packages, tools/install-deps.sh).
Exit status: 0 on success, 2 for a usage or input-file error (the message
names the file, and the line where there is one), 1 when a plot cannot be
written.
"""

import argparse
import csv
import math
import os
import re
import sys

PROG = "plot_run.py"
ROBOT_RADIUS_M = 0.26    # the B21r's base (the simulator's robot_radius_m)
SLOW_RADIUS_M = 0.50     # the law slows inside this circle of the goal (section 5.5)
CONTROLLER_COLOURS = {"none": "0.55", "sonar": "tab:orange", "vision": "tab:blue"}
STATE_COLOURS = {"localizing": "#fff3c4", "navigating": "#e3f4e1", "arrived": "#dfe9f7", "stopped": "#f8dcdc",
                 "driving": "#efe3f7"}


class InputError(Exception):
    """An input file is missing or malformed: exit status 2."""


def fail(message, status):
    print(f"{PROG}: {message}", file=sys.stderr)
    sys.exit(status)


# ---- reading ----------------------------------------------------------------------

class Run:
    """A telemetry or trace CSV: columns by name, and the '#' event lines."""

    def __init__(self, path):
        self.path = path
        self.columns = {}
        self.events = []        # (t_s, kind, text)
        self.comments = []
        self.has_truth = False
        self._read()

    def _read(self):
        try:
            handle = open(self.path, newline="")
        except OSError as error:
            raise InputError(f"{self.path}: cannot read: {error.strerror}")
        header = None
        header_line = 0
        rows = []
        event = re.compile(r"#\s*(-?[0-9.]+)\s+([A-Za-z_]+):\s*(.*)$")
        with handle:
            for number, line in enumerate(handle, start=1):
                line = line.rstrip("\r\n")
                if not line:
                    continue
                if line.startswith("#"):
                    self.comments.append(line)
                    match = event.match(line)
                    if match:
                        self.events.append((float(match.group(1)), match.group(2), match.group(3)))
                    continue
                fields = next(csv.reader([line]))
                if header is None:
                    header = fields
                    header_line = number
                    continue
                if len(fields) != len(header):
                    raise InputError(f"{self.path}:{number}: {len(fields)} fields, the header has {len(header)}")
                rows.append(fields)
        if header is None:
            raise InputError(f"{self.path}: no CSV header (is it a b21r telemetry or trace file?)")
        for required in ("t_s", "x_m", "y_m", "theta_deg", "v_mps", "omega_radps", "controller", "steer_deg",
                         "target_deg"):
            if required not in header:
                raise InputError(f"{self.path}:{header_line}: no '{required}' column in the header")
        import numpy as np
        for index, name in enumerate(header):
            values = [row[index] for row in rows]
            try:
                self.columns[name] = np.array([float(v) for v in values], dtype=float)
            except ValueError:
                self.columns[name] = np.array(values, dtype=object)
        self.has_truth = "est_x_m" in self.columns

    def __len__(self):
        return len(self.columns["t_s"])

    def __getitem__(self, name):
        return self.columns[name]

    def get(self, name):
        return self.columns.get(name)

    def world_from_comments(self):
        for comment in self.comments:
            match = re.search(r"world=(\S+?);?(\s|$)", comment)
            if match:
                return match.group(1)
        return None


class World:
    """The world file (CONTRACTS.md section 4, format v1), as far as plots need it."""

    def __init__(self, path):
        self.path = path
        self.bounds = None
        self.tapes = []      # (colour, x1, y1, x2, y2, width)
        self.boxes = []      # (cx, cy, sx, sy, yaw_deg, attrs)
        self.circles = []    # (cx, cy, r, attrs)
        self.grids = []      # (image array, resolution, ox, oy, attrs)
        self.movers = []     # (shape "circle" | "box", size tuple, [(x, y), ...] path, attrs)
        self.start = None
        self.goal = None
        self._read()

    def _read(self):
        try:
            with open(self.path) as handle:
                lines = handle.readlines()
        except OSError as error:
            raise InputError(f"{self.path}: cannot read: {error.strerror}")
        base = os.path.dirname(os.path.abspath(self.path))
        for number, raw in enumerate(lines, start=1):
            words = raw.split("#", 1)[0].split()
            if not words:
                continue
            keyword, rest = words[0], words[1:]
            numbers = []
            attrs = {}
            for word in rest:
                if "=" in word:
                    key, value = word.split("=", 1)
                    attrs[key] = value
                else:
                    numbers.append(word)
            try:
                if keyword == "world":
                    continue
                if keyword == "bounds":
                    self.bounds = tuple(float(v) for v in numbers[:4])
                elif keyword == "tape":
                    values = [float(v) for v in numbers[1:]]
                    width = values[4] if len(values) > 4 else 0.05
                    self.tapes.append((numbers[0], values[0], values[1], values[2], values[3], width))
                elif keyword == "box":
                    values = [float(v) for v in numbers]
                    yaw = values[4] if len(values) > 4 else 0.0
                    self.boxes.append((values[0], values[1], values[2], values[3], yaw, attrs))
                elif keyword == "circle":
                    values = [float(v) for v in numbers]
                    self.circles.append((values[0], values[1], values[2], attrs))
                elif keyword == "grid":
                    image_path = numbers[0] if os.path.isabs(numbers[0]) else os.path.join(base, numbers[0])
                    image, _ = read_pgm(image_path)
                    self.grids.append((image, float(numbers[1]), float(numbers[2]), float(numbers[3]), attrs))
                elif keyword == "mover":
                    # mover circle R path X1 Y1 X2 Y2 ... | mover box SX SY [YAW] path X1 Y1 ...
                    shape, after = numbers[0], numbers[1:]
                    cut = after.index("path")
                    size = tuple(float(v) for v in after[:cut])
                    points = [float(v) for v in after[cut + 1:]]
                    if shape not in ("circle", "box") or len(points) < 4 or len(points) % 2:
                        raise ValueError("a circle or box and a path of two points or more")
                    self.movers.append((shape, size, list(zip(points[0::2], points[1::2])), attrs))
                elif keyword == "start":
                    self.start = tuple(float(v) for v in numbers[:3])
                elif keyword == "goal":
                    self.goal = tuple(float(v) for v in numbers[:2])
            except (IndexError, ValueError) as error:
                raise InputError(f"{self.path}:{number}: cannot read '{keyword}': {error}")


def read_pgm(path):
    """A PGM image (P2 or P5) as a 2-D uint8 array, row 0 at the top, and its maxval."""
    import numpy as np
    try:
        with open(path, "rb") as handle:
            data = handle.read()
    except OSError as error:
        raise InputError(f"{path}: cannot read: {error.strerror}")
    tokens = []
    at = 0
    while len(tokens) < 4:
        while at < len(data) and data[at:at + 1].isspace():
            at += 1
        if at < len(data) and data[at:at + 1] == b"#":
            while at < len(data) and data[at:at + 1] not in (b"\n", b"\r"):
                at += 1
            continue
        start = at
        while at < len(data) and not data[at:at + 1].isspace() and data[at:at + 1] != b"#":
            at += 1
        if start == at:
            raise InputError(f"{path}: truncated PGM header")
        tokens.append(data[start:at])
    magic = tokens[0]
    try:
        width, height, maxval = (int(t) for t in tokens[1:4])
    except ValueError:
        raise InputError(f"{path}: bad PGM header")
    if magic == b"P5":
        raster = data[at + 1:at + 1 + width * height]
        if len(raster) != width * height or maxval > 255:
            raise InputError(f"{path}: truncated or 16-bit PGM raster")
        image = np.frombuffer(raster, dtype=np.uint8).reshape(height, width)
    elif magic == b"P2":
        values = data[at:].split()
        if len(values) < width * height:
            raise InputError(f"{path}: truncated PGM raster")
        image = np.array([int(v) for v in values[:width * height]], dtype=np.uint8).reshape(height, width)
    else:
        raise InputError(f"{path}: not a PGM (P2 or P5) image")
    return image, maxval


class Grid:
    """A histogram grid saved by `grid save` (map_server PGM + YAML)."""

    def __init__(self, yaml_path):
        import numpy as np
        self.yaml_path = yaml_path
        keys = {}
        certainty_max = None
        try:
            with open(yaml_path) as handle:
                for line in handle:
                    match = re.match(r"#\s*certainty_max:\s*(\d+)", line)
                    if match:
                        certainty_max = int(match.group(1))
                    line = line.split("#", 1)[0].strip()
                    if ":" in line:
                        key, value = line.split(":", 1)
                        keys[key.strip()] = value.strip()
        except OSError as error:
            raise InputError(f"{yaml_path}: cannot read: {error.strerror}")
        for key in ("image", "resolution", "origin"):
            if key not in keys:
                raise InputError(f"{yaml_path}: no '{key}' key (a map_server YAML has image, resolution, origin)")
        image_path = keys["image"]
        if not os.path.isabs(image_path):
            image_path = os.path.join(os.path.dirname(os.path.abspath(yaml_path)), image_path)
        image, _ = read_pgm(image_path)
        self.resolution = float(keys["resolution"])
        origin = [float(v) for v in keys["origin"].strip("[]").split(",")]
        self.origin = (origin[0], origin[1])
        self.certainty_max = certainty_max if certainty_max else 50
        negate = keys.get("negate", "0") == "1"
        dark = image.astype(float) if negate else 255.0 - image.astype(float)
        # pixel = 255 - round(255 CV / CV_max) (grid_export.hpp): exact inverse.
        self.cv = np.rint(dark * self.certainty_max / 255.0)
        height, width = image.shape
        self.extent = (self.origin[0], self.origin[0] + width * self.resolution,
                       self.origin[1], self.origin[1] + height * self.resolution)


# ---- drawing helpers ----------------------------------------------------------------

def unwrapped_heading(theta_deg):
    """The heading made continuous (no jump at 0/360), NaN-safe."""
    import numpy as np
    theta = np.array(theta_deg, dtype=float)
    out = np.full_like(theta, np.nan)
    finite = np.isfinite(theta)
    if np.any(finite):
        out[finite] = np.degrees(np.unwrap(np.radians(theta[finite])))
    return out


def beside(reference_deg, angle_deg):
    """An angle moved by whole turns to lie within 180 degrees of the reference,
    so the target and the steering angle are drawn next to the heading."""
    import numpy as np
    difference = (np.array(angle_deg, dtype=float) - reference_deg + 180.0) % 360.0 - 180.0
    return reference_deg + difference


def state_spans(run):
    states = run.get("state")
    t = run["t_s"]
    spans = []
    if states is None or len(t) == 0:
        return spans
    begin = 0
    for i in range(1, len(t) + 1):
        if i == len(t) or states[i] != states[begin]:
            spans.append((states[begin], t[begin], t[i - 1] + 0.1))
            begin = i
    return spans


def draw_world(ax, world, faint=False):
    from matplotlib.patches import Circle, Polygon, Rectangle
    alpha = 0.35 if faint else 1.0
    if world.bounds:
        x0, y0, x1, y1 = world.bounds
        ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, lw=3 if not faint else 1.5, ec="0.25",
                               alpha=alpha, zorder=2))
    for colour, x1, y1, x2, y2, width in world.tapes:
        length = math.hypot(x2 - x1, y2 - y1)
        if length == 0:
            continue
        nx, ny = -(y2 - y1) / length * width / 2, (x2 - x1) / length * width / 2
        ax.add_patch(Polygon([(x1 + nx, y1 + ny), (x2 + nx, y2 + ny), (x2 - nx, y2 - ny), (x1 - nx, y1 - ny)],
                             closed=True, fc={"red": "tab:red", "green": "tab:green"}.get(colour, colour),
                             ec="none", alpha=alpha, zorder=3))
    for image, resolution, ox, oy, attrs in world.grids:
        import numpy as np
        height, width = image.shape
        mask = np.where(image < 128, 1.0, np.nan)
        ax.imshow(mask, extent=(ox, ox + width * resolution, oy, oy + height * resolution), origin="upper",
                  cmap="Greys", vmin=0, vmax=1, alpha=alpha, zorder=2, interpolation="nearest")
    for cx, cy, sx, sy, yaw, attrs in world.boxes:
        c, s = math.cos(math.radians(yaw)), math.sin(math.radians(yaw))
        corners = [(cx + c * dx - s * dy, cy + s * dx + c * dy)
                   for dx, dy in ((-sx / 2, -sy / 2), (sx / 2, -sy / 2), (sx / 2, sy / 2), (-sx / 2, sy / 2))]
        ax.add_patch(Polygon(corners, closed=True, alpha=alpha, zorder=4, **obstacle_style(attrs)))
    for cx, cy, r, attrs in world.circles:
        ax.add_patch(Circle((cx, cy), r, alpha=alpha, zorder=4, **obstacle_style(attrs)))
    for shape, size, path, attrs in world.movers:
        # Where it sets off, hatched, and its path (the simulator's README
        # "World files": it follows the path at its speed, once, back and
        # forth or round).
        style = dict(obstacle_style(attrs), hatch="xx", alpha=0.55 * alpha, zorder=4)
        x0, y0 = path[0]
        if shape == "circle":
            ax.add_patch(Circle((x0, y0), size[0], **style))
        else:
            yaw = math.radians(size[2]) if len(size) > 2 else 0.0
            c, s = math.cos(yaw), math.sin(yaw)
            corners = [(x0 + c * dx - s * dy, y0 + s * dx + c * dy) for dx, dy in
                       ((-size[0] / 2, -size[1] / 2), (size[0] / 2, -size[1] / 2), (size[0] / 2, size[1] / 2),
                        (-size[0] / 2, size[1] / 2))]
            ax.add_patch(Polygon(corners, closed=True, **style))
        xs, ys = zip(*path)
        ax.plot(xs, ys, ls=(0, (4, 2)), lw=1.3, color="tab:orange", alpha=alpha, zorder=5)
        ax.annotate("", xy=path[1], xytext=path[0], zorder=5,
                    arrowprops={"arrowstyle": "->", "color": "tab:orange", "lw": 1.3, "alpha": alpha})


def label_heights(ax, world):
    """Heights of the obstacles lower than the sonar body ring (0.75 m): the
    base ring (0.30 m) alone finds them, or only the camera."""
    for cx, cy, *_, attrs in world.boxes + world.circles:
        height = float(attrs.get("height", "1.0"))
        if height < 0.75:
            ax.annotate(f"{height:.2g} m", (cx, cy), ha="center", va="center", fontsize=7, color="white",
                        zorder=10)


def obstacle_style(attrs):
    """The thesis' Figure 5.28 colours: blue bases the camera sees, black what only the sonar finds."""
    if attrs.get("surface") == "glass":
        return {"fc": "#cdeff5", "ec": "tab:cyan", "lw": 1.5, "hatch": "//"}
    if attrs.get("base") == "blue":
        return {"fc": "#3b6fd1", "ec": "#1d3f85", "lw": 1.0}
    return {"fc": "0.15", "ec": "black", "lw": 1.0}


def world_legend_handles(world):
    from matplotlib.patches import Patch
    handles = []
    attrs = [a for *_, a in world.boxes] + [a for *_, a in world.circles]
    if any(a.get("base") == "blue" and a.get("surface") != "glass" for a in attrs):
        handles.append(Patch(**obstacle_style({"base": "blue"}), label="obstacle, blue base (camera and sonar)"))
    if any(a.get("base") != "blue" and a.get("surface") != "glass" for a in attrs) or world.grids:
        handles.append(Patch(**obstacle_style({}), label="obstacle, plain (sonar only)"))
    if any(a.get("surface") == "glass" for a in attrs):
        handles.append(Patch(**obstacle_style({"surface": "glass"}), label="glass (sonar only)"))
    if world.movers:
        from matplotlib.lines import Line2D
        handles.append(Line2D([], [], ls=(0, (4, 2)), lw=1.3, color="tab:orange",
                              label="a mover's path, hatched where it sets off"))
    return handles


def draw_path(ax, x, y, controllers, label_prefix=""):
    """The path as segments coloured by the controller that steered (section 5.3.3)."""
    import numpy as np
    from matplotlib.collections import LineCollection
    points = np.column_stack([x, y])
    segments = np.stack([points[:-1], points[1:]], axis=1) if len(points) > 1 else np.zeros((0, 2, 2))
    colours = [CONTROLLER_COLOURS.get(str(c), "0.55") for c in controllers[1:]]
    ax.add_collection(LineCollection(segments, colors=colours, linewidths=2.2, zorder=6))


# ---- the three figures --------------------------------------------------------------

def figure_trajectory(run, world, fix, out_path, title):
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle, FancyArrow

    fig, ax = plt.subplots(figsize=(8.2, 7.4))
    if world:
        draw_world(ax, world)
    t = run["t_s"]
    if run.has_truth:
        x, y = run["x_m"], run["y_m"]
        est_ok = run["pose"] == "known"
        ex, ey = np.where(est_ok, run["est_x_m"], np.nan), np.where(est_ok, run["est_y_m"], np.nan)
    else:
        known = run.get("pose")
        keep = (known == "known") if known is not None else np.ones(len(run), dtype=bool)
        x, y = np.where(keep, run["x_m"], np.nan), np.where(keep, run["y_m"], np.nan)
        ex = ey = None
    draw_path(ax, x, y, run["controller"])
    if world:
        label_heights(ax, world)
    handles = [Line2D([], [], color=CONTROLLER_COLOURS[k], lw=2.2,
                      label=f"path, the {k} VFH controller steers" if k != "none" else "path, no VFH controller steers")
               for k in ("none", "sonar", "vision") if np.any(run["controller"] == k) or k == "none"]
    if ex is not None and np.any(np.isfinite(ex)):
        ax.plot(ex, ey, ls=(0, (2, 2)), lw=0.9, color="tab:red", zorder=7)
        handles.append(Line2D([], [], ls=(0, (2, 2)), lw=0.9, color="tab:red", label="firmware's estimate"))
    finite = np.isfinite(x) & np.isfinite(y)
    if np.any(finite):
        i0, i1 = np.argmax(finite), len(finite) - 1 - np.argmax(finite[::-1])
        # The trace starts at the true start; the firmware's own record at
        # its first known pose (the fix).
        theta0 = math.radians(run["theta_deg"][i0])
        sx, sy = x[i0], y[i0]
        ax.add_patch(Circle((sx, sy), ROBOT_RADIUS_M, fill=False, ec="black", lw=1.5, zorder=8))
        ax.add_patch(FancyArrow(sx, sy, 0.35 * math.cos(theta0), 0.35 * math.sin(theta0), width=0.02,
                                head_width=0.09, color="black", zorder=8))
        ax.add_patch(Circle((x[i1], y[i1]), ROBOT_RADIUS_M, fill=False, ec="tab:purple", lw=1.5, ls="--", zorder=8))
        handles.append(Line2D([], [], marker="o", ls="none", mfc="none", mec="black", ms=11,
                              label="start" if run.has_truth else "first known pose"))
        handles.append(Line2D([], [], marker="o", ls="none", mfc="none", mec="tab:purple", ms=11,
                              label=f"end, t = {t[i1]:.1f} s"))
    goal = world.goal if world and world.goal else None
    if goal:
        ax.plot(goal[0], goal[1], marker="*", ms=18, color="gold", mec="black", zorder=9)
        ax.add_patch(Circle(goal, SLOW_RADIUS_M, fill=False, ec="goldenrod", ls=":", lw=1.0, zorder=5))
        handles.append(Line2D([], [], marker="*", ls="none", color="gold", mec="black", ms=14, label="goal"))
    if fix:
        ax.plot(fix[0], fix[1], marker="x", ms=10, mew=2, color="tab:red", zorder=9)
        handles.append(Line2D([], [], marker="x", ls="none", color="tab:red", mew=2, ms=9,
                              label=f"localization fix ({fix[0]:.2f}, {fix[1]:.2f}, {fix[2]:.1f} deg)"))
    if world:
        handles += world_legend_handles(world)
    ax.set_aspect("equal")
    if world and world.bounds:
        x0, y0, x1, y1 = world.bounds
        ax.set_xlim(x0 - 0.2, x1 + 0.2)
        ax.set_ylim(y0 - 0.2, y1 + 0.2)
    else:
        ax.autoscale_view()
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(True, ls=":", lw=0.6)
    ax.set_title(title or "Top view and the trajectory (Figure 5.16)")
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.09), ncol=2, fontsize=8, frameon=False)
    fig.tight_layout()
    fig.savefig(out_path, dpi=110, bbox_inches="tight")  # the legend below the axes whole
    plt.close(fig)


def figure_navigation(run, out_path, title):
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.patches import Patch
    from matplotlib.ticker import MultipleLocator

    t = run["t_s"]
    fig, axes = plt.subplots(5, 1, figsize=(9.5, 11), sharex=True,
                             gridspec_kw={"height_ratios": [1.0, 1.2, 1.0, 1.2, 0.6]})
    spans = state_spans(run)
    for ax in axes:
        for state, a, b in spans:
            if state in STATE_COLOURS:
                ax.axvspan(a, b, color=STATE_COLOURS[state], lw=0, zorder=0)
        ax.grid(True, ls=":", lw=0.6)

    ax = axes[0]
    ax.plot(t, run["x_m"], color="tab:blue", label="x")
    ax.plot(t, run["y_m"], color="tab:green", label="y")
    if run.has_truth:
        known = run["pose"] == "known"
        ax.plot(t, np.where(known, run["est_x_m"], np.nan), color="tab:blue", ls="--", lw=0.9, label="x estimated")
        ax.plot(t, np.where(known, run["est_y_m"], np.nan), color="tab:green", ls="--", lw=0.9, label="y estimated")
    ax.set_ylabel("position (m)")
    ax.legend(loc="upper left", fontsize=8, ncol=4)

    ax = axes[1]
    heading = unwrapped_heading(run["theta_deg"])
    ax.plot(t, heading, color="black", lw=1.6, label="theta (heading)")
    ax.plot(t, beside(heading, run["target_deg"]), color="tab:red", ls="--", lw=1.2, label="theta_t* (target, eq. 5.3)")
    ax.plot(t, beside(heading, run["steer_deg"]), color="tab:purple", lw=0.9, alpha=0.8,
            label="theta* (steering, eq. 5.2)")
    ax.set_ylabel("direction (deg, unwrapped)")
    # Ticks at multiples of 90 degrees, at most about eight of them.
    finite = heading[np.isfinite(heading)]
    span = float(np.ptp(finite)) if finite.size else 360.0
    base = 90.0
    while span / base > 8.0:
        base *= 2.0
    ax.yaxis.set_major_locator(MultipleLocator(base))
    ax.legend(loc="best", fontsize=8, ncol=3, framealpha=0.85)

    ax = axes[2]
    ax.plot(t, run["omega_radps"], color="tab:brown", label="omega (rad/s)")
    ax.set_ylabel("omega (rad/s)")
    speed = ax.twinx()
    speed.plot(t, run["v_mps"], color="tab:cyan", label="v (m/s)")
    speed.set_ylabel("v (m/s)")
    lines = ax.get_lines() + speed.get_lines()
    # On the twin axes, which are drawn last: a legend on `ax` would sit under v's line.
    speed.legend(lines, [line.get_label() for line in lines], loc="lower left", fontsize=8, ncol=2, framealpha=0.9)

    ax = axes[3]
    if run.get("sonar_dev_deg") is not None:
        ax.plot(t, run["sonar_dev_deg"], color=CONTROLLER_COLOURS["sonar"], label="Sonar theta_Steer - theta_t*")
        ax.plot(t, run["vision_dev_deg"], color=CONTROLLER_COLOURS["vision"], label="Vision theta_Steer - theta_t*")
    ax.axhline(0.0, color="0.4", lw=0.8)
    ax.set_ylabel("deviation (deg)")
    ax.legend(loc="upper left", fontsize=8, ncol=2)

    ax = axes[4]
    levels = {"none": 0, "sonar": 1, "vision": 2}
    controller = np.array([levels.get(str(c), 0) for c in run["controller"]], dtype=float)
    ax.step(t, controller, where="post", color="black", lw=1.2)
    for name, level in levels.items():
        hit = controller == level
        if np.any(hit):
            ax.scatter(t[hit], controller[hit], s=6, color=CONTROLLER_COLOURS[name], zorder=3)
    ax.set_yticks([0, 1, 2])
    ax.set_yticklabels(["none", "sonar", "vision"])
    ax.set_ylim(-0.5, 2.5)
    ax.set_ylabel("steering")
    ax.set_xlabel("t (s)")
    present = [s for s in STATE_COLOURS if any(span[0] == s for span in spans)]
    if present:
        fig.legend(handles=[Patch(color=STATE_COLOURS[s], label=s) for s in present], loc="lower center",
                   ncol=len(present), fontsize=8, frameon=False, title="mission state", title_fontsize=8)
    fig.suptitle(title or "Parameters of the navigation (Figure 5.17)")
    fig.tight_layout(rect=(0, 0.035, 1, 0.98))
    fig.savefig(out_path, dpi=100)
    plt.close(fig)


def figure_grids(grids, world, run, out_path, title):
    import matplotlib.pyplot as plt
    import numpy as np

    names = [name for name in ("sonar", "vision") if grids.get(name) is not None]
    panels = max(1, len(names))
    fig, axes = plt.subplots(1, panels, figsize=(6.2 * panels, 6.0), squeeze=False)
    image = None
    for k in range(panels):
        ax = axes[0][k]
        if not names:
            ax.text(0.5, 0.5, "no grid files", ha="center", va="center", transform=ax.transAxes)
            ax.set_axis_off()
            continue
        name = names[k]
        grid = grids[name]
        cv = np.where(grid.cv > 0, grid.cv, np.nan)
        image = ax.imshow(cv, extent=grid.extent, origin="upper", cmap="viridis", vmin=0, vmax=grid.certainty_max,
                          interpolation="nearest", zorder=1)
        if world:
            draw_world(ax, world, faint=True)
        if run is not None and run.has_truth:
            ax.plot(run["x_m"], run["y_m"], color="white", lw=2.4, zorder=5)
            ax.plot(run["x_m"], run["y_m"], color="tab:red", lw=1.0, zorder=6, label="trajectory")
        if world and world.bounds:
            x0, y0, x1, y1 = world.bounds
            ax.set_xlim(x0 - 0.3, x1 + 0.3)
            ax.set_ylim(y0 - 0.3, y1 + 0.3)
        ax.set_facecolor("white")
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.grid(True, ls=":", lw=0.5, color="0.6")
        occupied = int(np.count_nonzero(grid.cv > 0))
        ax.set_title(f"{name} grid: {occupied} cells with CV > 0 (max {int(np.nanmax(grid.cv))} of {grid.certainty_max})",
                     fontsize=10)
        bar = fig.colorbar(image, ax=ax, fraction=0.046, pad=0.03)
        bar.set_label("certainty value CV")
    fig.suptitle(title or "The histogram grids after the run (Figure 5.18)")
    fig.tight_layout()
    fig.savefig(out_path, dpi=100)
    plt.close(fig)


# ---- the command line -----------------------------------------------------------------

def main(argv):
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0],
                                     epilog="Writes trajectory.png (Figure 5.16), navigation.png (Figure 5.17) and "
                                            "histogram_grid.png (Figure 5.18).")
    parser.add_argument("run", metavar="RUN", help="a b21r-sim --out directory, or a trace/telemetry CSV")
    parser.add_argument("--trace", metavar="CSV", help="the CSV to plot (default: RUN/trace.csv, else RUN/telemetry.csv)")
    parser.add_argument("--world", metavar="FILE", help="the world file (default: the one the trace names)")
    parser.add_argument("--grid", metavar="PREFIX",
                        help="the grids' prefix, as given to 'grid save' (default: RUN/grid, or the CSV's dir/grid)")
    parser.add_argument("--out", metavar="DIR", help="where the PNG files go (default: RUN's directory)")
    parser.add_argument("--title", help="a title for all three figures")
    parser.add_argument("--quiet", action="store_true", help="print nothing on success")
    args = parser.parse_args(argv)

    if os.path.isdir(args.run):
        run_dir = args.run
        csv_path = args.trace
        if csv_path is None:
            for name in ("trace.csv", "telemetry.csv"):
                if os.path.isfile(os.path.join(run_dir, name)):
                    csv_path = os.path.join(run_dir, name)
                    break
        if csv_path is None:
            raise InputError(f"{run_dir}: no trace.csv or telemetry.csv in the directory")
    elif os.path.isfile(args.run):
        csv_path = args.trace or args.run
        run_dir = os.path.dirname(os.path.abspath(args.run))
    else:
        raise InputError(f"{args.run}: no such file or directory")
    out_dir = args.out or run_dir
    grid_prefix = args.grid or os.path.join(run_dir, "grid")
    for suffix in (".pgm", ".yaml"):
        if grid_prefix.endswith(suffix):
            grid_prefix = grid_prefix[:-len(suffix)]

    try:
        import numpy  # noqa: F401
    except ImportError as error:
        fail(f"cannot import {error.name}: run with Debian's /usr/bin/python3 and install python3-numpy "
             "python3-matplotlib (tools/install-deps.sh)", 1)

    run = Run(csv_path)
    if len(run) == 0:
        raise InputError(f"{csv_path}: no rows")
    world_path = args.world or run.world_from_comments()
    world = None
    if world_path:
        world = World(world_path)
    grids = {}
    for name in ("sonar", "vision"):
        yaml_path = f"{grid_prefix}_{name}.yaml"
        if os.path.isfile(yaml_path):
            grids[name] = Grid(yaml_path)
    # A trace carries no events; the firmware's telemetry beside it does.
    events = list(run.events)
    telemetry_path = os.path.join(os.path.dirname(os.path.abspath(csv_path)), "telemetry.csv")
    if not events and os.path.isfile(telemetry_path) and os.path.abspath(telemetry_path) != os.path.abspath(csv_path):
        events = Run(telemetry_path).events
    run.events = events
    fix = None
    for t_s, kind, text in run.events:
        if kind == "fix":
            match = re.match(r"x=(-?[0-9.]+) y=(-?[0-9.]+) theta=(-?[0-9.]+)", text)
            if match:
                fix = tuple(float(v) for v in match.groups())

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot  # noqa: F401
    except ImportError as error:
        fail(f"cannot import {error.name}: run with Debian's /usr/bin/python3 and install python3-matplotlib "
             "(tools/install-deps.sh)", 1)
    try:
        os.makedirs(out_dir, exist_ok=True)
    except OSError as error:
        fail(f"{out_dir}: cannot create: {error.strerror}", 1)
    outputs = [os.path.join(out_dir, name) for name in ("trajectory.png", "navigation.png", "histogram_grid.png")]
    try:
        figure_trajectory(run, world, fix, outputs[0], args.title)
        figure_navigation(run, outputs[1], args.title)
        figure_grids(grids, world, run, outputs[2], args.title)
    except OSError as error:
        fail(f"cannot write a plot in {out_dir}: {error.strerror}", 1)
    if not args.quiet:
        duration = run["t_s"][-1] - run["t_s"][0]
        print(f"{csv_path}: {len(run)} rows over {duration:.1f} s; "
              f"{len(run.events)} events; grids: {', '.join(grids) or 'none'}")
        for path in outputs:
            print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except InputError as error:
        fail(str(error), 2)
