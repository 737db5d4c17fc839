//! Tiled collision objects (a tile's `<objectgroup>` in its tileset, and
//! objects in object layers) as polygons, then on the sub-tile lattice
//! (the contract: `docs/shapes.md`).

use tilepoly::{Point, ShapeError, TileShape, SUBTILE};

/// A Tiled object as collision needs it: its position, rotation (degrees,
/// clockwise on screen, about (x, y)) and shape, in pixels, y down.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Obj {
    pub x: f64,
    pub y: f64,
    pub rotation: f64,
    pub shape: ObjShape,
}

/// An object's shape.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum ObjShape {
    /// A rectangle from (x, y).
    Rect { width: f64, height: f64 },
    /// The ellipse inscribed in that rectangle.
    Ellipse { width: f64, height: f64 },
    /// The capsule (a rectangle with round ends) inscribed in it.
    Capsule { width: f64, height: f64 },
    /// A polygon, points relative to (x, y).
    Polygon(Vec<(f64, f64)>),
    /// What has no area: a point, a polyline, a text (its kind).
    Ignored(&'static str),
}

impl Obj {
    /// From the `tiled` crate's object.
    pub fn of_tiled(o: &tiled::ObjectData) -> Obj {
        use tiled::ObjectShape as S;
        let f = |v: f32| v as f64;
        let shape = match &o.shape {
            S::Rect { width, height } => ObjShape::Rect {
                width: f(*width),
                height: f(*height),
            },
            S::Ellipse { width, height } => ObjShape::Ellipse {
                width: f(*width),
                height: f(*height),
            },
            S::Capsule { width, height } => ObjShape::Capsule {
                width: f(*width),
                height: f(*height),
            },
            S::Polygon { points } => {
                ObjShape::Polygon(points.iter().map(|&(x, y)| (f(x), f(y))).collect())
            }
            S::Polyline { .. } => ObjShape::Ignored("polyline"),
            S::Point(..) => ObjShape::Ignored("point"),
            _ => ObjShape::Ignored("text"),
        };
        Obj {
            x: f(o.x),
            y: f(o.y),
            rotation: f(o.rotation),
            shape,
        }
    }

    /// From a Tiled JSON object (`.tmj`, `.tsj`).
    pub fn of_json(v: &serde_json::Value) -> Obj {
        let num = |k: &str| v.get(k).and_then(serde_json::Value::as_f64).unwrap_or(0.0);
        let flag = |k: &str| {
            v.get(k)
                .and_then(serde_json::Value::as_bool)
                .unwrap_or(false)
        };
        let (width, height) = (num("width"), num("height"));
        let shape = if let Some(points) = v.get("polygon").and_then(|p| p.as_array()) {
            ObjShape::Polygon(
                points
                    .iter()
                    .map(|p| {
                        let c =
                            |k: &str| p.get(k).and_then(serde_json::Value::as_f64).unwrap_or(0.0);
                        (c("x"), c("y"))
                    })
                    .collect(),
            )
        } else if v.get("polyline").is_some() {
            ObjShape::Ignored("polyline")
        } else if flag("point") {
            ObjShape::Ignored("point")
        } else if v.get("text").is_some() {
            ObjShape::Ignored("text")
        } else if v.get("template").is_some() {
            ObjShape::Ignored("template (in a JSON tileset of an XML map: not read)")
        } else if flag("ellipse") {
            ObjShape::Ellipse { width, height }
        } else if flag("capsule") {
            ObjShape::Capsule { width, height }
        } else {
            ObjShape::Rect { width, height }
        };
        Obj {
            x: num("x"),
            y: num("y"),
            rotation: num("rotation"),
            shape,
        }
    }

    /// Its outline in pixels (ellipses and capsules as polygons whose
    /// vertices lie on the curve, no point of the curve further than
    /// `max_deviation` pixels from them); `None` if it has no area kind.
    pub fn ring(&self, max_deviation: f64) -> Option<Vec<(f64, f64)>> {
        let local: Vec<(f64, f64)> = match &self.shape {
            ObjShape::Rect {
                width: w,
                height: h,
            } => vec![(0.0, 0.0), (*w, 0.0), (*w, *h), (0.0, *h)],
            ObjShape::Ellipse {
                width: w,
                height: h,
            } => {
                let (rx, ry) = (w / 2.0, h / 2.0);
                let n = segments(rx.max(ry), max_deviation);
                (0..n)
                    .map(|k| {
                        let a = std::f64::consts::TAU * k as f64 / n as f64;
                        (rx + rx * a.cos(), ry + ry * a.sin())
                    })
                    .collect()
            }
            ObjShape::Capsule {
                width: w,
                height: h,
            } => capsule(*w, *h, max_deviation),
            ObjShape::Polygon(points) => points.clone(),
            ObjShape::Ignored(_) => return None,
        };
        let (s, c) = self.rotation.to_radians().sin_cos();
        let rotate = self.rotation != 0.0;
        Some(
            local
                .into_iter()
                .map(|(x, y)| {
                    let (x, y) = if rotate {
                        (x * c - y * s, x * s + y * c)
                    } else {
                        (x, y)
                    };
                    (self.x + x, self.y + y)
                })
                .collect(),
        )
    }
}

/// The outline of an object of an object layer in map pixels: its own
/// shape; for a tile object (drawn with its bottom-left corner at the
/// object's position, scaled to the object's size, flipped, then rotated
/// about that corner) its tile's collision objects, or the tile's rectangle
/// if it has none. `None` for an object without area.
pub(crate) fn object_rings(
    o: &Obj,
    tile: Option<(&[Obj], (f64, f64))>,
    flips: (bool, bool, bool),
    max_deviation: f64,
) -> Option<Vec<Vec<(f64, f64)>>> {
    let Some((objects, (tw, th))) = tile else {
        return o.ring(max_deviation).map(|r| vec![r]);
    };
    let (w, h) = match o.shape {
        ObjShape::Rect { width, height } if width > 0.0 && height > 0.0 => (width, height),
        _ => (tw, th),
    };
    let (h_, v_, d_) = flips;
    let (ftw, fth) = if d_ { (th, tw) } else { (tw, th) };
    let (sx, sy) = (
        w / ftw.max(f64::MIN_POSITIVE),
        h / fth.max(f64::MIN_POSITIVE),
    );
    let (s, c) = o.rotation.to_radians().sin_cos();
    // A point in the flipped tile's pixels → map pixels.
    let place = |(x, y): (f64, f64)| {
        let (x, y) = if d_ { (y, x) } else { (x, y) };
        let x = if h_ { ftw - x } else { x };
        let y = if v_ { fth - y } else { y };
        let (x, y) = (x * sx, y * sy - h);
        (o.x + x * c - y * s, o.y + x * s + y * c)
    };
    let rings: Vec<Vec<(f64, f64)>> = if objects.is_empty() {
        vec![[(0.0, 0.0), (ftw, 0.0), (ftw, fth), (0.0, fth)]
            .map(place)
            .to_vec()]
    } else {
        objects
            .iter()
            .filter_map(|t| t.ring(max_deviation))
            .map(|r| r.into_iter().map(place).collect())
            .collect()
    };
    (!rings.is_empty()).then_some(rings)
}

/// Segments of a full circle of radius `r` whose chords stay within `d` of it.
fn segments(r: f64, d: f64) -> usize {
    // NaN sizes fall through to the minimum too.
    if r.is_nan() || d.is_nan() || r <= 0.0 || d <= 0.0 || d >= r {
        return 8;
    }
    let n = std::f64::consts::PI / (1.0 - d / r).acos();
    (n.ceil() as usize).clamp(8, 1024)
}

/// A capsule inscribed in w × h: semicircles on the short sides.
fn capsule(w: f64, h: f64, d: f64) -> Vec<(f64, f64)> {
    let r = w.min(h) / 2.0;
    let n = segments(r, d).div_ceil(2).max(4);
    let arc = |cx: f64, cy: f64, from: f64| {
        (0..=n).map(move |k| {
            let a = from + std::f64::consts::PI * k as f64 / n as f64;
            (cx + r * a.cos(), cy + r * a.sin())
        })
    };
    use std::f64::consts::FRAC_PI_2 as Q;
    if w >= h {
        // Right end from the top (−90°) down, then the left end from the bottom.
        arc(w - r, r, -Q).chain(arc(r, r, Q)).collect()
    } else {
        arc(r, h - r, 0.0).chain(arc(r, r, 2.0 * Q)).collect()
    }
}

/// Pixel rings → a cell's shape on the sub-tile lattice.
///
/// `tile` is the tile's own size in pixels (its image, or the tileset's
/// tile size) and `cell` the map's; a tile is drawn with its bottom-left
/// corner on its cell's (Tiled's rule for tiles larger than the grid), after
/// its flips: diagonal first (x and y swapped, and the tile's size with them),
/// then horizontal, then vertical, each within the tile. Every point is
/// rounded to the nearest lattice point (it moves at most 2^-17 of a tile).
pub(crate) fn tile_shape(
    rings: &[Vec<(f64, f64)>],
    tile: (f64, f64),
    cell: (u32, u32),
    (h, v, d): (bool, bool, bool),
) -> Result<TileShape, ShapeError> {
    let (mut tw, mut th) = tile;
    if d {
        (tw, th) = (th, tw);
    }
    let (cw, ch) = (cell.0.max(1) as f64, cell.1.max(1) as f64);
    let lattice = |(x, y): (f64, f64)| {
        let (x, y) = if d { (y, x) } else { (x, y) };
        let x = if h { tw - x } else { x };
        let y = if v { th - y } else { y };
        // Bottom-left anchored: the tile's top is th − ch above the cell's.
        to_lattice(x / cw, (y + ch - th) / ch)
    };
    let rings = rings
        .iter()
        .map(|r| {
            r.iter()
                .map(|&p| lattice(p))
                .collect::<Option<Vec<Point>>>()
        })
        .collect::<Option<Vec<_>>>()
        .ok_or(ShapeError::TooFar(Point::new(i32::MAX, i32::MAX)))?;
    TileShape::new(rings)
}

/// A point in tiles → the nearest lattice point; `None` past what fits (the
/// shape is then refused as too far).
pub(crate) fn to_lattice(x: f64, y: f64) -> Option<Point> {
    let u = SUBTILE as f64;
    let (x, y) = ((x * u).round(), (y * u).round());
    let lim = (1u64 << 30) as f64;
    (x.abs() < lim && y.abs() < lim).then(|| Point::new(x as i32, y as i32))
}

#[cfg(test)]
mod tests {
    use super::*;
    use tilepoly::{BuiltinShape, Corner};

    fn obj(shape: ObjShape) -> Obj {
        Obj {
            x: 0.0,
            y: 0.0,
            rotation: 0.0,
            shape,
        }
    }

    #[test]
    fn a_polygon_tile_object_is_a_built_in_shape_under_every_flip() {
        // A 16-px tile whose object is the bottom-right 45° slope.
        let slope = obj(ObjShape::Polygon(vec![
            (16.0, 0.0),
            (16.0, 16.0),
            (0.0, 16.0),
        ]));
        let ring = slope.ring(0.1).unwrap();
        let s = tile_shape(
            std::slice::from_ref(&ring),
            (16.0, 16.0),
            (16, 16),
            (false, false, false),
        )
        .unwrap();
        assert_eq!(s, BuiltinShape::Slope45(Corner::BottomRight).shape());
        for f in 0..8 {
            let (h, v, d) = (f & 1 != 0, f & 2 != 0, f & 4 != 0);
            let t = tile_shape(
                std::slice::from_ref(&ring),
                (16.0, 16.0),
                (16, 16),
                (h, v, d),
            )
            .unwrap();
            assert_eq!(t, s.flipped(h, v, d), "flags {f}");
        }
    }

    #[test]
    fn a_tile_taller_than_its_cell_reaches_up_from_the_bottom_left() {
        // A 16 × 32 tile on a 16 × 16 grid, its object the whole tile.
        let r = obj(ObjShape::Rect {
            width: 16.0,
            height: 32.0,
        })
        .ring(0.1)
        .unwrap();
        let s = tile_shape(&[r], (16.0, 32.0), (16, 16), (false, false, false)).unwrap();
        let u = SUBTILE;
        assert_eq!(
            s.rings()[0],
            [
                Point::new(0, -u),
                Point::new(u, -u),
                Point::new(u, u),
                Point::new(0, u)
            ]
        );
    }

    #[test]
    fn rotation_is_clockwise_about_the_object_position() {
        let r = Obj {
            x: 8.0,
            y: 0.0,
            rotation: 90.0,
            shape: ObjShape::Rect {
                width: 8.0,
                height: 4.0,
            },
        };
        let ring: Vec<(i64, i64)> = r
            .ring(0.1)
            .unwrap()
            .iter()
            .map(|&(x, y)| (x.round() as i64, y.round() as i64))
            .collect();
        assert_eq!(ring, [(8, 0), (8, 8), (4, 8), (4, 0)]);
    }

    #[test]
    fn ellipses_keep_within_the_deviation() {
        for d in [0.01, 0.1, 1.0] {
            let e = obj(ObjShape::Ellipse {
                width: 32.0,
                height: 32.0,
            })
            .ring(d)
            .unwrap();
            let n = e.len();
            for i in 0..n {
                let (a, b) = (e[i], e[(i + 1) % n]);
                let mid = ((a.0 + b.0) / 2.0 - 16.0, (a.1 + b.1) / 2.0 - 16.0);
                let sag = 16.0 - (mid.0 * mid.0 + mid.1 * mid.1).sqrt();
                assert!(sag <= d + 1e-9, "deviation {sag} over {d}");
            }
        }
        assert_eq!(obj(ObjShape::Ignored("point")).ring(0.1), None);
        let c = obj(ObjShape::Capsule {
            width: 32.0,
            height: 16.0,
        })
        .ring(0.1)
        .unwrap();
        assert!(c.iter().all(
            |&(x, y)| (-1e-9..=32.0 + 1e-9).contains(&x) && (-1e-9..=16.0 + 1e-9).contains(&y)
        ));
    }
}
