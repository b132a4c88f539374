//! Fluid–particle drag laws, each written as the particle drag coefficient
//! β_p [kg/s] of F_d = β_p (u_g − v) on one sphere of diameter d in a cell of
//! voidage ε, with |u_r| = |u_g − v| the interstitial slip speed.
//!
//! Every law is arranged so that u_r → 0 and (where the law allows it) ε → 1
//! involve no division by zero: C_D |u_r| is evaluated as one finite expression.
//! Voidage-dependent laws are defined for 0 < ε ≤ 1 only; the caller refuses ε ≤ 0.

use crate::params::DragLaw;
use std::f64::consts::PI;

/// β_p [kg/s] of `law` for gas density `rho_f`, viscosity `mu`, particle diameter
/// `d`, cell voidage `eps` and slip speed `slip` = |u_g − v|. Static dispatch on
/// the enum; see the individual functions for formulas and validity.
#[inline]
pub fn beta_p(law: DragLaw, rho_f: f64, mu: f64, d: f64, eps: f64, slip: f64) -> f64 {
    match law {
        DragLaw::SchillerNaumann => schiller_naumann(rho_f, mu, d, slip),
        DragLaw::DiFelice => di_felice(rho_f, mu, d, eps, slip),
        DragLaw::Gidaspow => gidaspow(rho_f, mu, d, eps, slip),
    }
}

/// C_D |u_r| of Schiller–Naumann at Re = ε ρ_f d |u_r| / μ:
/// C_D = 24/Re (1 + 0.15 Re^0.687) for Re < 1000, else 0.44 (Schiller and Naumann
/// 1933). Written as 24 μ/(ε ρ_f d) (1 + 0.15 Re^0.687), finite at u_r = 0.
#[inline]
fn schiller_naumann_cd_slip(rho_f: f64, mu: f64, d: f64, eps: f64, slip: f64) -> f64 {
    let re = eps * rho_f * d * slip / mu;
    if re < 1000.0 {
        24.0 * mu / (eps * rho_f * d) * (1.0 + 0.15 * re.powf(0.687))
    } else {
        0.44 * slip
    }
}

/// Single sphere, Schiller–Naumann (voidage not used):
/// Re = ρ_f d |u_r| / μ; β_p = 3 π μ d (1 + 0.15 Re^0.687) for Re < 1000, else
/// β_p = 0.44 · ½ ρ_f (π d²/4) |u_r|. Valid for an isolated rigid sphere, Re up to
/// about 2·10⁵ (drag crisis above).
#[inline]
pub fn schiller_naumann(rho_f: f64, mu: f64, d: f64, slip: f64) -> f64 {
    let re = rho_f * d * slip / mu;
    if re < 1000.0 {
        3.0 * PI * mu * d * (1.0 + 0.15 * re.powf(0.687))
    } else {
        0.44 * 0.5 * rho_f * (PI * d * d / 4.0) * slip
    }
}

/// Di Felice (1994; seed 003 eqs 5–6) with the Dallavalle coefficient
/// C_D = (0.63 + 4.8/√Re)², Re = ε ρ_f d |u_r| / μ:
/// F = ½ C_D ρ_f (π d²/4) ε² |u_r| u_r ε^(−χ), χ = 3.7 − 0.65 exp(−(1.5 − log₁₀ Re)²/2),
/// with u_r the interstitial slip (so ε²|u_r|u_r = |U|U with the superficial slip U,
/// i.e. the ε^(2−χ) form of the cards). C_D |u_r| = (0.63 √|u_r| + 4.8 √(μ/(ε ρ_f d)))²
/// keeps u_r → 0 finite; there Re → 0 and χ → 3.7. Valid for spheres,
/// 10⁻² < Re < 10⁴ (the range of the fit), 0 < ε ≤ 1.
#[inline]
pub fn di_felice(rho_f: f64, mu: f64, d: f64, eps: f64, slip: f64) -> f64 {
    let re = eps * rho_f * d * slip / mu;
    let chi = if re > 0.0 {
        let l = 1.5 - re.log10();
        3.7 - 0.65 * (-0.5 * l * l).exp()
    } else {
        3.7
    };
    let s = 0.63 * slip.sqrt() + 4.8 * (mu / (eps * rho_f * d)).sqrt();
    0.5 * s * s * rho_f * (PI * d * d / 4.0) * eps.powf(2.0 - chi)
}

/// Gidaspow (1994): Ergun for ε ≤ 0.8,
/// β = 150 (1−ε)² μ/(ε d²) + 1.75 (1−ε) ρ_f |u_r|/d; Wen–Yu for ε > 0.8,
/// β = ¾ C_D ε (1−ε) ρ_f |u_r|/d ε^−2.65 with Schiller–Naumann C_D at
/// Re = ε ρ_f d |u_r|/μ; per particle β_p = V_p β/(1−ε) (seed 000 eq 9).
/// The factor (1−ε) is cancelled analytically, so ε → 1 is finite (the Wen–Yu
/// branch then tends to the single-sphere Schiller–Naumann drag). Valid for
/// 0 < ε ≤ 1, monodisperse spheres; the switch at 0.8 is discontinuous.
#[inline]
pub fn gidaspow(rho_f: f64, mu: f64, d: f64, eps: f64, slip: f64) -> f64 {
    let v_p = PI * d * d * d / 6.0;
    if eps <= 0.8 {
        v_p * (150.0 * (1.0 - eps) * mu / (eps * d * d) + 1.75 * rho_f * slip / d)
    } else {
        let cd_slip = schiller_naumann_cd_slip(rho_f, mu, d, eps, slip);
        v_p * 0.75 * cd_slip * rho_f / d * eps.powf(-1.65)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const G: f64 = 9.81;

    /// Terminal speed v of a sphere with (ρ_p − ρ_f) V g = β_p(v) v, by bisection.
    fn terminal(beta: impl Fn(f64) -> f64, d: f64, rho_p: f64, rho_f: f64) -> f64 {
        let w = (rho_p - rho_f) * PI * d * d * d / 6.0 * G;
        let (mut lo, mut hi) = (0.0, 100.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if beta(mid) * mid < w {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }

    #[test]
    fn schiller_naumann_is_stokes_at_low_re_and_newton_above_1000() {
        let (rho, mu, d) = (1.2, 1.8e-5, 1e-4);
        let b = schiller_naumann(rho, mu, d, 1e-9);
        assert!((b / (3.0 * PI * mu * d) - 1.0).abs() < 1e-6);
        let slip = 2000.0 * mu / (rho * d); // Re = 2000
        let newton = 0.44 * 0.5 * rho * PI * d * d / 4.0 * slip;
        assert!((schiller_naumann(rho, mu, d, slip) - newton).abs() < 1e-15 * newton);
        // the Gidaspow Wen–Yu branch at ε = 1 is the single-sphere law
        let s = 0.3;
        let a = gidaspow(rho, mu, d, 1.0, s);
        assert!((a / schiller_naumann(rho, mu, d, s) - 1.0).abs() < 1e-13);
    }

    #[test]
    fn card_terminal_velocities() {
        // single-particle settling card: d = 100 µm, ρ_p = 3000, ρ_f = 10, μ = 1e-4
        let (d, rho_p, rho_f, mu) = (1e-4, 3000.0, 10.0, 1e-4);
        let v_sn = terminal(|v| schiller_naumann(rho_f, mu, d, v), d, rho_p, rho_f);
        let v_df = terminal(|v| di_felice(rho_f, mu, d, 1.0, v), d, rho_p, rho_f);
        let v_st = (rho_p - rho_f) * G * d * d / (18.0 * mu);
        // the card's computed values (0.1373, 0.1286, 0.1630 m/s), as a cross-check
        assert!((v_sn / 0.1373 - 1.0).abs() < 1e-3, "{v_sn}");
        assert!((v_df / 0.1286 - 1.0).abs() < 1e-3, "{v_df}");
        assert!((v_st / 0.1630 - 1.0).abs() < 1e-3, "{v_st}");
    }

    #[test]
    fn di_felice_matches_dallavalle_form_and_is_finite_at_rest() {
        let (rho, mu, d, eps, s): (f64, f64, f64, f64, f64) = (10.0, 1e-4, 1e-3, 0.6, 0.2);
        let re = eps * rho * d * s / mu;
        let cd = (0.63 + 4.8 / re.sqrt()).powi(2);
        let chi = 3.7 - 0.65 * (-(1.5 - re.log10()).powi(2) / 2.0).exp();
        let f = 0.5 * cd * rho * PI * d * d / 4.0 * eps * eps * s * s * eps.powf(-chi);
        let b = di_felice(rho, mu, d, eps, s);
        assert!((b * s / f - 1.0).abs() < 1e-13);
        let b0 = di_felice(rho, mu, d, eps, 0.0);
        assert!(b0.is_finite() && b0 > 0.0);
        // continuous towards zero slip
        assert!((di_felice(rho, mu, d, eps, 1e-14) / b0 - 1.0).abs() < 1e-3);
    }

    #[test]
    fn gidaspow_reproduces_ergun_in_packed_bed() {
        // packed-bed card: d = 1 mm, ε = 0.451, ρ_f = 10, μ = 1.5e-3, bed 15.6 mm
        let (d, eps, rho, mu, h): (f64, f64, f64, f64, f64) = (1e-3, 0.451, 10.0, 1.5e-3, 15.6e-3);
        let v_p = PI * d * d * d / 6.0;
        let n = (1.0 - eps) / v_p; // particles per m³
        for (k, u_sup) in [0.005, 0.010, 0.015, 0.020].into_iter().enumerate() {
            let u = u_sup / eps; // interstitial slip
            let force_density = n * gidaspow(rho, mu, d, eps, u) * u / eps;
            let ergun = 150.0 * (1.0 - eps).powi(2) * mu * u_sup / (eps.powi(3) * d * d)
                + 1.75 * (1.0 - eps) * rho * u_sup * u_sup / (eps.powi(3) * d);
            assert!((force_density / ergun - 1.0).abs() < 1e-12, "U = {u_sup}");
            // the card's "about" values of Δp (57.5 … 230.5 Pa), as a cross-check
            let card = [57.5, 115.1, 172.8, 230.5][k];
            assert!((ergun * h / card - 1.0).abs() < 5e-3, "{}", ergun * h);
        }
    }

    #[test]
    fn gidaspow_wen_yu_branch_follows_formula() {
        let (rho, mu, d, eps, s): (f64, f64, f64, f64, f64) = (10.0, 1.5e-3, 1e-3, 0.9, 0.5);
        let re = eps * rho * d * s / mu;
        let cd = 24.0 / re * (1.0 + 0.15 * re.powf(0.687));
        let beta = 0.75 * cd * eps * (1.0 - eps) * rho * s / d * eps.powf(-2.65);
        let expect = PI * d * d * d / 6.0 * beta / (1.0 - eps);
        assert!((gidaspow(rho, mu, d, eps, s) / expect - 1.0).abs() < 1e-13);
        assert!(gidaspow(rho, mu, d, 0.9, 0.0).is_finite());
        assert!(gidaspow(rho, mu, d, 1.0, 0.0) > 0.0);
        assert_eq!(
            beta_p(DragLaw::Gidaspow, rho, mu, d, eps, s),
            gidaspow(rho, mu, d, eps, s)
        );
    }
}
