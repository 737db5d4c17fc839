//! Seeded map generators: the kinds the benchmarks and property tests use.

use tilepoly::Grid;

/// SplitMix64: a tiny, seeded, portable generator (same maps on every machine).
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// True with probability `p`.
    pub fn chance(&mut self, p: f64) -> bool {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64) < p
    }

    /// A number in `0..n` (n > 0).
    pub fn below(&mut self, n: u32) -> u32 {
        (((self.next_u64() >> 32) * n as u64) >> 32) as u32
    }
}

/// The generated map kinds of the benchmarks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MapKind {
    /// Each cell solid with p = 0.5.
    Noise,
    /// Cellular-automaton caves.
    Caves,
    /// Sparse platforms and rooms.
    Platformer,
    /// Every cell solid.
    Solid,
    /// A checkerboard.
    Checker,
}

impl MapKind {
    /// Every kind.
    pub const ALL: [MapKind; 5] = [
        MapKind::Noise,
        MapKind::Caves,
        MapKind::Platformer,
        MapKind::Solid,
        MapKind::Checker,
    ];

    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            MapKind::Noise => "noise",
            MapKind::Caves => "caves",
            MapKind::Platformer => "platformer",
            MapKind::Solid => "solid",
            MapKind::Checker => "checker",
        }
    }

    /// A `w × h` map of this kind.
    pub fn generate(self, w: u32, h: u32, seed: u64) -> Grid {
        match self {
            MapKind::Noise => noise(w, h, 0.5, seed),
            MapKind::Caves => caves(w, h, seed),
            MapKind::Platformer => platformer(w, h, seed),
            MapKind::Solid => solid(w, h),
            MapKind::Checker => checker(w, h),
        }
    }
}

/// Each cell solid with probability `p`.
pub fn noise(w: u32, h: u32, p: f64, seed: u64) -> Grid {
    let mut rng = Rng::new(seed);
    Grid::from_fn(w, h, |_, _| rng.chance(p)).unwrap()
}

/// Caves: 45 % noise smoothed by four rounds of the 4-5 rule (a cell becomes
/// solid with five or more solid cells among its 3 × 3 block; outside is solid).
pub fn caves(w: u32, h: u32, seed: u64) -> Grid {
    let mut rng = Rng::new(seed);
    let (wu, hu) = (w as usize, h as usize);
    let mut cells: Vec<u8> = (0..wu * hu).map(|_| rng.chance(0.45) as u8).collect();
    let mut next = vec![0u8; cells.len()];
    for _ in 0..4 {
        for y in 0..hu {
            for x in 0..wu {
                let mut n = 0;
                for dy in -1i64..=1 {
                    for dx in -1i64..=1 {
                        let (xx, yy) = (x as i64 + dx, y as i64 + dy);
                        n += if xx < 0 || yy < 0 || xx >= w as i64 || yy >= h as i64 {
                            1
                        } else {
                            cells[yy as usize * wu + xx as usize]
                        };
                    }
                }
                next[y * wu + x] = (n >= 5) as u8;
            }
        }
        std::mem::swap(&mut cells, &mut next);
    }
    Grid::from_bytes(w, h, &cells).unwrap()
}

/// A platformer level: a solid border and floor, then sparse one-tile-thick
/// platforms and hollow rooms (about one per 256 cells).
pub fn platformer(w: u32, h: u32, seed: u64) -> Grid {
    let mut rng = Rng::new(seed);
    let mut g = Grid::new(w, h).unwrap();
    if w == 0 || h == 0 {
        return g;
    }
    for x in 0..w {
        g.set(x, 0, true).expect("inside the grid");
        g.set(x, h - 1, true).expect("inside the grid");
        if h > 2 {
            g.set(x, h - 2, true).expect("inside the grid");
        }
    }
    for y in 0..h {
        g.set(0, y, true).expect("inside the grid");
        g.set(w - 1, y, true).expect("inside the grid");
    }
    let n = (w as u64 * h as u64 / 256).max(1);
    for _ in 0..n {
        let (x, y) = (rng.below(w), rng.below(h));
        if rng.chance(0.7) {
            let len = 3 + rng.below(10);
            for dx in 0..len.min(w - x) {
                g.set(x + dx, y, true).expect("inside the grid");
            }
        } else {
            let (rw, rh) = (4 + rng.below(8), 3 + rng.below(6));
            for dy in 0..rh.min(h - y) {
                for dx in 0..rw.min(w - x) {
                    let edge = dy == 0 || dx == 0 || dy == rh - 1 || dx == rw - 1;
                    if edge {
                        g.set(x + dx, y + dy, true).expect("inside the grid");
                    }
                }
            }
        }
    }
    g
}

/// Every cell solid.
pub fn solid(w: u32, h: u32) -> Grid {
    Grid::from_fn(w, h, |_, _| true).unwrap()
}

/// A checkerboard, solid where x + y is even.
pub fn checker(w: u32, h: u32) -> Grid {
    Grid::from_fn(w, h, |x, y| (x + y) % 2 == 0).unwrap()
}
