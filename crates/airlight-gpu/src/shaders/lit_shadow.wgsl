// lit_shadow: the lit pieces of a shadowed segment, integrated from one
// frame (the renderer's air-light pass; lit_full.wgsl is the interface).
// The pass writes the window's lit pieces in t, (t_a, t_b) with t_b < 0
// unbounded, into this invocation's row of lit_t (shadow.wgsl's sh_id),
// sets lit_cnt and calls airlight_segment on [t_a of the first, t_b of the
// last]; after the frame, lit_prepare rewrites each piece in place as
// (y_a, y_b, dv, 0): y = v(t) - x_ref with v(t) = frame_v(h, t - x_h, r)
// (cancellation-free, frame.wgsl's error bound), the first start and the
// last end the job's own y_lo and y_hi (bit for bit), and the piece's
// length in v, dv = (t_b - t_a)(v_a + v_b)/(r_a + r_b) (every term positive:
// no difference of two v's; frame.wgsl). airlight() then integrates only
// these pieces (the kernel's exponent from the first piece's start), so the
// pieces of a segment cost one frame, one kink split and one tail instead of
// one whole air-light each (on lavapipe, where every line of a loop body
// runs for the whole SIMD group, they cost that even for the lanes with
// fewer pieces). lit_cnt = 0: the job's whole range (what airlight_segment
// is without shadows).
const LIT_MAX: i32 = 9;
// 9 x 16 bytes x 64 = 9 KiB of workgroup memory
var<workgroup> lit_t: array<array<vec4f, LIT_MAX>, SH_WG>;
var<private> lit_cnt: i32;

fn lit_count() -> i32 {
    return lit_cnt;
}

fn lit_y(k: i32) -> vec4f {
    return lit_t[sh_id][k];
}

fn lit_prepare(h: f32, x_h: f32, x_ref: f32, y_lo: f32, y_hi: f32) {
    for (var k = 0; k < lit_cnt; k++) {
        let p = lit_t[sh_id][k];
        let dta = p.x - x_h;
        let ra = sqrt(h * h + dta * dta);
        let va = frame_v(h, dta, ra);
        var out = vec4f(va - x_ref, 3.0e38, -1.0, 0.0);
        if (k == 0) {
            out.x = y_lo;
        }
        if (p.y >= 0.0) {
            let dtb = p.y - x_h;
            let rb = sqrt(h * h + dtb * dtb);
            let vb = frame_v(h, dtb, rb);
            out.y = vb - x_ref;
            out.z = (p.y - p.x) * (va + vb) / (ra + rb);
        }
        if (k == lit_cnt - 1) {
            out.y = y_hi;
        }
        lit_t[sh_id][k] = out;
    }
}
