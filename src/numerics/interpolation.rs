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
#[inline]
pub fn quintic_hermite(t0: f64, t1: f64, p0: [f64; 3], p1: [f64; 3], t: f64) -> (f64, f64, f64) {
    let h = t1 - t0;
    let s = (t - t0) / h;
    let (s2, s3) = (s * s, s * s * s);
    let (s4, s5) = (s3 * s, s3 * s2);
    let b = [
        1.0 - 10.0 * s3 + 15.0 * s4 - 6.0 * s5,
        s - 6.0 * s3 + 8.0 * s4 - 3.0 * s5,
        0.5 * (s2 - 3.0 * s3 + 3.0 * s4 - s5),
        10.0 * s3 - 15.0 * s4 + 6.0 * s5,
        -4.0 * s3 + 7.0 * s4 - 3.0 * s5,
        0.5 * (s3 - 2.0 * s4 + s5),
    ];
    let d = [
        -30.0 * s2 + 60.0 * s3 - 30.0 * s4,
        1.0 - 18.0 * s2 + 32.0 * s3 - 15.0 * s4,
        0.5 * (2.0 * s - 9.0 * s2 + 12.0 * s3 - 5.0 * s4),
        30.0 * s2 - 60.0 * s3 + 30.0 * s4,
        -12.0 * s2 + 28.0 * s3 - 15.0 * s4,
        0.5 * (3.0 * s2 - 8.0 * s3 + 5.0 * s4),
    ];
    let dd = [
        -60.0 * s + 180.0 * s2 - 120.0 * s3,
        -36.0 * s + 96.0 * s2 - 60.0 * s3,
        0.5 * (2.0 - 18.0 * s + 36.0 * s2 - 20.0 * s3),
        60.0 * s - 180.0 * s2 + 120.0 * s3,
        -24.0 * s + 84.0 * s2 - 60.0 * s3,
        0.5 * (6.0 * s - 24.0 * s2 + 20.0 * s3),
    ];
    let c = [p0[0], h * p0[1], h * h * p0[2], p1[0], h * p1[1], h * h * p1[2]];
    let dot = |w: &[f64; 6]| w.iter().zip(&c).map(|(a, b)| a * b).sum::<f64>();
    (dot(&b), dot(&d) / h, dot(&dd) / (h * h))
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
