// segment_entry: the air-light pass of a frame, on the device, after
// render_main in the same submission: per camera sample k, the segment
// [0, t_hit] of its ray (camera_dir, the same f32 ray as render_main; t_hit
// from out[k].w, -1: unbounded), per light and medium channel the f32 frame
// (frame.wgsl: relative to the light, q = l - camera from the host in f64)
// and the air-light, through the library's public entry airlight_segment
// (airlight_api.wgsl: the cone cull, the frame, the variant's airlight()),
// added to out[k].xyz; a light whose lit cone the segment misses costs only
// segment_may_be_lit.
// seg_lights: an AirlightMedium ([0] sigma_s, [1] sigma_t, [2] phase params),
// then per light an AirlightLight of 4 vec4: (q, kind), (axis, 0), profile
// params, (intensity, 0).
// A ray whose cross product with q rounds to 0 (aimed at the light) gets no
// frame (frame.wgsl) and that light's air-light is left out of the sample,
// as the CPU renderer does for a ray through a light.
@group(0) @binding(3) var<storage, read> seg_lights: array<vec4f>;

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
    var medium: AirlightMedium;
    medium.sigma_s = seg_lights[0];
    medium.sigma_t = seg_lights[1];
    medium.phase = seg_lights[2];
    var sum = vec3f(0.0);
    for (var li = 0u; li < params.counts2.x; li++) {
        let b = 3u + 4u * li;
        let light = AirlightLight(seg_lights[b], seg_lights[b + 1u], seg_lights[b + 2u], seg_lights[b + 3u]);
        sum = sum + airlight_segment(d, 0.0, t_max, light, medium);
    }
    out[k] = vec4f(prev.xyz + sum, t_max);
}
