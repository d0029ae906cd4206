// The time integrators of src/physics/integrate.rs (composed after common.wgsl), dispatched by
// src/backend/gpu/mod.rs as the CPU backend's step_verlet / step_symplectic apply them, with
// the exclusion test of CpuBackend::exclude fused into the last update of a step.

// The values of one step (GpuStep in src/backend/gpu/mod.rs).
struct Step {
    dt: f32,
    // Verlet: 2Δt, or Δt on the Euler step; symplectic: Δt/2.
    dt_vel: f32,
    // Verlet: 1 on the Euler step.
    euler: u32,
    _pad: u32,
}

@group(0) @binding(1) var<storage, read_write> posr: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read_write> velp: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read_write> oldv: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read_write> oldp: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read> ace: array<vec4<f32>>;
@group(0) @binding(6) var<storage, read_write> flags: array<u32>;
@group(0) @binding(7) var<storage, read_write> red: array<atomic<u32>, 8>;
@group(0) @binding(8) var<uniform> S: Step;
@group(0) @binding(9) var<storage, read> shift: array<vec4<f32>>;
// mDBC2's no-penetration velocity corrections (nopen_pass of forces.wgsl; 0: none).
@group(0) @binding(10) var<storage, read> nopen: array<vec4<f32>>;

// Verlet's Δt chosen on the device (verlet_dt): the step buffer, whose Euler flag the host
// wrote, completed with Δt, the velocity step and whether Δt was floored (in _pad).
@group(0) @binding(12) var<storage, read_write> step_out: Step;

// The dt rule's constants (Scheme::cfl, h, cs0, dt_min).
override DT_CFL: f32 = 0.2;
override DT_H: f32 = 1.0;
override DT_CS0: f32 = 1.0;
override DT_MIN: f32 = 0.0;

// physics::integrate::variable_dt: (Δt, 1 when it is floored at DtMin).
fn variable_dt(ace_max: f32, vel_max: f32, visc_max: f32) -> vec2<f32> {
    var dt1 = 3.4e38;
    if ace_max > 0.0 {
        dt1 = sqrt(DT_H / ace_max);
    }
    let dt2 = DT_H / (max(DT_CS0, 10.0 * vel_max) + DT_H * visc_max);
    let dt = DT_CFL * min(dt1, dt2);
    if dt < DT_MIN {
        return vec2<f32>(DT_MIN, 1.0);
    }
    return vec2<f32>(dt, 0.0);
}

// Δt of a Verlet step from the maxima reduce_max left in red (CpuBackend::dt), written into the
// step the update then reads: one submission per step, Δt read back with the excluded count.
@compute @workgroup_size(1)
fn verlet_dt() {
    let v = variable_dt(
        bitcast<f32>(atomicLoad(&red[0])),
        bitcast<f32>(atomicLoad(&red[1])),
        bitcast<f32>(atomicLoad(&red[2])),
    );
    step_out.dt = v.x;
    step_out.dt_vel = select(2.0 * v.x, v.x, step_out.euler != 0u);
    step_out._pad = u32(v.y);
}

// NoPenetration=1: a corrected axis of a fluid particle moves at vⁿ + δv.
override NOPEN: bool = false;
// Advanced shifting: the shifting velocity δu of every particle (xyz).
@group(0) @binding(11) var<storage, read> adv_vel: array<vec4<f32>>;

// Advanced shifting (Shifting=4): the corrector moves every fluid particle by δu·Δt.
override ADV_SHIFT: bool = false;

// Particle shifting (Shifting::displacement): on, A·h, ShiftTFS, the dimension, 0.1·dp.
override SHIFT_ON: bool = false;
override SHIFT_AH: f32 = 0.0;
override SHIFT_TFS: f32 = 0.0;
override SHIFT_NDIM: f32 = 3.0;
override SHIFT_CAP: f32 = 0.0;

// Shifting::displacement of fluid particle i with velocity `vel` over `dt` (zero when off).
fn shift_of(i: u32, vel: vec3<f32>, dt: f32) -> vec3<f32> {
    if !SHIFT_ON {
        return vec3<f32>(0.0);
    }
    let s = shift[i];
    if s.w == SHIFT_CANCELLED {
        return vec3<f32>(0.0);
    }
    var umagn = SHIFT_AH * length(vel) * dt;
    if SHIFT_TFS != 0.0 {
        if s.w < SHIFT_TFS {
            umagn = 0.0;
        } else {
            umagn *= (s.w - SHIFT_TFS) / (SHIFT_NDIM - SHIFT_TFS);
        }
    }
    return clamp(s.xyz * umagn, vec3<f32>(-SHIFT_CAP), vec3<f32>(SHIFT_CAP));
}

// The result of verlet_fluid: displacement, new velocity, new density.
struct Verlet {
    dx: vec3<f32>,
    v: vec3<f32>,
    rho: f32,
}

// integrate::verlet_fluid.
fn verlet_fluid(vel: vec3<f32>, vel_old: vec3<f32>, rho_old: f32, a: vec3<f32>, ar: f32, dt: f32, dt_vel: f32) -> Verlet {
    let half_dt2 = 0.5 * dt * dt;
    let dx = vel * dt + a * half_dt2;
    let v = vel_old + a * dt_vel;
    return Verlet(dx, v, rho_old + ar * dt_vel);
}

// integrate::boundary_density.
fn boundary_density(rho_old: f32, ar: f32, dt_rho: f32, rho0: f32) -> f32 {
    return max(rho_old + ar * dt_rho, rho0);
}

// integrate::symplectic_density.
fn symplectic_density(rho_pre: f32, rho_half: f32, ar: f32, dt: f32) -> f32 {
    let eps = -(ar / rho_half) * dt;
    return rho_pre * (2.0 - eps) / (2.0 + eps);
}

// Whether an f32 is NaN or infinite, from its bits (the compiler may assume finite floats).
fn not_finite(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7f800000u) == 0x7f800000u;
}

// The `reason` closure of CpuBackend::exclude for a fluid particle after its update, with the
// step's displacement `disp`: 0 kept, else DualSPHysics' motive (1 position, 2 density,
// 3 movement or a non-finite value).
fn exclusion(p: vec3<f32>, v: vec3<f32>, rho: f32, disp: vec3<f32>) -> u32 {
    if not_finite(p.x) || not_finite(p.y) || not_finite(p.z) || not_finite(v.x) || not_finite(v.y) || not_finite(v.z) || not_finite(rho) {
        return 3u;
    }
    let hi = P.domain_hi.xyz;
    // A periodic axis wraps the particle back in instead (periodic_wrap after the test).
    let out_x = !is_periodic(0u) && (p.x < 0.0 || p.x > hi.x);
    let out_y = P.two_d == 0u && !is_periodic(1u) && (p.y < 0.0 || p.y > hi.y);
    let out_z = !is_periodic(2u) && (p.z < 0.0 || p.z > hi.z);
    if out_x || out_y || out_z {
        return 1u;
    }
    if rho < P.rhop_min || rho > P.rhop_max {
        return 2u;
    }
    if any(abs(disp) > vec3<f32>(P.move_lim)) {
        return 3u;
    }
    return 0u;
}

// Records the exclusion flag of fluid particle i and counts it in red[3].
fn flag(i: u32, reason: u32) {
    flags[i] = reason;
    if reason != 0u {
        atomicAdd(&red[3], 1u);
    }
}

// One Verlet update (CpuBackend::step_verlet) of every particle.
@compute @workgroup_size(WG)
fn verlet_update(
    @builtin(local_invocation_index) lid: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let i = linear_index(wid, nwg, lid);
    if i >= P.n {
        return;
    }
    let euler = S.euler != 0u;
    let pr = posr[i];
    let r = ace[i];
    let old = oldv[i];
    if i >= P.nb {
        let vel = velp[i].xyz;
        var vo = old.xyz;
        var ro = old.w;
        if euler {
            vo = vel;
            ro = pr.w;
        }
        let u = verlet_fluid(vel, vo, ro, r.xyz, r.w, S.dt, S.dt_vel);
        oldv[i] = vec4<f32>(vel, pr.w);
        var dx = u.dx + shift_of(i, vel, S.dt);
        var v = u.v;
        if NOPEN {
            // The corrected axis moves at vⁿ + δv, unshifted (CpuBackend::step_verlet).
            let c = nopen[i].xyz;
            for (var k = 0u; k < 3u; k++) {
                if c[k] != 0.0 {
                    v[k] = vel[k] + c[k];
                    dx[k] = v[k] * S.dt;
                }
            }
        }
        let p = pr.xyz + dx;
        posr[i] = vec4<f32>(periodic_wrap(p), u.rho);
        velp[i] = vec4<f32>(v, 0.0);
        flag(i, exclusion(p, v, u.rho, dx));
    } else {
        var ro = old.w;
        if euler {
            ro = pr.w;
        }
        oldv[i].w = pr.w;
        posr[i].w = boundary_density(ro, r.w, S.dt_vel, P.rho0);
    }
}

// The symplectic predictor (first half of CpuBackend::step_symplectic); S.dt_vel = Δt/2.
@compute @workgroup_size(WG)
fn symplectic_predict(
    @builtin(local_invocation_index) lid: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let i = linear_index(wid, nwg, lid);
    if i >= P.n {
        return;
    }
    let half = S.dt_vel;
    let pr = posr[i];
    let vel = velp[i].xyz;
    let r = ace[i];
    oldp[i] = vec4<f32>(pr.xyz, 0.0);
    oldv[i] = vec4<f32>(vel, pr.w);
    if i >= P.nb {
        posr[i] = vec4<f32>(pr.xyz + half * vel + shift_of(i, vel, half), pr.w + half * r.w);
        velp[i] = vec4<f32>(vel + half * r.xyz, 0.0);
    } else {
        posr[i].w = boundary_density(pr.w, r.w, half, P.rho0);
    }
}

// The symplectic corrector (second half of CpuBackend::step_symplectic), with the exclusion
// test of the fluid particles.
@compute @workgroup_size(WG)
fn symplectic_correct(
    @builtin(local_invocation_index) lid: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let i = linear_index(wid, nwg, lid);
    if i >= P.n {
        return;
    }
    let dt = S.dt;
    let half = S.dt_vel;
    let pr = posr[i];
    let old = oldv[i];
    let r = ace[i];
    if i >= P.nb {
        var vn = old.xyz + dt * r.xyz;
        var disp = half * (old.xyz + vn) + shift_of(i, velp[i].xyz, dt);
        if NOPEN {
            // The corrected axis moves at vⁿ + δv (CpuBackend::step_symplectic).
            let c = nopen[i].xyz;
            let sh = shift_of(i, velp[i].xyz, dt);
            for (var k = 0u; k < 3u; k++) {
                if c[k] != 0.0 {
                    vn[k] = old[k] + c[k];
                    disp[k] = vn[k] * dt + sh[k];
                }
            }
        }
        if ADV_SHIFT {
            disp += adv_vel[i].xyz * dt;
        }
        let p = oldp[i].xyz + disp;
        let rho = symplectic_density(old.w, pr.w, r.w, dt);
        posr[i] = vec4<f32>(periodic_wrap(p), rho);
        velp[i] = vec4<f32>(vn, 0.0);
        flag(i, exclusion(p, vn, rho, disp));
    } else {
        let rn = symplectic_density(old.w, pr.w, r.w, dt);
        posr[i].w = max(rn, P.rho0);
    }
}
