//! Classical fixed-step Runge–Kutta 4, kept for comparison with the adaptive
//! solver (convergence-order tests and the integrator benchmark).

/// One RK4 step of size `h` from (t, y).
#[inline]
pub fn step<const N: usize, F: FnMut(f64, &[f64; N]) -> [f64; N]>(
    f: &mut F,
    t: f64,
    y: &[f64; N],
    h: f64,
) -> [f64; N] {
    let k1 = f(t, y);
    let y2: [f64; N] = std::array::from_fn(|i| y[i] + 0.5 * h * k1[i]);
    let k2 = f(t + 0.5 * h, &y2);
    let y3: [f64; N] = std::array::from_fn(|i| y[i] + 0.5 * h * k2[i]);
    let k3 = f(t + 0.5 * h, &y3);
    let y4: [f64; N] = std::array::from_fn(|i| y[i] + h * k3[i]);
    let k4 = f(t + h, &y4);
    std::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

/// Integrates from (t0, y0) to t1 in `n` equal steps.
pub fn integrate<const N: usize, F: FnMut(f64, &[f64; N]) -> [f64; N]>(
    f: &mut F,
    t0: f64,
    y0: [f64; N],
    t1: f64,
    n: usize,
) -> [f64; N] {
    let h = (t1 - t0) / n.max(1) as f64;
    let mut y = y0;
    for i in 0..n.max(1) {
        y = step(f, t0 + i as f64 * h, &y, h);
    }
    y
}
