//! The Dormand–Prince 5(4) embedded Runge–Kutta step that tracking integrates with.

use nalgebra::SVector;

/// Nodes c_s of the tableau.
const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
/// Coefficients a_sp.
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// Weights of the 5th-order solution (the last stage is its first-same-as-last derivative).
const B5: [f64; 7] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
    0.0,
];
/// Weights of the embedded 4th-order solution.
const B4: [f64; 7] = [
    5179.0 / 57600.0,
    0.0,
    7571.0 / 16695.0,
    393.0 / 640.0,
    -92097.0 / 339200.0,
    187.0 / 2100.0,
    1.0 / 40.0,
];

/// One step of θ̇ = f(t, θ) of length `h` from `(t, q)`, with `k1` = f(t, q): the
/// 5th-order state and the RMS of the error estimate scaled by `atol + rtol |θ|`
/// (accept where ≤ 1). Where `f` fails (`None`), the error is ∞ and the state `q`.
pub(crate) fn step<const N: usize>(
    mut f: impl FnMut(f64, &SVector<f64, N>) -> Option<SVector<f64, N>>,
    (t, q): (f64, &SVector<f64, N>),
    k1: &SVector<f64, N>,
    h: f64,
    (atol, rtol): (f64, f64),
) -> (SVector<f64, N>, f64) {
    let mut k = [*k1; 7];
    for s in 1..7 {
        let mut qs = *q;
        for (p, kp) in k.iter().enumerate().take(s) {
            qs += kp * (A[s][p] * h);
        }
        match f(t + C[s] * h, &qs) {
            Some(dq) => k[s] = dq,
            None => return (*q, f64::INFINITY),
        }
    }
    let weighted = |b: &[f64; 7]| {
        *q + (0..7).fold(SVector::<f64, N>::zeros(), |acc, s| acc + k[s] * (b[s] * h))
    };
    let (q5, q4) = (weighted(&B5), weighted(&B4));
    let err = (0..N)
        .map(|i| ((q5[i] - q4[i]) / (atol + rtol * q5[i].abs().max(q[i].abs()))).powi(2))
        .sum::<f64>()
        / N as f64;
    (q5, err.sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exponential_growth_to_fifth_order() {
        let f = |_: f64, q: &SVector<f64, 1>| Some(*q);
        for h in [0.1, 0.05] {
            let (q1, err) = step(
                f,
                (0.0, &SVector::from([1.0])),
                &SVector::from([1.0]),
                h,
                (1e-12, 1e-12),
            );
            // local error of a 5th-order step is O(h^6): below 2e-9 at h = 0.1
            assert!(
                (q1[0] - f64::exp(h)).abs() < 2e-9 * (h / 0.1).powi(6),
                "{h}: {}",
                q1[0]
            );
            assert!(err.is_finite() && err > 0.0);
        }
    }

    #[test]
    fn a_failing_rate_rejects_the_step() {
        let mut calls = 0;
        let f = |_: f64, _: &SVector<f64, 2>| {
            calls += 1;
            (calls < 3).then(|| SVector::from([1.0, 0.0]))
        };
        let q = SVector::from([0.5, 0.5]);
        let (q1, err) = step(f, (0.0, &q), &SVector::from([1.0, 0.0]), 0.1, (1e-9, 1e-9));
        assert_eq!((q1, err), (q, f64::INFINITY));
    }
}
