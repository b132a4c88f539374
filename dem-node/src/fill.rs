//! Random insertion without overlaps (random sequential addition): spheres
//! with radii from a [`SizeDistribution`] are placed one by one at uniform
//! random positions inside a region (box or upright cylinder), each kept only
//! if it overlaps neither an earlier sphere nor the region's boundary, until
//! N spheres are placed or their volume reaches a fill fraction of the region.
//!
//! Overlap tests use a hash grid of cells of the largest diameter (each
//! candidate looks at 27 cells), so a fill is O(N × attempts). Random
//! sequential addition jams near a solid fraction of 0.38 for equal spheres:
//! a request the attempts cannot meet fails and says how far it got (fill
//! looser, or settle a loose fill under gravity).

use crate::error::DemError;
use crate::insertion::SplitMix64;
use crate::params::Vec3;
use crate::particles::{sphere_volume, Particles};
use crate::sizes::SizeDistribution;
use std::collections::HashMap;

/// Where to insert.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Region {
    Box {
        min: Vec3,
        max: Vec3,
    },
    /// Upright cylinder about the z axis through `centre` (x, y), from z_min to z_max.
    Cylinder {
        centre: Vec3,
        radius: f64,
        z_min: f64,
        z_max: f64,
    },
}

impl Region {
    pub fn volume(&self) -> f64 {
        match *self {
            Region::Box { min, max } => (max - min).product(),
            Region::Cylinder {
                radius,
                z_min,
                z_max,
                ..
            } => std::f64::consts::PI * radius * radius * (z_max - z_min),
        }
    }

    /// Uniform random point from which a sphere of radius r fits inside.
    fn sample(&self, r: f64, rng: &mut SplitMix64) -> Option<Vec3> {
        match *self {
            Region::Box { min, max } => {
                let (lo, hi) = (min + Vec3::repeat(r), max - Vec3::repeat(r));
                if (0..3).any(|a| hi[a] < lo[a]) {
                    return None;
                }
                Some(Vec3::new(
                    lo.x + (hi.x - lo.x) * rng.uniform(),
                    lo.y + (hi.y - lo.y) * rng.uniform(),
                    lo.z + (hi.z - lo.z) * rng.uniform(),
                ))
            }
            Region::Cylinder {
                centre,
                radius,
                z_min,
                z_max,
            } => {
                let rr = radius - r;
                if rr < 0.0 || z_max - z_min < 2.0 * r {
                    return None;
                }
                // uniform in the disc by rejection from its square
                loop {
                    let (x, y) = (rng.symmetric(), rng.symmetric());
                    if x * x + y * y <= 1.0 {
                        let z = z_min + r + (z_max - z_min - 2.0 * r) * rng.uniform();
                        return Some(Vec3::new(centre.x + rr * x, centre.y + rr * y, z));
                    }
                }
            }
        }
    }
}

/// How many to insert.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FillTarget {
    Count(usize),
    /// Solid volume / region volume.
    Fraction(f64),
}

/// Attempts per sphere before the fill is declared jammed.
pub const ATTEMPTS: usize = 2000;

/// Random sequential fill of `region` (see the module doc), at rest, density
/// `density`, deterministic from `seed`; `existing` spheres (may be empty) are
/// avoided too and are not part of the result.
pub fn fill_random(
    region: Region,
    target: FillTarget,
    sizes: SizeDistribution,
    density: f64,
    existing: &Particles,
    seed: u64,
) -> Result<Particles, DemError> {
    sizes.validate()?;
    if !(density > 0.0 && density.is_finite()) {
        return Err(DemError::invalid("density", format!("{density}")));
    }
    let vol = region.volume();
    if !(vol > 0.0 && vol.is_finite()) {
        return Err(DemError::invalid(
            "region",
            format!("{region:?} has no volume"),
        ));
    }
    if let FillTarget::Fraction(f) = target {
        if !(f > 0.0 && f < 1.0) {
            return Err(DemError::invalid(
                "fill fraction",
                format!("must lie in (0, 1), got {f}"),
            ));
        }
    }
    let r_max = sizes.range().1.max(existing.max_radius());
    let cell = 2.0 * r_max;
    let key = |x: &Vec3| -> (i64, i64, i64) {
        (
            (x.x / cell).floor() as i64,
            (x.y / cell).floor() as i64,
            (x.z / cell).floor() as i64,
        )
    };
    let mut grid: HashMap<(i64, i64, i64), Vec<(Vec3, f64)>> = HashMap::new();
    for i in 0..existing.len() {
        grid.entry(key(&existing.pos[i]))
            .or_default()
            .push((existing.pos[i], existing.radius[i]));
    }
    let mut rng = SplitMix64::new(seed);
    let mut out = Particles::new();
    let mut solid = 0.0;
    let done = |n: usize, solid: f64| match target {
        FillTarget::Count(c) => n >= c,
        FillTarget::Fraction(f) => solid >= f * vol,
    };
    while !done(out.len(), solid) {
        let r = sizes.sample(&mut rng);
        let mut placed = false;
        for _ in 0..ATTEMPTS {
            let Some(x) = region.sample(r, &mut rng) else {
                break;
            };
            let (cx, cy, cz) = key(&x);
            let free = (-1..=1).all(|dx| {
                (-1..=1).all(|dy| {
                    (-1..=1).all(|dz| {
                        grid.get(&(cx + dx, cy + dy, cz + dz)).is_none_or(|v| {
                            v.iter()
                                .all(|(y, ry)| (x - y).norm_squared() >= (r + ry) * (r + ry))
                        })
                    })
                })
            });
            if free {
                grid.entry((cx, cy, cz)).or_default().push((x, r));
                out.push(x, Vec3::zeros(), r, density);
                solid += sphere_volume(r);
                placed = true;
                break;
            }
        }
        if !placed {
            let requested = match target {
                FillTarget::Count(c) => c,
                FillTarget::Fraction(_) => out.len() + 1,
            };
            return Err(DemError::InsertionImpossible {
                requested,
                fits: out.len(),
                radius: r,
                detail: format!("random sequential addition jammed at solid fraction {:.3} of the region after {ATTEMPTS} attempts for one sphere", solid / vol),
            });
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn no_overlap(p: &Particles) -> bool {
        (0..p.len()).all(|a| {
            (a + 1..p.len()).all(|b| (p.pos[a] - p.pos[b]).norm() >= p.radius[a] + p.radius[b])
        })
    }

    #[test]
    fn fills_a_box_with_n_and_a_cylinder_to_a_fraction() {
        let sizes = SizeDistribution::UniformByMass {
            r_min: 1e-3,
            r_max: 1.25e-3,
        };
        let b = Region::Box {
            min: Vec3::zeros(),
            max: Vec3::new(0.02, 0.02, 0.03),
        };
        let p = fill_random(
            b,
            FillTarget::Count(100),
            sizes,
            700.0,
            &Particles::new(),
            1,
        )
        .unwrap();
        assert_eq!(p.len(), 100);
        assert!(no_overlap(&p));
        assert!(p
            .pos
            .iter()
            .zip(&p.radius)
            .all(|(x, r)| (0..3).all(|a| x[a] - r >= 0.0)
                && x.x + r <= 0.02
                && x.y + r <= 0.02
                && x.z + r <= 0.03));
        let c = Region::Cylinder {
            centre: Vec3::new(0.01, 0.01, 0.0),
            radius: 0.01,
            z_min: 0.0,
            z_max: 0.03,
        };
        let q = fill_random(
            c,
            FillTarget::Fraction(0.2),
            SizeDistribution::Fixed { radius: 1e-3 },
            2500.0,
            &p,
            2,
        )
        .unwrap();
        let solid: f64 = q.radius.iter().map(|&r| sphere_volume(r)).sum();
        let f = solid / c.volume();
        assert!(
            (0.2..0.2 + sphere_volume(1e-3) / c.volume() + 1e-12).contains(&f),
            "{f}"
        );
        assert!(no_overlap(&q));
        // none overlaps the existing spheres either
        assert!((0..q.len()).all(
            |a| (0..p.len()).all(|b| (q.pos[a] - p.pos[b]).norm() >= q.radius[a] + p.radius[b])
        ));
        assert!(q
            .pos
            .iter()
            .all(|x| ((x.x - 0.01).powi(2) + (x.y - 0.01).powi(2)).sqrt() <= 0.009 + 1e-12));
    }

    #[test]
    fn an_impossible_fill_says_how_far_it_got() {
        let b = Region::Box {
            min: Vec3::zeros(),
            max: Vec3::repeat(0.01),
        };
        match fill_random(
            b,
            FillTarget::Fraction(0.6),
            SizeDistribution::Fixed { radius: 5e-4 },
            1000.0,
            &Particles::new(),
            1,
        ) {
            Err(DemError::InsertionImpossible { fits, detail, .. }) => {
                assert!(fits > 100 && detail.contains("jammed"), "{fits} {detail}");
            }
            other => panic!("expected a jam, got {:?}", other.map(|p| p.len())),
        }
    }
}
