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
    python3 tools/geos_check.py shapes              # tile collision objects (docs/shapes.md):
        # each in-scope `tile_objects` target of a .tmx map through the CLI with
        # --solid shapes, against GEOS's union of the collision objects its tiles
        # declare, parsed here (ElementTree: tilesets, templates, flips, rotation,
        # ellipses, tiles larger than the grid); the symmetric difference must stay
        # within the lattice rounding (2^-17 tile per vertex) and, for ellipses,
        # the --max-deviation (1/16 px) along their perimeter
    python3 tools/geos_check.py objects             # object layers: each object layer of the
        # in-scope .tmx maps through --objects LAYER --solid shapes, against GEOS's
        # union of its drawn objects and tile objects (offsets, rotation, flips,
        # scaling, capsules, templates), with the same bound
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


# --- tile collision objects (the "shapes" mode) ---------------------------

FLIP_H, FLIP_V, FLIP_D = 0x80000000, 0x40000000, 0x20000000


def _tileset(el, folder):
    """(firstgid, tileset element, the folder its paths are relative to)."""
    import xml.etree.ElementTree as ET
    if el.get("source"):
        path = os.path.join(folder, el.get("source"))
        return int(el.get("firstgid")), ET.parse(path).getroot(), os.path.dirname(path)
    return int(el.get("firstgid")), el, folder


def _object(o, folder):
    """A collision object as a shapely geometry in tile pixels (None: no area),
    and the perimeter of it that is an ellipse."""
    import xml.etree.ElementTree as ET
    from shapely import affinity
    from shapely.geometry import Point
    o, _ = _with_template(o, folder)
    x, y = float(o.get("x", 0)), float(o.get("y", 0))
    w, h = float(o.get("width", 0)), float(o.get("height", 0))
    curve = 0.0
    if o.find("polygon") is not None:
        pts = [tuple(map(float, p.split(","))) for p in o.find("polygon").get("points").split()]
        g = Polygon([(x + a, y + b) for a, b in pts])
    elif o.find("ellipse") is not None:
        g = affinity.scale(Point(0, 0).buffer(1, quad_segs=256), w / 2, h / 2, origin=(0, 0))
        g = affinity.translate(g, x + w / 2, y + h / 2)
        curve = g.length
    elif o.find("capsule") is not None:
        # A rectangle with round ends (along its longer side), inscribed in the box.
        from shapely.geometry import LineString
        r = min(w, h) / 2
        a, b = ((x + r, y + r), (x + w - r, y + r)) if w >= h else ((x + r, y + r), (x + r, y + h - r))
        g = LineString([a, b]).buffer(r, quad_segs=256) if a != b else Point(a).buffer(r, quad_segs=256)
        curve = 2 * 3.14159265 * r
    elif any(o.find(k) is not None for k in ("point", "polyline", "text")) or w <= 0 or h <= 0:
        return None, 0.0
    else:
        g = box(x, y, x + w, y + h)
    if float(o.get("rotation", 0)):
        # y down: a positive angle turns clockwise on screen, about (x, y).
        g = affinity.rotate(g, float(o.get("rotation")), origin=(x, y))
    return g.buffer(0), curve


def _with_template(o, folder):
    """An object with its template's attributes and shape under its own, and
    the template's own tileset if its tile comes from there (else None)."""
    import xml.etree.ElementTree as ET
    if not o.get("template"):
        return o, None
    path = os.path.join(folder, o.get("template"))
    t = ET.parse(path).getroot()
    merged = ET.Element("object", dict(t.find("object").attrib))
    merged.attrib.update({k: v for k, v in o.attrib.items() if k != "template"})
    for c in list(o) if len(list(o)) else list(t.find("object")):
        merged.append(c)
    own = None
    if t.find("tileset") is not None and "gid" not in o.attrib:
        own = _tileset(t.find("tileset"), os.path.dirname(path))
    return merged, own


def _tile_shape(raw, sets):
    """The union of gid `raw`'s tile's collision objects in its own pixels,
    flipped as its flags say (Tiled's order: diagonal, horizontal, vertical),
    the flipped tile's width and height, and its ellipse perimeter; None if
    the tile has no collision objects."""
    from shapely import affinity
    gid = raw & ~(FLIP_H | FLIP_V | FLIP_D) & 0xFFFFFFFF
    first, ts, ts_folder = next(t for t in reversed(sets) if gid >= t[0])
    tile = next((t for t in ts.findall("tile") if int(t.get("id")) == gid - first), None)
    tw, th = int(ts.get("tilewidth")), int(ts.get("tileheight"))
    if tile is not None and tile.find("image") is not None:
        tw, th = int(tile.find("image").get("width")), int(tile.find("image").get("height"))
    group = tile.find("objectgroup") if tile is not None else None
    parts = [_object(o, ts_folder) for o in (group.findall("object") if group is not None else [])]
    parts = [p for p in parts if p[0] is not None]
    if not parts:
        return None
    g = unary_union([p[0] for p in parts])
    bw, bh = tw, th
    if raw & FLIP_D:
        g, bw, bh = affinity.affine_transform(g, [0, 1, 1, 0, 0, 0]), th, tw
    if raw & FLIP_H:
        g = affinity.affine_transform(g, [-1, 0, 0, 1, bw, 0])
    if raw & FLIP_V:
        g = affinity.affine_transform(g, [1, 0, 0, -1, 0, bh])
    return g, bw, bh, sum(p[1] for p in parts)


def _layer_gids(layer):
    import base64
    import gzip
    import struct
    import zlib
    data = layer.find("data")
    if data.findall("chunk"):
        raise ValueError("infinite maps are not handled here")
    enc, comp = data.get("encoding"), data.get("compression")
    if enc == "csv":
        return [int(v) for v in data.text.replace("\n", "").split(",") if v.strip()]
    if enc == "base64":
        raw = base64.b64decode(data.text.strip())
        codecs = {"zlib": zlib.decompress, "gzip": gzip.decompress, None: lambda b: b}
        if comp not in codecs:
            raise ValueError(f"{comp} compression is not handled here")
        raw = codecs[comp](raw)
        return list(struct.unpack("<%dI" % (len(raw) // 4), raw))
    return [int(t.get("gid", 0)) for t in data.findall("tile")]


def declared_shapes(path, layers):
    """GEOS's union of the collision objects the tiles of `layers` ("*": all)
    declare, in map pixels, the length of its ellipse arcs, and the tile size."""
    import xml.etree.ElementTree as ET
    from shapely import affinity
    root = ET.parse(path).getroot()
    folder = os.path.dirname(path)
    mw, mh, width = int(root.get("tilewidth")), int(root.get("tileheight")), int(root.get("width"))
    sets = sorted((_tileset(t, folder) for t in root.findall("tileset")), key=lambda t: t[0])
    placed, curves, cache = [], 0.0, {}
    for layer in root.iter("layer"):
        if layers != "*" and layer.get("name") not in layers:
            continue
        for i, raw in enumerate(_layer_gids(layer)):
            gid = raw & ~(FLIP_H | FLIP_V | FLIP_D) & 0xFFFFFFFF
            if gid == 0:
                continue
            if raw not in cache:
                cache[raw] = _tile_shape(raw, sets)
            if cache[raw] is None:
                continue
            g, _, bh, curve = cache[raw]
            # Bottom-left anchored at the cell's bottom-left corner.
            placed.append(affinity.translate(g, (i % width) * mw, (i // width + 1) * mh - bh))
            curves += curve
    return unary_union(placed), curves, (mw, mh)


def check_shapes(path, layers):
    """Problems of tilepoly's --solid shapes outlines of `layers` against the declared union."""
    import tempfile
    from shapely import affinity
    from shapely.geometry import shape
    want, curves, (mw, mh) = declared_shapes(path, layers)
    problems = []
    for conn in ("4", "8"):
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "g.geojson")
            args = [BIN, path, "--solid", "shapes", "--connectivity", conn, "-o", out]
            for l in ["*"] if layers == "*" else layers:
                args += ["--layer", l]
            r = subprocess.run(args, capture_output=True, text=True)
            if r.returncode:
                return [r.stderr.strip()]
            fc = json.load(open(out))
        got = [shape(f["geometry"]) for f in fc["features"]]
        if not all(g.is_valid for g in got):
            problems.append(f"{conn}: an invalid polygon")
        # GeoJSON is in tiles, y down as the map: to pixels.
        got = affinity.scale(unary_union(got), mw, mh, origin=(0, 0))
        diff = want.symmetric_difference(got).area
        bound = want.length * max(mw, mh) / 2**16 + curves / 16
        print(f"  {conn}-connected: declared {want.area:.2f} px², tilepoly {got.area:.2f}, "
              f"symmetric difference {diff:.4f} px² (bound {bound:.4f})")
        if diff > bound:
            problems.append(f"{conn}: symmetric difference {diff} px² over the bound {bound}")
    return problems


def declared_objects(path, layer_name, tile_layer):
    """GEOS's union of what `--objects layer_name --solid shapes` reads: the
    drawn objects of the object layer (group and layer offsets added) and its
    tile objects whose tile has collision objects (scaled to the object,
    flipped, bottom-left at its position, rotated about it); with the
    collision objects of `tile_layer`'s tiles. Map pixels."""
    import xml.etree.ElementTree as ET
    from shapely import affinity
    root = ET.parse(path).getroot()
    folder = os.path.dirname(path)
    sets = sorted((_tileset(t, folder) for t in root.findall("tileset")), key=lambda t: t[0])
    placed, curves = [], 0.0

    def walk(el, ox, oy):
        nonlocal curves
        for child in el:
            dx, dy = float(child.get("offsetx", 0)), float(child.get("offsety", 0))
            if child.tag == "group":
                walk(child, ox + dx, oy + dy)
            elif child.tag == "objectgroup" and child.get("name") == layer_name:
                for o in child.findall("object"):
                    o, own = _with_template(o, folder)
                    if o.get("gid"):
                        shaped = _tile_shape(int(o.get("gid")), [own] if own else sets)
                        if shaped is None:
                            continue  # no collision objects: not solid under `shapes`
                        g, bw, bh, curve = shaped
                        w, h = float(o.get("width", bw)), float(o.get("height", bh))
                        x, y = float(o.get("x", 0)) + ox + dx, float(o.get("y", 0)) + oy + dy
                        g = affinity.scale(g, w / bw, h / bh, origin=(0, 0))
                        g = affinity.translate(g, x, y - h)
                        if float(o.get("rotation", 0)):
                            g = affinity.rotate(g, float(o.get("rotation")), origin=(x, y))
                        placed.append(g)
                        curves += curve * max(w / bw, h / bh)
                    else:
                        g, curve = _object(o, folder)
                        if g is not None:
                            placed.append(affinity.translate(g, ox + dx, oy + dy))
                            curves += curve

    walk(root, 0.0, 0.0)
    tiles, tile_curves, size = declared_shapes(path, [tile_layer])
    return unary_union(placed + [tiles]), curves + tile_curves, size


def check_objects(path, layer_name, tile_layer):
    """Problems of tilepoly's outlines of an object layer (and a tile layer's
    collision objects) against the declared union."""
    import tempfile
    from shapely import affinity
    from shapely.geometry import shape
    want, curves, (mw, mh) = declared_objects(path, layer_name, tile_layer)
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "g.geojson")
        args = [BIN, path, "--solid", "shapes", "--layer", tile_layer, "--objects", layer_name, "-o", out]
        r = subprocess.run(args, capture_output=True, text=True)
        if r.returncode:
            return [r.stderr.strip()]
        fc = json.load(open(out))
    got = [shape(f["geometry"]) for f in fc["features"]]
    problems = [] if all(g.is_valid for g in got) else ["an invalid polygon"]
    got = affinity.scale(unary_union(got), mw, mh, origin=(0, 0)) if got else Polygon()
    diff = want.symmetric_difference(got).area
    bound = want.length * max(mw, mh) / 2**16 + curves / 16
    print(f"  declared {want.area:.2f} px², tilepoly {got.area:.2f}, "
          f"symmetric difference {diff:.4f} px² (bound {bound:.4f})")
    if diff > bound:
        problems.append(f"symmetric difference {diff} px² over the bound {bound}")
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
                    # The manifest's grids are whole cells: the old rule.
                    "tile_objects": lambda: "shapes:whole",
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
    elif mode == "shapes":
        manifest = json.load(open(os.path.join(ROOT, "testdata/maps/manifest.json")))
        for m in manifest["maps"]:
            if not m["in_scope"] or m["format"] != "tmx":
                continue
            for t in m["targets"]:
                if t["rule"]["kind"] != "tile_objects":
                    continue
                print(t["id"])
                problems = check_shapes(os.path.join(ROOT, "testdata/maps", m["file"]), t["layers"])
                total += 1
                if problems:
                    bad += 1
                    print("MISMATCH", t["id"], problems)
    elif mode == "objects":
        manifest = json.load(open(os.path.join(ROOT, "testdata/maps/manifest.json")))
        for m in manifest["maps"]:
            info = m.get("map", {})
            if not m["in_scope"] or m["format"] != "tmx" or not info.get("object_layers"):
                continue
            if not info.get("tile_layers") or info.get("infinite"):
                continue
            for layer in info["object_layers"]:
                print(m["file"], layer)
                try:
                    problems = check_objects(os.path.join(ROOT, "testdata/maps", m["file"]), layer, info["tile_layers"][0])
                except ValueError as e:
                    print("  skipped:", e)
                    continue
                total += 1
                if problems:
                    bad += 1
                    print("MISMATCH", m["file"], layer, problems)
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
    what = {"maps": "targets", "shapes": "targets", "objects": "object layers", "pieces": "grid × connectivity runs (3 modes each)"}.get(mode, "grids")
    print(f"{total} {what}, {bad} mismatches")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
