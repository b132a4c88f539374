//! Static connectivity of the staggered grid, built once from the grid and the
//! boundary kinds: which faces carry unknown velocities, which cells lie on
//! either side of a face, and how each unknown face couples to its six
//! neighbours in the momentum equation (periodic wrap included). Keeping this
//! out of the per-step loops means the loops never branch on boundary logic
//! they do not need.

use crate::boundary::SideKind;
use crate::grid::Grid;

/// Marker for "no such cell / face".
pub(crate) const NONE: usize = usize::MAX;

/// What a face of one velocity component is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Role {
    /// Interior face, or the low face of a periodic axis: cells on both sides.
    Interior,
    /// On pressure-outlet domain face `side`: unknown velocity, one cell, the
    /// pressure on the other side is the outlet's Dirichlet value.
    Outlet(usize),
    /// On wall, slip or inlet domain face `side`: velocity set each step.
    Fixed(usize),
    /// High face of a periodic axis: a copy of face `master`.
    Copy(usize),
}

/// Momentum coupling of an unknown face with one of its six neighbours.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Link {
    /// Neighbour face of the same component.
    Face(usize),
    /// Tangential velocity 0 prescribed half a spacing away (wall or inlet).
    Dirichlet0,
    /// No coupling: zero gradient (outlet, slip) or a periodic self-image.
    Nothing,
}

/// Connectivity of the faces of one velocity component.
pub(crate) struct Staggered {
    pub role: Vec<Role>,
    /// Cell on the low side along the component's axis, or `NONE`.
    pub lo: Vec<usize>,
    /// Cell on the high side, or `NONE`.
    pub hi: Vec<usize>,
    /// Per face, links in slot order `2*axis + (side is high)`.
    pub links: Vec<[Link; 6]>,
    /// Same as `links` reduced to neighbour face indices (`NONE` elsewhere).
    pub nb: Vec<[usize; 6]>,
    /// Faces whose velocity is solved for (`Interior` and `Outlet`).
    pub unknowns: Vec<usize>,
}

/// Whole-grid connectivity.
pub(crate) struct Topology {
    pub grid: Grid,
    pub sides: [SideKind; 6],
    pub periodic: [bool; 3],
    pub comps: [Staggered; 3],
    /// Per cell, neighbour cell across each of its faces in slot order, `NONE`
    /// on non-periodic boundaries and for periodic self-images.
    pub cell_nb: Vec<[usize; 6]>,
    /// Per cell, its six faces in slot order: entry `2*a + high` is an index
    /// into component `a`'s faces.
    pub cell_faces: Vec<[usize; 6]>,
    /// True when some face fixes the pressure (else the pressure is defined up
    /// to a constant and its mean is fixed to zero).
    pub has_dirichlet: bool,
}

impl Topology {
    pub fn new(grid: &Grid, sides: [SideKind; 6]) -> Topology {
        let periodic = [0, 1, 2].map(|a| sides[2 * a] == SideKind::Periodic);
        let mut t = Topology {
            grid: grid.clone(),
            sides,
            periodic,
            comps: std::array::from_fn(|_| Staggered {
                role: Vec::new(),
                lo: Vec::new(),
                hi: Vec::new(),
                links: Vec::new(),
                nb: Vec::new(),
                unknowns: Vec::new(),
            }),
            cell_nb: Vec::with_capacity(grid.n_cells()),
            cell_faces: Vec::with_capacity(grid.n_cells()),
            has_dirichlet: sides.contains(&SideKind::Outlet),
        };
        for c in 0..grid.n_cells() {
            let ijk = grid.cell_ijk(c);
            let nb = std::array::from_fn(|slot| {
                let (a, s) = (slot / 2, if slot % 2 == 1 { 1 } else { -1 });
                match t.shift_cell(ijk, a, s) {
                    Some(n) if n != c => n,
                    _ => NONE,
                }
            });
            t.cell_nb.push(nb);
            let faces = std::array::from_fn(|slot| t.cell_face(slot / 2, ijk, slot % 2 == 1));
            t.cell_faces.push(faces);
        }
        for d in 0..3 {
            t.comps[d] = t.build_component(d);
        }
        t
    }

    /// Index of the cell `ijk` moved by `s` (±1) along `a`, wrapping on a
    /// periodic axis; `None` outside a non-periodic box.
    #[inline]
    pub fn shift_cell(&self, ijk: [usize; 3], a: usize, s: isize) -> Option<usize> {
        let n = self.grid.cells[a] as isize;
        let mut m = ijk[a] as isize + s;
        if m < 0 || m >= n {
            if !self.periodic[a] {
                return None;
            }
            m = m.rem_euclid(n);
        }
        let mut q = ijk;
        q[a] = m as usize;
        Some(self.grid.cell_index(q))
    }

    /// Face of component `d` on the low (`high = false`) or high side of cell `ijk`.
    #[inline]
    pub fn cell_face(&self, d: usize, ijk: [usize; 3], high: bool) -> usize {
        let mut q = ijk;
        q[d] += high as usize;
        self.grid.face_index(d, q)
    }

    fn build_component(&self, d: usize) -> Staggered {
        let g = &self.grid;
        let nf = g.n_faces(d);
        let n_d = g.cells[d];
        let mut st = Staggered {
            role: Vec::with_capacity(nf),
            lo: Vec::with_capacity(nf),
            hi: Vec::with_capacity(nf),
            links: Vec::with_capacity(nf),
            nb: Vec::with_capacity(nf),
            unknowns: Vec::new(),
        };
        for f in 0..nf {
            let fijk = g.face_ijk(d, f);
            let pos = fijk[d];
            let role = if pos > 0 && pos < n_d {
                Role::Interior
            } else {
                let side = 2 * d + (pos == n_d) as usize;
                match self.sides[side] {
                    SideKind::Periodic if pos == 0 => Role::Interior,
                    SideKind::Periodic => {
                        let mut m = fijk;
                        m[d] = 0;
                        Role::Copy(g.face_index(d, m))
                    }
                    SideKind::Outlet => Role::Outlet(side),
                    _ => Role::Fixed(side),
                }
            };
            let lo = if pos > 0 {
                let mut q = fijk;
                q[d] -= 1;
                g.cell_index(q)
            } else if self.periodic[d] {
                let mut q = fijk;
                q[d] = n_d - 1;
                g.cell_index(q)
            } else {
                NONE
            };
            let hi = if pos < n_d { g.cell_index(fijk) } else { NONE };
            let links = match role {
                Role::Interior | Role::Outlet(_) => self.face_links(d, f, fijk),
                _ => [Link::Nothing; 6],
            };
            let nb = links.map(|l| match l {
                Link::Face(n) => n,
                _ => NONE,
            });
            if matches!(role, Role::Interior | Role::Outlet(_)) {
                st.unknowns.push(f);
            }
            st.role.push(role);
            st.lo.push(lo);
            st.hi.push(hi);
            st.links.push(links);
            st.nb.push(nb);
        }
        st
    }

    fn face_links(&self, d: usize, f: usize, fijk: [usize; 3]) -> [Link; 6] {
        let g = &self.grid;
        let dims = g.face_dims(d);
        std::array::from_fn(|slot| {
            let (a, s) = (slot / 2, if slot % 2 == 1 { 1isize } else { -1 });
            let m = fijk[a] as isize + s;
            let (lim, wrap) = if a == d {
                // Along its own axis the faces run 0..=n; periodic wraps on 0..n.
                (dims[a] as isize, g.cells[a] as isize)
            } else {
                (dims[a] as isize, dims[a] as isize)
            };
            let m = if m >= 0 && m < lim && !(self.periodic[a] && a == d && m == wrap) {
                m
            } else if self.periodic[a] {
                m.rem_euclid(wrap)
            } else if a == d {
                // Beyond an outlet face: zero normal gradient.
                return Link::Nothing;
            } else {
                let side = 2 * a + (s > 0) as usize;
                return match self.sides[side] {
                    SideKind::Wall | SideKind::Inlet => Link::Dirichlet0,
                    _ => Link::Nothing,
                };
            };
            let mut q = fijk;
            q[a] = m as usize;
            let n = g.face_index(d, q);
            if n == f {
                Link::Nothing
            } else {
                Link::Face(n)
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn topo(cells: [usize; 3], sides: [SideKind; 6]) -> Topology {
        Topology::new(
            &Grid {
                origin: [0.0; 3],
                spacing: [1.0; 3],
                cells,
            },
            sides,
        )
    }

    #[test]
    fn roles_on_walls_outlet_and_periodic() {
        use SideKind::*;
        let t = topo([3, 2, 4], [Periodic, Periodic, Wall, Slip, Inlet, Outlet]);
        let g = &t.grid;
        // x faces: low periodic face is a master, high face a copy of it.
        let f0 = g.face_index(0, [0, 1, 2]);
        let f3 = g.face_index(0, [3, 1, 2]);
        assert_eq!(t.comps[0].role[f0], Role::Interior);
        assert_eq!(t.comps[0].role[f3], Role::Copy(f0));
        assert_eq!(t.comps[0].lo[f0], g.cell_index([2, 1, 2]));
        // z faces: inlet fixed, outlet unknown.
        assert_eq!(t.comps[2].role[g.face_index(2, [1, 1, 0])], Role::Fixed(4));
        assert_eq!(t.comps[2].role[g.face_index(2, [1, 1, 4])], Role::Outlet(5));
        assert!(t.has_dirichlet);
        // number of unknowns: x: 3*2*4 masters+interior, y: 3*1*4, z: 3*2*4 (3 interior + outlet).
        assert_eq!(t.comps[0].unknowns.len(), 24);
        assert_eq!(t.comps[1].unknowns.len(), 12);
        assert_eq!(t.comps[2].unknowns.len(), 24);
    }

    #[test]
    fn links_wrap_and_stop_at_boundaries() {
        use SideKind::*;
        let t = topo([3, 2, 4], [Periodic, Periodic, Wall, Slip, Inlet, Outlet]);
        let g = &t.grid;
        let f0 = g.face_index(0, [0, 0, 0]);
        let l = t.comps[0].links[f0];
        // −x of the periodic master wraps to face 2 (never to the copy at 3).
        assert_eq!(l[0], Link::Face(g.face_index(0, [2, 0, 0])));
        assert_eq!(l[1], Link::Face(g.face_index(0, [1, 0, 0])));
        assert_eq!(l[2], Link::Dirichlet0); // wall at ymin
        assert_eq!(l[3], Link::Face(g.face_index(0, [0, 1, 0])));
        assert_eq!(l[4], Link::Dirichlet0); // inlet: tangential velocity 0
        let top = g.face_index(0, [0, 1, 3]);
        assert_eq!(t.comps[0].links[top][3], Link::Nothing); // slip
        assert_eq!(t.comps[0].links[top][5], Link::Nothing); // outlet
        let out = g.face_index(2, [0, 0, 4]);
        assert_eq!(t.comps[2].links[out][5], Link::Nothing);
        assert_eq!(
            t.comps[2].links[out][4],
            Link::Face(g.face_index(2, [0, 0, 3]))
        );
    }

    #[test]
    fn single_cell_periodic_axis_has_no_self_links() {
        use SideKind::*;
        let t = topo(
            [1, 4, 1],
            [Periodic, Periodic, Wall, Wall, Periodic, Periodic],
        );
        let f = t.grid.face_index(0, [0, 2, 0]);
        let l = t.comps[0].links[f];
        assert_eq!(l[0], Link::Nothing);
        assert_eq!(l[1], Link::Nothing);
        assert_eq!(l[4], Link::Nothing);
        assert!(t.cell_nb[0][0] == NONE && t.cell_nb[0][1] == NONE);
        assert!(!t.has_dirichlet);
    }
}
