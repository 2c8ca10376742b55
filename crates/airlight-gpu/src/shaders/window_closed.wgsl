// window_closed: window.wgsl's window_airlight for the closed form's
// variants (isotropic or Rayleigh phase, point lights: closed_form.wgsl), where a lit
// piece's air-light is two complex Ei terms (or 8 Gauss nodes) and no tail:
// a job per lit piece, through airlight_segment_cx (the library's entry).
fn window_airlight(d: vec3f, cx: vec4f, light: AirlightLight, medium: AirlightMedium, n: i32, s: f32, e: f32, last: bool, unbounded: bool, scale: f32) -> vec3f {
    var sum = vec3f(0.0);
    var a = s;
    var m = 0;
    var pc = next_piece(&a, &m, n, e, last, unbounded, scale);
    if (pc.x != 0.0) {
        // the exit test at the end (segment_entry.wgsl's loop_note)
        loop {
            sum = sum + airlight_segment_cx(d, pc.y, pc.z, light, medium, cx);
            pc = next_piece(&a, &m, n, e, last, unbounded, scale);
            if (pc.x == 0.0) {
                break;
            }
        }
    }
    return sum;
}
