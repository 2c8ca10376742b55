//! Batch evaluation of eval queries on the GPU.
//!
//! The host builds each query's frame in f64 with airlight-core
//! ([`airlight_core::frame::Geometry`]: foot of the perpendicular, `h` from a
//! cross product, `d_c` without cancellation), so that the grazing and
//! near-light cases keep their digits, and sends the GPU one [`Job`] per
//! medium channel in f32: `v_lo`, `v_hi`, `H`, the folded exponent `E_lo` and
//! `ln(2 sigma_s / h)`. The GPU plans the pieces and evaluates the series
//! (airlight.wgsl) or the closed form (closed_form.wgsl). The degenerate
//! configurations (light on the ray's line outside the segment, nothing to
//! integrate) are elementary and evaluated on the host.
//!
//! **Occluders** (volumetric shadows, conventions.md sections 5 and 6): the
//! host splits the segment into its lit intervals with the core's own
//! [`lit_intervals`] (the CPU backend's `airlight_occluded` calls the same
//! function, so both integrate the same pieces), plans one job per lit piece
//! and channel in f64 as above (the piece's sub-ray, [`sub_ray`]), and sums
//! on the host in f64, as the core's `airlight_over_intervals` does:
//!
//! ```text
//! L = sum over lit [a_k, b_k] of e^{-sigma_t (a_k - t_min)} L[a_k, b_k]      (attenuation)
//! ```
//!
//! The error budget is split as on the CPU: every piece is planned for the
//! query's relative tolerance, so each piece's error is at most `tol` times
//! its value and, the pieces being non-negative, the sum's relative error is
//! at most the largest piece's (f32 rounding of each piece included). A
//! segment that is wholly occluded has no lit piece and answers exactly 0; a
//! query with no occluder is the single piece `[t_min, t_max]`, the same job
//! as without the field.

use std::collections::{btree_map, BTreeMap};

use airlight_core::frame::{Frame, Geometry};
use airlight_core::scene::shadow::eval::{attenuation, sub_ray};
use airlight_core::scene::shadow::{lit_intervals, Occluder};
use airlight_core::{EvalError, Light, Medium, MediumRgb, Ray};
use bytemuck::{Pod, Zeroable};

use crate::device::{groups_for, pipeline, run_compute_with, Gpu};
use crate::error::GpuError;
use crate::shader::{profile_params, Entry, PhaseKind, SeriesParams, Variant};

/// One eval query (conventions.md section 5), already validated.
#[derive(Clone, Debug)]
pub struct EvalQuery {
    /// The camera segment (origin, unit direction, `[t0, t1]`).
    pub ray: Ray,
    /// The medium, per RGB channel.
    pub medium: MediumRgb,
    /// The light's position, axis and profile.
    pub light: Light,
    /// RGB radiant intensity, W/sr.
    pub intensity: [f64; 3],
    /// Relative tolerance (f32 bounds what is reachable to about 1e-6).
    pub tolerance: f64,
    /// The objects that cast volumetric shadows on the segment (the query's
    /// `occluders`; empty for none, and for a light whose
    /// `volumetric_shadows` is false). Validated again here (an invalid
    /// one is the query's error).
    pub occluders: Vec<Occluder>,
}

/// The GPU's record of one evaluation (see job.wgsl).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable, PartialEq)]
pub struct Job {
    /// Ray-light frame, first part (job.wgsl names each lane; `geo0[0] < 0`
    /// marks a job with no frame).
    pub geo0: [f32; 4],
    /// Ray-light frame, second part; `geo1[3]` is the light kind
    /// ([`crate::shader::LIGHT_POINT`] and the others).
    pub geo1: [f32; 4],
    /// Ray-light frame, third part.
    pub geo2: [f32; 4],
    /// Ray-light frame, fourth part.
    pub geo3: [f32; 4],
    /// Phase function parameters and the medium's coefficients.
    pub phase: [f32; 4],
    /// Profile parameters ([`crate::shader::profile_params`]).
    pub prof: [f32; 4],
}

/// `v` at `t = x_h + dt`, cancellation-free on both sides of the foot.
fn v_of(h: f64, dt: f64) -> f64 {
    let r = h.hypot(dt);
    if dt < 0.0 {
        h / (r + dt.abs())
    } else {
        (r + dt) / h
    }
}

/// A frame's job (unit intensity).
pub fn job_of(f: &Frame, light: &Light) -> Job {
    let dt_lo = f.t_min - f.x_h;
    let v_lo = v_of(f.h, dt_lo).max(1e-30);
    let v_hi = if f.t_max.is_finite() {
        v_of(f.h, f.t_max - f.x_h)
    } else {
        f64::INFINITY
    };
    let unbounded = v_hi > 1e30;
    // the segment's length in v without subtracting two v's: v = (r + dt)/h
    // on both sides of the foot (r^2 - dt^2 = h^2), so
    // v_b - v_a = (dt_b - dt_a) (v_a + v_b) / (r_a + r_b), every term positive
    let dv = if unbounded {
        -1.0
    } else {
        let (ra, rb) = (f.h.hypot(dt_lo), f.h.hypot(f.t_max - f.x_h));
        (f.t_max - f.t_min) * (v_lo + v_hi) / (ra + rb)
    };
    let e_lo = -f.sigma_t * f.h.hypot(dt_lo);
    let ln_pre = (2.0 * f.sigma_s / f.h).ln();
    let (_, phase) = PhaseKind::of(&f.phase);
    let (kind, prof) = profile_params(&light.profile());
    // 1 - cos_l in centred form (job.wgsl): A = 1 - d_el as a sum of squares where d_el > 0
    let a = if f.d_el > 0.0 {
        (f.d_c * f.d_c + f.d_out * f.d_out) / (1.0 + f.d_el)
    } else {
        1.0 - f.d_el
    };
    // the cone and a table plan in 1 - cos_l, relative to the crossing
    let cone = kind == crate::shader::LIGHT_CONE || kind == crate::shader::LIGHT_TABLE;
    // uncentred where the ray is parallel to the axis (A = 0): K = 1 + d_el, w = d_c
    let (x_c, k, w) = if a > 1e-20 {
        (f.d_c / a, f.d_out * f.d_out / a, 0.0)
    } else {
        (0.0, 1.0 + f.d_el, f.d_c)
    };
    // the cone's planner works relative to the crossing where it lies near
    // the segment (then v - x_c keeps f32's relative precision)
    let near = cone && a > 1e-20 && x_c >= 0.5 * v_lo && (unbounded || x_c <= 2.0 * v_hi) && x_c <= 1e4;
    let x_ref = if near { x_c } else { 0.0 };
    let y_hi = if unbounded { 3.0e38 } else { v_hi - x_ref };
    Job {
        geo0: [
            v_lo as f32,
            if unbounded { -1.0 } else { v_hi as f32 },
            f.big_h as f32,
            e_lo as f32,
        ],
        geo1: [ln_pre as f32, f.d_el as f32, f.d_c as f32, kind as f32],
        geo2: [x_ref as f32, (v_lo - x_ref) as f32, y_hi as f32, a as f32],
        geo3: [k as f32, dv as f32, (x_c - x_ref) as f32, w as f32],
        phase,
        prof,
    }
}

/// How one channel of a query is answered.
#[derive(Clone, Copy, Debug)]
pub enum Planned {
    /// On the GPU, in this variant.
    Gpu(Variant, Job),
    /// Exactly on the host (degenerate geometry), unit intensity.
    Host(f64),
}

/// The variant that evaluates `medium`'s phase with `light`'s profile.
pub fn eval_variant(phase: &airlight_core::Phase, light: &Light, series: SeriesParams) -> Variant {
    let (phase, _) = PhaseKind::of(phase);
    let (kind, _) = profile_params(&light.profile());
    Variant {
        entry: Entry::Eval,
        phase,
        cos_power: kind == crate::shader::LIGHT_COS_POWER,
        cos_power_int: false,
        cone: kind == crate::shader::LIGHT_CONE,
        tabulated: kind == crate::shader::LIGHT_TABLE,
        series,
    }
}

/// Plans one channel.
pub fn plan(ray: &Ray, medium: &Medium, light: &Light, tolerance: f64) -> Result<Planned, EvalError> {
    let series = SeriesParams::for_tolerance(tolerance);
    match Geometry::new(ray, medium, light)? {
        Geometry::Zero => Ok(Planned::Host(0.0)),
        Geometry::OnLine(l) => Ok(Planned::Host(l.value())),
        Geometry::Frame(f) => Ok(Planned::Gpu(
            eval_variant(&medium.phase(), light, series),
            job_of(&f, light),
        )),
    }
}

/// Compiled pipelines, one per variant, reused across calls.
/// Batch evaluation of eval queries on a device, with its compiled
/// pipelines kept across batches (one per [`Variant`]).
#[derive(Default)]
pub struct Evaluator {
    pipelines: BTreeMap<Variant, wgpu::ComputePipeline>,
}

impl Evaluator {
    /// An evaluator with no pipeline compiled yet.
    pub fn new() -> Self {
        Self::default()
    }

    fn pipeline(&mut self, device: &wgpu::Device, v: Variant) -> Result<&wgpu::ComputePipeline, GpuError> {
        match self.pipelines.entry(v) {
            btree_map::Entry::Occupied(e) => Ok(e.into_mut()),
            btree_map::Entry::Vacant(e) => {
                Ok(e.insert(pipeline(device, &v.source()?, v.entry_point(), "airlight eval")?))
            }
        }
    }

    /// Runs `jobs` through `variant`: the unit-intensity air-light of each.
    /// `tables`: the tabulated profiles' records (table.wgsl) the jobs'
    /// profile parameters point into, bound at 2 in a tabulated variant.
    pub fn execute(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        variant: Variant,
        jobs: &[Job],
        tables: &[[f32; 4]],
    ) -> Result<Vec<f32>, GpuError> {
        if jobs.is_empty() {
            return Ok(Vec::new());
        }
        let p = self.pipeline(device, variant)?;
        let extra: Vec<(u32, &[u8])> = if variant.tabulated {
            vec![(2, bytemuck::cast_slice(tables))]
        } else {
            Vec::new()
        };
        let out = run_compute_with(
            device,
            queue,
            p,
            &[bytemuck::cast_slice(jobs)],
            None,
            (jobs.len() * 4) as u64,
            groups_for(jobs.len()),
            &extra,
        )?;
        Ok(bytemuck::cast_slice::<u8, f32>(&out).to_vec())
    }

    /// Evaluates a batch: per query the RGB radiance, or the query's error.
    /// A query with occluders is the attenuated sum of its lit pieces (the
    /// module's docs), each piece one job per channel in the same batch.
    pub fn eval_batch(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        queries: &[EvalQuery],
    ) -> Result<Vec<QueryResult>, GpuError> {
        // one lit piece of one channel: a host value or (variant, index in its group)
        #[derive(Clone, Copy)]
        enum Slot {
            Host(f64),
            Gpu(Variant, usize),
        }
        // a channel: the sum of weight x piece over its lit pieces
        type Chan = Vec<(f64, Slot)>;
        let mut groups: BTreeMap<Variant, Vec<Job>> = BTreeMap::new();
        // the batch's distinct tables, each once (table.wgsl's records)
        let mut tables: Vec<[f32; 4]> = Vec::new();
        let mut seen: Vec<(Vec<[f32; 4]>, u32)> = Vec::new();
        let mut slots: Vec<Result<[Chan; 3], EvalError>> = Vec::with_capacity(queries.len());
        for q in queries {
            slots.push(pieces_of(q).and_then(|pieces| {
                let grey = q.medium.is_grey();
                let mut chans: Vec<Chan> = Vec::with_capacity(3);
                for c in 0..3 {
                    if grey && c > 0 {
                        chans.push(chans[0].clone());
                        continue;
                    }
                    if q.intensity[c] == 0.0 && !grey {
                        chans.push(Vec::new());
                        continue;
                    }
                    let m = q.medium.channel(c);
                    let mut chan: Chan = Vec::with_capacity(pieces.len());
                    for ray in &pieces {
                        let w = attenuation(m.sigma_t(), ray.t_min() - q.ray.t_min());
                        let slot = match plan(ray, &m, &q.light, q.tolerance)? {
                            Planned::Host(v) => Slot::Host(v),
                            Planned::Gpu(var, mut job) => {
                                if let airlight_core::Profile::Tabulated(t) = q.light.profile() {
                                    let r = crate::shader::table_records(&t);
                                    let base = match seen.iter().find(|(x, _)| *x == r) {
                                        Some((_, b)) => *b,
                                        None => {
                                            let b = tables.len() as u32;
                                            tables.extend_from_slice(&r);
                                            seen.push((r, b));
                                            b
                                        }
                                    };
                                    job.prof[0] = base as f32;
                                }
                                let g = groups.entry(var).or_default();
                                g.push(job);
                                Slot::Gpu(var, g.len() - 1)
                            }
                        };
                        chan.push((w, slot));
                    }
                    chans.push(chan);
                }
                let mut it = chans.into_iter();
                Ok([it.next().unwrap(), it.next().unwrap(), it.next().unwrap()])
            }));
        }
        let mut results: BTreeMap<Variant, Vec<f32>> = BTreeMap::new();
        for (v, jobs) in &groups {
            results.insert(*v, self.execute(device, queue, *v, jobs, &tables)?);
        }
        Ok(slots
            .into_iter()
            .zip(queries)
            .map(|(s, q)| {
                s.map(|chans| {
                    let mut out = [0.0f32; 3];
                    for c in 0..3 {
                        let unit: f64 = chans[c]
                            .iter()
                            .map(|&(w, p)| {
                                w * match p {
                                    Slot::Host(v) => v,
                                    Slot::Gpu(v, i) => results[&v][i] as f64,
                                }
                            })
                            .sum();
                        out[c] = (unit * q.intensity[c]) as f32;
                    }
                    out
                })
            })
            .collect())
    }
}

/// The sub-rays a query integrates: the segment itself without occluders,
/// else its lit intervals ([`lit_intervals`], in increasing order; none
/// when the segment is wholly occluded).
fn pieces_of(q: &EvalQuery) -> Result<Vec<Ray>, EvalError> {
    if q.occluders.is_empty() {
        return Ok(vec![q.ray]);
    }
    for o in &q.occluders {
        o.validate()?;
    }
    let r = &q.ray;
    lit_intervals(
        q.light.position(),
        r.origin(),
        r.direction(),
        r.t_min(),
        r.t_max(),
        &q.occluders,
    )
    .into_iter()
    .map(|(a, b)| sub_ray(r, a, b))
    .collect()
}

/// One query's answer: its RGB air-light, or why it could not be evaluated.
pub type QueryResult = Result<[f32; 3], EvalError>;

/// Evaluates a batch on a device of the crate's choosing (what
/// `airlight eval --backend gpu` calls). `Err(GpuError::NoAdapter)` when
/// there is no GPU.
pub fn eval_batch(queries: &[EvalQuery]) -> Result<(Vec<QueryResult>, String), GpuError> {
    let gpu = Gpu::new()?;
    let r = Evaluator::new().eval_batch(&gpu.device, &gpu.queue, queries)?;
    Ok((r, gpu.adapter_name))
}
