// Moving boundaries (composed after common.wgsl), dispatched by src/backend/gpu/mod.rs as
// CpuBackend::move_bodies does it: every boundary particle of a moving body goes to its body's
// pose at t + Δt applied to its initial position, with velocity = displacement/Δt (from the
// body's velocity pose, the pose change over Δt that the host differences in f64); a body
// without a pose this step stays (velocity 0). Under mDBC (the MDBC override) the ghost offset
// of every particle that moves turns with its body: ghost = R·ghost0. Under mDBC2 (the MDBC2
// override) every particle of a body also leaves its motion acceleration (change of velocity over
// Δt) for the wall pressure of mdbc2_pass.

override MDBC: bool = false;
override MDBC2: bool = false;

// A rigid pose for positions relative to the domain origin: x = R·x0 + t (R's rows in r0..r2,
// t in r0.w, r1.w, r2.w); `moving` 0 when the body has no pose this step.
struct Pose {
    r0: vec4<f32>,
    r1: vec4<f32>,
    r2: vec4<f32>,
    moving: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

@group(0) @binding(1) var<storage, read_write> posr: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read_write> velp: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> idp: array<u32>;
// Per id below P.nbody_ids: the body (u32::MAX for none) and the initial position.
@group(0) @binding(4) var<storage, read> body_of: array<u32>;
@group(0) @binding(5) var<storage, read> pos0: array<vec4<f32>>;
// The pose of every body, then its velocity pose (the pose change over Δt, over Δt).
@group(0) @binding(6) var<storage, read> poses: array<Pose>;
// mDBC: the current and the initial ghost offset of every boundary id.
@group(0) @binding(7) var<storage, read_write> ghost: array<vec4<f32>>;
@group(0) @binding(9) var<storage, read> ghost0: array<vec4<f32>>;
@group(0) @binding(8) var<uniform> S: Step;
// mDBC2: the motion acceleration of every boundary id.
@group(0) @binding(10) var<storage, read_write> mace: array<vec4<f32>>;

// The values of one step (integrate.wgsl's Step).
struct Step {
    dt: f32,
    dt_vel: f32,
    euler: u32,
    _pad: u32,
}

@compute @workgroup_size(WG)
fn move_bodies(
    @builtin(local_invocation_index) lid: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let i = linear_index(wid, nwg, lid);
    if i >= P.nb {
        return;
    }
    let id = idp[i];
    if id >= P.nbody_ids {
        return;
    }
    let body = body_of[id];
    if body == 0xffffffffu {
        return;
    }
    let pose = poses[body];
    let old = posr[i];
    var p = old.xyz;
    var vel = vec3<f32>(0.0);
    if pose.moving != 0u {
        let x0 = vec4<f32>(pos0[id].xyz, 1.0);
        p = vec3<f32>(dot(pose.r0, x0), dot(pose.r1, x0), dot(pose.r2, x0));
        let vp = poses[arrayLength(&poses) / 2u + body];
        vel = vec3<f32>(dot(vp.r0, x0), dot(vp.r1, x0), dot(vp.r2, x0));
        if MDBC {
            let g0 = ghost0[id].xyz;
            ghost[id] = vec4<f32>(dot(pose.r0.xyz, g0), dot(pose.r1.xyz, g0), dot(pose.r2.xyz, g0), 0.0);
        }
    }
    if MDBC2 {
        mace[id] = vec4<f32>((vel - velp[i].xyz) / S.dt, 0.0);
    }
    velp[i] = vec4<f32>(vel, velp[i].w);
    posr[i] = vec4<f32>(p, old.w);
}
