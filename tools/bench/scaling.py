#!/usr/bin/env python3
"""How MR-GTAMP's planning time grows with movable objects and robots.

Generates packaging instances (`gtamp generate pa`, 3 goal objects, the rest other objects)
for every pair of --objects and --robots, runs `gtamp bench` on them (ours, one trial at a
time) and writes <out>/scaling.md (success, median and max planning time per cell) and
<out>/scaling.svg (median planning time against movable objects, a line per robot count, log
scale; a cross marks a cell with a failed trial).

    tools/bench/scaling.py --objects 10,20,30,40 --robots 2,4,6,8 --trials 5 --out out/bench/scaling
"""
import argparse
import json
import math
import os
import statistics
import subprocess
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--gtamp", default="build/tools/gtamp")
    ap.add_argument("--objects", default="10,20,30,40", help="movable objects per instance (4..43)")
    ap.add_argument("--robots", default="2,4,6,8", help="arms per instance (2..8)")
    ap.add_argument("--instance-seed", type=int, default=1)
    ap.add_argument("--trials", type=int, default=5)
    ap.add_argument("--timeout", type=float, default=120)
    ap.add_argument("--out", default="out/bench/scaling")
    args = ap.parse_args()
    objects = [int(x) for x in args.objects.split(",")]
    robots = [int(x) for x in args.robots.split(",")]
    inst_dir = os.path.join(args.out, "instances")
    os.makedirs(inst_dir, exist_ok=True)

    files, skipped = [], []
    for r in robots:
        for o in objects:
            path = os.path.join(inst_dir, f"pa{o}_r{r}.json")
            gen = subprocess.run([args.gtamp, "generate", "pa", "--goals", "3", "--others", str(o - 3), "--robots", str(r),
                                  "--seed", str(args.instance_seed), "-o", path], capture_output=True, text=True)
            if gen.returncode != 0:
                skipped.append((o, r, (gen.stderr or gen.stdout).strip().splitlines()[-1]))
                continue
            files.append(path)
    if not files:
        sys.exit("no instance could be generated")
    bench = subprocess.run([args.gtamp, "bench", "--problem", *files, "--planner", "ours", "--trials", str(args.trials),
                            "--timeout", str(args.timeout), "--jobs", "1", "-q", "--out", args.out])
    if bench.returncode != 0:
        sys.exit(f"gtamp bench failed with exit code {bench.returncode}")

    result = json.load(open(os.path.join(args.out, os.path.basename(os.path.normpath(args.out)) + ".json")))
    cells = {}
    for t in result["trials"]:
        name, arms = t["instance"].split("_")  # pa<objects>_r<robots>
        o, r = int(name[2:]), int(arms[1:])
        cells.setdefault((o, r), []).append(t)

    lines = [f"`{' '.join(sys.argv)}`", "",
             f"Packaging, 3 goal objects, instance seed {args.instance_seed}, {args.trials} trials per cell "
             f"(planner seeds 1000 on), timeout {args.timeout:g} s. Planning time: predicates and search to the "
             "first validated plan; the median over all trials, a failed trial counting as the timeout.", "",
             "| movable objects | " + " | ".join(f"{r} arms" for r in robots) + " |",
             "|---|" + "---|" * len(robots)]
    for o in objects:
        row = [str(o)]
        for r in robots:
            ts = cells.get((o, r))
            if not ts:
                row.append("not generated")
                continue
            ok = sum(1 for t in ts if t["success"])
            times = [t["planning_s"] if t["success"] else args.timeout for t in ts]
            row.append(f"{ok}/{len(ts)}, median {statistics.median(times):.2f} s, max {max(times):.2f} s")
        lines.append("| " + " | ".join(row) + " |")
    for o, r, why in skipped:
        lines.append(f"\n{o} objects, {r} arms: {why}")
    open(os.path.join(args.out, "scaling.md"), "w").write("\n".join(lines) + "\n")
    write_svg(os.path.join(args.out, "scaling.svg"), objects, robots, cells, args.timeout)
    print("\n".join(lines))
    print(f"wrote {args.out}/scaling.{{md,svg}}")


def write_svg(path, objects, robots, cells, timeout):
    w, h, left, right, top, bottom = 640, 400, 70, 110, 30, 50
    medians = {k: statistics.median([t["planning_s"] if t["success"] else timeout for t in v]) for k, v in cells.items()}
    lo = 10 ** math.floor(math.log10(max(1e-3, min(medians.values()))))
    hi = 10 ** math.ceil(math.log10(max(medians.values())))
    if hi <= lo:
        hi = lo * 10
    x_min, x_max = min(objects), max(objects)

    def px(o):
        return left + (o - x_min) / max(1, x_max - x_min) * (w - left - right)

    def py(s):
        return top + (math.log10(hi) - math.log10(max(s, lo))) / (math.log10(hi) - math.log10(lo)) * (h - top - bottom)

    colours = ["#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e", "#e6ab02", "#a6761d"]
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="12">',
           f'<rect width="{w}" height="{h}" fill="white"/>',
           f'<text x="{w / 2}" y="18" text-anchor="middle">median planning time (s, log scale) against movable objects</text>']
    decade = lo
    while decade <= hi * 1.0001:
        y = py(decade)
        out.append(f'<line x1="{left}" y1="{y:.1f}" x2="{w - right}" y2="{y:.1f}" stroke="#ddd"/>')
        out.append(f'<text x="{left - 6}" y="{y + 4:.1f}" text-anchor="end">{decade:g}</text>')
        decade *= 10
    for o in objects:
        out.append(f'<text x="{px(o):.1f}" y="{h - bottom + 18}" text-anchor="middle">{o}</text>')
    out.append(f'<text x="{(left + w - right) / 2}" y="{h - 10}" text-anchor="middle">movable objects</text>')
    for i, r in enumerate(robots):
        c = colours[i % len(colours)]
        pts = [(px(o), py(medians[(o, r)]), (o, r)) for o in objects if (o, r) in medians]
        if len(pts) > 1:
            out.append(f'<polyline fill="none" stroke="{c}" stroke-width="2" points="' +
                       " ".join(f"{x:.1f},{y:.1f}" for x, y, _ in pts) + '"/>')
        for x, y, key in pts:
            if all(t["success"] for t in cells[key]):
                out.append(f'<circle cx="{x:.1f}" cy="{y:.1f}" r="3.5" fill="{c}"/>')
            else:
                out.append(f'<path d="M{x - 4:.1f},{y - 4:.1f}L{x + 4:.1f},{y + 4:.1f}M{x - 4:.1f},{y + 4:.1f}L{x + 4:.1f},{y - 4:.1f}" '
                           f'stroke="{c}" stroke-width="2"/>')
        ly = top + 20 + 18 * i
        out.append(f'<line x1="{w - right + 15}" y1="{ly}" x2="{w - right + 35}" y2="{ly}" stroke="{c}" stroke-width="2"/>')
        out.append(f'<text x="{w - right + 40}" y="{ly + 4}">{r} arms</text>')
    out.append("</svg>")
    open(path, "w").write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
