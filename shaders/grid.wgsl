// The counting sort of src/solver/grid.rs (composed after common.wgsl), dispatched by
// src/backend/gpu/grid.rs: histogram of the cell keys with atomics (the returned count is the
// particle's rank in its cell), prefix scan (scan.wgsl), scatter into the permutation, a stable
// order within each cell, reorder
// of each particle array into a scratch array that the host copies back.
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
// The reorder's source and its scratch destination (the arrays dead while the sort runs: the
// accelerations for vec4 arrays, the keys for u32 arrays, which scatter has consumed).
@group(0) @binding(7) var<storage, read> src4: array<vec4<f32>>;
@group(0) @binding(8) var<storage, read_write> dst4: array<vec4<f32>>;
@group(0) @binding(9) var<storage, read> src1: array<u32>;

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

// Stable order within each cell (one thread per key): the scatter's ranks come in the order the
// atomics were taken, which varies from run to run; sorting each key's slice of the
// permutation by old index makes the sort CellGrid::sort's stable counting sort, order and
// all, so a GPU run is reproducible. Insertion sort: a cell holds a few dozen particles.
@compute @workgroup_size(WG)
fn stable_cells(
    @builtin(local_invocation_index) lid: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let k = linear_index(wid, nwg, lid);
    if k >= 2u * P.ncells {
        return;
    }
    let b = starts[k];
    let e = starts[k + 1u];
    for (var i = b + 1u; i < e; i++) {
        let v = perm[i];
        var j = i;
        while j > b && perm[j - 1u] > v {
            perm[j] = perm[j - 1u];
            j--;
        }
        perm[j] = v;
    }
}

// Reorder of a vec4 array into the scratch, gathering through the permutation.
@compute @workgroup_size(WG)
fn gather4(
    @builtin(local_invocation_index) lid: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let d = linear_index(wid, nwg, lid);
    if d >= P.n {
        return;
    }
    dst4[d] = src4[perm[d]];
}

// Reorder of a u32 array into the keys, gathering through the permutation.
@compute @workgroup_size(WG)
fn gather1(
    @builtin(local_invocation_index) lid: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let d = linear_index(wid, nwg, lid);
    if d >= P.n {
        return;
    }
    keys[d] = src1[perm[d]];
}
