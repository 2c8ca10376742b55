// resolve_entry: the frame's last pass. Pixel (i, j) of the storage texture
// is the mean of its camera samples (pixel-major, the spp samples of a pixel
// adjacent, as render_entry writes them):
//   image(i, j) = (1 / spp) sum_{s < spp} samples[(j w + i) spp + s].rgb,  alpha 1.
// f32 sum of at most spp terms of one sign: relative error <= spp u (u = 2^-24),
// below 1e-6 for spp <= 16.
struct Resolve {
    dims: vec4u, // width, height, samples per pixel, 0
}

@group(0) @binding(0) var<storage, read> samples: array<vec4f>;
@group(0) @binding(1) var image: texture_storage_2d<rgba32float, write>;
@group(0) @binding(2) var<uniform> resolve: Resolve;

@compute @workgroup_size(8, 8)
fn resolve_main(@builtin(global_invocation_id) id: vec3u) {
    let w = resolve.dims.x;
    let h = resolve.dims.y;
    let spp = resolve.dims.z;
    if (id.x >= w || id.y >= h) {
        return;
    }
    let base = (id.y * w + id.x) * spp;
    var a = vec3f(0.0);
    for (var s = 0u; s < spp; s++) {
        a = a + samples[base + s].xyz;
    }
    textureStore(image, vec2i(id.xy), vec4f(a / f32(spp), 1.0));
}
