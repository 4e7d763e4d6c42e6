//! A uniform cell grid over the box for neighbour queries.
//!
//! Cells are cubes of a fixed side; each holds copies of its spheres' centres
//! and radii, so a query reads contiguous memory instead of chasing indices.
//! The floor cross-section is allocated up front and the grid grows along z
//! as the pack rises, so a tall box with `max_particles` set allocates only
//! what the spheres reach.

use std::ops::ControlFlow;

use crate::math::{Point, Real};

/// A sphere as the grid stores it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Entry {
    pub center: Point,
    pub radius: Real,
    pub id: u32,
}

pub(crate) struct Grid {
    inv_cell: Real,
    nx: usize,
    ny: usize,
    nz: usize,
    cells: Vec<Vec<Entry>>,
}

impl Grid {
    /// A grid over `[0, size[0]] x [0, size[1]] x [0, size[2]]` with cubic cells of side `cell`.
    pub fn new(size: [Real; 3], cell: Real) -> Grid {
        let count = |s: Real| ((s / cell).ceil() as usize).max(1);
        Grid { inv_cell: 1.0 / cell, nx: count(size[0]), ny: count(size[1]), nz: count(size[2]), cells: Vec::new() }
    }

    fn coord(&self, v: Real, n: usize) -> usize {
        // Centres may lie a rounding error outside the box; clamp them in.
        ((v * self.inv_cell).max(0.0) as usize).min(n - 1)
    }

    pub fn insert(&mut self, entry: Entry) {
        let c = entry.center;
        let (ix, iy, iz) = (self.coord(c.x, self.nx), self.coord(c.y, self.ny), self.coord(c.z, self.nz));
        let slab = self.nx * self.ny;
        let needed = (iz + 1) * slab;
        if self.cells.len() < needed {
            self.cells.resize_with(needed, Vec::new);
        }
        self.cells[iz * slab + iy * self.nx + ix].push(entry);
    }

    /// Calls `f` on every sphere in the cells that meet the cube of half-side
    /// `reach` around `p`, until `f` breaks. The caller tests distances.
    pub fn visit<B>(&self, p: Point, reach: Real, mut f: impl FnMut(&Entry) -> ControlFlow<B>) -> ControlFlow<B> {
        self.visit_cells(p, reach, |cell| cell.iter().try_for_each(&mut f))
    }

    /// Like [`Grid::visit`], but only for spheres with `id >= since`. Cells
    /// list their spheres in insertion order, which is id order, so each cell
    /// is read backwards and left at the first older sphere: checking a
    /// candidate against the few spheres placed after it costs a handful of
    /// reads instead of a full neighbourhood scan.
    pub fn visit_since<B>(
        &self,
        p: Point,
        reach: Real,
        since: u32,
        mut f: impl FnMut(&Entry) -> ControlFlow<B>,
    ) -> ControlFlow<B> {
        self.visit_cells(p, reach, |cell| cell.iter().rev().take_while(|e| e.id >= since).try_for_each(&mut f))
    }

    /// Calls `f` on every allocated cell that meets the cube of half-side
    /// `reach` around `p`, until `f` breaks.
    fn visit_cells<B>(&self, p: Point, reach: Real, mut f: impl FnMut(&[Entry]) -> ControlFlow<B>) -> ControlFlow<B> {
        let Some([(x0, x1), (y0, y1), (z0, z1)]) = self.cell_range(p, reach) else {
            return ControlFlow::Continue(());
        };
        let slab = self.nx * self.ny;
        for iz in z0..=z1 {
            for iy in y0..=y1 {
                let row = iz * slab + iy * self.nx;
                for cell in &self.cells[row + x0..=row + x1] {
                    f(cell)?;
                }
            }
        }
        ControlFlow::Continue(())
    }

    /// The inclusive cell index ranges along x, y, z of the cube of half-side
    /// `reach` around `p`, clipped to the allocated slabs; `None` if empty.
    fn cell_range(&self, p: Point, reach: Real) -> Option<[(usize, usize); 3]> {
        let slab = self.nx * self.ny;
        let allocated_slabs = self.cells.len() / slab;
        let z0 = self.coord(p.z - reach, self.nz);
        if allocated_slabs == 0 || z0 >= allocated_slabs {
            return None;
        }
        let range = |v: Real, n: usize| (self.coord(v - reach, n), self.coord(v + reach, n));
        let (_, z1) = range(p.z, self.nz);
        Some([range(p.x, self.nx), range(p.y, self.ny), (z0, z1.min(allocated_slabs - 1))])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::point;

    #[test]
    fn finds_everything_within_reach_and_grows_along_z() {
        let mut grid = Grid::new([4.0, 4.0, 100.0], 1.0);
        let pts = [point(0.5, 0.5, 0.5), point(3.9, 3.9, 0.1), point(1.0, 1.0, 50.0), point(-1e-12, 2.0, 3.0)];
        for (i, &p) in pts.iter().enumerate() {
            grid.insert(Entry { center: p, radius: 0.5, id: i as u32 });
        }
        let mut seen = Vec::new();
        let _ = grid.visit::<()>(point(1.0, 1.0, 1.5), 1.5, |e| {
            seen.push(e.id);
            ControlFlow::Continue(())
        });
        seen.sort_unstable();
        assert_eq!(seen, vec![0, 3]);
        let found = grid.visit(point(1.0, 1.0, 49.0), 1.5, |e| {
            if e.id == 2 { ControlFlow::Break(()) } else { ControlFlow::Continue(()) }
        });
        assert!(found.is_break());
        let mut recent = Vec::new();
        let _ = grid.visit_since::<()>(point(1.0, 1.0, 1.5), 1.5, 3, |e| {
            recent.push(e.id);
            ControlFlow::Continue(())
        });
        assert_eq!(recent, vec![3]);
        // Queries above the highest slab are empty, not out of bounds.
        assert!(grid.visit::<()>(point(1.0, 1.0, 99.0), 0.5, |_| ControlFlow::Break(())).is_continue());
    }
}
