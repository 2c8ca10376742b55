// ei_entry: the complex Ei of each input (test shader): out = (m.re, m.im, k, 0)
// with Ei(z) = e^k m.
@group(0) @binding(0) var<storage, read> ei_in: array<vec2f>;
@group(0) @binding(1) var<storage, read_write> ei_out: array<vec4f>;

@compute @workgroup_size(64)
fn ei_main(@builtin(global_invocation_id) id: vec3u) {
    if (id.x >= arrayLength(&ei_in)) {
        return;
    }
    ei_out[id.x] = vec4f(ei_folded(ei_in[id.x]), 0.0);
}
