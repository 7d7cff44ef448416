//! Adaptive Dormand–Prince 5(4) integration of y' = f(t, y) with dense output and terminal
//! events.
//!
//! - Method: the embedded pair of Dormand & Prince (1980), FSAL, error estimated from the
//!   difference of the 5th- and 4th-order solutions, standard step control
//!   h ← h·clamp(0.9·err^(−1/5), 0.2, 5) (no growth right after a rejection).
//! - Dense output: Hairer's continuous extension of order 4 (Hairer, Nørsett & Wanner,
//!   *Solving ODEs I*, §II.6, code `dopri5`), so that events and samples between steps cost no
//!   extra right-hand-side evaluations.
//! - Events: scalar functions g_k(t, y); an event fires when g_k changes sign over an accepted
//!   step; its position is located on the dense output with Brent's method to `event_tol`, and
//!   the integration stops there (all events here are terminal). At a fired event the other
//!   functions are checked again, so one that dipped below zero inside the step and is still
//!   below at the event is located too.
//! - Piecewise right-hand sides (a drag curve's pieces, a measured profile's levels) are
//!   integrated one piece at a time when the caller says where the pieces end: f is then
//!   evaluated in a *regime* the caller keeps (one piece's formula, extended smoothly past its
//!   ends), the switching functions (positive inside the regime) are watched like events, and
//!   a step ends where the first of them reaches zero; the caller switches regime there (told
//!   by `on_step`) and the next step starts afresh. No step then straddles a jump or a kink,
//!   so there is no cascade of rejected steps and the solution keeps full order.
//! - A right-hand side with jumps the caller does not announce is handled by step rejection:
//!   the error estimate of a step that straddles a jump is large, the step shrinks until the
//!   jump's contribution is near tolerance, and integration continues at full order on the far
//!   side. This costs a handful of rejected steps per jump and leaves a local error of ~100×
//!   the tolerance at the jump (measured in the tests below: 1.2e-8 for rtol 1e-10).

// The stage formulas index several arrays (k1…k7, y, r) in lockstep; index loops say that
// more plainly than zipped iterators.
#![allow(clippy::needless_range_loop)]

use crate::numerics::root;

/// Options of the integrator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Relative tolerance [-].
    pub rtol: f64,
    /// Absolute tolerance, in the units of each component.
    pub atol: f64,
    /// First step (0: choose automatically).
    pub first_step: f64,
    /// Largest step allowed (∞: none).
    pub max_step: f64,
    /// Accepted + rejected step limit.
    pub max_steps: usize,
    /// Absolute tolerance in t of located events.
    pub event_tol: f64,
    /// How many of the event functions are terminal (the first ones); the others are
    /// switching functions (see [`integrate`]).
    pub terminal_events: usize,
    /// Components that are one vector (start, end): the error of each is measured against
    /// the vector's length rather than its own size, so that a component passing through
    /// zero (a vector turning through an axis) is not held to the absolute tolerance. Empty:
    /// every component on its own.
    pub vectors: &'static [(usize, usize)],
}

impl Default for Options {
    fn default() -> Self {
        Self {
            rtol: 1e-9,
            atol: 1e-9,
            first_step: 0.0,
            max_step: f64::INFINITY,
            max_steps: 100_000,
            event_tol: 1e-10,
            terminal_events: usize::MAX,
            vectors: &[],
        }
    }
}

/// Why the integration stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Termination {
    /// Event `index` fired.
    Event(usize),
    /// `t_end` was reached without an event.
    End,
    /// `max_steps` was exhausted.
    MaxSteps,
    /// The step size fell below what f64 can resolve at t.
    StepUnderflow,
    /// f returned a non-finite value.
    NonFinite,
}

impl std::fmt::Display for Termination {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Termination::Event(i) => write!(f, "event {i} fired"),
            Termination::End => write!(f, "the end was reached"),
            Termination::MaxSteps => write!(f, "the step limit was reached"),
            Termination::StepUnderflow => write!(f, "the step size fell below f64 resolution"),
            Termination::NonFinite => write!(f, "the right-hand side was not finite"),
        }
    }
}

/// Final state and counts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome<const N: usize> {
    /// Where the integration stopped.
    pub t: f64,
    /// State there.
    pub y: [f64; N],
    /// Why.
    pub termination: Termination,
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Right-hand-side evaluations.
    pub evaluations: usize,
    /// The step size the controller would take next (after a last step cut short to reach
    /// `t_end`, the step it had planned): a restart from (t, y) may begin with it instead of
    /// probing for a first step.
    pub next_step: f64,
}

/// One accepted step with its continuous extension, handed to the step observer.
#[derive(Debug, Clone, Copy)]
pub struct DenseStep<const N: usize> {
    /// Start of the step.
    pub t0: f64,
    /// End of the step (the event position if an event cut it short).
    pub t1: f64,
    h: f64,
    r: [[f64; N]; 5],
}

impl<const N: usize> DenseStep<N> {
    /// The interpolated state at `t` ∈ [t0, t0 + h] (4th order).
    pub fn at(&self, t: f64) -> [f64; N] {
        let th = (t - self.t0) / self.h;
        let th1 = 1.0 - th;
        let mut y = [0.0; N];
        for i in 0..N {
            y[i] = self.r[0][i]
                + th * (self.r[1][i]
                    + th1 * (self.r[2][i] + th * (self.r[3][i] + th1 * self.r[4][i])));
        }
        y
    }
}

/// Switches in a row without progress after which one step is taken without switching (a
/// state sliding along a boundary would otherwise switch back and forth on the spot).
const MAX_STALLED_SWITCHES: usize = 8;

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

fn axpy<const N: usize>(y: &[f64; N], h: f64, terms: &[(f64, &[f64; N])]) -> [f64; N] {
    let mut out = *y;
    for (c, k) in terms {
        for i in 0..N {
            out[i] += h * c * k[i];
        }
    }
    out
}

/// Integrate from (t0, y0) towards `t_end` (> t0), stopping at the first terminal event of
/// `events`, calling `on_step` for every accepted step (the last one truncated at the event).
///
/// `events` writes g_k(t, y) for every k. The first [`Options::terminal_events`] are terminal:
/// one fires when its sign changes from that at t0. The others are switching functions,
/// positive inside the caller's current regime: when one goes negative the step is ended
/// there and handed to `on_step` with `Some(k)`; the caller changes the regime that `f` and
/// `events` read (a `Cell`), and integration goes on from that point with f and the
/// switching functions evaluated afresh. `on_step` gets `None` for every other step.
pub fn integrate<const N: usize, F, G, S>(
    f: F,
    t0: f64,
    y0: [f64; N],
    t_end: f64,
    events: G,
    options: &Options,
    mut on_step: S,
) -> Outcome<N>
where
    F: Fn(f64, &[f64; N]) -> [f64; N],
    G: Fn(f64, &[f64; N], &mut Vec<f64>),
    S: FnMut(&DenseStep<N>, Option<usize>),
{
    let mut evaluations = 0usize;
    let mut eval = |t: f64, y: &[f64; N]| {
        evaluations += 1;
        f(t, y)
    };
    let mut t = t0;
    let mut y = y0;
    let mut k1 = eval(t, &y);
    let mut g_old = Vec::new();
    events(t, &y, &mut g_old);
    let mut g_new = Vec::new();
    let span = t_end - t0;
    let scale = |a: f64, b: f64| options.atol + options.rtol * a.abs().max(b.abs());
    let mut h = if options.first_step > 0.0 {
        options.first_step
    } else {
        // Hairer's starting-step heuristic (explicit Euler probe).
        let d0 = (y.iter().map(|v| (v / scale(*v, *v)).powi(2)).sum::<f64>() / N as f64).sqrt();
        let d1 = (k1
            .iter()
            .zip(&y)
            .map(|(k, v)| (k / scale(*v, *v)).powi(2))
            .sum::<f64>()
            / N as f64)
            .sqrt();
        let h0 = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        };
        h0.min(span)
    }
    .min(options.max_step);
    let (mut accepted, mut rejected) = (0usize, 0usize);
    let mut just_rejected = false;
    // Switches in a row that made no progress (a state sliding along a boundary).
    let mut stalled_switches = 0usize;
    let finish = |t, y, termination, accepted, rejected, evaluations, next_step| Outcome {
        t,
        y,
        termination,
        accepted,
        rejected,
        evaluations,
        next_step,
    };
    loop {
        if accepted + rejected >= options.max_steps {
            return finish(
                t,
                y,
                Termination::MaxSteps,
                accepted,
                rejected,
                evaluations,
                h,
            );
        }
        let last = t + h >= t_end;
        let planned = h;
        if last {
            h = t_end - t;
        }
        if h <= 4.0 * f64::EPSILON * t.abs().max(1.0) {
            return finish(
                t,
                y,
                Termination::StepUnderflow,
                accepted,
                rejected,
                evaluations,
                h,
            );
        }
        let k2 = eval(t + C2 * h, &axpy(&y, h, &[(A21, &k1)]));
        let k3 = eval(t + C3 * h, &axpy(&y, h, &[(A31, &k1), (A32, &k2)]));
        let k4 = eval(
            t + C4 * h,
            &axpy(&y, h, &[(A41, &k1), (A42, &k2), (A43, &k3)]),
        );
        let k5 = eval(
            t + C5 * h,
            &axpy(&y, h, &[(A51, &k1), (A52, &k2), (A53, &k3), (A54, &k4)]),
        );
        let k6 = eval(
            t + h,
            &axpy(
                &y,
                h,
                &[(A61, &k1), (A62, &k2), (A63, &k3), (A64, &k4), (A65, &k5)],
            ),
        );
        let y1 = axpy(
            &y,
            h,
            &[(A71, &k1), (A73, &k3), (A74, &k4), (A75, &k5), (A76, &k6)],
        );
        let t1 = if last { t_end } else { t + h };
        let k7 = eval(t1, &y1);
        let mut err = 0.0;
        let size = |y: &[f64; N]| {
            let mut m = y.map(f64::abs);
            for &(a, b) in options.vectors {
                let n = y[a..b].iter().map(|v| v * v).sum::<f64>().sqrt();
                m[a..b].fill(n);
            }
            m
        };
        let (s0, s1) = if options.vectors.is_empty() {
            (y, y1)
        } else {
            (size(&y), size(&y1))
        };
        for i in 0..N {
            let e =
                h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
            err += (e / scale(s0[i], s1[i])).powi(2);
        }
        let err = (err / N as f64).sqrt();
        if !err.is_finite() || y1.iter().any(|v| !v.is_finite()) {
            // Treat a non-finite trial like a failed step; give up if it persists.
            rejected += 1;
            h *= 0.2;
            just_rejected = true;
            if !y1.iter().all(|v| v.is_finite()) && h < 1e-12 * span.abs() {
                return finish(
                    t,
                    y,
                    Termination::NonFinite,
                    accepted,
                    rejected,
                    evaluations,
                    h,
                );
            }
            continue;
        }
        let factor = (0.9 * err.powf(-0.2)).clamp(0.2, if just_rejected { 1.0 } else { 5.0 });
        if err > 1.0 {
            rejected += 1;
            just_rejected = true;
            h *= factor.min(0.9);
            continue;
        }
        let mut r = [[0.0; N]; 5];
        for i in 0..N {
            let dy = y1[i] - y[i];
            let bspl = h * k1[i] - dy;
            r[0][i] = y[i];
            r[1][i] = dy;
            r[2][i] = bspl;
            r[3][i] = dy - h * k7[i] - bspl;
            r[4][i] =
                h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
        }
        let mut step = DenseStep { t0: t, t1, h, r };
        events(t1, &y1, &mut g_new);
        // Event k located on the dense output between lo and hi (Brent–Dekker; the ends are
        // evaluated on the dense output too, where it may differ from y1 in the last bit).
        let mut scratch = Vec::with_capacity(g_old.len());
        let mut locate = |k: usize, lo: f64, hi: f64| -> f64 {
            let mut g = |s: f64| {
                events(s, &step.at(s), &mut scratch);
                scratch[k]
            };
            let (g_lo, g_hi) = (g(lo), g(hi));
            root::zero(g, lo, hi, g_lo, g_hi, options.event_tol, 200).map_or(hi, |r| r.0)
        };
        let terminal = options.terminal_events.min(g_new.len());
        // First event (in t) whose sign changed over the step.
        let mut hit: Option<(usize, f64)> = None;
        for (k, (&a, &b)) in g_old.iter().zip(&g_new).enumerate().take(terminal) {
            if a == 0.0 || a.signum() == b.signum() && b != 0.0 {
                continue;
            }
            let located = if b == 0.0 { t1 } else { locate(k, t, t1) };
            if hit.is_none_or(|(_, tl)| located < tl) {
                hit = Some((k, located));
            }
        }
        // An event function can dip below zero and come back inside one step, which the ends
        // do not show. At the first event found, check the others against their start-of-step
        // signs and locate any that crossed before it. (This catches a dip that is still open
        // at that event, as the tether height is where its vertical force vanishes; a dip that
        // closes before any event is left to step-size control.)
        if let Some((k0, te)) = hit {
            let mut at_te = Vec::new();
            events(te, &step.at(te), &mut at_te);
            for (j, (&a, &c)) in g_old.iter().zip(&at_te).enumerate().take(terminal) {
                if j == k0 || a == 0.0 || a.signum() == c.signum() && c != 0.0 {
                    continue;
                }
                let located = if c == 0.0 { te } else { locate(j, t, te) };
                if hit.is_none_or(|(_, tl)| located < tl) {
                    hit = Some((j, located));
                }
            }
        }
        accepted += 1;
        just_rejected = false;
        let next = if last { planned } else { h * factor };
        // The first switching function to go negative, located on the dense output; one that
        // was ≤ 0 already at the start switches there (the state went back across).
        let mut switch: Option<(usize, f64)> = None;
        if stalled_switches < MAX_STALLED_SWITCHES {
            for k in terminal..g_new.len() {
                if g_new[k] < 0.0 {
                    let located = if g_old[k] <= 0.0 { t } else { locate(k, t, t1) };
                    if switch.is_none_or(|(_, ts)| located < ts) {
                        switch = Some((k, located));
                    }
                }
            }
        }
        if let Some((k, ts)) = switch.filter(|&(_, ts)| hit.is_none_or(|(_, te)| ts < te)) {
            // End the step at the switch; the caller changes its regime in `on_step`, and
            // the next step starts there with f and the switching functions of the new one.
            let ys = step.at(ts);
            step.t1 = ts;
            on_step(&step, Some(k));
            stalled_switches = if ts > t { 0 } else { stalled_switches + 1 };
            t = ts;
            y = ys;
            k1 = eval(t, &y);
            events(t, &y, &mut g_old);
            h = next.min(options.max_step);
            continue;
        }
        if let Some((k, te)) = hit {
            let ye = step.at(te);
            step.t1 = te;
            on_step(&step, None);
            return finish(
                te,
                ye,
                Termination::Event(k),
                accepted,
                rejected,
                evaluations,
                next,
            );
        }
        on_step(&step, None);
        stalled_switches = 0;
        t = t1;
        y = y1;
        k1 = k7;
        std::mem::swap(&mut g_old, &mut g_new);
        if last {
            return finish(
                t,
                y,
                Termination::End,
                accepted,
                rejected,
                evaluations,
                planned,
            );
        }
        h = next.min(options.max_step);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn no_events<const N: usize>(_: f64, _: &[f64; N], _: &mut Vec<f64>) {}

    #[test]
    fn exponential_growth_to_tolerance() {
        let opt = Options {
            rtol: 1e-10,
            atol: 1e-12,
            ..Options::default()
        };
        let out = integrate(
            |_, y: &[f64; 1]| [y[0]],
            0.0,
            [1.0],
            2.0,
            no_events,
            &opt,
            |_, _| {},
        );
        assert_eq!(out.termination, Termination::End);
        assert_relative_eq!(out.y[0], 2f64.exp(), max_relative = 1e-9);
        assert!(out.evaluations < 400, "{}", out.evaluations);
    }

    #[test]
    fn harmonic_oscillator_and_dense_output() {
        let opt = Options {
            rtol: 1e-10,
            atol: 1e-12,
            ..Options::default()
        };
        let mut worst: f64 = 0.0;
        let out = integrate(
            |_, y: &[f64; 2]| [y[1], -y[0]],
            0.0,
            [0.0, 1.0],
            10.0,
            no_events,
            &opt,
            |s, _| {
                for j in 0..=10 {
                    let t = s.t0 + (s.t1 - s.t0) * j as f64 / 10.0;
                    worst = worst.max((s.at(t)[0] - t.sin()).abs());
                }
            },
        );
        assert_relative_eq!(out.y[0], 10f64.sin(), epsilon = 1e-8);
        // Dense output is 4th order: between steps the error stays near the tolerance.
        assert!(worst < 1e-7, "dense output error {worst}");
    }

    #[test]
    fn terminal_event_is_located_to_its_tolerance() {
        // Free fall from 100 m: y = 100 − g t²/2 hits 0 at sqrt(200/g).
        let g = 9.81;
        let opt = Options {
            rtol: 1e-10,
            atol: 1e-10,
            event_tol: 1e-12,
            ..Options::default()
        };
        let out = integrate(
            |_, y: &[f64; 2]| [y[1], -g],
            0.0,
            [100.0, 0.0],
            100.0,
            |_, y, v| {
                v.clear();
                v.push(y[0]);
            },
            &opt,
            |_, _| {},
        );
        assert_eq!(out.termination, Termination::Event(0));
        assert_relative_eq!(out.t, (200.0 / g).sqrt(), epsilon = 1e-10);
        assert!(out.y[0].abs() < 1e-9);
    }

    #[test]
    fn a_dip_below_zero_inside_one_step_is_not_missed() {
        // y0 = (t − 1)² − 1e-4 dips below 0 on (0.99, 1.01) with its minimum where
        // y1 = 1 − t fires (as the tether's height is lowest where its vertical force vanishes).
        // A large step (exact polynomial RHS) jumps over the dip; the check at the second event
        // finds it.
        let opt = Options {
            rtol: 1e-6,
            atol: 1e-6,
            first_step: 1.2,
            event_tol: 1e-12,
            ..Options::default()
        };
        let out = integrate(
            |t, _: &[f64; 2]| [2.0 * (t - 1.0), -1.0],
            0.0,
            [1.0 - 1e-4, 1.0],
            10.0,
            |_, y, v| {
                v.clear();
                v.push(y[0]);
                v.push(y[1]);
            },
            &opt,
            |_, _| {},
        );
        assert_eq!(out.termination, Termination::Event(0));
        assert_relative_eq!(out.t, 0.99, epsilon = 1e-9);
    }

    #[test]
    fn a_jump_in_the_right_hand_side_costs_a_few_rejections_and_stays_near_tolerance() {
        // y' = 1 for t < 1, 3 after: y(2) = 1 + 3 = 4 exactly.
        let opt = Options {
            rtol: 1e-10,
            atol: 1e-10,
            ..Options::default()
        };
        let out = integrate(
            |t, _: &[f64; 1]| [if t < 1.0 { 1.0 } else { 3.0 }],
            0.0,
            [0.0],
            2.0,
            no_events,
            &opt,
            |_, _| {},
        );
        assert_eq!(out.termination, Termination::End);
        // The embedded estimate sees a jump only partly: the step straddling it keeps an error
        // of ~100 rtol (measured 1.2e-8 here), still far below any physical resolution.
        assert_relative_eq!(out.y[0], 4.0, epsilon = 5e-8);
        assert!(out.rejected < 40, "rejected {}", out.rejected);
    }

    #[test]
    fn switching_at_the_pieces_of_a_piecewise_right_hand_side_keeps_full_order_without_rejections()
    {
        // y' = p(t), p piecewise linear through (t_k, v_k) with a kink at every t_k and a jump
        // at t = 1.05: y(2) is the exact integral (trapezoids), and no step straddles a piece.
        let knots: Vec<f64> = (0..=20).map(|k| 0.1 * k as f64).collect();
        let values: Vec<f64> = (0..=20).map(|k| ((k * 7) % 5) as f64 - 1.5).collect();
        let jump = 1.05;
        let piece = std::cell::Cell::new(0usize); // knots[piece] ≤ t < knots[piece + 1]
        let extra = std::cell::Cell::new(0.0); // +2 after the jump
        let p = |t: f64| {
            let k = piece.get().min(19);
            let w = (t - knots[k]) / (knots[k + 1] - knots[k]);
            values[k] + w * (values[k + 1] - values[k]) + extra.get()
        };
        let mut exact = 0.0;
        for k in 0..20 {
            exact += 0.05 * (values[k] + values[k + 1]);
        }
        exact += 2.0 * (2.0 - jump);
        let opt = Options {
            rtol: 1e-12,
            atol: 1e-12,
            terminal_events: 0,
            ..Options::default()
        };
        let mut switches = 0;
        let out = integrate(
            |t, _: &[f64; 1]| [p(t)],
            0.0,
            [0.0],
            2.0,
            |t, _, g| {
                g.clear();
                g.push(knots[(piece.get() + 1).min(20)] - t); // the piece's end
                g.push(if extra.get() == 0.0 { jump - t } else { 1.0 });
            },
            &opt,
            |_, switched| match switched {
                Some(0) => {
                    piece.set(piece.get() + 1);
                    switches += 1;
                }
                Some(_) => {
                    extra.set(2.0);
                    switches += 1;
                }
                None => {}
            },
        );
        assert_eq!(out.termination, Termination::End);
        assert_eq!(switches, 20, "19 knots inside (0, 2) and the jump");
        assert_eq!(out.rejected, 0);
        assert_relative_eq!(out.y[0], exact, epsilon = 1e-12);
        // the same function without switching: rejections, and a larger error
        piece.set(0);
        extra.set(0.0);
        let plain = |t: f64| {
            let k = ((t / 0.1) as usize).min(19);
            let w = (t - knots[k]) / 0.1;
            values[k] + w * (values[k + 1] - values[k]) + if t < jump { 0.0 } else { 2.0 }
        };
        let rough = integrate(
            |t, _: &[f64; 1]| [plain(t)],
            0.0,
            [0.0],
            2.0,
            no_events,
            &opt,
            |_, _| {},
        );
        assert!(rough.rejected > 10, "{}", rough.rejected);
        assert!(
            rough.evaluations > out.evaluations,
            "{} vs {}",
            rough.evaluations,
            out.evaluations
        );
    }
}
