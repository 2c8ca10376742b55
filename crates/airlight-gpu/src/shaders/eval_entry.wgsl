// eval_entry: one invocation per Job.
@group(0) @binding(0) var<storage, read> jobs: array<Job>;
@group(0) @binding(1) var<storage, read_write> radiance: array<f32>;

@compute @workgroup_size(64)
fn eval_main(@builtin(global_invocation_id) id: vec3u) {
    let i = id.x + id.y * 65535u * 64u;
    if (i >= arrayLength(&jobs)) {
        return;
    }
    radiance[i] = airlight(jobs[i]);
}
