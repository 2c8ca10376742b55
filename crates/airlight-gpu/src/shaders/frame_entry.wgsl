// frame_entry: one invocation per (ray, light): the device frame (frame.wgsl)
// and, with the variant's airlight(), the unit-intensity air-light of it
// (tests: the frame against the host's f64 job_of, the whole f32 path
// against airlight-core).
struct FrameOut {
    job: Job,
    // x: the air-light (0 where there is no frame)
    value: vec4f,
}
@group(0) @binding(0) var<storage, read> frame_in: array<FrameIn>;
@group(0) @binding(1) var<storage, read_write> frame_out: array<FrameOut>;

@compute @workgroup_size(64)
fn frame_main(@builtin(global_invocation_id) id: vec3u) {
    let i = id.x + id.y * 65535u * 64u;
    if (i >= arrayLength(&frame_in)) {
        return;
    }
    let j = frame_job(frame_in[i]);
    var o: FrameOut;
    o.job = j;
    if (j.geo0.x > 0.0) {
        o.value = vec4f(airlight(j), 0.0, 0.0, 0.0);
    }
    frame_out[i] = o;
}
