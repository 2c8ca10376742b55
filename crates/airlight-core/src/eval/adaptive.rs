//! `adaptive`: beyond the paper. The dual domain is cut at the light
//! profile's kinks (cone boundaries are roots of quadratics in `v` and `nu`,
//! [`Frame::kinks`]); pieces outside the cone are dropped, pieces inside its
//! inner angle have profile 1. Each remaining piece gets the midpoint Taylor
//! series of `f` integrated in closed form against the kernel, and the piece
//! with the largest error estimate is bisected until the summed estimate is
//! below the tolerance (a global error-driven strategy, as in QUADPACK's QAG,
//! with a fixed-capacity piece list: no allocation).
//!
//! Per piece `[a, b]`, midpoint `x0`, half-width `R`, `s = (x - x0)/R`:
//! - `v` side: `Int e^{-H x} f(x) / (1 + x^2) dx = e^{-H x0} sum_n c_n m_n`
//!   with `c_n` the scaled Taylor coefficients of `f` ([`Series`]) and `m_n`
//!   the rational-kernel moments ([`rational_moments`](crate::moments::rational_moments), downward recurrence,
//!   stable on every piece: the smaller the piece the faster it converges).
//! - `nu` side, piece `[a, b]` not close to 0 (`a > b/4`): integrated as the
//!   piece `[1/b, 1/a]` of `v = 1/nu > 1`, where the kernel is again the
//!   linear exponential `e^{-H v}` (and `dnu/(1 + nu^2) = dv/(1 + v^2)`), so the
//!   same moments apply with `R/x0 <= 0.6`. (A first version split `e^{-H/nu}`
//!   into its tangent exponential and a Taylor-expanded remainder; in thick
//!   media the remainder needed small pieces.)
//! - `nu` side, a piece `[a, b]` close to 0 (`a <= b/4`; `[0, b]` for an
//!   unbounded ray, `t -> inf`): `e^{-H/x}` has an essential singularity at 0,
//!   which the tangent split above cannot follow, but `f/(1 + x^2)` is analytic
//!   there, so it is expanded at 0 and integrated against `e^{-H/x}` exactly:
//!   `Int_a^b e^{-H/x} (x/b)^n dx = b [E_{n+2}(H/b) - (a/b)^{n+1} E_{n+2}(H/a)]`
//!   (real `E_n`, [`en_scaled_to`] at 1e-4 of the tolerance; two positive terms, the second at most
//!   `4^{-n-1}` of the first).
//! - `nu` side from 0 where that expansion's disc would hold a `cos^e` zero
//!   (the spot's axis perpendicular to the ray puts `cos_l = 0` at `nu = 0`;
//!   `zero_reach`): a *tail piece* `[0, b]`, value 0 and a rigorous bound as
//!   its error (`tail_bound`), halved by the loop where it matters, and `v`
//!   pieces above it.
//!
//! Error estimate of a piece: the geometric extrapolation of its last series
//! terms (`tail_estimate`; the Taylor coefficients of an analytic function
//! decay geometrically, at the rate set by the nearest complex singularity).
//! The loop stops when the summed estimate is below `tolerance / 2` of the
//! total. Measured against the mpmath data (tests/reference_airlight.rs):
//! relative error below the tolerance on every line for 1e-3, 1e-6, 1e-9.

use crate::eval::cut::{Cut, CUT_SHARE};
use crate::eval::taylor::with_order;
use crate::eval::{Estimate, Method, Work};
use crate::frame::{Frame, Side, ANALYTIC_KINKS, MAX_KINKS};
use crate::light::Regime;
use crate::math;
use crate::moments::{rational_moments_ws, Workspace};
use crate::series::{Scalar, Series};
use crate::special::en_scaled_to;

/// A `nu` piece `[a, b]` with `a <= NEAR_ZERO b` is expanded at 0 (in
/// `v = 1/nu` it would converge with ratio `R/x0 >= 0.6`, and reach `v = inf`).
const NEAR_ZERO: f64 = 0.25;

/// The most pieces one evaluation may use.
pub const MAX_PIECES: usize = 384;

/// A `cos^e` zero (`cos_l = 0`, the branch point of a `powf` exponent) closer
/// to `nu = 0` than this fraction of the first `nu` interval's end (or at 0
/// itself) is treated like a kink at 0: no expansion at 0, whose disc would
/// contain it, but a [tail piece](tail_bound) next to 0 and `v` pieces above.
const ZERO_TAIL: f64 = 1e-6;

/// `ln(1e-300)`: the absolute floor below which a piece's whole contribution
/// (prefactor included) is not worth a split (the reference's own floor,
/// docs/numerics.md section 12).
const LN_FLOOR: f64 = -690.7755278982137;

#[derive(Clone, Copy, Debug)]
struct Piece {
    side: Side,
    a: f64,
    b: f64,
    regime: Regime,
    /// `nu` side: the profile's branch on this piece extends analytically to
    /// `nu = 0` (no kink between 0 and the piece), so a piece near 0 may be
    /// expanded there.
    zero_ok: bool,
    /// A plain Gauss rule's piece ([`super::bound::gauss_piece`]): its `err`
    /// is its share of the tolerance, which splitting would not lower, so
    /// the refinement splits only the other pieces.
    gauss: bool,
    value: f64,
    err: f64,
}

/// The distance from `x = 0` of the phase function's complex singularities
/// on a side (`+- i s`; `1 + g^2 - 2 g mu = 0` there), when it is small enough
/// to call for a mesh graded towards 0 (geometric, starting at `s`), else
/// `inf`. HG and Cornette-Shanks: `s = (1 - |g|)/(1 + |g|)` on the side the
/// peak faces (`g > 0`: v, forward; `g < 0`: nu); Schlick:
/// `s = sqrt((1 - |k|)/(1 + |k|))`.
fn peak_scale(phase: crate::phase::Phase, side: Side) -> f64 {
    use crate::phase::Phase;
    let one = |g: f64, sqrt: bool| -> f64 {
        let faces = if g > 0.0 { Side::V } else { Side::Nu };
        if faces != side {
            return f64::INFINITY;
        }
        let s = (1.0 - math::abs(g)) / (1.0 + math::abs(g));
        let s = if sqrt { math::sqrt(s) } else { s };
        if s < 0.25 {
            s
        } else {
            f64::INFINITY
        }
    };
    match phase {
        Phase::HenyeyGreenstein { g } | Phase::CornetteShanks { g } => one(g, false),
        Phase::Schlick { k } => one(k, true),
        Phase::DoubleHg { g1, g2, weight } => {
            let a = if weight > 0.0 { one(g1, false) } else { f64::INFINITY };
            let b = if weight < 1.0 { one(g2, false) } else { f64::INFINITY };
            a.min(b)
        }
        _ => f64::INFINITY,
    }
}

/// Taylor terms used when the caller leaves the choice to the tolerance.
/// Measured (instruction counts over the reference lines, callgrind): at
/// 1e-3 / 1e-6 / 1e-9 the cheapest fixed orders were 8-12 / 12-16 / 16,
/// about 30% below the orders 6 / 8 / 11 of a first guess.
pub fn default_terms(tolerance: f64) -> usize {
    let digits = -math::log10(tolerance);
    (math::ceil(digits * 4.0 / 3.0) as usize + 4).clamp(6, 24)
}

/// Everything an evaluation needs that depends only on the phase function,
/// the tolerance and the order, not on the ray: computed once per light by
/// [`crate::Prepared`], per call by the one-shot functions.
#[derive(Clone, Copy)]
pub(crate) struct Plan {
    tolerance: f64,
    terms: usize,
    /// `auto`'s mode: Gauss rules by the bound, Gauss-Kronrod on gentle pieces
    hybrid: bool,
    /// the initial mesh's grading ratio ([`run`])
    grade: f64,
    /// [`peak_scale`] of each side
    peak: [f64; 2],
    /// no sharp peak on either side and a mild phase ([`gentle_f`])
    gentle_phase: bool,
    bounds: [super::bound::PhaseBound; 2],
}

impl Plan {
    /// The plan of `adaptive` (`hybrid: false`) or `auto`'s hybrid pieces.
    pub(crate) fn new(phase: crate::phase::Phase, tolerance: f64, terms: usize, hybrid: bool) -> Plan {
        let terms = if terms == 0 { default_terms(tolerance) } else { terms };
        // A piece [a, k a] next to singularities at +- i s, s <= a, converges at
        // a ratio below (k - 1)/(k + 1); with q = (tolerance/10)^(1/terms) that is
        // k = (1 + q)/(1 - q): 3.5 at 1e-2 with 8 terms, 1.9 at 1e-6 with 12.
        // (only a peaked phase grades its mesh: no pow otherwise)
        let peak = [peak_scale(phase, Side::V), peak_scale(phase, Side::Nu)];
        let q = if peak[0].is_finite() || peak[1].is_finite() {
            math::powf(0.1 * tolerance, 1.0 / terms as f64)
        } else {
            0.2
        };
        Plan {
            tolerance,
            terms,
            hybrid,
            grade: ((1.0 + q) / (1.0 - q)).clamp(1.5, 4.0),
            peak,
            gentle_phase: peak[0].is_infinite() && peak[1].is_infinite() && phase_mild(phase),
            bounds: super::bound::PhaseBound::both(phase),
        }
    }
}

/// The `adaptive` method on a frame: relative `tolerance` in (0, 1), `terms`
/// Taylor terms per piece (0: [`default_terms`]).
pub fn evaluate(f: &Frame, tolerance: f64, terms: usize) -> Estimate {
    evaluate_planned(f, &Plan::new(f.phase, tolerance, terms, false))
}

/// The same piece machinery, but each piece on which the kernel is gentle
/// (`H R <= GK_BETA_MAX` in `v`) and `f` is smooth (constant profile, mild
/// phase: `gentle_f`) is integrated by one Gauss-Kronrod 7-15
/// panel instead of the series (15 plain evaluations cost less than one
/// series piece; both come with an error estimate); steep-kernel pieces and
/// the pieces next to `nu = 0` stay analytic; a kink-free piece whose
/// a-priori bound allows it gets a plain Gauss rule (`eval/bound.rs`); and in
/// a thick medium the kernel's negligible tail is cut off first (`eval/cut.rs`).
/// Used by `auto`.
pub fn evaluate_hybrid(f: &Frame, tolerance: f64) -> Estimate {
    evaluate_planned(f, &Plan::new(f.phase, tolerance, 0, true))
}

/// [`evaluate`] or [`evaluate_hybrid`] by a plan made for `f`'s phase.
pub(crate) fn evaluate_planned(f: &Frame, plan: &Plan) -> Estimate {
    // auto's cut of the kernel's tail (`eval/cut.rs`): chosen a priori,
    // checked against the computed total a posteriori, else redone without
    let cut = if plan.hybrid {
        Cut::new(f, plan.tolerance)
    } else {
        Cut::NONE
    };
    let mut e = with_order!(plan.terms, N => run::<N>(f, plan, &cut));
    if cut.v_cut != f64::INFINITY {
        let dropped = cut.dropped(f) * f.pre;
        if dropped <= CUT_SHARE * plan.tolerance * math::abs(e.value) {
            e.error_estimate += dropped;
        } else {
            let work = e.work;
            e = with_order!(plan.terms, N => run::<N>(f, plan, &Cut::NONE));
            e.work = e.work + work;
        }
    }
    if plan.hybrid {
        e.method = Method::Auto {
            tolerance: plan.tolerance,
        };
    }
    e
}

/// [`evaluate_planned`] of `auto`'s hybrid plan for the channels of an RGB
/// medium at once ([`run_rgb`]: `fs[c]` the channels' frames of one ray,
/// [`Frame::with_channel`]; `active[c]` which to evaluate), or `None` where
/// the kernel's tail would be cut in some channel (thick media: the cut and
/// its a-posteriori check are per channel; the caller evaluates the channels
/// one by one). Each channel's estimate is [`evaluate_planned`]'s, bit for bit.
pub(crate) fn evaluate_planned_rgb(fs: &[Frame; 3], active: [bool; 3], plan: &Plan) -> Option<[Estimate; 3]> {
    if !plan.hybrid {
        return None;
    }
    for c in 0..3 {
        if active[c] && Cut::new(&fs[c], plan.tolerance).v_cut != f64::INFINITY {
            return None;
        }
    }
    let mut e = with_order!(plan.terms, N => run_rgb::<N>(fs, active, plan));
    for e in e.iter_mut() {
        e.method = Method::Auto {
            tolerance: plan.tolerance,
        };
    }
    Some(e)
}

/// auto's shares of the relative tolerance (issue 10): `(loop, gauss)`.
/// The refinement stops when the pieces' summed error estimates are within
/// `loop` times the tolerance of the total: all of it, or 3/4 where a
/// kernel tail is cut ([`CUT_SHARE`], checked a posteriori, takes the
/// rest). Each plain Gauss piece claims `gauss = 1/2` of the tolerance of
/// its own value (its a-priori bound meets that), so that whatever the
/// Gauss pieces claim (the integrand is positive: at most half the tolerance
/// of the total), the series pieces keep at least a quarter; the loop splits
/// only those (a Gauss piece's claim is its share, not lowered by
/// splitting). The claimed error, cut included, is at most the tolerance.
/// Before: the loop at 1/2 and the Gauss pieces at 1/4 in every case, so
/// that at most 3/4 of the tolerance was ever claimed. Measured (docs/bench,
/// "The whole tolerance"): at a given tolerance 0-11% fewer instructions a
/// query in the bench's categories (3% on the stage), the errors 1.7-2.9x
/// larger and so closer to the tolerance; at a given achieved error the
/// stage costs the same.
fn shares(cut: &Cut) -> (f64, f64) {
    let loop_share = if cut.v_cut != f64::INFINITY {
        1.0 - CUT_SHARE
    } else {
        1.0
    };
    (loop_share, 0.5)
}

/// The `adaptive` method's refinement target (no Gauss pieces, no cut).
const ADAPTIVE_SHARE: f64 = 0.5;

/// Kernel steepness `H R` up to which a piece goes to Gauss-Kronrod in hybrid mode.
const GK_BETA_MAX: f64 = 2.0;

/// Per-evaluation scratch: the moment recurrences' buffers.
struct Scratch {
    /// Relative accuracy asked of the moments: `tolerance / 100`.
    eps: f64,
    ws: Workspace<WS_LEN>,
    m: [f64; 40],
    en: [f64; 40],
    en_a: [f64; 40],
}

/// Recurrence length bound for adaptive pieces (`rho <= 0.6`, <= 32 terms).
const WS_LEN: usize = 128;

fn run<const N: usize>(f: &Frame, plan: &Plan, cut: &Cut) -> Estimate {
    let (tolerance, hybrid) = (plan.tolerance, plan.hybrid);
    let (loop_share, gauss_share) = if hybrid { shares(cut) } else { (ADAPTIVE_SHARE, 0.0) };
    // made by the first series piece: an evaluation whose pieces are all
    // plain Gauss rules or Gauss-Kronrod panels does not zero its 4 kB
    // (measured: 5% of auto's time on point-far at 1e-2)
    let mut sc: Option<Scratch> = None;
    // Only `pieces[..len]` is ever read, and each is written first: a
    // MaybeUninit array saves zeroing 18 kB per evaluation.
    let mut store = [core::mem::MaybeUninit::<Piece>::uninit(); MAX_PIECES];
    let mut len = 0;
    let (mut gauss_evals, mut gauss_pieces) = (0u32, 0u32);
    intervals(f, cut, |side, lo, x, regime, zero_ok| {
        // auto's cost model: a plain Gauss rule on the whole
        // kink-free interval when its a-priori bound says that at most
        // MAX_GAUSS nodes meet the tolerance ([`super::bound`])
        let gauss = if hybrid && regime != Regime::Dark && len < MAX_PIECES {
            super::bound::gauss_piece(f, &plan.bounds, side, regime, lo, x, gauss_share * tolerance)
        } else {
            None
        };
        if let Some((value, err, nodes)) = gauss {
            store[len].write(Piece {
                side,
                a: lo,
                b: x,
                regime,
                zero_ok,
                gauss: true,
                value,
                err,
            });
            len += 1;
            gauss_evals += nodes as u32;
            gauss_pieces += 1;
        } else if regime != Regime::Dark {
            series_interval::<N>(f, plan, side, lo, x, regime, zero_ok, &mut store, &mut len, &mut sc);
        }
    });
    refine::<N>(f, plan, loop_share, &mut store, len, gauss_pieces, gauss_evals, &mut sc)
}

/// [`run`] for the channels of an RGB medium at once (`auto`'s hybrid plan,
/// no kernel cut in any channel): `fs[c]` are one ray's frames for the
/// channels ([`Frame::with_channel`]), `active[c]` which to evaluate. The
/// kink split is made once (it is geometry); each kink-free interval goes to
/// [`super::bound::gauss_piece_rgb`] for all channels together, and where a
/// channel's bound declines, to that channel's own series pieces; the
/// error-driven refinement is per channel. Each channel's estimate is the
/// one [`run`] gives it alone, bit for bit (`gauss_piece_rgb`'s contract;
/// the rest is the same code on the same frame).
pub(crate) fn run_rgb<const N: usize>(fs: &[Frame; 3], active: [bool; 3], plan: &Plan) -> [Estimate; 3] {
    let tolerance = plan.tolerance;
    let (loop_share, gauss_share) = shares(&Cut::NONE);
    let first = active.iter().position(|&a| a).unwrap_or(0);
    let mut sc: [Option<Scratch>; 3] = [None, None, None];
    let mut store = [[core::mem::MaybeUninit::<Piece>::uninit(); MAX_PIECES]; 3];
    let mut len = [0usize; 3];
    let (mut gauss_evals, mut gauss_pieces) = ([0u32; 3], [0u32; 3]);
    intervals(&fs[first], &Cut::NONE, |side, lo, x, regime, zero_ok| {
        if regime == Regime::Dark {
            return;
        }
        let mut room = [false; 3];
        for c in 0..3 {
            room[c] = active[c] && len[c] < MAX_PIECES;
        }
        let gauss = super::bound::gauss_piece_rgb(fs, room, &plan.bounds, side, regime, lo, x, gauss_share * tolerance);
        for c in 0..3 {
            if !active[c] {
                continue;
            }
            if let Some((value, err, nodes)) = gauss[c] {
                store[c][len[c]].write(Piece {
                    side,
                    a: lo,
                    b: x,
                    regime,
                    zero_ok,
                    gauss: true,
                    value,
                    err,
                });
                len[c] += 1;
                gauss_evals[c] += nodes as u32;
                gauss_pieces[c] += 1;
            } else {
                series_interval::<N>(
                    &fs[c],
                    plan,
                    side,
                    lo,
                    x,
                    regime,
                    zero_ok,
                    &mut store[c],
                    &mut len[c],
                    &mut sc[c],
                );
            }
        }
    });
    let mut out = [Estimate::new(0.0, Method::Auto { tolerance }, Work::NONE, 0.0); 3];
    for c in 0..3 {
        if active[c] {
            out[c] = refine::<N>(
                &fs[c],
                plan,
                loop_share,
                &mut store[c],
                len[c],
                gauss_pieces[c],
                gauss_evals[c],
                &mut sc[c],
            );
        }
    }
    out
}

/// The kink split of `f`'s halves, each kink-free interval clipped by `cut`:
/// `each(side, lo, x, regime, zero_ok)` for each kept part `[lo, x]` (dark ones
/// included), in order. Geometry only: the same intervals in every channel.
#[inline(always)]
fn intervals(f: &Frame, cut: &Cut, mut each: impl FnMut(Side, f64, f64, Regime, bool)) {
    // (room for a tabulated profile's kinks only where there is one: 1 kB
    // zeroed per array otherwise)
    let (mut small, mut small_tmp) = ([0.0; ANALYTIC_KINKS], [0.0; ANALYTIC_KINKS]);
    let (mut big, mut big_tmp);
    let (kinks, tmp): (&mut [f64], &mut [f64]) = if f.kink_room() > ANALYTIC_KINKS {
        big = [0.0; MAX_KINKS];
        big_tmp = [0.0; MAX_KINKS];
        (&mut big, &mut big_tmp)
    } else {
        (&mut small, &mut small_tmp)
    };
    for half in f.halves() {
        let k = f.kinks(half, kinks);
        let kinks_below = if half.side == Side::Nu && half.lo > 0.0 {
            f.kinks(
                crate::frame::Half {
                    side: Side::Nu,
                    lo: 0.0,
                    hi: half.lo,
                },
                tmp,
            )
        } else {
            0
        };
        let mut lo = half.lo;
        for &end in kinks[..k].iter().chain(core::iter::once(&half.hi)) {
            let next = if end > lo {
                let regime = f.regime(half.side, 0.5 * (lo + end));
                let mut zero_ok = half.side == Side::Nu && lo == half.lo && kinks_below == 0;
                // the part [lo, x] of the kink-free interval that the kernel's
                // cut keeps (all of it without a cut)
                let Some((lo_kept, x)) = cut.clip(half.side, lo, end) else {
                    lo = end;
                    continue;
                };
                let lo = lo_kept;
                if zero_ok && lo < NEAR_ZERO * x && zero_reach(f) < ZERO_TAIL * x {
                    // cos^e's zero at (or next to) nu = 0: the profile's branch
                    // is not analytic on any disc about 0 that reaches the piece
                    // (also for a bounded ray, lo > 0: the expansion at 0 of
                    // [5e-10, 1] with the zero at 1e-17 overflowed to inf)
                    zero_ok = false;
                }
                each(half.side, lo, x, regime, zero_ok);
                end
            } else {
                lo
            };
            lo = next;
        }
    }
}

/// The series (and Gauss-Kronrod) pieces of a kink-free interval `[lo, x]`
/// that no plain Gauss rule took, appended to `store[..len]`.
#[allow(clippy::too_many_arguments)]
fn series_interval<const N: usize>(
    f: &Frame,
    plan: &Plan,
    side: Side,
    lo: f64,
    x: f64,
    regime: Regime,
    zero_ok: bool,
    store: &mut [core::mem::MaybeUninit<Piece>; MAX_PIECES],
    len: &mut usize,
    sc: &mut Option<Scratch>,
) {
    // graded towards a forward (or backward) peak at x = 0,
    // by the ratio `grade` that the tolerance allows
    let mut a = lo;
    let mut edge = plan.peak[super::bound::side_index(side)];
    let mut ratio = plan.grade;
    if side == Side::Nu && !zero_ok && a < NEAR_ZERO * x {
        // a nu piece from a kink close to 0 (possibly a rounding
        // artefact: cos_l = 0 at nu ~ 1e-17), or from nu = 0 with
        // cos^e's zero there ([`zero_reach`]): as one v piece it
        // would reach v = 1/a. Below x_u = H / (745 + log_shift)
        // the kernel underflows (contributes < 1e-323): clipped;
        // the rest in pieces of ratio 4 (each a v piece with R/x0 = 0.6).
        let x_u = f.big_h / (745.0 + f.log_shift);
        if x_u > a {
            a = x_u.min(x);
        }
        if a == 0.0 && x_u < NEAR_ZERO * x && *len < MAX_PIECES {
            // from nu = 0 itself, with the kernel alive down to
            // ~0: [0, x/4] as a tail piece (a rigorous bound,
            // refined towards 0 by the error-driven loop)
            let mut p = Piece {
                side,
                a: 0.0,
                b: NEAR_ZERO * x,
                regime,
                zero_ok: false,
                gauss: false,
                value: 0.0,
                err: 0.0,
            };
            eval_any::<N>(f, &mut p, plan, sc);
            store[*len].write(p);
            *len += 1;
            a = NEAR_ZERO * x;
        }
        edge = 4.0 * a;
        ratio = 4.0;
    }
    while *len < MAX_PIECES {
        // the last free slot takes the rest of the interval
        let b = if *len + 1 == MAX_PIECES { x } else { edge.min(x) };
        if b > a {
            let mut p = Piece {
                side,
                a,
                b,
                regime,
                zero_ok,
                gauss: false,
                value: 0.0,
                err: 0.0,
            };
            eval_any::<N>(f, &mut p, plan, sc);
            store[*len].write(p);
            *len += 1;
            a = b;
        }
        if b >= x {
            break;
        }
        edge *= ratio;
    }
}

/// The error-driven loop over `store[..len]`: bisects the series or
/// Gauss-Kronrod piece of largest error (never a plain Gauss piece: see
/// [`shares`]) until the total error is below `loop_share` times the
/// tolerance (or the pieces run out, or none is left to split).
#[allow(clippy::too_many_arguments)]
fn refine<const N: usize>(
    f: &Frame,
    plan: &Plan,
    loop_share: f64,
    store: &mut [core::mem::MaybeUninit<Piece>; MAX_PIECES],
    mut len: usize,
    gauss_pieces: u32,
    gauss_evals: u32,
    sc: &mut Option<Scratch>,
) -> Estimate {
    let (tolerance, terms) = (plan.tolerance, plan.terms);
    macro_rules! piece {
        ($i:expr) => {
            // SAFETY: indices below `len` have been written.
            unsafe { store[$i].assume_init_mut() }
        };
    }
    let target = loop_share * tolerance;
    let mut evaluations = len as u32 - gauss_pieces;
    loop {
        let (mut total, mut err) = (0.0, 0.0);
        let (mut worst, mut worst_err) = (0, -1.0);
        for i in 0..len {
            let p = *piece!(i);
            total += p.value;
            err += p.err;
            if !p.gauss && p.err > worst_err {
                worst = i;
                worst_err = p.err;
            }
        }
        if len == 0 || err <= target * math::abs(total) || len + 1 > MAX_PIECES || !(worst_err > 0.0) {
            return Estimate::new(
                total * f.pre,
                Method::Adaptive { tolerance, terms },
                Work::pieces(evaluations) + Work::evaluations(gauss_evals),
                err * f.pre,
            );
        }
        let p = *piece!(worst);
        let mid = 0.5 * (p.a + p.b);
        if !(mid > p.a && mid < p.b) {
            piece!(worst).err = 0.0;
            continue;
        }
        let mut left = Piece { b: mid, ..p };
        let mut right = Piece { a: mid, ..p };
        eval_any::<N>(f, &mut left, plan, sc);
        eval_any::<N>(f, &mut right, plan, sc);
        *piece!(worst) = left;
        store[len].write(right);
        len += 1;
        evaluations += 2;
    }
}

/// The truncation error of `sum c_n m_n` from its last terms: with
/// `A = |t_{N-1}| + |t_{N-2}|` and `B = |t_{N-3}| + |t_{N-4}|` (pairs, so that
/// series with vanishing odd or even terms are covered), the ratio `q = A/B`
/// extrapolates the geometric tail, `A / (1 - q)`. A series that is not
/// visibly converging (`q > 0.7`, e.g. `cos^20` near its zero, where the
/// terms cancel to a tiny sum) reports `2 sum |c_n| |m_0|`, a bound on the
/// polynomial's integral, so that the piece is split.
fn tail_estimate(c: &[f64], m: &[f64]) -> f64 {
    let n = c.len();
    let t = |k: usize| math::abs(c[k] * m[k]);
    let bound = || 2.0 * c.iter().map(|x| math::abs(*x)).sum::<f64>() * math::abs(m[0]);
    if n < 4 {
        return bound();
    }
    let a = t(n - 1) + t(n - 2);
    let b = t(n - 3) + t(n - 4);
    if a == 0.0 {
        return 0.0;
    }
    let q = a / b;
    if q <= 0.7 {
        a / (1.0 - q)
    } else {
        bound()
    }
}

/// A piece's span in `v`, where the kernel is the linear exponential
/// `e^{-H v}`: the v side itself, or a `nu` piece away from 0 (or whose
/// profile branch does not reach 0) as `[1/b, 1/a]`; `None` for a `nu` piece
/// that is expanded at `nu = 0` instead.
fn v_span(p: &Piece) -> Option<(f64, f64)> {
    match p.side {
        Side::V => Some((p.a, p.b)),
        Side::Nu if p.a > NEAR_ZERO * p.b || (!p.zero_ok && p.a > 0.0) => Some((1.0 / p.b, 1.0 / p.a)),
        Side::Nu => None,
    }
}

/// One piece by Gauss-Kronrod (hybrid mode, gentle kernel) or by the series.
fn eval_any<const N: usize>(f: &Frame, p: &mut Piece, plan: &Plan, sc: &mut Option<Scratch>) {
    let terms = plan.terms;
    if p.side == Side::Nu && !p.zero_ok && p.a == 0.0 {
        p.value = 0.0;
        p.err = tail_bound(f, p);
        return;
    }
    if plan.hybrid && gentle_f(plan, p) {
        // the piece in the variable with the linear kernel e^{-H v}
        if let Some((va, vb)) = v_span(p) {
            if f.big_h * 0.5 * (vb - va) <= GK_BETA_MAX {
                let g = |x: f64| math::exp(f.log_shift - f.big_h * x) * f.f(Side::V, x, p.regime) / (1.0 + x * x);
                let (v, e) = crate::quad::gk15(&mut { g }, va, vb);
                p.value = v;
                p.err = e;
                return;
            }
        }
    }
    let sc = sc.get_or_insert_with(|| Scratch {
        eps: (plan.tolerance * 1e-2).clamp(1e-17, 1e-5),
        ws: Workspace::new(),
        m: [0.0; 40],
        en: [0.0; 40],
        en_a: [0.0; 40],
    });
    eval_piece::<N>(f, p, terms, sc);
}

/// Whether `f` itself is smooth enough on a piece for a 15-point rule whose
/// error estimate cannot be fooled by a feature between its nodes: the
/// profile constant on the piece (point light, or inside a cone's inner
/// angle) and the phase function without a sharp peak (the
/// stress tests caught Gauss-Kronrod missing a `cos^1000` beam entirely,
/// with an estimate of 0).
fn gentle_f(plan: &Plan, p: &Piece) -> bool {
    p.regime == Regime::Full && plan.gentle_phase
}

/// `|g| <= 0.6` for the Henyey-Greenstein family and Schlick.
fn phase_mild(phase: crate::phase::Phase) -> bool {
    use crate::phase::Phase;
    match phase {
        Phase::HenyeyGreenstein { g } | Phase::CornetteShanks { g } => math::abs(g) <= 0.6,
        Phase::Schlick { k } => math::abs(k) <= 0.6,
        Phase::DoubleHg { g1, g2, .. } => math::abs(g1) <= 0.6 && math::abs(g2) <= 0.6,
        _ => true,
    }
}

/// Value and error estimate of one piece, without the factor `f.pre`.
///
/// Besides the tail of the series, the Taylor polynomial is compared with the
/// function it stands for at both ends of the piece (two plain evaluations):
/// a function that the polynomial cannot follow (a steep `cos^e` near its
/// zero, seen only through its first few tiny coefficients) shows there.
fn eval_piece<const N: usize>(f: &Frame, p: &mut Piece, terms: usize, sc: &mut Scratch) {
    let h = f.big_h;
    let Scratch { ws, m, en, en_a, eps } = sc;
    let sc_eps = *eps;
    let (a, b) = (p.a, p.b);
    // (coefficients, log of the front factor, the function at a and b, s at a and b)
    let (coef, log_front, fa, fb, sa, sb): (Series<N>, f64, f64, f64, f64, f64) = if let Some((va, vb)) = v_span(p) {
        // the v side, or a nu piece away from 0 taken as the same points in
        // v = 1/nu > 1, where the kernel is the exact linear exponential
        // e^{-H v} (dnu/(1 + nu^2) = dv/(1 + v^2), and the v side's formulas
        // hold for every v > 0)
        let (x0, r) = (0.5 * (va + vb), 0.5 * (vb - va));
        let shift = rational_moments_ws(ws, h, x0, r, va, vb, sc_eps, &mut m[..terms]);
        let g = |x: f64| f.f(Side::V, x, p.regime);
        (
            f.f_series(Side::V, x0, r, p.regime),
            f.log_shift - h * x0 + shift,
            g(va),
            g(vb),
            -1.0,
            1.0,
        )
    } else {
        // [a, b] near 0: expansion at 0, moments
        // b [E_{n+2}(H/b) - (a/b)^{n+1} E_{n+2}(H/a)] (scaled by e^{H/b})
        // (E_n to 1e-4 of the tolerance, at most 1e-6: the moments' own
        // accuracy is a hundredth, but at 1e-9 a hundredth moved adaptive's
        // median error on the mpmath lines from 8.5e-13 to 1.2e-12)
        let en_eps = (1e-2 * sc_eps).min(1e-6);
        en_scaled_to(h / b, &mut en[..terms + 1], en_eps);
        let fold_a = if a > 0.0 { math::exp(h / b - h / a) } else { 0.0 };
        if fold_a > 0.0 {
            en_scaled_to(h / a, &mut en_a[..terms + 1], en_eps);
        }
        let ratio = a / b;
        let mut pw = ratio * fold_a;
        for k in 0..terms {
            m[k] = b * (en[k + 1] - if pw > 0.0 { pw * en_a[k + 1] } else { 0.0 });
            pw *= ratio;
        }
        let x = Series::<N>::variable(0.0, b);
        let series = f.f_series::<N>(Side::Nu, 0.0, b, p.regime) * (x * x + 1.0).recip();
        let g = |x: f64| f.f(Side::Nu, x, p.regime) / (1.0 + x * x);
        (series, f.log_shift - h / b, g(a), g(b), ratio, 1.0)
    };
    if log_front.is_nan() {
        // the moment recurrence could not converge in its workspace (a piece
        // far too long for its position): no value, and split it
        p.value = 0.0;
        p.err = f64::INFINITY;
        return;
    }
    let front = math::exp(log_front);
    let mut sum = 0.0;
    for k in 0..terms {
        sum += coef.c[k] * m[k];
    }
    let poly = |s: f64| coef.c[..terms].iter().rev().fold(0.0, |acc, &c| acc * s + c);
    let end_err = math::abs(poly(sa) - fa).max(math::abs(poly(sb) - fb)) * math::abs(m[0]);
    p.value = front * sum;
    p.err = front * tail_estimate(&coef.c[..terms], &m[..terms]).max(end_err);
    if !p.value.is_finite() || !p.err.is_finite() {
        // a series or moment that is not a finite number (no case known since
        // the tail pieces and the zero check of bounded rays; kept so that no
        // NaN or inf leaves a piece): the trapezoid in
        // the piece's variable, and split (at the resolution of f64 the
        // loop keeps the trapezoid)
        let g = |x: f64| {
            let k = f.log_kernel(p.side, x);
            if k == f64::NEG_INFINITY {
                0.0
            } else {
                math::exp(k) * f.f(p.side, x, p.regime) / (1.0 + x * x)
            }
        };
        let v = 0.5 * (b - a) * (g(a) + g(b));
        p.value = if v.is_finite() { v } else { 0.0 };
        p.err = f64::INFINITY;
        return;
    }
    if (p.value == 0.0 && p.err == 0.0 && underflows_inside(f, p)) || hidden_beam(f, p) {
        p.err = f64::INFINITY;
    }
}

/// The distance from `nu = 0` to the nearest zero of `cos_l` on the `nu`
/// side, for a `cos^e` profile whose power is taken by `powf` (non-integer or
/// above 64; there `c^e` has a branch point at `c = 0` and the Taylor
/// recurrence divides by `c_0`); `inf` for other profiles. The zeros are the
/// roots of `d_el x^2 - 2 d_c x - d_el` (real, product -1): the one nearer 0 is
/// `|x_s| = |d_el| / (|d_c| + sqrt(d_c^2 + d_el^2))`, 0 when the axis is
/// perpendicular to the ray (`d_el = 0`: the profile vanishes at nu = 0, like `x^e`).
fn zero_reach(f: &Frame) -> f64 {
    match *f.profile {
        crate::light::Profile::CosPower { exponent } if exponent > 64.0 || !math::is_integer(exponent) => {
            let (e, c) = (math::abs(f.d_el), math::abs(f.d_c));
            if e == 0.0 {
                0.0
            } else {
                e / (c + math::sqrt(c * c + e * e))
            }
        }
        _ => f64::INFINITY,
    }
}

/// The largest `cos_l` on `[a, b]` of a side: at the ends or at an interior
/// critical point (a root of `-d_c x^2 +- 2 d_el x + d_c`, the numerator of
/// the derivative of the rational `cos_l`), and where on `[a, b]` it is.
fn cos_l_max(f: &Frame, side: Side, a: f64, b: f64) -> (f64, f64) {
    let b_lin = match side {
        Side::V => 2.0 * f.d_el,
        Side::Nu => -2.0 * f.d_el,
    };
    let (roots, n) = crate::frame::quadratic_roots(-f.d_c, b_lin, f.d_c);
    let mut best = (f.cos_l(side, a), a);
    let cb = f.cos_l(side, b);
    if cb > best.0 {
        best = (cb, b);
    }
    for &x in &roots[..n] {
        if x > a && x < b {
            let c = f.cos_l(side, x);
            if c > best.0 {
                best = (c, x);
            }
        }
    }
    best
}

/// The error bound of a tail piece `[0, b]` on the `nu` side (value 0):
/// `Int_0^b e^{log_shift - H/x} f / (1 + x^2) dx <= b e^{log_shift - H/b} max P max Phi`
/// (the kernel increases with `x`, `1/(1 + x^2) <= 1`), with `max P` the profile at
/// the largest `cos_l` on the piece ([`cos_l_max`]; `cos^e` increases with `cos_l`)
/// and `max Phi` the phase function's maximum over all angles, `max(Phi(1), Phi(-1))`:
/// every phase function here is log-convex in `mu` (powers `-3/2` and `-2` of
/// affine functions, `1 + mu^2`, their products and positive sums), so its
/// maximum on `[-1, 1]` lies at an end. Rigorous but for the roundings of
/// `cos_l` (a few ulps, times `e`); for a profile vanishing like `x^e` at 0 it
/// falls like `b^{e + 1}` as the loop halves the piece.
fn tail_bound(f: &Frame, p: &Piece) -> f64 {
    let b = p.b;
    let prof = match *f.profile {
        crate::light::Profile::CosPower { exponent } => {
            let (c, _) = cos_l_max(f, p.side, 0.0, b);
            if c > 0.0 {
                math::powf(c.min(1.0), exponent)
            } else {
                0.0
            }
        }
        // (tail pieces are made for cos^e only; any other profile is at most 1 but tabulated)
        crate::light::Profile::Tabulated(ref t) => t.values().iter().fold(0.0f64, |m, v| m.max(*v)),
        _ => 1.0,
    };
    let phase = f.phase.eval(1.0).max(f.phase.eval(-1.0));
    let k = f.log_kernel(p.side, b);
    if k == f64::NEG_INFINITY || prof == 0.0 {
        return 0.0;
    }
    b * math::exp(k) * prof * phase
}

/// The logarithm of the integrand at `x` of a steep `cos^e` piece, prefactor
/// included, `cos^e` in logarithms (it underflows long before the product
/// does): `ln(pre) + kernel + e ln cos_l + ln Phi - ln(1 + x^2)`.
fn log_integrand(f: &Frame, side: Side, x: f64, exponent: f64) -> f64 {
    let c = f.cos_l(side, x);
    let k = f.log_kernel(side, x);
    if !(c > 0.0) || k == f64::NEG_INFINITY {
        return f64::NEG_INFINITY;
    }
    let phase = f.f(side, x, Regime::Full);
    math::ln(f.pre) + k + exponent * math::ln(c) + math::ln(phase) - math::ln(1.0 + x * x)
}

/// A steep `cos^e` (`e >= 100`) whose beam passes between the three points
/// the series checks (its ends and midpoint): the maximum of `cos_l` on the
/// piece (a root of `-d_c x^2 +- 2 d_el x + d_c`, the derivative's numerator
/// of the rational `cos_l`) gives `cos_l^e` more than `e^3` times the largest
/// of the three. The series and the ends check would report the piece as
/// (nearly) dark: issue 10's `cos^10000` spot grazing the segment, where
/// auto answered 0 for 3.5e-20. The piece is split instead.
fn hidden_beam(f: &Frame, p: &Piece) -> bool {
    let crate::light::Profile::CosPower { exponent } = *f.profile else {
        return false;
    };
    if p.regime != Regime::Smooth || exponent < 100.0 {
        return false;
    }
    let le = |x: f64| {
        let c = f.cos_l(p.side, x);
        if c > 0.0 {
            exponent * math::ln(c)
        } else {
            f64::NEG_INFINITY
        }
    };
    let (c, x) = cos_l_max(f, p.side, p.a, p.b);
    if !(x > p.a && x < p.b && c > 0.0) {
        return false;
    }
    let peak = exponent * math::ln(c);
    // nothing to find where the beam's peak, kernel and prefactor included,
    // over the whole piece stays below the absolute floor
    if !(peak > -745.0) || !(log_integrand(f, p.side, x, exponent) + math::ln(p.b - p.a) > LN_FLOOR) {
        return false;
    }
    let seen = le(p.a).max(le(0.5 * (p.a + p.b))).max(le(p.b));
    peak > seen + 3.0
}

/// A steep `cos^e` piece whose value and estimate came out 0 (the series'
/// coefficients underflow where `cos^e` does, e.g. at the expansion point,
/// and the ends check with them) although the integrand at its ends or
/// midpoint, times the piece's width (the kernel and the prefactor
/// included: [`log_integrand`]), is above the absolute floor `1e-300`: the
/// piece is split when this says so. (Against `cos^e` alone, as it was, a
/// piece whose kernel underflows, in a thick medium, was split down to the
/// ulp, where the moments give NaN.)
fn underflows_inside(f: &Frame, p: &Piece) -> bool {
    let crate::light::Profile::CosPower { exponent } = *f.profile else {
        return false;
    };
    if p.regime != Regime::Smooth || exponent < 100.0 {
        return false;
    }
    let li = |x: f64| log_integrand(f, p.side, x, exponent);
    let hi = li(p.a).max(li(0.5 * (p.a + p.b))).max(li(p.b));
    hi + math::ln(p.b - p.a) > LN_FLOOR
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::Geometry;
    use crate::light::Light;
    use crate::medium::{Medium, Ray};
    use crate::phase::Phase;

    /// The refinement splits only the series pieces: a Gauss piece that
    /// claims most of the loop's share (here 0.9 of the tolerance of the
    /// total, the series piece 0.5: the Gauss piece is the worst piece and
    /// the sum is over the target)
    /// keeps its value and its claim, and the series piece beside it is
    /// split until the sum is within the target; the total is then within
    /// the tolerance of the reference. With the loop free to split the Gauss
    /// piece (before the `gauss` flag), it replaced the claim by a series
    /// piece's estimate, and this test fails.
    #[test]
    fn refine_splits_series_pieces_not_gauss_pieces() {
        let tol = 1e-4;
        for (phase, pos) in [
            (Phase::HenyeyGreenstein { g: 0.9 }, [1.0, 0.5, 3.0]),
            (Phase::Isotropic, [0.3, -2.0, 1.0]),
            (Phase::Rayleigh, [-1.5, 0.2, 7.0]),
        ] {
            let ray = Ray::new([0.0; 3], [0.0, 0.0, 1.0], 0.0, 10.0).unwrap();
            let medium = Medium::new(0.05, 0.1, phase).unwrap();
            let light = Light::point(pos).unwrap();
            let Ok(Geometry::Frame(f)) = Geometry::new(&ray, &medium, &light) else {
                panic!("no frame")
            };
            let plan = Plan::new(f.phase, tol, 0, true);
            let half = f.halves().find(|h| h.side == Side::V).expect("a v half");
            let mid = 0.5 * (half.lo + half.hi);
            let (gv, _, _) =
                super::super::bound::gauss_piece(&f, &plan.bounds, Side::V, Regime::Full, half.lo, mid, 1e-12)
                    .expect("a Gauss rule on the v half's first half");
            let mut sc = None;
            let mut store = [core::mem::MaybeUninit::<Piece>::uninit(); MAX_PIECES];
            let mut series = Piece {
                side: Side::V,
                a: mid,
                b: half.hi,
                regime: Regime::Full,
                zero_ok: false,
                gauss: false,
                value: 0.0,
                err: 0.0,
            };
            with_order!(plan.terms, N => eval_any::<N>(&f, &mut series, &plan, &mut sc));
            // the series piece's estimate set to half the tolerance of the
            // total: with the claim, 1.4 times the target, so the loop must
            // split, and the Gauss piece is the worst piece
            series.err = 0.5 * tol * (gv + series.value);
            let claim = 0.9 * tol * (gv + series.value);
            store[0].write(Piece {
                side: Side::V,
                a: half.lo,
                b: mid,
                regime: Regime::Full,
                zero_ok: false,
                gauss: true,
                value: gv,
                err: claim,
            });
            store[1].write(series);
            let e = with_order!(plan.terms, N => refine::<N>(&f, &plan, 1.0, &mut store, 2, 1, 8, &mut sc));
            let total = e.value / f.pre;
            assert!(
                e.error_estimate / f.pre >= claim,
                "{phase:?}: the Gauss piece's claim was dropped"
            );
            assert!(e.error_estimate <= tol * e.value.abs(), "{phase:?}: {e:?}");
            assert!(e.work.pieces > 1, "{phase:?}: the series piece was not split");
            // the reference over the same two pieces: the v half from lo to hi
            let n = 200;
            let r: f64 = (0..n)
                .map(|k| {
                    let at = |k: usize| half.lo + (half.hi - half.lo) * k as f64 / n as f64;
                    crate::quad::gk15(&mut |x: f64| f.integrand(Side::V, x) / f.pre, at(k), at(k + 1)).0
                })
                .sum();
            assert!((total - r).abs() <= tol * r, "{phase:?}: {total} vs {r}");
        }
    }
}
