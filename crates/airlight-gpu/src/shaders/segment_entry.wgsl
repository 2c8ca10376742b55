// segment_entry: the air-light pass of a frame, on the device, after
// render_main in the same submission (per band of rows, as render_main):
// per camera sample k, the segment
// [0, t_hit] of its ray (camera_dir, the same f32 ray as render_main; t_hit
// from out[k].w, -1: unbounded), per light and medium channel the f32 frame
// (frame.wgsl: relative to the light, q = l - camera from the host in f64;
// its cross product and foot from pixel offsets, camera_cx below) and the
// air-light, through the body of the library's public entry,
// airlight_segment_cx (airlight_api.wgsl: the cone cull, the frame, the
// variant's airlight_rgb, its tail included) on each lit piece of the
// segment (shadow.wgsl), added to out[k].xyz; a light whose lit cone the
// segment misses costs only segment_may_be_lit. (The tails were queued and
// evaluated once per chunk of lights until the fourth round of docs/gpu.md:
// with the loops tested at the end, the queue's private array cost more
// than the masked tails it saved; 273 against 299 ms a 960x540 stage frame
// without shadows, 439 against 498 ms with them.)
// seg_lights: an AirlightMedium ([0] sigma_s (w: 1 grey), [1] sigma_t, [2]
// phase params), then per light (SEG_STRIDE = 6 vec4) an AirlightLight of 4
// vec4: (q, kind), (axis, shadows: 1 when the light's air-light is shadowed,
// shadow.wgsl), profile params, (intensity, 0); a table's records
// (table.wgsl) are in the scene buffer (intersect.wgsl's table_data);
// and two vec4 of the light's image (render.rs's light_image, per frame):
// (i_L, n_X, j_L, n_Y), (phi_X, phi_Y, G, q . f): the light's projected
// position in pixels X_L = i_L + (n_X + phi_X) / G on the grid of G points a
// pixel that the sample offsets lie on (render.rs's offset_grid), the same
// for Y; all 0 (q . f = 0) for the plain cross product.
// A ray whose cross product with q is 0 (aimed at the light) gets no frame
// (frame.wgsl) and that light's air-light is left out of the sample, as the
// CPU renderer does for a ray through a light.
// A storage buffer here; a uniform buffer where the lights fit one
// (shader::frame_source_with, render.rs's buffer_layout), as the scene's pages.
@group(0) @binding(3) var<storage, read> seg_lights: array<vec4f>;

// per light, vec4s in seg_lights
const SEG_STRIDE: u32 = 6u;

// The ray-light cross product and foot (frame.wgsl's frame_cx layout) of
// camera sample k (unit direction d) and the light at seg_lights[b]: for a
// light whose image the host sent (in front of the camera, near the image),
// from the sample's offset to the image, with the ray f + x r + y up,
// q = q_f (f + x_L r + y_L up), du = x - x_L, dv = y - y_L:
//   q x (f + x r + y up) = q_f [dv r - du up - (x_L dv - y_L du) f]   (r = f x up, up = r x f)
//   q . (f + x r + y up) = q_f (1 + x_L x + y_L y)
// both over |f + x r + y up| = sqrt(1 + x^2 + y^2). The offsets in grid
// units: the sample is at the grid point G i + G sx (so.z, an integer), so
//   G (X - X_L) = k - phi_X,   k = (i - i_L) G + (G sx - n_X)   (integers, exact)
// and du = (k - phi_X) 2 tan_half / (h G) (dv: -, the rows): k = 0 where the
// offset is below half a grid step, then -phi_X carries only its own f32
// rounding, else |k - phi_X| >= 1/2 and one rounding: du has relative error
// <= 4 eps, with no hi + lo pair that the compiler could reassociate away.
// |c| is then within O(eps) relative (docs/gpu.md). Elsewhere (a light
// behind the camera or far outside the image) frame_cx's q x d.
fn camera_cx(k: u32, d: vec3f, b: u32) -> vec4f {
    let q = seg_lights[b].xyz;
    let pl = seg_lights[b + 4u];
    let pr = seg_lights[b + 5u];
    if (!(pr.w > 0.0)) {
        return frame_cx(q, d);
    }
    // the sample's pixel and offsets, derived again here (a few integer
    // operations) rather than kept live through the light loop and the
    // occluder walk (kept live, stage_timing measured cpu/gpu 1.37 against
    // 1.40-1.63 for main in 3 runs; derived here, 1.475 against 1.49 in 14)
    let cs = camera_sample(k);
    let g = i32(pr.z);
    let kx = (i32(cs.i) - i32(pl.x)) * g + (i32(cs.so.z) - i32(pl.y));
    let ky = (i32(cs.j) - i32(pl.z)) * g + (i32(cs.so.w) - i32(pl.w));
    let sc = 2.0 * params.cam_pos.w / (f32(params.counts2.w) * pr.z);
    let du = (f32(kx) - pr.x) * sc;
    let dv = -(f32(ky) - pr.y) * sc;
    let x_l = cs.x - du;
    let y_l = cs.y - dv;
    let qf = pr.w / sqrt(1.0 + cs.x * cs.x + cs.y * cs.y);
    let c = dv * params.cam_right.xyz - du * params.cam_up.xyz - (x_l * dv - y_l * du) * params.cam_fwd.xyz;
    return vec4f(qf * c, qf * (1.0 + x_l * cs.x + y_l * cs.y));
}

// light li's air-light on the lit pieces of [0, t_max] (t_max < 0:
// unbounded): per window of the occluded union (shadow.wgsl: one, unless
// more than SHK intervals overflow the list) the occluders once, then the
// window's lit pieces (the gaps between its intervals longer than SH_EPS,
// and the last one up to the window's end) from one job (window_airlight).
// A light that is not shadowed has the one piece [0, t_max], whose job is
// airlight_segment_cx's.
fn shadowed_airlight(d: vec3f, t_max: f32, li: u32, light: AirlightLight, medium: AirlightMedium, k: u32) -> vec3f {
    let lw = scene_at(params.offs2.x + 3u * li).xyz;
    let shadowed = light.axis.w > 0.5;
    let unbounded = t_max < 0.0;
    let t1 = select(t_max, SH_INF, unbounded);
    let scale = length(light.to_light.xyz);
    var sum = vec3f(0.0);
    var sp: Spans;
    sp.s = 0.0;
    sp.scale = scale;
    loop {
        sp.n = 0;
        sp.e = t1;
        if (shadowed) {
            sh_collect(&sp, lw, params.cam_pos.xyz, d, li);
        }
        let e = sp.e;
        let last = e >= t1;
        // formed here, per window, not kept live through the occluder walk
        let cx = camera_cx(k, d, 3u + SEG_STRIDE * li);
        sum = sum + window_airlight(d, cx, light, medium, sp.n, sp.s, e, last, unbounded, scale);
        if (last) {
            break;
        }
        sp.s = e;
    }
    return sum;
}

// the lights a sample's segment may see, per invocation (shadow.wgsl's
// sh_id); 8 x 4 bytes x 64 = 2 KiB of workgroup memory
const LIT_CAP: u32 = 8u;
var<workgroup> seg_lit: array<array<u32, LIT_CAP>, SH_WG>;

@compute @workgroup_size(64)
fn segment_main(@builtin(global_invocation_id) id: vec3u, @builtin(local_invocation_index) lid: u32) {
    sh_id = lid;
    // the band's sample kl is the frame's sample k (render_entry.wgsl's band_sample)
    let kl = id.x + id.y * 65535u * 64u;
    if (kl >= band_samples()) {
        return;
    }
    let k = band_sample(kl);
    let d = camera_dir(k);
    let prev = out[kl];
    let t_max = prev.w;
    var medium: AirlightMedium;
    medium.sigma_s = seg_lights[0];
    medium.sigma_t = seg_lights[1];
    medium.phase = seg_lights[2];
    var sum = vec3f(0.0);
    let n_lights = params.counts2.x;
    var next = 0u;
    loop {
        // the lights whose lit cone the segment may meet (segment_may_be_lit),
        // up to LIT_CAP at a time (this invocation's row of workgroup
        // memory); the loop below runs over these only. On lavapipe (Mesa
        // 22.3) a branch is a mask, not a jump: every line of a loop body
        // runs for the whole SIMD group, so a culled light left in the
        // loop cost its whole air-light code; a loop runs as often as its
        // busiest lane needs (at least once; loop_note below)
        var n_lit = 0u;
        if (next < n_lights) {
            loop {
                let b = 3u + SEG_STRIDE * next;
                let q = seg_lights[b];
                let ax = seg_lights[b + 1u];
                if (any(seg_lights[b + 3u].xyz != vec3f(0.0))
                    && segment_may_be_lit(q.xyz, d, t_max, ax.xyz, u32(q.w), seg_lights[b + 2u])) {
                    seg_lit[sh_id][n_lit] = next;
                    n_lit = n_lit + 1u;
                }
                next = next + 1u;
                if (next >= n_lights || n_lit == LIT_CAP) {
                    break;
                }
            }
        }
        // loop_note: on lavapipe (Mesa 22.3) a break is a mask, not a jump:
        // the body runs on to its end, masked, after every lane has left,
        // and the loop ends at the test at the bottom. So a loop with its
        // exit test at the top ran its whole body once more after the last
        // lane's last iteration (here an air-light; in airlight.wgsl's piece
        // loops a Gauss piece per kink-free interval; in the BVH walks a node
        // and a triangle). The hot loops therefore test as the last statement
        // of the body and are entered only where there is work (an `if`
        // around them); a WGSL `continuing { break if }` block measured
        // slower than the plain test (docs/gpu.md, fourth round)
        if (n_lit > 0u) {
            var i = 0u;
            loop {
                let li = seg_lit[sh_id][i];
                let b = 3u + SEG_STRIDE * li;
                let light = AirlightLight(seg_lights[b], seg_lights[b + 1u], seg_lights[b + 2u], seg_lights[b + 3u]);
                // the shader compiler inlines each call site of airlight(): one
                // is live per module (SHADOWS, a generated const, removes the
                // other; four live sites took lavapipe over ten minutes to compile)
                if (!SHADOWS) {
                    // no light of the scene is shadowed: the segment in one piece;
                    // the frame's cross product and foot from pixel offsets where
                    // the host sent the light's image (camera_cx)
                    let cx = camera_cx(k, d, b);
                    sum = sum + airlight_segment_cx(d, 0.0, t_max, light, medium, cx);
                } else {
                    // the lit pieces (shadow.wgsl; [0, t_max] itself for a light
                    // that is not shadowed)
                    sum = sum + shadowed_airlight(d, t_max, li, light, medium, k);
                }
                i = i + 1u;
                if (i >= n_lit) {
                    break;
                }
            }
        }
        if (next >= n_lights) {
            break;
        }
    }
    out[kl] = vec4f(prev.xyz + sum, t_max);
}
