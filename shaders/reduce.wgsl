// The maxima of the time-step rule (composed after common.wgsl), dispatched by
// src/backend/gpu/mod.rs after every force evaluation, as CpuBackend::dt takes them: max |ace|
// and max |v| over the fluid, max visc over every particle, as atomicMax on the bits of the
// non-negative f32 (their order as u32 is the order of the numbers): per workgroup, then one
// per workgroup into `red`. NaN counts as 0, as f64::max ignores it on the CPU.

@group(0) @binding(1) var<storage, read> ace: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> velp: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> visc: array<f32>;
@group(0) @binding(7) var<storage, read_write> red: array<atomic<u32>, 8>;

// The workgroup's maxima: every invocation takes its atomicMax on them (workgroup memory is
// zero-initialised), then the first folds them into `red`: two barriers, where a tree takes one
// per level (barriers are what costs on a CPU driver such as llvmpipe).
var<workgroup> w_max: array<atomic<u32>, 3>;

// The bits of x when x ≥ 0 (infinity included), else 0 (negative numbers and NaN).
fn nonneg_bits(x: f32) -> u32 {
    let b = bitcast<u32>(x);
    if b > 0x7f800000u {
        return 0u;
    }
    return b;
}

@compute @workgroup_size(WG)
fn reduce_max(
    @builtin(local_invocation_index) lid: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let i = linear_index(wid, nwg, lid);
    if i < P.n {
        atomicMax(&w_max[2], nonneg_bits(visc[i]));
        if i >= P.nb {
            atomicMax(&w_max[0], nonneg_bits(length(ace[i].xyz)));
            atomicMax(&w_max[1], nonneg_bits(length(velp[i].xyz)));
        }
    }
    workgroupBarrier();
    if lid == 0u {
        atomicMax(&red[0], atomicLoad(&w_max[0]));
        atomicMax(&red[1], atomicLoad(&w_max[1]));
        atomicMax(&red[2], atomicLoad(&w_max[2]));
    }
}
