#!/usr/bin/env python3
"""Independent check of tilepoly's 4-connected outlines against GEOS.

Runs the built CLI (target/release/tilepoly) and compares its polygons with
shapely's unary_union of the solid cell squares: OGC validity, topological
equality, polygon and hole counts, identical ring vertex sets (GEOS's
collinear points dropped), and simple rings. Not part of CI (it needs
`pip install shapely`).

    cargo build --release -p tilepoly-cli
    python3 tools/geos_check.py random 400 [SEED]   # random grids up to 24 x 24
    python3 tools/geos_check.py real                # testdata/maps/grids/**/*.txt
    python3 tools/geos_check.py pieces [N] [SEED]   # piece modes on the real grids and N random grids
    python3 tools/geos_check.py maps                # the real maps themselves (Tiled, LDtk):
        # each in-scope manifest target through the CLI with its layers and rule,
        # against the cells of its expected grid, shifted by its origin
"""
import glob
import json
import os
import random
import subprocess
import sys

from shapely.geometry import MultiPolygon, Polygon, box
from shapely.ops import unary_union

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "target", "release", "tilepoly")


def canon(poly):
    """The polygon's rings as sets of corner vertices (collinear points dropped)."""
    rings = []
    for ring in [poly.exterior] + list(poly.interiors):
        pts = list(ring.coords)[:-1]
        n = len(pts)

        def corner(i):
            a, b, c = pts[i - 1], pts[i], pts[(i + 1) % n]
            return (b[0] - a[0]) * (c[1] - b[1]) != (b[1] - a[1]) * (c[0] - b[0])

        rings.append(frozenset(pts[i] for i in range(n) if corner(i)))
    return frozenset(rings)


def check(rows, text, name, extra=(), origin=(0, 0)):
    args = ([BIN, "-"] if text is not None else [BIN, name]) + list(extra)
    out = subprocess.run(args, input=text.encode() if text else None, capture_output=True, check=True).stdout
    maps = json.loads(out)["maps"]
    assert len(maps) == 1, name
    polys = [Polygon(p["outer"], p["holes"]) for p in maps[0]["classes"][0]["polygons"]]
    ours = MultiPolygon(polys)
    ox, oy = origin
    cells = [box(x + ox, y + oy, x + ox + 1, y + oy + 1) for y, r in enumerate(rows) for x, c in enumerate(r) if c == "#"]
    geos = unary_union(cells) if cells else MultiPolygon()
    theirs = [g for g in (geos.geoms if hasattr(geos, "geoms") else [geos]) if not g.is_empty]
    problems = []
    if not ours.is_valid:
        problems.append("not OGC-valid")
    if not (ours.is_empty and geos.is_empty) and not ours.equals(geos):
        problems.append("covers a different area")
    if len(polys) != len(theirs):
        problems.append(f"{len(polys)} polygons, GEOS {len(theirs)}")
    if sorted(len(p.interiors) for p in polys) != sorted(len(p.interiors) for p in theirs):
        problems.append("hole counts differ")
    if set(map(canon, polys)) != set(map(canon, theirs)):
        problems.append("ring vertices differ")
    if any(not r.is_simple for p in polys for r in [p.exterior] + list(p.interiors)):
        problems.append("a ring is not simple")
    return problems


def check_pieces(rows, name, conn):
    """Each piece mode: every piece OGC-valid, convex, under its cap; pieces
    pairwise disjoint (their areas add up to the union's) and their union
    equal to the cells' union."""
    text = "\n".join(rows) + "\n"
    cells = [box(x, y, x + 1, y + 1) for y, r in enumerate(rows) for x, c in enumerate(r) if c == "#"]
    geos = unary_union(cells) if cells else MultiPolygon()
    problems = []
    for mode, cap in (("triangles", 3), ("convex", 8), ("rects", 4)):
        args = [BIN, "-", "--mode", mode, "--connectivity", conn]
        out = subprocess.run(args, input=text.encode(), capture_output=True, check=True).stdout
        pieces = [Polygon(p) for p in json.loads(out)["maps"][0]["classes"][0]["pieces"]]
        for p in pieces:
            if not p.is_valid or p.area == 0:
                problems.append(f"{mode}: invalid piece {p.wkt}")
            elif not p.convex_hull.equals(p):
                problems.append(f"{mode}: not convex {p.wkt}")
            if len(p.exterior.coords) - 1 > cap:
                problems.append(f"{mode}: {len(p.exterior.coords) - 1} vertices > {cap}")
            if mode == "rects" and not p.equals(p.envelope):
                problems.append(f"{mode}: not a rectangle {p.wkt}")
        union = unary_union(pieces) if pieces else MultiPolygon()
        if abs(sum(p.area for p in pieces) - union.area) > 0:
            problems.append(f"{mode}: pieces overlap")
        if not (union.is_empty and geos.is_empty) and not union.equals(geos):
            problems.append(f"{mode}: union differs from the cells")
        if problems:
            break
    return problems


def main():
    mode = sys.argv[1] if len(sys.argv) > 1 else "random"
    bad = total = 0
    if mode == "pieces":
        count = int(sys.argv[2]) if len(sys.argv) > 2 else 200
        random.seed(int(sys.argv[3]) if len(sys.argv) > 3 else 1)
        grids = []
        for f in sorted(glob.glob(os.path.join(ROOT, "testdata/maps/grids/**/*.txt"), recursive=True)):
            grids.append((f, [line for line in open(f).read().split("\n") if line]))
        for i in range(count):
            w, h, p = random.randint(1, 20), random.randint(1, 20), random.uniform(0.2, 0.9)
            grids.append((f"random {i}", ["".join("#" if random.random() < p else "." for _ in range(w)) for _ in range(h)]))
        for name, rows in grids:
            for conn in ("4", "8"):
                problems = check_pieces(rows, name, conn)
                total += 1
                if problems:
                    bad += 1
                    if bad <= 5:
                        print("MISMATCH", name, conn, problems[:3])
    elif mode == "maps":
        manifest = json.load(open(os.path.join(ROOT, "testdata/maps/manifest.json")))
        for m in manifest["maps"]:
            if not m["in_scope"]:
                continue
            for t in m["targets"]:
                layers = [t["layers"]] if isinstance(t["layers"], str) else t["layers"]
                extra = [a for l in layers for a in ("--layer", l)]
                r = t["rule"]
                extra += ["--solid", {
                    "any_nonempty": lambda: "any",
                    "tile_property": lambda: f"property:{r['name']}={str(r['value']).lower()}",
                    "tile_ids": lambda: "gids:" + ",".join(map(str, r["gids"])),
                    "tile_objects": lambda: "shapes",
                    "intgrid": lambda: ",".join(map(str, r["values"])),
                }[r["kind"]]()]
                if m["format"] == "ldtk":
                    extra += ["--level", t["id"].rsplit("/", 1)[1].split(".")[0]]
                if m["format"] == "tiled-json":
                    extra += ["--input-format", "tmj"]
                grid = os.path.join(ROOT, "testdata/maps", t["grid"])
                rows = [line for line in open(grid).read().split("\n") if line]
                problems = check(rows, None, os.path.join(ROOT, "testdata/maps", m["file"]), extra, tuple(t["origin"]))
                total += 1
                if problems:
                    bad += 1
                    print("MISMATCH", t["id"], problems)
    elif mode == "real":
        for f in sorted(glob.glob(os.path.join(ROOT, "testdata/maps/grids/**/*.txt"), recursive=True)):
            rows = [line for line in open(f).read().split("\n") if line]
            problems = check(rows, None, f)
            total += 1
            if problems:
                bad += 1
                print("MISMATCH", f, problems)
    else:
        count = int(sys.argv[2]) if len(sys.argv) > 2 else 300
        random.seed(int(sys.argv[3]) if len(sys.argv) > 3 else 1)
        for _ in range(count):
            w, h, p = random.randint(1, 24), random.randint(1, 24), random.uniform(0.1, 0.9)
            rows = ["".join("#" if random.random() < p else "." for _ in range(w)) for _ in range(h)]
            text = "\n".join(rows) + "\n"
            problems = check(rows, text, "<stdin>")
            total += 1
            if problems:
                bad += 1
                if bad <= 3:
                    print("MISMATCH", problems, "\n" + text)
    what = {"maps": "targets", "pieces": "grid × connectivity runs (3 modes each)"}.get(mode, "grids")
    print(f"{total} {what}, {bad} mismatches")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
