// segment_entry: the air-light pass of a frame, on the device, after
// render_main in the same submission: per camera sample k, the segment
// [0, t_hit] of its ray (camera_dir, the same f32 ray as render_main; t_hit
// from out[k].w, -1: unbounded), per light and medium channel the f32 frame
// (frame.wgsl: relative to the light, q = l - camera from the host in f64)
// and the air-light (the variant's airlight()), added to out[k].xyz; a light
// whose lit cone the segment misses costs only segment_may_be_lit.
// seg_lights: [0] sigma_s (rgb, w: 1 grey), [1] sigma_t, [2] phase params,
// then per light 4 vec4: (q, kind), (axis, shadows: 1 when the light's air-light
// is shadowed, shadow.wgsl), profile params, (intensity, 0);
// a table's records (table.wgsl) are in the scene buffer (intersect.wgsl's table_data).
// A ray whose cross product with q rounds to 0 (aimed at the light) gets no
// frame (frame.wgsl) and that light's air-light is left out of the sample,
// as the CPU renderer does for a ray through a light.
@group(0) @binding(3) var<storage, read> seg_lights: array<vec4f>;

// Does the segment [0, t1] (t1 < 0: unbounded) of o + t d meet the lit cone
// of the light at o + q? airlight-core's scene::cone::segment_may_be_lit in
// f32: f(t) = (p - l).a - c |p - l| (c = cos_outer for the cone, 0 for cos^e)
// is concave; its maximum is at the clamped stationary point
// t* = x_h + h k / sqrt(1 - k^2), k = (d.a)/c, or at an end. Dark (false)
// only when that maximum is below -1e-5 (1 + |q| + t): a margin a hundred
// times f32's rounding, so the test errs towards "lit" (which costs time, not
// accuracy: airlight() skips dark pieces exactly).
fn segment_may_be_lit(q: vec3f, d: vec3f, t1: f32, axis: vec3f, kind: u32, prof: vec4f) -> bool {
    if (kind == 0u) {
        return true;
    }
    var c = 0.0;
    if (kind == 2u) {
        c = max(1.0 - prof.y, 0.0);
    }
    if (kind == 3u) {
        // a table: dark for cos_l <= prof.z (Table::cos_dark_below); lit
        // beyond 90 degrees, the test's concavity fails: never culled
        if (prof.z < 0.0) {
            return true;
        }
        c = prof.z;
    }
    let x_h = dot(q, d);
    let h = length(q - d * x_h);
    let b = dot(d, axis);
    let a0 = -dot(q, axis);
    let unbounded = t1 < 0.0;
    if (unbounded && b >= c) {
        return true;
    }
    var ts = 0.0;
    if (c > 0.0 && abs(b) < c) {
        let k = b / c;
        ts = x_h + h * k / sqrt(1.0 - k * k);
    } else if (b >= c) {
        ts = t1;
    }
    let t = clamp(ts, 0.0, select(t1, 3.0e38, unbounded));
    let dt = t - x_h;
    let f = a0 + t * b - c * sqrt(dt * dt + h * h);
    return f > -1e-5 * (1.0 + length(q) + abs(t));
}

// The lit pieces of a light's segment [0, t_max], one per call of
// walk_next (shadow.wgsl's windows of the occluded union, the gaps between
// its intervals longer than SH_EPS), so that segment_main evaluates every
// piece at one call site of airlight() (the shader compiler inlines each
// call site: four of them took lavapipe over ten minutes to compile).
// Without shadows the walk gives [0, t_max] once.
struct Walk {
    sp: Spans,
    k: i32,
    a: f32,
    t1: f32,
    // 0: collect the window from sp.s, 1: walking its list, 2: done
    state: i32,
    shadowed: bool,
    unbounded: bool,
}

fn walk_start(w: ptr<function, Walk>, t_max: f32, shadowed: bool, scale: f32) {
    (*w).unbounded = t_max < 0.0;
    (*w).t1 = select(t_max, SH_INF, t_max < 0.0);
    (*w).shadowed = shadowed;
    (*w).state = 0;
    (*w).sp.s = 0.0;
    (*w).sp.scale = scale;
}

// the next lit piece (ok, a, b), b < 0: unbounded
fn walk_next(w: ptr<function, Walk>, l: vec3f, o: vec3f, d: vec3f) -> vec3f {
    if (!(*w).shadowed) {
        if ((*w).state == 2) {
            return vec3f(0.0);
        }
        (*w).state = 2;
        return vec3f(1.0, 0.0, select((*w).t1, -1.0, (*w).unbounded));
    }
    let scale = (*w).sp.scale;
    loop {
        if ((*w).state == 2) {
            return vec3f(0.0);
        }
        if ((*w).state == 0) {
            var sp = (*w).sp;
            sp.n = 0;
            sp.e = (*w).t1;
            sh_collect(&sp, l, o, d);
            (*w).sp = sp;
            (*w).k = 0;
            (*w).a = sp.s;
            (*w).state = 1;
        }
        loop {
            let k = (*w).k;
            if (k >= (*w).sp.n) {
                break;
            }
            let lo = (*w).sp.lo[k];
            let hi = (*w).sp.hi[k];
            (*w).k = k + 1;
            if (hi - lo <= sh_eps_at(scale, hi)) {
                continue;
            }
            let a = (*w).a;
            (*w).a = max(a, hi);
            if (lo - a > sh_eps_at(scale, lo)) {
                return vec3f(1.0, a, lo);
            }
        }
        let a = (*w).a;
        let e = (*w).sp.e;
        if (e >= (*w).t1) {
            (*w).state = 2;
            if ((*w).unbounded) {
                return vec3f(1.0, a, -1.0);
            }
            if ((*w).t1 - a > sh_eps_at(scale, (*w).t1)) {
                return vec3f(1.0, a, (*w).t1);
            }
            return vec3f(0.0);
        }
        (*w).sp.s = e;
        (*w).state = 0;
        if (e - a > sh_eps_at(scale, e)) {
            return vec3f(1.0, a, e);
        }
    }
    return vec3f(0.0);
}

@compute @workgroup_size(64)
fn segment_main(@builtin(global_invocation_id) id: vec3u) {
    let k = id.x + id.y * 65535u * 64u;
    let n = params.counts2.y * params.counts2.z * params.counts2.w;
    if (k >= n) {
        return;
    }
    let d = camera_dir(k);
    let prev = out[k];
    let t_max = prev.w;
    let sig_s = seg_lights[0];
    let sig_t = seg_lights[1];
    let grey = sig_s.w > 0.5;
    var fi: FrameIn;
    fi.d = vec4f(d, t_max);
    fi.phase = seg_lights[2];
    var sum = vec3f(0.0);
    // one walk for every light (declared here: zeroed once, not per light)
    var walk: Walk;
    for (var li = 0u; li < params.counts2.x; li++) {
        let b = 3u + 4u * li;
        let inten = seg_lights[b + 3u].xyz;
        if (all(inten == vec3f(0.0))) {
            continue;
        }
        fi.q = vec4f(seg_lights[b].xyz, 0.0);
        fi.axis = vec4f(seg_lights[b + 1u].xyz, seg_lights[b].w);
        fi.prof = seg_lights[b + 2u];
        if (!segment_may_be_lit(fi.q.xyz, d, t_max, fi.axis.xyz, u32(fi.axis.w), fi.prof)) {
            continue;
        }
        // the lit pieces (shadow.wgsl; [0, t_max] itself without shadows),
        // each attenuated from the camera (its job folds the exponent from a)
        let lw = scene[params.offs2.x + 3u * li].xyz;
        walk_start(&walk, t_max, seg_lights[b + 1u].w > 0.5, length(fi.q.xyz));
        loop {
            let pc = walk_next(&walk, lw, params.cam_pos.xyz, d);
            if (pc.x == 0.0) {
                break;
            }
            fi.q.w = pc.y;
            fi.d.w = pc.z;
            for (var c = 0u; c < select(3u, 1u, grey); c++) {
                if (sig_s[c] == 0.0 || (!grey && inten[c] == 0.0)) {
                    continue;
                }
                fi.medium = vec4f(sig_s[c], sig_t[c], 0.0, 0.0);
                let j = frame_job(fi);
                if (!(j.geo0.x > 0.0)) {
                    continue;
                }
                var v = airlight(j);
                if (pc.y > 0.0 && sig_t[c] > 0.0) {
                    v = v * exp(-sig_t[c] * pc.y);
                }
                if (grey) {
                    sum = sum + v * inten;
                } else {
                    sum[c] = sum[c] + v * inten[c];
                }
            }
        }
    }
    out[k] = vec4f(prev.xyz + sum, t_max);
}
