// render_entry: one invocation per camera sample (pixel-major, samples of a
// pixel adjacent): the camera ray of conventions.md section 6, its nearest
// hit, and the attenuated Lambertian surface radiance with shadow rays:
//   out = (e^{-sigma_t t_hit} L_surface, t_hit)   (t_hit = -1: no hit; then
//   the background, attenuated like a surface at infinity)
//   L_surface = sum over lights of albedo/pi I(cos_l) max(0, n.w_l)/r^2 e^{-sigma_t r} V.
// The air-light of the segment [0, t_hit] is added afterwards, on the device,
// by segment_entry.wgsl in the same submission.
@group(0) @binding(1) var<storage, read_write> out: array<vec4f>;

const R_PI: f32 = 0.31830988618379067;

// light k's profile in the unit direction u from the light (towards the
// lit point, whose distance the caller has checked is not 0): kind 0
// uniform, 1 cos^e (p0 = e), 2 cone from
// omc = 1 - cos_l = |u - axis|^2 / 2 (p0 = omc_inner, p1 = omc_outer), no
// difference of two numbers near 1; 3 a table (table.wgsl, p0 = its base)
// from the same omc
fn light_profile(k: u32, u: vec3f) -> f32 {
    let b = params.offs2.x + 3u * k;
    let kind = u32(scene_at(b).w);
    if (kind == 0u) {
        return 1.0;
    }
    let axis = scene_at(b + 1u).xyz;
    if (HAS_COS_POWER && kind == 1u) {
        let c = dot(u, axis);
        if (c <= 0.0) {
            return 0.0;
        }
        return pow(c, scene_at(b + 1u).w);
    }
    let w = u - axis;
    let omc = 0.5 * dot(w, w);
    if (HAS_TABLE && kind == 3u) {
        return tab_at(u32(scene_at(b + 1u).w), omc);
    }
    if (!HAS_CONE) {
        return 0.0;
    }
    let omc_in = scene_at(b + 1u).w;
    let omc_out = scene_at(b + 2u).w;
    if (omc >= omc_out) {
        return 0.0;
    }
    if (omc <= omc_in) {
        return 1.0;
    }
    let s = (omc_out - omc) / (omc_out - omc_in);
    return s * s;
}

fn transmittance(r: f32) -> vec3f {
    let s = params.sigma_t.xyz;
    return select(exp(-s * r), vec3f(1.0), s == vec3f(0.0));
}

// camera sample k (pixel-major, samples of a pixel adjacent): its pixel
// (i, j), its offset in the pixel (so.xy; so.zw: the same times the sample
// grid's G, integers, render.rs's offset_grid) and its
// coordinates (x, y) on the image plane at distance 1, conventions.md section 6:
//   x = (2 (i + sx) / w - 1) tan_half w / h,   y = (1 - 2 (j + sy) / h) tan_half
struct CamSample {
    i: u32,
    j: u32,
    so: vec4f,
    x: f32,
    y: f32,
}

fn camera_sample(k: u32) -> CamSample {
    let spp = params.counts2.y;
    let w = params.counts2.z;
    let hgt = params.counts2.w;
    let px = k / spp;
    let s = k - px * spp;
    let i = px % w;
    let j = px / w;
    let so = scene_at(params.offs2.z + s);
    let wf = f32(w);
    let hf = f32(hgt);
    let tan_half = params.cam_pos.w;
    let x = (2.0 * (f32(i) + so.x) / wf - 1.0) * tan_half * wf / hf;
    let y = (1.0 - 2.0 * (f32(j) + so.y) / hf) * tan_half;
    return CamSample(i, j, so, x, y);
}

// the unit direction of a camera sample, f + x r + y up normalised
fn camera_dir_of(cs: CamSample) -> vec3f {
    return normalize(params.cam_fwd.xyz + cs.x * params.cam_right.xyz + cs.y * params.cam_up.xyz);
}

// the camera ray of sample k
fn camera_dir(k: u32) -> vec3f {
    return camera_dir_of(camera_sample(k));
}

// the image in bands of rows (params.offs3.y: the band's first row, .z: its
// rows): invocation kl of the band is the frame's sample k = kl + first row
// x w x spp, written to out[kl] (the band's sample buffer); one band of all
// rows when the frame's samples fit one storage binding
fn band_sample(kl: u32) -> u32 {
    return kl + params.offs3.y * params.counts2.z * params.counts2.y;
}

fn band_samples() -> u32 {
    return params.counts2.z * params.offs3.z * params.counts2.y;
}

// the lights that reach a sample's surface point (in front of it, profile
// above 0), up to RD_CAP at a time, with their geometric factor
// prof cos_n / (pi r^2): one row of workgroup memory per invocation
// (8 x 2 x 4 bytes x 64 = 4 KiB). The shadow rays run over these only: on
// lavapipe (Mesa 22.3) a branch is a mask, so a shadow ray inside the loop
// over all lights ran (masked) for every light that reaches no lane's
// point: 100 street lamps cost 460 ms of render pass at 480x270 against
// 47 ms for the stage's 4 lights
const RD_CAP: u32 = 8u;
var<workgroup> rd_lit: array<array<u32, RD_CAP>, 64>;
var<workgroup> rd_g: array<array<f32, RD_CAP>, 64>;

@compute @workgroup_size(64)
fn render_main(@builtin(global_invocation_id) id: vec3u, @builtin(local_invocation_index) lid: u32) {
    let kl = id.x + id.y * 65535u * 64u;
    if (kl >= band_samples()) {
        return;
    }
    let k = band_sample(kl);
    let d = camera_dir(k);
    let o = params.cam_pos.xyz;
    let hit = scene_hit(o, d, 0.0, T_INF);
    if (hit.t < 0.0) {
        let bg = params.background.xyz;
        let tr = select(vec3f(0.0), vec3f(1.0), params.sigma_t.xyz == vec3f(0.0));
        out[kl] = vec4f(select(bg * tr, vec3f(0.0), bg == vec3f(0.0)), NO_HIT);
        return;
    }
    let p = o + d * hit.t;
    var n = hit.n;
    if (dot(n, d) > 0.0) {
        n = -n;
    }
    let ap = abs(p);
    let eps = params.sigma_t.w * (1.0 + max(ap.x, max(ap.y, ap.z)));
    let origin = p + n * eps;
    let albedo = scene_at(params.offs2.y + hit.object).xyz;
    var l = vec3f(0.0);
    let n_lights = params.counts2.x;
    var next = 0u;
    loop {
        var n_lit = 0u;
        // the loops test at the end of the body (segment_entry.wgsl's
        // loop_note: a test at the top ran one more masked body on lavapipe,
        // here a shadow ray), entered only where there is work
        if (next < n_lights) {
            loop {
                let lk = next;
                next = next + 1u;
                let b = params.offs2.x + 3u * lk;
                let inten = scene_at(b + 2u).xyz;
                let wv = scene_at(b).xyz - p;
                let r = length(wv);
                if (r > 0.0 && !all(inten == vec3f(0.0))) {
                    let wl = wv / r;
                    let cos_n = dot(n, wl);
                    if (cos_n > 0.0) {
                        // the unit direction from the light to p: -wl, exactly
                        // (p - l) / |p - l|
                        let prof = light_profile(lk, -wl);
                        if (prof != 0.0) {
                            rd_lit[lid][n_lit] = lk;
                            rd_g[lid][n_lit] = prof * cos_n / (r * r) * R_PI;
                            n_lit = n_lit + 1u;
                        }
                    }
                }
                if (next >= n_lights || n_lit == RD_CAP) {
                    break;
                }
            }
        }
        if (n_lit > 0u) {
            var i = 0u;
            loop {
                let lk = rd_lit[lid][i];
                let b = params.offs2.x + 3u * lk;
                let wv = scene_at(b).xyz - p;
                let r = length(wv);
                if (!scene_occluded(origin, wv / r, 0.0, r - 2.0 * eps)) {
                    l = l + albedo * scene_at(b + 2u).xyz * rd_g[lid][i] * transmittance(r);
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
    let tr = transmittance(hit.t);
    out[kl] = vec4f(select(tr * l, vec3f(0.0), l == vec3f(0.0)), hit.t);
}
