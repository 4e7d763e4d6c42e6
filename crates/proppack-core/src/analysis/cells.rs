//! A static cell list over sphere centres (compressed rows), for the
//! neighbour queries of the contact search and the Monte Carlo estimator.
//!
//! Unlike the packer's growing grid it covers the bounding box of the centres
//! rather than the fracture, so spheres of imported packs that lie outside
//! the box cost nothing extra, and it stores every sphere index once in one
//! array (4 bytes a sphere plus one offset a cell).

use crate::math::{Point, Real};

pub(crate) struct CellList {
    lo: [Real; 3],
    inv_cell: Real,
    dims: [usize; 3],
    /// `start[c]..start[c + 1]` indexes `items` for cell `c`.
    start: Vec<u32>,
    items: Vec<u32>,
}

impl CellList {
    /// A cell list of the `centers` with cubic cells of side at least `cell`
    /// (larger when the centres spread so far that cells would outnumber
    /// the spheres many times over).
    ///
    /// # Panics
    /// If there are 2^32 spheres or more (packs are capped far below).
    pub fn new(centers: &[Point], cell: Real) -> CellList {
        assert!(u32::try_from(centers.len()).is_ok(), "too many spheres for a cell list");
        let mut lo = [Real::INFINITY; 3];
        let mut hi = [Real::NEG_INFINITY; 3];
        for c in centers {
            for a in 0..3 {
                lo[a] = lo[a].min(c[a]);
                hi[a] = hi[a].max(c[a]);
            }
        }
        if centers.is_empty() {
            lo = [0.0; 3];
            hi = [0.0; 3];
        }
        let limit = 8 * centers.len() + 64;
        let mut cell = if cell.is_finite() && cell > 0.0 { cell } else { 1.0 };
        let dims = loop {
            let dims = [0, 1, 2].map(|a| (((hi[a] - lo[a]) / cell).floor() as usize).saturating_add(1));
            let count = dims.iter().fold(1_usize, |n, &d| n.saturating_mul(d));
            if count <= limit {
                break dims;
            }
            cell *= ((count as Real / limit as Real).cbrt()).max(1.01);
        };
        let mut list = CellList { lo, inv_cell: 1.0 / cell, dims, start: Vec::new(), items: Vec::new() };
        let ncells = dims[0] * dims[1] * dims[2];
        let cell_of: Vec<u32> = centers.iter().map(|&c| list.flat(list.coords(c)) as u32).collect();
        let mut start = vec![0_u32; ncells + 1];
        for &k in &cell_of {
            start[k as usize + 1] += 1;
        }
        for k in 0..ncells {
            start[k + 1] += start[k];
        }
        let mut fill = start.clone();
        let mut items = vec![0_u32; centers.len()];
        for (i, &k) in cell_of.iter().enumerate() {
            let slot = &mut fill[k as usize];
            items[*slot as usize] = i as u32;
            *slot += 1;
        }
        list.start = start;
        list.items = items;
        list
    }

    fn coord(&self, v: Real, a: usize) -> usize {
        // Saturating float-to-int casts clamp queries far outside onto the edge cells.
        (((v - self.lo[a]) * self.inv_cell).max(0.0) as usize).min(self.dims[a] - 1)
    }

    fn coords(&self, p: Point) -> [usize; 3] {
        [self.coord(p.x, 0), self.coord(p.y, 1), self.coord(p.z, 2)]
    }

    fn flat(&self, c: [usize; 3]) -> usize {
        (c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]
    }

    /// Whether `f` returns true for some sphere whose centre lies in a cell
    /// meeting the cube of half-side `reach` around `p` (the caller tests
    /// distances). Stops at the first true.
    pub fn any_near(&self, p: Point, reach: Real, mut f: impl FnMut(usize) -> bool) -> bool {
        let lo = [0, 1, 2].map(|a| self.coord(p[a] - reach, a));
        let hi = [0, 1, 2].map(|a| self.coord(p[a] + reach, a));
        for z in lo[2]..=hi[2] {
            for y in lo[1]..=hi[1] {
                let row = self.flat([0, y, z]);
                let (s, e) = (self.start[row + lo[0]] as usize, self.start[row + hi[0] + 1] as usize);
                if self.items[s..e].iter().any(|&i| f(i as usize)) {
                    return true;
                }
            }
        }
        false
    }

    /// Calls `f` on every sphere whose centre lies in a cell meeting the cube
    /// of half-side `reach` around `p`.
    pub fn for_each_near(&self, p: Point, reach: Real, mut f: impl FnMut(usize)) {
        self.any_near(p, reach, |i| {
            f(i);
            false
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::point;

    #[test]
    fn finds_all_within_reach_even_far_outside() {
        let pts = [point(0.0, 0.0, 0.0), point(1.0, 0.0, 0.0), point(5.0, 5.0, 5.0), point(-3.0, 0.5, 0.2)];
        let list = CellList::new(&pts, 1.0);
        let mut seen = Vec::new();
        list.for_each_near(point(0.4, 0.0, 0.0), 0.7, |i| seen.push(i));
        seen.sort_unstable();
        assert!(seen.contains(&0) && seen.contains(&1) && !seen.contains(&2));
        let mut far = Vec::new();
        list.for_each_near(point(100.0, 100.0, 100.0), 0.5, |i| far.push(i));
        assert!(far.contains(&2));
        // A far outlier makes cells larger instead of allocating a huge grid.
        let spread = CellList::new(&[point(0.0, 0.0, 0.0), point(1e9, 1e9, 1e9)], 1.0);
        assert!(spread.start.len() <= 8 * 2 + 64 + 1);
    }
}
