//! Triangle-mesh walls (from STL, [`super::stl`]) with rigid motion, their
//! sphere contacts (face, edge and vertex) and the load on each mesh.
//!
//! Motion: translation at `velocity` plus rotation at `omega` [rad/s] about
//! the axis through `axis_point` (moving with the translation) along `axis`:
//! x(t) = p₀ + v t + R(ω t) (x₀ − p₀) (Rodrigues), evaluated from the initial
//! vertices at every step, so the pose does not drift. The wall velocity at a
//! contact point q is v + ω axis × (q − p(t)); it enters the relative velocity
//! of the contact like a second body of infinite mass.
//!
//! Contacts: a sphere touches a triangle when its centre is closer than r to
//! the triangle's closest point q ([`super::triangle`]); normal n = (x − q)/|x − q|,
//! overlap δ = r − |x − q|, lever arm r − δ/2, R* = r, m* = m, the law of the
//! particle–wall pair. Per particle and mesh, face contacts come first; edge
//! and vertex contacts count only when the sphere touches no face of the mesh
//! (on a flat or convex edge they repeat a face contact), and a contact whose
//! normal repeats an accepted one is dropped (the shared edge of two coplanar
//! triangles), so a sphere on a meshed plane feels one plane.
//!
//! Search: a (particle, triangle) near list of gaps below the skin, rebuilt
//! with the particle list or when the mesh has moved half the skin since its
//! build; O(particles × triangles) per rebuild (a cell grid of triangles is
//! the step for large meshes). Tangential history per listed pair; a contact
//! that moves onto the neighbouring triangle within a step (one pair of the
//! particle lost, one new) takes its history along.
//! Validity: rigid, non-deforming meshes; spheres larger than the mesh's
//! features are fine, spheres passing through a face between steps are not.

use super::triangle::{closest_point, Feature};
use crate::params::Vec3;

/// Rigid motion of a mesh.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshMotion {
    pub velocity: Vec3,
    pub axis_point: Vec3,
    /// Unit rotation axis.
    pub axis: Vec3,
    /// Angular speed [rad/s] (rpm × 2π/60).
    pub omega: f64,
}

impl MeshMotion {
    /// At rest.
    pub const FIXED: MeshMotion = MeshMotion {
        velocity: Vec3::new(0.0, 0.0, 0.0),
        axis_point: Vec3::new(0.0, 0.0, 0.0),
        axis: Vec3::new(0.0, 0.0, 1.0),
        omega: 0.0,
    };

    /// Rotation at `rpm` revolutions a minute about the axis through `point` along `axis`.
    pub fn rotation_rpm(point: Vec3, axis: Vec3, rpm: f64) -> Self {
        Self {
            velocity: Vec3::zeros(),
            axis_point: point,
            axis: axis.normalize(),
            omega: rpm * std::f64::consts::PI / 30.0,
        }
    }

    /// Position at time t of the point at `x0` at t = 0.
    #[inline]
    pub fn position(&self, x0: &Vec3, t: f64) -> Vec3 {
        let r = x0 - self.axis_point;
        let (s, c) = (self.omega * t).sin_cos();
        let k = self.axis;
        let rot = r * c + k.cross(&r) * s + k * (k.dot(&r) * (1.0 - c));
        self.axis_point + self.velocity * t + rot
    }

    /// Velocity at time t of the mesh point now at `x`.
    #[inline]
    pub fn velocity_at(&self, x: &Vec3, t: f64) -> Vec3 {
        self.velocity + (self.axis * self.omega).cross(&(x - (self.axis_point + self.velocity * t)))
    }
}

/// A triangle-mesh wall as given: triangles at t = 0 and their motion.
#[derive(Debug, Clone, PartialEq)]
pub struct TriangleMesh {
    pub triangles: Vec<[Vec3; 3]>,
    pub motion: MeshMotion,
}

/// Force, torque and power of one mesh at the last force evaluation.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct MeshLoad {
    /// Force of the particles on the mesh [N].
    pub force: Vec3,
    /// Torque of the particles on the mesh about its (moving) axis point [N m].
    pub torque: Vec3,
    /// Power the mesh delivers to the particles, Σ F_particle · v_wall [W].
    pub power: f64,
}

/// One listed (particle, triangle) pair.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshPair {
    pub particle: u32,
    pub triangle: u32,
    pub xi: Vec3,
    /// Rolling-spring torque (elastic–plastic rolling).
    pub roll: Vec3,
    pub touching: bool,
}

/// The run-time state of one mesh.
#[derive(Debug, Clone)]
pub struct MeshState {
    pub mesh: TriangleMesh,
    /// Current vertices.
    pub now: Vec<[Vec3; 3]>,
    /// Vertices at the last near-list build.
    pub built_at: Vec<[Vec3; 3]>,
    pub near: Vec<MeshPair>,
    pub load: MeshLoad,
    pub time: f64,
}

impl MeshState {
    pub fn new(mesh: TriangleMesh) -> Self {
        let now = mesh.triangles.clone();
        Self {
            built_at: now.clone(),
            now,
            mesh,
            near: Vec::new(),
            load: MeshLoad::default(),
            time: 0.0,
        }
    }

    /// Move the mesh to time `t`; true if it has moved more than `half_skin`
    /// since the last near-list build (the list must then be rebuilt).
    pub fn move_to(&mut self, t: f64, half_skin: f64) -> bool {
        self.time = t;
        let m = self.mesh.motion;
        if m.velocity == Vec3::zeros() && m.omega == 0.0 {
            return false;
        }
        let mut moved = 0.0f64;
        for (k, tri) in self.mesh.triangles.iter().enumerate() {
            for v in 0..3 {
                self.now[k][v] = m.position(&tri[v], t);
                moved = moved.max((self.now[k][v] - self.built_at[k][v]).norm_squared());
            }
        }
        moved > half_skin * half_skin
    }

    /// Rebuild the near list for spheres at `pos` of radii `radius` with gap
    /// below `skin`, carrying the histories of touching pairs.
    pub fn rebuild(&mut self, pos: &[Vec3], radius: &[f64], skin: f64) {
        let old = std::mem::take(&mut self.near);
        let mut k_old = 0;
        for (i, (x, r)) in pos.iter().zip(radius).enumerate() {
            let reach = r + skin;
            for (t, [a, b, c]) in self.now.iter().enumerate() {
                let lo = a.inf(b).inf(c) - Vec3::repeat(reach);
                let hi = a.sup(b).sup(c) + Vec3::repeat(reach);
                if (0..3).any(|d| x[d] < lo[d] || x[d] > hi[d]) {
                    continue;
                }
                let (q, _) = closest_point(x, a, b, c);
                if (x - q).norm_squared() >= reach * reach {
                    continue;
                }
                let key = (i as u32, t as u32);
                while k_old < old.len() && (old[k_old].particle, old[k_old].triangle) < key {
                    k_old += 1;
                }
                let prev = old
                    .get(k_old)
                    .filter(|o| (o.particle, o.triangle) == key && o.touching);
                self.near.push(MeshPair {
                    particle: key.0,
                    triangle: key.1,
                    xi: prev.map_or(Vec3::zeros(), |o| o.xi),
                    roll: prev.map_or(Vec3::zeros(), |o| o.roll),
                    touching: prev.is_some(),
                });
            }
        }
        self.built_at.clone_from(&self.now);
    }
}

/// One candidate contact of a particle with a mesh.
#[derive(Debug, Clone, Copy)]
pub struct Candidate {
    /// Index into the near list.
    pub k: usize,
    pub q: Vec3,
    pub n: Vec3,
    pub dist: f64,
    pub feature: Feature,
}

/// The accepted contacts of particle at `x` (radius r) among near-list
/// entries `range` (all of one particle): faces first, edges and vertices only
/// without a face contact, no repeated normal. Written into `out`.
pub fn accepted_contacts(
    s: &MeshState,
    range: std::ops::Range<usize>,
    x: &Vec3,
    r: f64,
    out: &mut Vec<Candidate>,
) {
    out.clear();
    let mut any_face = false;
    let start = out.len();
    for k in range.clone() {
        let [a, b, c] = &s.now[s.near[k].triangle as usize];
        let (q, feature) = closest_point(x, a, b, c);
        let d = x - q;
        let d2 = d.norm_squared();
        if d2 >= r * r {
            continue;
        }
        let dist = d2.sqrt();
        // a centre on the face itself has no direction: take the face normal
        let n = if dist > 0.0 {
            d / dist
        } else {
            (b - a).cross(&(c - a)).normalize()
        };
        any_face |= feature == Feature::Face;
        out.push(Candidate {
            k,
            q,
            n,
            dist,
            feature,
        });
    }
    if any_face {
        out.retain(|c| c.feature == Feature::Face);
    }
    let mut i = start;
    while i < out.len() {
        let n = out[i].n;
        if out[start..i].iter().any(|c| c.n.dot(&n) > 1.0 - 1e-9) {
            out.remove(i);
        } else {
            i += 1;
        }
    }
}
