// resolve_entry: the frame's last pass, per band of rows (render_entry.wgsl).
// Pixel (i, j0 + j) of the storage texture, j0 the band's first row, is the
// mean of its camera samples (pixel-major within the band, the spp samples of
// a pixel adjacent, as render_entry writes them):
//   image(i, j0 + j) = (1 / spp) sum_{s < spp} samples[(j w + i) spp + s].rgb,  alpha 1.
// f32 sum of at most spp terms of one sign: relative error <= spp u (u = 2^-24),
// below 1e-6 for spp <= 16.
struct Resolve {
    dims: vec4u, // width, the band's rows, samples per pixel, the band's first row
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
    textureStore(image, vec2i(i32(id.x), i32(id.y + resolve.dims.w)), vec4f(a / f32(spp), 1.0));
}
