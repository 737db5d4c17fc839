//! The grid: W × H solid/empty cells in bit-packed rows.

use std::fmt;

/// A W × H grid of solid or empty cells, stored as bit-packed rows.
///
/// Row 0 is at the top, column 0 at the left; cell (x, y) covers the lattice
/// square [x, x+1] × [y, y+1]. Each row is a run of `u64` words, bit `x % 64`
/// of word `x / 64` holding cell x; bits past the width are always zero.
///
/// Constructing a grid is the fallible step (sizes are checked); every stage
/// after it is total.
///
/// # Examples
///
/// ```
/// use tilepoly::Grid;
///
/// let grid = Grid::from_fn(3, 2, |x, y| x == y)?;
/// assert!(grid.get(0, 0) && grid.get(1, 1) && !grid.get(2, 1));
/// assert_eq!(grid.count_solid(), 2);
/// # Ok::<(), tilepoly::GridError>(())
/// ```
#[derive(Clone, PartialEq, Eq, Hash)]
pub struct Grid {
    width: u32,
    height: u32,
    words_per_row: usize,
    bits: Vec<u64>,
}

/// Why a grid could not be built.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum GridError {
    /// A side is longer than [`Grid::MAX_SIDE`], or the cell count exceeds [`Grid::MAX_CELLS`].
    TooLarge {
        /// Requested width in cells.
        width: u64,
        /// Requested height in cells.
        height: u64,
    },
    /// The cell slice does not hold `width × height` entries.
    LengthMismatch {
        /// `width × height`.
        expected: u64,
        /// The slice length given.
        actual: u64,
    },
    /// A cell outside the grid.
    OutOfBounds {
        /// Its column.
        x: u32,
        /// Its row.
        y: u32,
        /// The grid's width.
        width: u32,
        /// The grid's height.
        height: u32,
    },
}

impl fmt::Display for GridError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GridError::TooLarge { width, height } => write!(
                f,
                "a {width} × {height} grid is too large (sides up to {} cells, at most {} cells in all)",
                Grid::MAX_SIDE,
                Grid::MAX_CELLS
            ),
            GridError::LengthMismatch { expected, actual } => {
                write!(f, "expected {expected} cells, got {actual}")
            }
            GridError::OutOfBounds {
                x,
                y,
                width,
                height,
            } => write!(f, "cell ({x}, {y}) is outside the {width} × {height} grid"),
        }
    }
}

impl std::error::Error for GridError {}

impl Grid {
    /// Longest side, in cells: 2^24. Lattice coordinates up to this fit `i32`
    /// with room to spare, and twice an area fits `i64`.
    pub const MAX_SIDE: u32 = 1 << 24;
    /// Most cells in one grid: 2^30 (128 MiB of bits). This bounds the number of
    /// outline vertices below 2^32, so the tracer indexes them with `u32`.
    pub const MAX_CELLS: u64 = 1 << 30;

    /// An all-empty `width × height` grid.
    ///
    /// # Errors
    ///
    /// [`GridError::TooLarge`] past [`Grid::MAX_SIDE`] or [`Grid::MAX_CELLS`].
    ///
    /// # Examples
    ///
    /// ```
    /// let grid = tilepoly::Grid::new(4, 4)?;
    /// assert_eq!(grid.count_solid(), 0);
    /// # Ok::<(), tilepoly::GridError>(())
    /// ```
    pub fn new(width: u32, height: u32) -> Result<Grid, GridError> {
        Self::check_size(width as u64, height as u64)?;
        let words_per_row = (width as usize).div_ceil(64);
        Ok(Grid {
            width,
            height,
            words_per_row,
            bits: vec![0; words_per_row * height as usize],
        })
    }

    /// Checks that a `width × height` grid may be built, before anything is allocated.
    ///
    /// # Errors
    ///
    /// [`GridError::TooLarge`] past [`Grid::MAX_SIDE`] or [`Grid::MAX_CELLS`].
    ///
    /// # Examples
    ///
    /// ```
    /// assert!(tilepoly::Grid::check_size(1 << 20, 512).is_ok());
    /// assert!(tilepoly::Grid::check_size(100_000_000, 100_000_000).is_err());
    /// ```
    pub fn check_size(width: u64, height: u64) -> Result<(), GridError> {
        if width > Self::MAX_SIDE as u64
            || height > Self::MAX_SIDE as u64
            || width * height > Self::MAX_CELLS
        {
            return Err(GridError::TooLarge { width, height });
        }
        Ok(())
    }

    /// A grid whose cell (x, y) is `f(x, y)`.
    ///
    /// # Errors
    ///
    /// As [`Grid::new`].
    ///
    /// # Examples
    ///
    /// ```
    /// let checker = tilepoly::Grid::from_fn(8, 8, |x, y| (x + y) % 2 == 0)?;
    /// assert_eq!(checker.count_solid(), 32);
    /// # Ok::<(), tilepoly::GridError>(())
    /// ```
    pub fn from_fn(
        width: u32,
        height: u32,
        mut f: impl FnMut(u32, u32) -> bool,
    ) -> Result<Grid, GridError> {
        let mut grid = Grid::new(width, height)?;
        for y in 0..height {
            let row = grid.row_mut(y);
            for x in 0..width {
                if f(x, y) {
                    row[(x / 64) as usize] |= 1 << (x % 64);
                }
            }
        }
        Ok(grid)
    }

    /// A grid from row-major booleans (`true` is solid).
    ///
    /// # Errors
    ///
    /// [`GridError::LengthMismatch`] if `cells.len() != width × height`, else as [`Grid::new`].
    ///
    /// # Examples
    ///
    /// ```
    /// let grid = tilepoly::Grid::from_bools(2, 1, &[true, false])?;
    /// assert!(grid.get(0, 0) && !grid.get(1, 0));
    /// # Ok::<(), tilepoly::GridError>(())
    /// ```
    pub fn from_bools(width: u32, height: u32, cells: &[bool]) -> Result<Grid, GridError> {
        Self::check_len(width, height, cells.len())?;
        let mut grid = Grid::new(width, height)?;
        if width > 0 {
            for (y, row) in cells.chunks_exact(width as usize).enumerate() {
                pack_row(row, grid.row_mut(y as u32), |c| {
                    u64::from_le_bytes((*c).map(u8::from))
                });
            }
        }
        Ok(grid)
    }

    /// A grid from row-major bytes: any non-zero byte is solid.
    ///
    /// # Errors
    ///
    /// [`GridError::LengthMismatch`] if `cells.len() != width × height`, else as [`Grid::new`].
    ///
    /// # Examples
    ///
    /// ```
    /// let grid = tilepoly::Grid::from_bytes(3, 1, &[0, 7, 1])?;
    /// assert_eq!(grid.count_solid(), 2);
    /// # Ok::<(), tilepoly::GridError>(())
    /// ```
    pub fn from_bytes(width: u32, height: u32, cells: &[u8]) -> Result<Grid, GridError> {
        Self::check_len(width, height, cells.len())?;
        let mut grid = Grid::new(width, height)?;
        if width > 0 {
            for (y, row) in cells.chunks_exact(width as usize).enumerate() {
                pack_row(row, grid.row_mut(y as u32), |c| {
                    nonzero_bytes(u64::from_le_bytes(*c))
                });
            }
        }
        Ok(grid)
    }

    fn check_len(width: u32, height: u32, len: usize) -> Result<(), GridError> {
        Self::check_size(width as u64, height as u64)?;
        let expected = width as u64 * height as u64;
        if len as u64 != expected {
            return Err(GridError::LengthMismatch {
                expected,
                actual: len as u64,
            });
        }
        Ok(())
    }

    /// Width in cells.
    #[inline]
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in cells.
    #[inline]
    pub fn height(&self) -> u32 {
        self.height
    }

    /// `u64` words per row: `ceil(width / 64)`.
    #[inline]
    pub(crate) fn words_per_row(&self) -> usize {
        self.words_per_row
    }

    /// Whether cell (x, y) is solid; cells outside the grid are empty.
    ///
    /// # Examples
    ///
    /// ```
    /// let grid = tilepoly::Grid::from_fn(2, 2, |_, _| true)?;
    /// assert!(grid.get(1, 1));
    /// assert!(!grid.get(2, 0)); // outside
    /// # Ok::<(), tilepoly::GridError>(())
    /// ```
    #[inline]
    pub fn get(&self, x: u32, y: u32) -> bool {
        x < self.width && y < self.height && self.row(y)[(x / 64) as usize] >> (x % 64) & 1 == 1
    }

    /// Like [`Grid::get`] for signed coordinates (negative is outside, so empty).
    #[inline]
    pub fn get_i(&self, x: i64, y: i64) -> bool {
        x >= 0
            && y >= 0
            && x <= u32::MAX as i64
            && y <= u32::MAX as i64
            && self.get(x as u32, y as u32)
    }

    /// Sets cell (x, y).
    ///
    /// # Errors
    ///
    /// [`GridError::OutOfBounds`] if (x, y) is outside the grid (nothing changes).
    ///
    /// # Examples
    ///
    /// ```
    /// let mut grid = tilepoly::Grid::new(3, 3)?;
    /// grid.set(1, 2, true)?;
    /// assert!(grid.get(1, 2));
    /// assert!(grid.set(3, 0, true).is_err());
    /// # Ok::<(), tilepoly::GridError>(())
    /// ```
    pub fn set(&mut self, x: u32, y: u32, solid: bool) -> Result<(), GridError> {
        if x >= self.width || y >= self.height {
            return Err(GridError::OutOfBounds {
                x,
                y,
                width: self.width,
                height: self.height,
            });
        }
        let word = &mut self.row_mut(y)[(x / 64) as usize];
        let bit = 1u64 << (x % 64);
        if solid {
            *word |= bit;
        } else {
            *word &= !bit;
        }
        Ok(())
    }

    /// Sets row `y` at once: cell x is solid where `solid(x)` says, 64 cells
    /// packed into a word before it is stored (what the readers use, one row
    /// at a time).
    ///
    /// # Errors
    ///
    /// [`GridError::OutOfBounds`] for a row past the height.
    ///
    /// # Examples
    ///
    /// ```
    /// let mut grid = tilepoly::Grid::new(3, 2)?;
    /// grid.set_row(1, |x| x != 1)?;
    /// assert_eq!((grid.row(0), grid.row(1)), (&[0][..], &[0b101][..]));
    /// assert!(grid.set_row(2, |_| true).is_err());
    /// # Ok::<(), tilepoly::GridError>(())
    /// ```
    pub fn set_row(&mut self, y: u32, mut solid: impl FnMut(u32) -> bool) -> Result<(), GridError> {
        if y >= self.height {
            return Err(GridError::OutOfBounds {
                x: 0,
                y,
                width: self.width,
                height: self.height,
            });
        }
        let width = self.width;
        for (i, word) in self.row_mut(y).iter_mut().enumerate() {
            let x0 = i as u32 * 64;
            let n = (width - x0).min(64);
            let mut w = 0u64;
            for b in 0..n {
                w |= (solid(x0 + b) as u64) << b;
            }
            *word = w;
        }
        Ok(())
    }

    /// Sets row `y` from packed words, as [`Grid::row`] gives them: cell x is
    /// bit `x % 64` of `words[x / 64]`; bits past the width are ignored. For
    /// readers whose input is already one bit per cell (1-bit images).
    ///
    /// # Errors
    ///
    /// [`GridError::OutOfBounds`] if `y` is past the last row;
    /// [`GridError::LengthMismatch`] if `words` is not as long as a [`Grid::row`].
    ///
    /// # Examples
    ///
    /// ```
    /// let mut grid = tilepoly::Grid::new(3, 1)?;
    /// grid.set_row_bits(0, &[u64::MAX])?;
    /// assert_eq!(grid.row(0), &[0b111]);
    /// # Ok::<(), tilepoly::GridError>(())
    /// ```
    pub fn set_row_bits(&mut self, y: u32, words: &[u64]) -> Result<(), GridError> {
        if y >= self.height {
            return Err(GridError::OutOfBounds {
                x: 0,
                y,
                width: self.width,
                height: self.height,
            });
        }
        if words.len() != self.words_per_row {
            return Err(GridError::LengthMismatch {
                expected: self.words_per_row as u64,
                actual: words.len() as u64,
            });
        }
        let tail = self.width % 64;
        let row = self.row_mut(y);
        row.copy_from_slice(words);
        if tail != 0 {
            if let Some(last) = row.last_mut() {
                *last &= (1u64 << tail) - 1;
            }
        }
        Ok(())
    }

    /// Sets row `y` from one byte per cell: cell x is solid iff `cells[x] == value`.
    /// A reader that knows each cell's class (a byte) packs each class's grid
    /// with this, 64 cells at a time without a call per cell.
    ///
    /// # Errors
    ///
    /// [`GridError::OutOfBounds`] if `y` is past the last row;
    /// [`GridError::LengthMismatch`] if `cells.len()` is not the width.
    ///
    /// # Examples
    ///
    /// ```
    /// let mut grid = tilepoly::Grid::new(4, 1)?;
    /// grid.set_row_eq(0, &[2, 1, 2, 0], 2)?;
    /// assert_eq!(grid.row(0), &[0b0101]);
    /// # Ok::<(), tilepoly::GridError>(())
    /// ```
    pub fn set_row_eq(&mut self, y: u32, cells: &[u8], value: u8) -> Result<(), GridError> {
        if y >= self.height {
            return Err(GridError::OutOfBounds {
                x: 0,
                y,
                width: self.width,
                height: self.height,
            });
        }
        if cells.len() as u64 != self.width as u64 {
            return Err(GridError::LengthMismatch {
                expected: self.width as u64,
                actual: cells.len() as u64,
            });
        }
        let splat = u64::from_le_bytes([value; 8]);
        let out = self.row_mut(y);
        out.fill(0);
        pack_row(cells, out, |c| {
            nonzero_bytes(u64::from_le_bytes(*c) ^ splat) ^ 0x0101_0101_0101_0101
        });
        Ok(())
    }

    /// The packed words of row `y` (bits past the width are zero).
    ///
    /// # Examples
    ///
    /// ```
    /// let grid = tilepoly::Grid::from_fn(3, 1, |x, _| x != 1)?;
    /// assert_eq!(grid.row(0), &[0b101]);
    /// # Ok::<(), tilepoly::GridError>(())
    /// ```
    #[inline]
    pub fn row(&self, y: u32) -> &[u64] {
        let start = y as usize * self.words_per_row;
        &self.bits[start..start + self.words_per_row]
    }

    /// The packed words of row `y`, mutable. Keep bits past the width zero.
    fn row_mut(&mut self, y: u32) -> &mut [u64] {
        let start = y as usize * self.words_per_row;
        &mut self.bits[start..start + self.words_per_row]
    }

    /// The `width × height` window of this grid whose cell (0, 0) is cell
    /// (x, y) here; cells past this grid's edge are empty. Copies 64 cells a word.
    ///
    /// # Errors
    ///
    /// As [`Grid::new`] for the window's size.
    ///
    /// # Examples
    ///
    /// ```
    /// let grid = tilepoly::Grid::from_fn(100, 3, |x, y| x == 70 && y == 1)?;
    /// let window = grid.crop(65, 1, 10, 4)?;
    /// assert!(window.get(5, 0));
    /// assert_eq!(window.count_solid(), 1);
    /// # Ok::<(), tilepoly::GridError>(())
    /// ```
    pub fn crop(&self, x: u32, y: u32, width: u32, height: u32) -> Result<Grid, GridError> {
        let mut out = Grid::new(width, height)?;
        self.crop_into(x, y, &mut out);
        Ok(out)
    }

    /// [`Grid::crop`] into `out`, a grid of the window's size, reusing its
    /// words (a live map's chunks, `live.rs`).
    pub(crate) fn crop_into(&self, x: u32, y: u32, out: &mut Grid) {
        let (width, height) = (out.width, out.height);
        let inside = x as u64 + width as u64 <= self.width as u64
            && y as u64 + height as u64 <= self.height as u64;
        if width <= 64 && inside {
            // One word per row (a live map's chunks): two reads, a shift, a mask.
            let (shift, first) = (x % 64, (x / 64) as usize);
            let mask = if width == 64 {
                u64::MAX
            } else {
                (1u64 << width) - 1
            };
            let wpr = self.words_per_row;
            let spill = shift != 0 && first + 1 < wpr;
            for (r, dst) in out.bits.iter_mut().enumerate() {
                let at = (y as usize + r) * wpr + first;
                let mut word = self.bits[at] >> shift;
                if spill {
                    word |= self.bits[at + 1] << (64 - shift);
                }
                *dst = word & mask;
            }
            return;
        }
        let rows = height.min(self.height.saturating_sub(y));
        let cols = width.min(self.width.saturating_sub(x));
        if cols == 0 {
            out.bits.fill(0);
            return;
        }
        let (shift, first) = (x % 64, (x / 64) as usize);
        for r in 0..rows {
            let src = self.row(y + r);
            let dst = out.row_mut(r);
            for (i, word) in dst.iter_mut().enumerate() {
                let lo = src.get(first + i).copied().unwrap_or(0) >> shift;
                let hi = if shift == 0 {
                    0
                } else {
                    src.get(first + i + 1).copied().unwrap_or(0) << (64 - shift)
                };
                *word = lo | hi;
            }
            // Keep bits past the window's width zero.
            let tail = cols % 64;
            let full = (cols / 64) as usize;
            if tail != 0 {
                dst[full] &= (1u64 << tail) - 1;
            }
            for w in dst.iter_mut().skip(full + (tail != 0) as usize) {
                *w = 0;
            }
        }
        for r in rows..height {
            out.row_mut(r).fill(0);
        }
    }

    /// Resizes to `width × height`, every cell empty, keeping the words'
    /// allocation. The size must be one [`Grid::new`] accepts.
    pub(crate) fn reset(&mut self, width: u32, height: u32) {
        debug_assert!(Self::check_size(width as u64, height as u64).is_ok());
        self.width = width;
        self.height = height;
        self.words_per_row = (width as usize).div_ceil(64);
        self.bits.clear();
        self.bits.resize(self.words_per_row * height as usize, 0);
    }

    /// Whether no cell is solid.
    pub(crate) fn is_empty(&self) -> bool {
        self.bits.iter().all(|&w| w == 0)
    }

    /// Whether any cell of the `width × height` window at (x, y) is solid
    /// (the window within the grid).
    pub(crate) fn any_in_rect(&self, x: u32, y: u32, width: u32, height: u32) -> bool {
        (y..y + height).any(|r| self.any_in_row(r, x, x + width))
    }

    /// The packed words, row after row (`words_per_row` each).
    pub(crate) fn words(&self) -> &[u64] {
        &self.bits
    }

    /// Number of packed words (`words_per_row × height`).
    pub(crate) fn words_len(&self) -> usize {
        self.bits.len()
    }

    /// Number of solid cells.
    pub fn count_solid(&self) -> u64 {
        self.bits.iter().map(|w| w.count_ones() as u64).sum()
    }

    /// First column of the run of cells equal to cell `x` in row `y`.
    pub(crate) fn run_start(&self, y: u32, x: u32) -> u32 {
        run_start_in(self.row(y), x, self.get(x, y))
    }

    /// Marks on the lattice points of `shaped`'s grid ((w + 1) × (h + 1)
    /// bits, point (x, y) at column x, row y), written over `corners` and
    /// `pinches` (their buffers reused): the corners of `shaped`'s solid
    /// cells, and the pinches of `full` (two diagonal solid cells around the
    /// point, the other two empty). Word by word, for the cell-by-cell union
    /// of shapes. Both grids are one size.
    pub(crate) fn corner_marks(shaped: &Grid, full: &Grid, corners: &mut Grid, pinches: &mut Grid) {
        let (w, h) = (shaped.width, shaped.height);
        corners.reset(w + 1, h + 1);
        pinches.reset(w + 1, h + 1);
        let wo = corners.words_per_row;
        let load = |g: &Grid, y: i64, into: &mut Vec<u64>| {
            into.clear();
            into.resize(wo, 0);
            if y >= 0 && y < g.height as i64 {
                let row = g.row(y as u32);
                into[..row.len()].copy_from_slice(row);
            }
        };
        let (mut su, mut sd, mut fu, mut fd) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        // The row moved one column right (cell x − 1 at bit x).
        let sh = |r: &[u64], k: usize| (r[k] << 1) | if k > 0 { r[k - 1] >> 63 } else { 0 };
        for y in 0..=h {
            let yi = y as i64;
            load(shaped, yi - 1, &mut su);
            load(shaped, yi, &mut sd);
            load(full, yi - 1, &mut fu);
            load(full, yi, &mut fd);
            for k in 0..wo {
                let c = su[k] | sd[k] | sh(&su, k) | sh(&sd, k);
                let (a, b, cc, d) = (sh(&fu, k), fu[k], sh(&fd, k), fd[k]);
                let pinch = (a & d & !b & !cc) | (b & cc & !a & !d);
                corners.row_mut(y)[k] = c;
                pinches.row_mut(y)[k] = pinch;
            }
        }
    }

    /// Whether a cell of row `y` (which must be a row) in `[x0, x1)` is solid,
    /// a word at a time.
    pub(crate) fn any_in_row(&self, y: u32, x0: u32, x1: u32) -> bool {
        let x1 = x1.min(self.width);
        if x0 >= x1 {
            return false;
        }
        let row = self.row(y);
        let (k0, k1) = ((x0 / 64) as usize, ((x1 - 1) / 64) as usize);
        (k0..=k1).any(|k| {
            let mut bits = row[k];
            if k == k0 {
                bits &= u64::MAX << (x0 % 64);
            }
            if k == k1 && x1 % 64 != 0 {
                bits &= u64::MAX >> (64 - x1 % 64);
            }
            bits != 0
        })
    }

    /// Appends to `out` the columns of the solid cells of row `y` (which must
    /// be a row) in `[x0, x1)`, ascending, a word at a time.
    pub(crate) fn set_in_row(&self, y: u32, x0: u32, x1: u32, out: &mut Vec<u32>) {
        let x1 = x1.min(self.width);
        if x0 >= x1 {
            return;
        }
        let row = self.row(y);
        let (k0, k1) = ((x0 / 64) as usize, ((x1 - 1) / 64) as usize);
        for (k, &word) in row.iter().enumerate().take(k1 + 1).skip(k0) {
            let mut bits = word;
            if k == k0 {
                bits &= u64::MAX << (x0 % 64);
            }
            if k == k1 && x1 % 64 != 0 {
                bits &= u64::MAX >> (64 - x1 % 64);
            }
            while bits != 0 {
                out.push(k as u32 * 64 + bits.trailing_zeros());
                bits &= bits - 1;
            }
        }
    }

    /// Last column of the run of cells equal to cell `x` in row `y`.
    pub(crate) fn run_end(&self, y: u32, x: u32) -> u32 {
        let flip = if self.get(x, y) { u64::MAX } else { 0 };
        let row = self.row(y);
        let mut k = (x / 64) as usize;
        let mut differ = (row[k] ^ flip) & (u64::MAX << (x % 64));
        loop {
            if differ != 0 {
                // Bits past the width are zero (empty): an empty run is clamped to the width.
                return ((k as u32) * 64 + differ.trailing_zeros()).min(self.width) - 1;
            }
            k += 1;
            if k == row.len() {
                return self.width - 1;
            }
            differ = row[k] ^ flip;
        }
    }

    /// The runs of solid cells of row `y` (which must be a row), left to right, as `[x0, x1)`.
    pub(crate) fn runs(&self, y: u32) -> impl Iterator<Item = (u32, u32)> + '_ {
        let w = self.width;
        let mut x = 0u32;
        std::iter::from_fn(move || {
            if x >= w {
                return None;
            }
            // The first solid cell at or after x, then the cell past its run.
            let x0 = if self.get(x, y) {
                x
            } else {
                self.run_end(y, x) + 1
            };
            if x0 >= w {
                x = w;
                return None;
            }
            let x1 = self.run_end(y, x0) + 1;
            x = x1;
            Some((x0, x1))
        })
    }

    /// Whether cells `x0..=x1` of row `y` are all solid (`y` must be a row).
    pub(crate) fn all_solid(&self, y: u32, x0: u32, x1: u32) -> bool {
        debug_assert!(x0 <= x1 && x1 < self.width);
        let row = self.row(y);
        let (k0, k1) = ((x0 / 64) as usize, (x1 / 64) as usize);
        let lo = u64::MAX << (x0 % 64);
        let hi = u64::MAX >> (63 - x1 % 64);
        if k0 == k1 {
            let m = lo & hi;
            return row[k0] & m == m;
        }
        row[k0] & lo == lo && row[k0 + 1..k1].iter().all(|&w| w == u64::MAX) && row[k1] & hi == hi
    }
}

/// First column of the run of cells equal to `solid` in the packed `row` that
/// holds cell `x` (which must be `solid`).
#[inline(always)]
pub(crate) fn run_start_in(row: &[u64], x: u32, solid: bool) -> u32 {
    let flip = if solid { u64::MAX } else { 0 };
    let mut k = (x / 64) as usize;
    // Cells at or below x that differ from cell x, as set bits.
    let mut differ = (row[k] ^ flip) & (u64::MAX >> (63 - x % 64));
    while differ == 0 {
        if k == 0 {
            return 0;
        }
        k -= 1;
        differ = row[k] ^ flip;
    }
    k as u32 * 64 + 64 - differ.leading_zeros()
}

/// Packs one row of cells into words: `eight` turns 8 cells into a word
/// whose byte k is 1 if cell k is solid, else 0 (for bytes,
/// [`nonzero_bytes`]). A word of 64 cells is 8 such words, each shifted by
/// its group and ORed (bit g of byte k is then cell 8g + k), and one 8 × 8 bit
/// transpose (three delta swaps) puts cell 8g + k at bit 8g + k. No branch,
/// no multiply and no call per cell: about a `memcpy` of the bytes.
fn pack_row<T: Copy>(row: &[T], out: &mut [u64], eight: impl Fn(&[T; 8]) -> u64) {
    let mut words = row.chunks_exact(64);
    for (c, o) in (&mut words).zip(out.iter_mut()) {
        let mut t = 0u64;
        for (g, e) in c.chunks_exact(8).enumerate() {
            t |= eight(e.try_into().expect("chunks of 8")) << g;
        }
        *o = transpose8(t);
    }
    let done = row.len() - words.remainder().len();
    let mut groups = words.remainder().chunks_exact(8);
    for (g, c) in (&mut groups).enumerate() {
        let ones = eight(c.try_into().expect("chunks of 8"));
        // Bit 0 of byte k → bit 56 + k, then down to bits 0..8.
        let byte = ones.wrapping_mul(0x0102_0408_1020_4080) >> 56;
        out[done / 64] |= byte << (g * 8);
    }
    let base = row.len() - groups.remainder().len();
    for (i, c) in groups.remainder().iter().enumerate() {
        let bit = eight(&[*c; 8]) & 1;
        let x = base + i;
        out[x / 64] |= bit << (x % 64);
    }
}

/// Transposes the 8 × 8 bit matrix whose row r is byte r of `x` (bit c of
/// byte r becomes bit r of byte c).
#[inline]
fn transpose8(mut x: u64) -> u64 {
    let mut t = (x ^ (x >> 7)) & 0x00AA_00AA_00AA_00AA;
    x ^= t ^ (t << 7);
    t = (x ^ (x >> 14)) & 0x0000_CCCC_0000_CCCC;
    x ^= t ^ (t << 14);
    t = (x ^ (x >> 28)) & 0x0000_0000_F0F0_F0F0;
    x ^ t ^ (t << 28)
}

/// Byte k of the result is 1 where byte k of `v` is non-zero, else 0.
#[inline]
fn nonzero_bytes(v: u64) -> u64 {
    const LOW7: u64 = 0x7f7f_7f7f_7f7f_7f7f;
    // The high bit of each byte: set if the byte's low 7 bits carry into it or it was set.
    ((((v & LOW7) + LOW7) | v) >> 7) & 0x0101_0101_0101_0101
}

impl fmt::Debug for Grid {
    /// Prints the grid as a picture: `#` solid, `.` empty.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "Grid {} × {}", self.width, self.height)?;
        for y in 0..self.height {
            for x in 0..self.width {
                f.write_str(if self.get(x, y) { "#" } else { "." })?;
            }
            writeln!(f)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row_grid(s: &str) -> Grid {
        let b: Vec<bool> = s.bytes().map(|c| c == b'#').collect();
        Grid::from_bools(b.len() as u32, 1, &b).unwrap()
    }

    #[test]
    fn a_crop_far_past_the_edge_is_empty() {
        let g = Grid::from_fn(100, 10, |_, _| true).unwrap();
        for (x, y) in [(u32::MAX - 10, 0), (0, u32::MAX - 3), (u32::MAX, u32::MAX)] {
            let c = g.crop(x, y, 20, 4).unwrap();
            assert_eq!((c.width(), c.height(), c.count_solid()), (20, 4, 0));
        }
    }

    #[test]
    fn cropping_into_a_reused_grid_matches_a_fresh_crop() {
        let g = Grid::from_fn(150, 40, |x, y| (x * 7 + y * 13) % 5 < 2).unwrap();
        let mut out = Grid::new(0, 0).unwrap();
        // Large then small windows, across word borders, some past the grid's edge.
        for (x, y, w, h) in [
            (0, 0, 150, 40),
            (63, 5, 70, 9),
            (1, 1, 3, 2),
            (140, 35, 16, 16),
            (70, 0, 1, 40),
            (60, 3, 20, 5),
            (64, 0, 64, 40),
            (86, 10, 64, 5),
            (0, 39, 64, 1),
        ] {
            out.reset(w, h);
            g.crop_into(x, y, &mut out);
            let fresh = g.crop(x, y, w, h).unwrap();
            assert_eq!(out, fresh, "window {x},{y} {w}×{h}");
            let any = (0..h).any(|r| (0..w).any(|c| g.get_i((x + c) as i64, (y + r) as i64)));
            if x + w <= 150 && y + h <= 40 {
                assert_eq!(g.any_in_rect(x, y, w, h), any);
            }
        }
        assert!(!Grid::new(64, 8).unwrap().any_in_rect(0, 0, 64, 8));
    }

    #[test]
    fn packing_bytes_and_bools_matches_cell_by_cell() {
        let mut seed = 7u64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed
        };
        for width in (0..140).chain([255, 256, 257, 1000]) {
            let height = 1 + (next() % 4) as u32;
            let n = (width * height) as usize;
            // Every byte value, zero most often.
            let bytes: Vec<u8> = (0..n)
                .map(|_| if next() % 3 == 0 { next() as u8 } else { 0 })
                .collect();
            let bools: Vec<bool> = bytes.iter().map(|&b| b != 0).collect();
            let want =
                Grid::from_fn(width, height, |x, y| bytes[(y * width + x) as usize] != 0).unwrap();
            assert_eq!(
                Grid::from_bytes(width, height, &bytes).unwrap(),
                want,
                "width {width}"
            );
            assert_eq!(
                Grid::from_bools(width, height, &bools).unwrap(),
                want,
                "width {width}"
            );
            // Classes by equality, on a grid whose rows start dirty.
            for value in [0u8, 1, 255, bytes.first().copied().unwrap_or(9)] {
                let want = Grid::from_fn(width, height, |x, y| {
                    bytes[(y * width + x) as usize] == value
                })
                .unwrap();
                let mut g = Grid::from_fn(width, height, |_, _| true).unwrap();
                for y in 0..height {
                    let row = &bytes[(y * width) as usize..((y + 1) * width) as usize];
                    g.set_row_eq(y, row, value).unwrap();
                }
                assert_eq!(g, want, "width {width}, value {value}");
            }
        }
        // Every single byte value on its own.
        let all: Vec<u8> = (0..=255).collect();
        let g = Grid::from_bytes(256, 1, &all).unwrap();
        assert!(!g.get(0, 0) && (1..256).all(|x| g.get(x, 0)));
    }

    #[test]
    fn runs_across_words() {
        let s = format!("{}{}{}", ".".repeat(3), "#".repeat(130), ".".repeat(2));
        let g = row_grid(&s);
        for x in [3, 64, 100, 132] {
            assert_eq!(g.run_start(0, x), 3);
            assert_eq!(g.run_end(0, x), 132);
        }
        assert!(g.all_solid(0, 3, 132));
        assert!(!g.all_solid(0, 2, 132));
        assert!(!g.all_solid(0, 3, 133));
        assert_eq!((g.run_start(0, 1), g.run_end(0, 1)), (0, 2));
        assert_eq!((g.run_start(0, 134), g.run_end(0, 134)), (133, 134));
        let full = row_grid(&"#".repeat(128));
        assert_eq!(full.run_start(0, 127), 0);
        assert_eq!(full.run_end(0, 0), 127);
        assert!(full.all_solid(0, 0, 127));
    }

    #[test]
    fn sizes_are_checked_before_allocating() {
        assert!(matches!(
            Grid::new(1 << 25, 1),
            Err(GridError::TooLarge { .. })
        ));
        assert!(matches!(
            Grid::new(1 << 20, 1 << 20),
            Err(GridError::TooLarge { .. })
        ));
        assert!(Grid::new(1 << 20, 4).is_ok());
        assert!(matches!(
            Grid::from_bools(2, 2, &[true]),
            Err(GridError::LengthMismatch {
                expected: 4,
                actual: 1
            })
        ));
    }
}
