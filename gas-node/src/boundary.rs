//! Boundary conditions on the six faces of the box.
//!
//! Domain faces are numbered `2*axis + side`: 0 xmin, 1 xmax, 2 ymin, 3 ymax,
//! 4 zmin, 5 zmax (side 0 = low, 1 = high).

use crate::error::{require_finite, GasError};
use crate::schedule::Schedule;

/// Domain face numbers (`2*axis + side`).
pub const XMIN: usize = 0;
pub const XMAX: usize = 1;
pub const YMIN: usize = 2;
pub const YMAX: usize = 3;
pub const ZMIN: usize = 4;
pub const ZMAX: usize = 5;

/// Condition on one domain face.
///
/// - `Wall`: no slip, all velocity components zero at the face.
/// - `Slip`: symmetry plane, zero normal velocity and zero tangential stress.
/// - `VelocityInlet`: prescribed SUPERFICIAL normal velocity `ε u·n_in` \[m/s\]
///   (i.e. the volumetric flux per unit face area), positive INTO the domain;
///   tangential velocity zero. The interstitial face velocity is this value
///   divided by the voidage of the adjacent cell.
/// - `PressureOutlet`: modified pressure `p' = p − ρ g·(x − origin)` fixed to
///   `p` on the face, zero normal gradient of all velocity components.
/// - `Periodic`: must be set on both faces of an axis; the box is then periodic
///   along that axis (modified pressure periodic too; drive such flows with the
///   explicit source `S`).
#[derive(Debug, Clone, PartialEq)]
pub enum Boundary {
    Wall,
    Slip,
    VelocityInlet { normal_superficial: Schedule },
    PressureOutlet { p: f64 },
    Periodic,
}

/// Copy-free classification used by the discretization.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum SideKind {
    Wall,
    Slip,
    Inlet,
    Outlet,
    Periodic,
}

impl Boundary {
    pub(crate) fn kind(&self) -> SideKind {
        match self {
            Boundary::Wall => SideKind::Wall,
            Boundary::Slip => SideKind::Slip,
            Boundary::VelocityInlet { .. } => SideKind::Inlet,
            Boundary::PressureOutlet { .. } => SideKind::Outlet,
            Boundary::Periodic => SideKind::Periodic,
        }
    }
}

/// Checks every face's values and that periodicity is set in pairs.
pub(crate) fn validate(boundaries: &[Boundary; 6]) -> Result<(), GasError> {
    for (face, b) in boundaries.iter().enumerate() {
        match b {
            Boundary::VelocityInlet { normal_superficial } => normal_superficial.validate()?,
            Boundary::PressureOutlet { p } => require_finite(*p, "outlet pressure")?,
            _ => {}
        }
        let partner = face ^ 1;
        let (a, b2) = (
            b.kind() == SideKind::Periodic,
            boundaries[partner].kind() == SideKind::Periodic,
        );
        if a != b2 {
            return Err(GasError::bad(format!(
                "face {face} and face {partner} must both be Periodic or neither"
            )));
        }
    }
    Ok(())
}

/// Outward normal sign of domain face `face`: −1 on low faces, +1 on high.
#[inline]
pub(crate) fn outward_sign(face: usize) -> f64 {
    if face.is_multiple_of(2) {
        -1.0
    } else {
        1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn periodic_must_be_paired() {
        let mut b = [
            Boundary::Wall,
            Boundary::Wall,
            Boundary::Wall,
            Boundary::Wall,
            Boundary::Wall,
            Boundary::Wall,
        ];
        assert!(validate(&b).is_ok());
        b[XMIN] = Boundary::Periodic;
        assert!(validate(&b).is_err());
        b[XMAX] = Boundary::Periodic;
        assert!(validate(&b).is_ok());
    }

    #[test]
    fn bad_values_rejected() {
        let mut b = [
            Boundary::Wall,
            Boundary::Wall,
            Boundary::Wall,
            Boundary::Wall,
            Boundary::Wall,
            Boundary::Wall,
        ];
        b[ZMAX] = Boundary::PressureOutlet { p: f64::INFINITY };
        assert!(validate(&b).is_err());
        b[ZMAX] = Boundary::PressureOutlet { p: 0.0 };
        b[ZMIN] = Boundary::VelocityInlet {
            normal_superficial: Schedule::Steps {
                times: vec![],
                values: vec![],
            },
        };
        assert!(validate(&b).is_err());
        assert_eq!(outward_sign(ZMIN), -1.0);
        assert_eq!(outward_sign(YMAX), 1.0);
    }
}
