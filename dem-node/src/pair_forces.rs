//! The particle–particle force loop, generic over the contact law and the
//! rolling law of the pair kind (monomorphized by [`crate::with_pair_model!`]
//! in the solver: no dynamic dispatch per contact).
//!
//! Per listed pair: the overlap δ = r_a + r_b − |x_a − x_b| (a cohesive law
//! keeps a touching pair down to δ = −reach), the normal n from b to a, one
//! contact point for both at x_a − ℓ_a n = x_b + ℓ_b n with the lever arms
//! ℓ = r − δ/2 (ℓ_a + ℓ_b = distance, so the torques conserve angular momentum
//! exactly), the contact-point slip u of the half-step velocities, and the
//! normal velocity of the dampers' end-of-step prediction
//! ([`crate::contact::damping`]). Then the law's force, equal and opposite,
//! its torques (−ℓ n) × F_t, and the rolling torque (on a; −it on b).

use crate::contact::damping::Dampers;
use crate::contact::rolling::{RollingInput, RollingLaw};
use crate::contact::ContactLaw;
use crate::neighbour_list::NeighbourList;
use crate::params::Vec3;
use crate::particles::Particles;
use crate::stats::ContactTally;

/// Add the forces and torques of all listed pairs to `p.force`, `p.torque`
/// and the dampers' share and rates to `dmp`; histories advance by `dt_hist`.
#[allow(clippy::too_many_arguments)]
#[inline(never)]
pub fn pair_forces<L: ContactLaw, R: RollingLaw>(
    law: &L,
    rolling: &R,
    list: &mut NeighbourList,
    p: &mut Particles,
    inv_m: &[f64],
    inv_i: &[f64],
    dmp: &mut Dampers,
    dt_hist: f64,
    tally: &mut ContactTally,
) {
    let (pos, vel, omega, radius, mass) = (&p.pos, &p.vel, &p.omega, &p.radius, &p.mass);
    let inertia = &p.inertia;
    let (force, torque) = (&mut p.force, &mut p.torque);
    let (pairs, roll) = list.pairs_and_roll_mut();
    let mut no_roll = Vec3::zeros();
    for (k, pair) in pairs.iter_mut().enumerate() {
        let (a, b) = (pair.a as usize, pair.b as usize);
        let (ra, rb) = (radius[a], radius[b]);
        let d = pos[a] - pos[b];
        let d2 = d.norm_squared();
        let mut reach = ra + rb;
        if L::COHESIVE && pair.touching {
            reach += law.reach(ra * rb / (ra + rb));
        }
        if d2 >= reach * reach {
            // write only on separation: most listed pairs stay apart for
            // many steps, and rewriting them costs memory traffic
            if pair.touching {
                pair.touching = false;
                pair.xi = Vec3::zeros();
                if R::HISTORY {
                    roll[k] = Vec3::zeros();
                }
            }
            continue;
        }
        pair.touching = true;
        let dist = d2.sqrt();
        // coincident centres have no normal; any fixed choice is as good
        let n = if dist > 0.0 {
            d * (1.0 / dist)
        } else {
            Vec3::x()
        };
        let delta = ra + rb - dist;
        let r_star = ra * rb / (ra + rb);
        let m_star = mass[a] * mass[b] / (mass[a] + mass[b]);
        let (la, lb) = (ra - 0.5 * delta, rb - 0.5 * delta);
        let u = vel[a] - vel[b] - (omega[a] * la + omega[b] * lb).cross(&n);
        let vn = (dmp.vel[a] - dmp.vel[b]).dot(&n);
        // the dampers relax the relative motion through both bodies' inertia
        let inv_m_ab = inv_m[a] + inv_m[b];
        let compliance = [inv_m_ab, inv_m_ab + la * la * inv_i[a] + lb * lb * inv_i[b]];
        let ctx = dmp.context(compliance, dmp.rates.pair(a, b));
        let f = law.force(
            delta,
            r_star,
            m_star,
            &n,
            vn,
            &u,
            dt_hist,
            &ctx,
            &mut pair.xi,
        );
        force[a] += f.force;
        force[b] -= f.force;
        dmp.force[a] += f.damping;
        dmp.force[b] -= f.damping;
        dmp.rates.add(a, f.rates);
        dmp.rates.add(b, f.rates);
        // T = (−ℓ_a n) × F_t on a; on b, (ℓ_b n) × (−F_t): the same sign
        let nxf = n.cross(&f.tangential);
        torque[a] -= nxf * la;
        torque[b] -= nxf * lb;
        if R::ACTIVE {
            let (ia, ib) = (
                inertia[a] + mass[a] * ra * ra,
                inertia[b] + mass[b] * rb * rb,
            );
            let input = RollingInput {
                omega_rel: omega[a] - omega[b],
                n,
                r_roll: r_star,
                f_n: f.normal,
                k_n: f.stiffness,
                inertia: ia * ib / (ia + ib),
                dt_hist,
            };
            let hist = if R::HISTORY {
                &mut roll[k]
            } else {
                &mut no_roll
            };
            let m = rolling.torque(&input, hist);
            torque[a] += m;
            torque[b] -= m;
        }
        tally.add_pair(delta / ra.min(rb));
    }
}
