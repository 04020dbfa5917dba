//! Hermite interpolation on one interval: through values and slopes (cubic) or values, slopes
//! and curvatures (quintic), each giving the value and its first and second derivative.

/// Cubic Hermite value, first and second derivative on [t0, t1].
pub fn hermite(t0: f64, t1: f64, x0: f64, x1: f64, m0: f64, m1: f64, t: f64) -> (f64, f64, f64) {
    let h = t1 - t0;
    let s = (t - t0) / h;
    let (s2, s3) = (s * s, s * s * s);
    let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
    let h10 = s3 - 2.0 * s2 + s;
    let h01 = -2.0 * s3 + 3.0 * s2;
    let h11 = s3 - s2;
    let x = h00 * x0 + h10 * h * m0 + h01 * x1 + h11 * h * m1;
    let d00 = 6.0 * s2 - 6.0 * s;
    let d10 = 3.0 * s2 - 4.0 * s + 1.0;
    let d11 = 3.0 * s2 - 2.0 * s;
    let v = (d00 * x0 - d00 * x1) / h + d10 * m0 + d11 * m1;
    let e00 = 12.0 * s - 6.0;
    let e10 = 6.0 * s - 4.0;
    let e11 = 6.0 * s - 2.0;
    let a = (e00 * x0 - e00 * x1) / (h * h) + (e10 * m0 + e11 * m1) / h;
    (x, v, a)
}

/// Quintic Hermite value, first and second derivative on [t0, t1] through (x, ẋ, ẍ) at both ends.
///
/// Evaluated in power form: with s = (t − t0)/h and the end data scaled to s (x, h·ẋ, h²·ẍ),
/// x(s) = c₀ + c₁s + … + c₅s⁵ with c₀ = x₀, c₁ = hẋ₀, c₂ = h²ẍ₀/2 and c₃…c₅ from the quintic
/// Hermite basis (1 − 10s³ + 15s⁴ − 6s⁵, s − 6s³ + 8s⁴ − 3s⁵, (s² − 3s³ + 3s⁴ − s⁵)/2 and their
/// mirror images), then Horner for the value and both derivatives: a third of the work of
/// summing the eighteen basis polynomials.
#[inline]
pub fn quintic_hermite(t0: f64, t1: f64, p0: [f64; 3], p1: [f64; 3], t: f64) -> (f64, f64, f64) {
    let h = t1 - t0;
    quintic_hermite_at((t - t0) / h, h, 1.0 / h, p0, p1)
}

/// As [`quintic_hermite`] at s = (t − t0)/h on an interval of length `h` (`inv_h` = 1/h), for a
/// table that knows s and 1/h without dividing.
#[inline]
pub fn quintic_hermite_at(s: f64, h: f64, inv_h: f64, p0: [f64; 3], p1: [f64; 3]) -> (f64, f64, f64) {
    let (x0, d0, e0) = (p0[0], h * p0[1], h * h * p0[2]);
    let (x1, d1, e1) = (p1[0], h * p1[1], h * h * p1[2]);
    let dx = x1 - x0;
    let c2 = 0.5 * e0;
    let c3 = 10.0 * dx - 6.0 * d0 - 4.0 * d1 - 1.5 * e0 + 0.5 * e1;
    let c4 = -15.0 * dx + 8.0 * d0 + 7.0 * d1 + 1.5 * e0 - e1;
    let c5 = 6.0 * dx - 3.0 * d0 - 3.0 * d1 - 0.5 * e0 + 0.5 * e1;
    let x = ((((c5 * s + c4) * s + c3) * s + c2) * s + d0) * s + x0;
    let v = (((5.0 * c5 * s + 4.0 * c4) * s + 3.0 * c3) * s + 2.0 * c2) * s + d0;
    let a = ((20.0 * c5 * s + 12.0 * c4) * s + 6.0 * c3) * s + 2.0 * c2;
    (x, v * inv_h, a * (inv_h * inv_h))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hermite_reproduces_a_cubic() {
        let f = |t: f64| 1.0 + 2.0 * t - t * t + 0.5 * t * t * t;
        let df = |t: f64| 2.0 - 2.0 * t + 1.5 * t * t;
        let (x, v, a) = hermite(0.5, 1.5, f(0.5), f(1.5), df(0.5), df(1.5), 1.1);
        assert!((x - f(1.1)).abs() < 1e-12);
        assert!((v - df(1.1)).abs() < 1e-12);
        assert!((a - (-2.0 + 3.0 * 1.1)).abs() < 1e-12);
    }

    #[test]
    fn quintic_hermite_matches_the_end_data_and_the_basis_form() {
        let (t0, t1) = (2.0, 2.02);
        let (p0, p1) = ([0.731, -1.27, 3.9], [0.705, -1.31, 4.4]);
        let (x, v, a) = quintic_hermite(t0, t1, p0, p1, t0);
        assert!((x - p0[0]).abs() < 1e-15 && (v - p0[1]).abs() < 1e-12 && (a - p0[2]).abs() < 1e-9);
        let (x, v, a) = quintic_hermite(t0, t1, p0, p1, t1);
        assert!((x - p1[0]).abs() < 1e-15 && (v - p1[1]).abs() < 1e-12 && (a - p1[2]).abs() < 1e-9);
        // the sum of the basis polynomials, at an inner point
        let (h, s) = (t1 - t0, 0.37f64);
        let (s2, s3, s4, s5) = (s * s, s * s * s, s.powi(4), s.powi(5));
        let b = [
            1.0 - 10.0 * s3 + 15.0 * s4 - 6.0 * s5,
            s - 6.0 * s3 + 8.0 * s4 - 3.0 * s5,
            0.5 * (s2 - 3.0 * s3 + 3.0 * s4 - s5),
            10.0 * s3 - 15.0 * s4 + 6.0 * s5,
            -4.0 * s3 + 7.0 * s4 - 3.0 * s5,
            0.5 * (s3 - 2.0 * s4 + s5),
        ];
        let c = [p0[0], h * p0[1], h * h * p0[2], p1[0], h * p1[1], h * h * p1[2]];
        let basis: f64 = b.iter().zip(&c).map(|(b, c)| b * c).sum();
        assert!((quintic_hermite(t0, t1, p0, p1, t0 + s * h).0 - basis).abs() < 1e-15);
    }

    #[test]
    fn quintic_hermite_reproduces_a_quintic() {
        let f = |t: f64| {
            [
                1.0 - t + 2.0 * t.powi(3) - 0.5 * t.powi(5),
                -1.0 + 6.0 * t * t - 2.5 * t.powi(4),
                12.0 * t - 10.0 * t.powi(3),
            ]
        };
        let (t0, t1, t) = (0.3, 1.1, 0.77);
        let (x, v, a) = quintic_hermite(t0, t1, f(t0), f(t1), t);
        let e = f(t);
        assert!((x - e[0]).abs() < 1e-12 && (v - e[1]).abs() < 1e-11 && (a - e[2]).abs() < 1e-10);
    }
}
