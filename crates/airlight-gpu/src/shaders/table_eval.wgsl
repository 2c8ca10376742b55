// table_eval: the tabulated profiles' records of an eval batch (table.wgsl's
// layout), at the eval kernel's binding 2; a job's profile parameters hold
// its table's base.
@group(0) @binding(2) var<storage, read> tables: array<vec4f>;

fn table_data(i: u32) -> vec4f {
    return tables[i];
}
