// The counting sort of src/solver/grid.rs (composed after common.wgsl), dispatched by
// src/backend/gpu/grid.rs: histogram of the cell keys with atomics (the returned count is the
// particle's rank in its cell), prefix scan (scan.wgsl), scatter into the permutation, reorder.
//
// Boundaries and fluid are sorted apart with one key space: key = group·ncells + cell, so that
// starts[0..=ncells] are CellGrid::bound_starts and starts[ncells..=2·ncells] its fluid_starts
// (absolute indices, the fluid beginning at nb).

@group(0) @binding(1) var<storage, read> posr: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read_write> keys: array<u32>;
@group(0) @binding(3) var<storage, read_write> rank: array<u32>;
@group(0) @binding(4) var<storage, read_write> counts: array<atomic<u32>>;
@group(0) @binding(5) var<storage, read> starts: array<u32>;
@group(0) @binding(6) var<storage, read_write> perm: array<u32>;
@group(0) @binding(7) var<storage, read> velp: array<vec4<f32>>;
@group(0) @binding(8) var<storage, read> idp: array<u32>;
@group(0) @binding(9) var<storage, read_write> tmp_posr: array<vec4<f32>>;
@group(0) @binding(10) var<storage, read_write> tmp_velp: array<vec4<f32>>;
@group(0) @binding(11) var<storage, read_write> tmp_idp: array<u32>;
@group(0) @binding(12) var<storage, read> oldv: array<vec4<f32>>;
@group(0) @binding(13) var<storage, read> oldp: array<vec4<f32>>;
@group(0) @binding(14) var<storage, read_write> tmp_oldv: array<vec4<f32>>;
@group(0) @binding(15) var<storage, read_write> tmp_oldp: array<vec4<f32>>;
@group(0) @binding(16) var<storage, read> adv_vel: array<vec4<f32>>;
@group(0) @binding(17) var<storage, read> fstype: array<u32>;
@group(0) @binding(18) var<storage, read_write> tmp_adv_vel: array<vec4<f32>>;
@group(0) @binding(19) var<storage, read_write> tmp_fstype: array<u32>;

// Histogram: the key of every particle and its rank among the particles of its key.
@compute @workgroup_size(WG)
fn cell_keys(
    @builtin(local_invocation_index) lid: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let i = linear_index(wid, nwg, lid);
    if i >= P.n {
        return;
    }
    let group = select(1u, 0u, i < P.nb);
    let key = group * P.ncells + cell_key(cell_coords(posr[i].xyz));
    keys[i] = key;
    rank[i] = atomicAdd(&counts[key], 1u);
}

// Scatter: perm[new index] = old index.
@compute @workgroup_size(WG)
fn scatter(
    @builtin(local_invocation_index) lid: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let i = linear_index(wid, nwg, lid);
    if i >= P.n {
        return;
    }
    perm[starts[keys[i]] + rank[i]] = i;
}

// Reorder of the state (positions and density, velocity and pressure, ids) into the scratch
// arrays, gathering through the permutation.
@compute @workgroup_size(WG)
fn reorder_state(
    @builtin(local_invocation_index) lid: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let d = linear_index(wid, nwg, lid);
    if d >= P.n {
        return;
    }
    let s = perm[d];
    tmp_posr[d] = posr[s];
    tmp_velp[d] = velp[s];
    tmp_idp[d] = idp[s];
}

// Reorder of the integrator's v and ρ (of the previous step, or of the symplectic predictor's
// start).
@compute @workgroup_size(WG)
fn reorder_aux(
    @builtin(local_invocation_index) lid: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let d = linear_index(wid, nwg, lid);
    if d >= P.n {
        return;
    }
    tmp_oldv[d] = oldv[perm[d]];
}

// Reorder of the symplectic predictor's start positions (symplectic runs only).
@compute @workgroup_size(WG)
fn reorder_oldp(
    @builtin(local_invocation_index) lid: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let d = linear_index(wid, nwg, lid);
    if d >= P.n {
        return;
    }
    tmp_oldp[d] = oldp[perm[d]];
}

// Reorder of advanced shifting's per-particle state: the shifting velocities and the surface
// types (Shifting=4 only).
@compute @workgroup_size(WG)
fn reorder_adv(
    @builtin(local_invocation_index) lid: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let d = linear_index(wid, nwg, lid);
    if d >= P.n {
        return;
    }
    let s = perm[d];
    tmp_adv_vel[d] = adv_vel[s];
    tmp_fstype[d] = fstype[s];
}
