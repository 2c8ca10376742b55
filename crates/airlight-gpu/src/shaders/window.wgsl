// window: the air-light of a shadowed segment's lit pieces in one window of
// its occluded union (shadow.wgsl's list and next_piece) from one job, for
// the renderer's air-light pass (segment_entry.wgsl's shadowed_airlight)
// with airlight.wgsl's planner; window_closed.wgsl is the same function for
// the closed form's variants (isotropic or Rayleigh point lights), a job per piece.
// cx: the ray-light cross product and foot (frame_cx's layout) of the ray
// o + t d, o the camera.

// y = v - x_ref of the point t of job j's ray (h, x_h: its frame),
// clamped to the job's [y_lo, y_hi]; t < 0: the unbounded end
fn job_y_at(t: f32, h: f32, x_h: f32, j: Job) -> f32 {
    if (t < 0.0) {
        return j.geo2.z;
    }
    let dt = t - x_h;
    let v = max(frame_v(h, dt, sqrt(h * h + dt * dt)), 1e-30);
    return clamp(v - j.geo2.x, j.geo2.y, j.geo2.z);
}

// The air-light of the lit pieces of one window [s, e] (the occluded
// intervals: the n entries of this invocation's list; last: e is the
// segment's end) from one job: its frame, tail plan and tail once for all
// the pieces instead of once per piece (a job per piece measured slower on
// the lighthouse, the same on the stage and the park: docs/gpu.md, fifth
// round). The job spans the first piece's start to the
// last one's end (the cone cull on that span); each piece's ends become
// offsets y on its v axis (job_y_at: the frame's own formula), and one
// sorted walk meets the pieces with the profile's kink intervals, each
// lit, non-dark sub-interval through integrate_v (a table's knots:
// integrate_knots per piece) with a piece budget of its own (MAXP, as a
// job of its own had). The tail t -> inf (airlight.wgsl's tail_plan_from)
// may begin no earlier than the last piece's start, so it lies inside
// that piece, where that piece's own job put it; the earlier pieces are
// finite and take v pieces only (as a job of their own did when it ran
// short of three times the tail's start; a longer one, which had a tail of
// its own, now takes its graded v pieces, about 7 more per decade of v).
// The sum is the per-piece jobs' sum, up to the rounding of the pieces'
// y ends (a few ulps of v) and of the per-channel exponents, which now
// count from the window's first lit point.
fn window_airlight(d: vec3f, cx: vec4f, light: AirlightLight, medium: AirlightMedium, n: i32, s: f32, e: f32, last: bool, unbounded: bool, scale: f32) -> vec3f {
    var a = s;
    var m = 0;
    let first = next_piece(&a, &m, n, e, last, unbounded, scale);
    if (first.x == 0.0) {
        return vec3f(0.0);
    }
    // the last piece and the count (a copy of the cursor; the exit test at
    // the end, loop_note)
    var pl = first;
    var n_pc = 1;
    var a2 = a;
    var m2 = m;
    if (m2 <= n) {
        loop {
            let q = next_piece(&a2, &m2, n, e, last, unbounded, scale);
            if (q.x != 0.0) {
                pl = q;
                n_pc = n_pc + 1;
            }
            if (q.x == 0.0 || m2 > n) {
                break;
            }
        }
    }
    let sj = airlight_segment_job(d, first.y, pl.z, light, medium, cx);
    if (!sj.ok) {
        return vec3f(0.0);
    }
    let j = sj.j;
    let ch = sj.ch;
    let h = length(cx.xyz);
    let x_h = cx.w;
    let kind = u32(j.geo1.w);
    let v_from = select(j.geo2.x + job_y_at(pl.y, h, x_h, j), j.geo0.x, n_pc == 1);
    let tp = tail_plan_from(j, v_from);
    var total = tail_value(tp.n, tp.top, tp.nu_lo, tp.reg, j, ch);
    let y_end = tp.y_end;
    let ks = tp.ks;
    let nk = profile_nknots(kind, j.prof);
    // the current piece [x, pb] (the first from the job's own start; the
    // last to the job's own end, so that a one-piece window is the job of
    // airlight_segment_cx exactly)
    var x = j.geo2.y;
    var pb = select(job_y_at(first.z, h, x_h, j), j.geo2.z, n_pc == 1);
    var p = 0;
    var count = select(0, tp.count, n_pc == 1);
    // (the exit test at the end, loop_note; at most n_pc + 4 sub-intervals,
    // the cap only against a NaN)
    var it = 0;
    loop {
        let pe = min(pb, y_end);
        var b = pe;
        if (nk > 0u) {
            if (pe > x) {
                total = total + integrate_knots(x, pe, j, ch, tp.sv, tp.wp, &count);
            }
        } else {
            // the next kink after x (kinks_v pads with 3e38)
            for (var c = 0; c < 4; c++) {
                b = min(b, select(3.0e38, ks.x[c], ks.x[c] > x));
            }
            if (b > x) {
                let reg = profile_regime(kind, profile_arg_at(false, 0.5 * (x + b), j), j.prof);
                if (reg != REG_DARK) {
                    total = total + integrate_v(x, b, reg, j, ch, tp.sv, tp.wp, &count);
                }
            }
        }
        x = max(x, b);
        var done = false;
        if (!(x < pe)) {
            // the piece is done: the next one (none past y_end, where the
            // last piece's tail is)
            p = p + 1;
            done = p >= n_pc || pe >= y_end;
            if (!done) {
                let pc = next_piece(&a, &m, n, e, last, unbounded, scale);
                x = max(x, job_y_at(pc.y, h, x_h, j));
                pb = select(job_y_at(pc.z, h, x_h, j), j.geo2.z, p == n_pc - 1);
                count = select(0, tp.count, p == n_pc - 1);
            }
        }
        it = it + 1;
        if (done || it >= 64) {
            break;
        }
    }
    return max(total, vec3f(0.0)) * sj.att * light.intensity.xyz;
}

