//! Phase two of case parsing: raw TOML values → [`Case`], with every error
//! collected and named by its key path.

use super::error::Errors;
use super::model::*;
use super::raw::*;
use std::path::Path;

/// Relative slack allowed when checking that one step divides another.
const DIVIDES_TOL: f64 = 1e-9;

pub fn validate(raw: RawCase, path: &Path) -> Result<Case, Vec<super::KeyError>> {
    let mut e = Errors::default();
    let meta = raw.case.unwrap_or_default();
    let name = e.req(&meta.name, "case.name", "a short case name, e.g. \"ergun-bed\"", String::new());
    let run = run(raw.run, &mut e);
    let gas = raw.gas.map(|g| gas(g, &mut e));
    let coupling = match (raw.coupling, &gas) {
        (Some(c), Some(_)) => Some(coupling(c, &mut e)),
        (None, Some(_)) => {
            e.missing("coupling", "a [coupling] table with `drag` and [coupling.grid] when [gas] is present");
            None
        }
        (Some(_), None) => {
            e.bad("coupling", "a table", "remove [coupling] or add a [gas] section: a DEM-only case has no coupling grid");
            None
        }
        (None, None) => None,
    };
    let dem = match raw.dem {
        Some(d) => dem(d, &run, &mut e),
        None => {
            e.missing("dem", "a [dem] section: every case has particles");
            dem(RawDem::default(), &run, &mut Errors::default())
        }
    };
    let verification = raw.verification.map(|v| verification(v, &mut e));
    if let (Some(_), None) = (&verification, &gas) {
        e.bad("verification", "a table", "remove [verification] or add a [gas] section: every verification kind measures a coupled result");
    }
    if let Some(c) = &coupling {
        check_grid_inside(&c.grid, &dem, &mut e);
    }
    let monitors = Monitors { bed_window: raw.monitors.and_then(|m| m.bed_window) };
    if let Some([lo, hi]) = monitors.bed_window {
        let (zmin, zmax) = (dem.domain_min[2], dem.domain_max[2]);
        if !(lo.is_finite() && hi.is_finite() && zmin <= lo && lo < hi && hi <= zmax) {
            e.bad("monitors.bed_window", format!("[{lo}, {hi}]"), &format!("two heights z_lo < z_hi inside the DEM domain [{zmin}, {zmax}] m"));
        }
    }
    if e.list.is_empty() {
        Ok(Case {
            name,
            description: meta.description.unwrap_or_default(),
            path: path.to_path_buf(),
            run,
            coupling,
            gas,
            dem,
            verification,
            monitors,
        })
    } else {
        Err(e.list)
    }
}

fn run(raw: Option<RawRun>, e: &mut Errors) -> Run {
    let r = raw.unwrap_or_else(|| {
        e.missing("run", "a [run] section with end_time and coupling_interval");
        RawRun::default()
    });
    let end_time = e.positive(r.end_time, "run.end_time", "s");
    let dt = e.positive(r.coupling_interval, "run.coupling_interval", "s");
    let ratio = end_time / dt;
    let steps = ratio.round().max(1.0) as u64;
    if r.end_time.is_some() && r.coupling_interval.is_some() && (ratio - ratio.round()).abs() > 1e-6 * ratio {
        e.bad(
            "run.end_time",
            end_time,
            &format!("a whole number of coupling intervals ({dt} s); {ratio:.4} is not"),
        );
    }
    let step_timeout = e.positive(r.step_timeout.or(Some(30.0)), "run.step_timeout", "s");
    Run {
        end_time,
        coupling_interval: dt,
        steps,
        gravity: e.finite3(r.gravity, "run.gravity", Some([0.0, 0.0, -9.81])),
        snapshot_every: r.snapshot_every.unwrap_or(0),
        step_timeout,
    }
}

fn coupling(c: RawCoupling, e: &mut Errors) -> Coupling {
    let drag = match e.choice(c.drag.as_deref(), "coupling.drag", &["schiller-naumann", "di-felice", "gidaspow"], None) {
        "di-felice" => DragLaw::DiFelice,
        "gidaspow" => DragLaw::Gidaspow,
        _ => DragLaw::SchillerNaumann,
    };
    let g = c.grid.unwrap_or_else(|| {
        e.missing("coupling.grid", "a [coupling.grid] table with origin, spacing and cells");
        RawGrid::default()
    });
    let origin = e.finite3(g.origin, "coupling.grid.origin", None);
    let spacing = match g.spacing {
        Some(s) if s.iter().all(|x| x.is_finite() && *x > 0.0) => s,
        Some(s) => {
            e.bad("coupling.grid.spacing", format!("{s:?}"), "three numbers > 0 in m");
            [1.0; 3]
        }
        None => {
            e.missing("coupling.grid.spacing", "three numbers > 0 in m");
            [1.0; 3]
        }
    };
    let cells = match g.cells {
        Some(c) if c.iter().all(|&n| (1..=4096).contains(&n)) => c.map(|n| n as usize),
        Some(c) => {
            e.bad("coupling.grid.cells", format!("{c:?}"), "three whole numbers in 1..=4096");
            [1; 3]
        }
        None => {
            e.missing("coupling.grid.cells", "three whole numbers in 1..=4096");
            [1; 3]
        }
    };
    Coupling { drag, grid: Grid { origin, spacing, cells } }
}

fn gas(g: RawGas, e: &mut Errors) -> Gas {
    e.choice(g.solver.as_deref(), "gas.solver", &["builtin"], Some("builtin"));
    e.choice(g.algorithm.as_deref(), "gas.algorithm", &["piso"], Some("piso"));
    let n = g.piso_correctors.unwrap_or(2);
    if !(1..=10).contains(&n) {
        e.bad("gas.piso_correctors", n, "a whole number in 1..=10");
    }
    let algorithm = Algorithm::Piso { correctors: n.clamp(1, 10) as usize };
    let max_iter = g.pressure_max_iter.unwrap_or(2000);
    if max_iter < 1 {
        e.bad("gas.pressure_max_iter", max_iter, "a whole number ≥ 1");
    }
    let b = g.boundaries.unwrap_or_else(|| {
        e.missing("gas.boundaries", "a [gas.boundaries] table with xmin, xmax, ymin, ymax, zmin, zmax");
        RawBoundaries::default()
    });
    let faces = [b.xmin, b.xmax, b.ymin, b.ymax, b.zmin, b.zmax];
    let boundaries: [Boundary; 6] = std::array::from_fn(|i| boundary(faces[i].as_ref(), FACE_NAMES[i], e));
    Gas {
        solver: GasSolverKind::Builtin,
        density: e.positive(g.density, "gas.density", "kg/m³"),
        viscosity: e.positive(g.viscosity, "gas.viscosity", "Pa s (dynamic viscosity)"),
        algorithm,
        pressure_tolerance: e.in_range(g.pressure_tolerance, "gas.pressure_tolerance", 1e-15, 1e-2, Some(1e-8)),
        pressure_max_iter: max_iter.max(1) as usize,
        momentum_tolerance: e.in_range(g.momentum_tolerance, "gas.momentum_tolerance", 1e-15, 1e-2, Some(1e-8)),
        boundaries,
    }
}

fn boundary(b: Option<&RawBoundary>, face: &str, e: &mut Errors) -> Boundary {
    let key = format!("gas.boundaries.{face}");
    let Some(b) = b else {
        e.missing(&key, "a boundary such as { type = \"wall\" }");
        return Boundary::Wall;
    };
    let kinds = ["wall", "slip", "velocity-inlet", "pressure-outlet"];
    match e.choice(b.kind.as_deref(), &format!("{key}.type"), &kinds, None) {
        "slip" => Boundary::Slip,
        "velocity-inlet" => Boundary::VelocityInlet(schedule(b, &key, e)),
        "pressure-outlet" => Boundary::PressureOutlet(finite(b.pressure, &format!("{key}.pressure"), Some(0.0), e)),
        _ => Boundary::Wall,
    }
}

fn schedule(b: &RawBoundary, key: &str, e: &mut Errors) -> Schedule {
    let given = [b.superficial_velocity.is_some(), b.ramp.is_some(), b.steps.is_some()];
    if given.iter().filter(|g| **g).count() != 1 {
        e.bad(key, "a velocity inlet", "exactly one of superficial_velocity, ramp = {from, to, t_start, t_end} or steps = {times, values}");
        return Schedule::Constant(0.0);
    }
    if let Some(v) = b.superficial_velocity {
        return Schedule::Constant(finite(Some(v), &format!("{key}.superficial_velocity"), None, e));
    }
    if let Some(r) = &b.ramp {
        let k = |s: &str| format!("{key}.ramp.{s}");
        let from = e.req(&r.from, &k("from"), "m/s", 0.0);
        let to = e.req(&r.to, &k("to"), "m/s", 0.0);
        let t_start = e.req(&r.t_start, &k("t_start"), "s", 0.0);
        let t_end = e.req(&r.t_end, &k("t_end"), "s, after t_start", 1.0);
        if !(t_end > t_start) {
            e.bad(&k("t_end"), t_end, &format!("a time after t_start = {t_start}"));
        }
        return Schedule::Ramp { from, to, t_start, t_end };
    }
    let s = b.steps.as_ref().unwrap();
    let times = e.req(&s.times, &format!("{key}.steps.times"), "a list of increasing times, s", vec![0.0]);
    let values = e.req(&s.values, &format!("{key}.steps.values"), "a list of velocities, m/s", vec![0.0]);
    if times.is_empty() || times.len() != values.len() || times.windows(2).any(|w| w[1] <= w[0]) {
        e.bad(&format!("{key}.steps"), format!("{} times, {} values", times.len(), values.len()), "as many values as times, times strictly increasing, at least one");
        return Schedule::Constant(0.0);
    }
    Schedule::Steps { times, values }
}

fn dem(d: RawDem, run: &Run, e: &mut Errors) -> Dem {
    let dt = e.positive(d.dt, "dem.dt", "s");
    let ratio = run.coupling_interval / dt;
    let substeps = ratio.round().max(1.0) as u64;
    if d.dt.is_some() && (ratio < 1.0 - DIVIDES_TOL || (ratio - ratio.round()).abs() > DIVIDES_TOL * ratio) {
        e.bad(
            "dem.dt",
            dt,
            &format!(
                "a step that divides run.coupling_interval = {} s a whole number of times ({ratio:.6} is not); e.g. {:e}",
                run.coupling_interval,
                dividing_step(run.coupling_interval, dt)
            ),
        );
    }
    let domain_min = e.finite3(d.domain_min, "dem.domain_min", None);
    let domain_max = e.finite3(d.domain_max, "dem.domain_max", None);
    if (0..3).any(|a| domain_max[a] <= domain_min[a]) && d.domain_min.is_some() && d.domain_max.is_some() {
        e.bad("dem.domain_max", format!("{domain_max:?}"), "each component greater than dem.domain_min's");
    }
    let p = d.particle.unwrap_or_else(|| {
        e.missing("dem.particle", "a [dem.particle] table with radius, density, young, poisson");
        RawParticle::default()
    });
    let particle = ParticleMaterial {
        radius: e.positive(p.radius, "dem.particle.radius", "m"),
        density: e.positive(p.density, "dem.particle.density", "kg/m³"),
        young: e.positive(p.young, "dem.particle.young", "Pa"),
        poisson: e.in_range(p.poisson, "dem.particle.poisson", 0.0, 0.499, None),
    };
    let w = d.wall.unwrap_or_default();
    let wall = WallMaterial {
        young: e.positive(w.young.or(Some(particle.young)), "dem.wall.young", "Pa"),
        poisson: e.in_range(w.poisson, "dem.wall.poisson", 0.0, 0.499, Some(particle.poisson)),
    };
    let pair = |r: Option<RawPair>, name: &str, e: &mut Errors| {
        let r = r.unwrap_or_else(|| {
            e.missing(&format!("dem.{name}"), "a table with restitution and friction");
            RawPair::default()
        });
        Pair {
            restitution: e.in_range(r.restitution, &format!("dem.{name}.restitution"), 0.01, 1.0, None),
            friction: e.in_range(r.friction, &format!("dem.{name}.friction"), 0.0, 10.0, None),
        }
    };
    let particle_particle = pair(d.particle_particle, "particle_particle", e);
    let particle_wall = pair(d.particle_wall, "particle_wall", e);
    let walls = d.walls.unwrap_or_default().iter().enumerate().map(|(i, w)| plane(w, i, e)).collect();
    let insert: Vec<Insert> = d.insert.unwrap_or_default().iter().enumerate().map(|(i, r)| insert(r, i, domain_min, domain_max, e)).collect();
    if insert.is_empty() {
        e.missing("dem.insert", "at least one [[dem.insert]] entry (kind = \"box-lattice\" or \"single\")");
    }
    Dem { dt, substeps, domain_min, domain_max, particle, wall, particle_particle, particle_wall, walls, insert }
}

fn plane(w: &RawPlane, i: usize, e: &mut Errors) -> Plane {
    let point = e.finite3(w.point, &format!("dem.walls[{i}].point"), None);
    let n = e.finite3(w.normal, &format!("dem.walls[{i}].normal"), None);
    let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    if !(len > 0.0) {
        if w.normal.is_some() {
            e.bad(&format!("dem.walls[{i}].normal"), format!("{n:?}"), "a non-zero vector pointing into the particle region");
        }
        return Plane { point, normal: [0.0, 0.0, 1.0] };
    }
    Plane { point, normal: n.map(|c| c / len) }
}

fn insert(r: &RawInsert, i: usize, lo: [f64; 3], hi: [f64; 3], e: &mut Errors) -> Insert {
    let key = |s: &str| format!("dem.insert[{i}].{s}");
    let inside = |p: [f64; 3]| (0..3).all(|a| p[a] >= lo[a] && p[a] <= hi[a]);
    match e.choice(r.kind.as_deref(), &key("kind"), &["box-lattice", "single"], None) {
        "single" => {
            let position = e.finite3(r.position, &key("position"), None);
            if r.position.is_some() && !inside(position) {
                e.bad(&key("position"), format!("{position:?}"), "a point inside dem.domain_min .. dem.domain_max");
            }
            Insert::Single { position, velocity: e.finite3(r.velocity, &key("velocity"), Some([0.0; 3])) }
        }
        _ => {
            let min = e.finite3(r.min, &key("min"), None);
            let max = e.finite3(r.max, &key("max"), None);
            if r.min.is_some() && r.max.is_some() && !(inside(min) && inside(max) && (0..3).all(|a| max[a] > min[a])) {
                e.bad(&key("max"), format!("{max:?}"), "a box min < max inside dem.domain_min .. dem.domain_max");
            }
            let count = match r.count {
                Some(c) if (1..=10_000_000).contains(&c) => c as usize,
                Some(c) => {
                    e.bad(&key("count"), c, "a whole number in 1..=10000000");
                    1
                }
                None => {
                    e.missing(&key("count"), "the number of particles to insert");
                    1
                }
            };
            Insert::BoxLattice { min, max, count, seed: r.seed.unwrap_or(1) as u64 }
        }
    }
}

fn verification(v: RawVerification, e: &mut Errors) -> Verification {
    let kind = match e.choice(v.kind.as_deref(), "verification.kind", &["settling-sphere", "ergun-bed", "fluidized-bed"], None) {
        "ergun-bed" => VerificationKind::ErgunBed,
        "fluidized-bed" => VerificationKind::FluidizedBed,
        _ => VerificationKind::SettlingSphere,
    };
    Verification {
        kind,
        tolerance: e.in_range(v.tolerance, "verification.tolerance", 0.0, 1.0, Some(0.05)),
        check_times: v.check_times.unwrap_or_default(),
        average_window: e.in_range(v.average_window, "verification.average_window", 0.0, 1e6, Some(0.0)),
        plateau_fraction: e.in_range(v.plateau_fraction, "verification.plateau_fraction", 0.0, 1.0, Some(0.25)),
    }
}

/// The coupling grid must cover the particle domain, or particles would leave
/// the gas region unnoticed.
fn check_grid_inside(g: &Grid, d: &Dem, e: &mut Errors) {
    let hi = g.max_corner();
    let tol = 1e-12;
    if (0..3).any(|a| d.domain_min[a] < g.origin[a] - tol || d.domain_max[a] > hi[a] + tol) {
        e.bad(
            "dem.domain_max",
            format!("{:?} .. {:?}", d.domain_min, d.domain_max),
            &format!("a DEM domain inside the coupling grid {:?} .. {:?}", g.origin, hi),
        );
    }
}

fn finite(v: Option<f64>, key: &str, default: Option<f64>, e: &mut Errors) -> f64 {
    e.finite3(v.map(|x| [x, 0.0, 0.0]), key, default.map(|d| [d, 0.0, 0.0]))[0]
}

/// The largest step ≤ `dt` of the form {1, 2, 2.5, 5} × 10^k that divides
/// `interval` a whole number of times (else interval / ceil(interval / dt)):
/// a suggestion a person would write into the case.
fn dividing_step(interval: f64, dt: f64) -> f64 {
    let fallback = interval / (interval / dt).ceil().max(1.0);
    let mut k = dt.log10().floor() as i32 + 1;
    while k > -15 {
        for m in [5.0, 2.5, 2.0, 1.0] {
            let c = m * 10f64.powi(k);
            let r = interval / c;
            if c <= dt * (1.0 + 1e-12) && (r - r.round()).abs() <= DIVIDES_TOL * r {
                return c;
            }
        }
        k -= 1;
    }
    fallback
}
