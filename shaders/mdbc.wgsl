// The mDBC passes (composed after common.wgsl and pair.wgsl), dispatched by
// src/backend/gpu/mdbc.rs before the pressures of a force evaluation: line for line
// interact::mdbc_pass (SlipMode 1) and interact::mdbc2_pass (SlipMode 2, 3) with
// physics::mdbc::{GhostSums, SlipSums, wall_state} in f32. Every boundary particle with a ghost
// offset refits its density from the fluid around its ghost node; it writes only its own density
// (posr.w) and its own wall slot, and reads only fluid particles, so there is no race.

// 0 Wendland, 1 cubic spline.
override KERNEL: u32 = 0u;
// 3D (true) or the x–z plane.
override DIM3: bool = true;

// mDBC2 (mdbc2_pass): 2 no-slip, 3 free-slip (SlipMode); the speed of sound c0 and dp.
override SLIP: u32 = 2u;
override CS0: f32 = 1.0;
override DP: f32 = 1.0;

const KERNEL_CUBIC: u32 = 1u;
const SLIP_FREE: u32 = 3u;
// physics::mdbc::DETERMINANT_LIMIT, CONDITION_LIMIT, KERNEL_SUM_LIMIT.
const DETERMINANT_LIMIT: f32 = 1e-3;
const CONDITION_LIMIT: f32 = 50.0;
const KERNEL_SUM_LIMIT: f32 = 0.1;

@group(0) @binding(1) var<storage, read_write> posr: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> starts: array<u32>;
@group(0) @binding(8) var<storage, read> idp: array<u32>;
// The current ghost offset 2·n of every boundary id (zero: no correction).
@group(0) @binding(12) var<storage, read> ghost: array<vec4<f32>>;
// mDBC2: the velocities (the motion velocity of a boundary particle).
@group(0) @binding(2) var<storage, read> velp: array<vec4<f32>>;
// mDBC2, per boundary id: what the fluid pass reads of the wall (interact::WallPair): xyz the
// tangential wall velocity of the viscous terms, w the mass (0 when the ghost node is dry).
@group(0) @binding(13) var<storage, read_write> wall: array<vec4<f32>>;
// mDBC2, per boundary id: the acceleration of the prescribed motion (move_bodies).
@group(0) @binding(14) var<storage, read> mace: array<vec4<f32>>;

// KernelFn::w_fac of the scheme's kernel: (W, F).
fn kernel_w_fac(rr2: f32) -> vec2<f32> {
    let k = KernelConsts(P.k_inv_h, P.k_a, P.k_b);
    if KERNEL == KERNEL_CUBIC {
        return cubic_w_fac(k, rr2);
    }
    return wendland_w_fac(k, rr2);
}

// GhostSums::boundary_density − ρ0 by Cramer's rule (the solution x of A x = rhs, x = (ρ_g − ρ0,
// −∇ρ_g) with the right-hand side about ρ0 of GhostNodeSums); the 2D system is the x–z one: rows
// and columns (1, x, z).
fn boundary_excess(a: mat4x4<f32>, rhs: vec4<f32>, dpos: vec3<f32>) -> f32 {
    // a[c][r]: column c (1, dx, dy, dz), row r (W, ∂x W, ∂y W, ∂z W).
    if DIM3 {
        let det = determinant(a);
        if abs(det) >= DETERMINANT_LIMIT {
            var x = vec4<f32>(0.0);
            for (var c = 0u; c < 4u; c++) {
                var m = a;
                m[c] = rhs;
                x[c] = determinant(m) / det;
            }
            return x.x - dot(x.yzw, dpos);
        }
    } else {
        let a3 = mat3x3<f32>(
            vec3<f32>(a[0].x, a[0].y, a[0].w),
            vec3<f32>(a[1].x, a[1].y, a[1].w),
            vec3<f32>(a[3].x, a[3].y, a[3].w),
        );
        let b3 = vec3<f32>(rhs.x, rhs.y, rhs.w);
        let det = determinant(a3);
        if abs(det) >= DETERMINANT_LIMIT {
            var x = vec3<f32>(0.0);
            for (var c = 0u; c < 3u; c++) {
                var m = a3;
                m[c] = b3;
                x[c] = determinant(m) / det;
            }
            return x.x - x.y * dpos.x - x.z * dpos.z;
        }
    }
    if a[0].x > 0.0 {
        return rhs.x / a[0].x;
    }
    return 0.0;
}

// The sums over the fluid neighbours of the ghost node g (for_ghost_fluid with GhostSums::add
// and SlipSums::add).
fn ghost_sums(g: vec3<f32>) -> GhostNodeSums {
    var s = GhostNodeSums(mat4x4<f32>(vec4<f32>(0.0), vec4<f32>(0.0), vec4<f32>(0.0), vec4<f32>(0.0)), vec4<f32>(0.0), vec3<f32>(0.0), 0.0);
    let nim = image_count(g);
    for (var im = 0u; im < nim; im++) {
        let q = image(g, im);
        let r = around(q);
        for (var x = r.lo.x; x <= r.hi.x; x++) {
            for (var y = r.lo.y; y <= r.hi.y; y++) {
                let js = row(r, x, y, P.ncells);
                for (var j = js.x; j < js.y; j++) {
                    let pj = posr[j];
                    let dr = q - pj.xyz;
                    let rr2 = dot(dr, dr);
                    if rr2 > P.support2 {
                        continue;
                    }
                    let wf = kernel_w_fac(rr2);
                    let row = vec4<f32>(wf.x, wf.y * dr);
                    let vol = P.mass_fluid / pj.w;
                    s.rhs += (vol * (pj.w - P.rho0)) * row;
                    s.a[0] += row * vol;
                    s.a[1] += row * (dr.x * vol);
                    s.a[2] += row * (dr.y * vol);
                    s.a[3] += row * (dr.z * vol);
                    s.vel += (vol * wf.x) * velp[j].xyz;
                    s.submerged -= vol * wf.y * rr2;
                }
            }
        }
    }
    return s;
}

@compute @workgroup_size(WG)
fn mdbc_pass(
    @builtin(local_invocation_index) lid: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let i = linear_index(wid, nwg, lid);
    if i >= P.nb {
        return;
    }
    let off = ghost[idp[i]].xyz;
    if all(off == vec3<f32>(0.0)) {
        return;
    }
    let g = periodic_wrap(posr[i].xyz + off);
    let sums = ghost_sums(g);
    posr[i].w = P.rho0 + boundary_excess(sums.a, sums.rhs, -off);
}

// The sums at one ghost node: GhostSums (a[c][r], rhs) and, for mDBC2, SlipSums (vel,
// submerged). In f32 the right-hand side is taken about ρ0, Σ V (ρ_j − ρ0) (W, ∇W) =
// rhs − ρ0·A·e0, so the fit gives ρ_g − ρ0 (and the same gradient) with a rounding relative to
// the density's departure from ρ0 instead of to ρ0 itself.
struct GhostNodeSums {
    a: mat4x4<f32>,
    rhs: vec4<f32>,
    vel: vec3<f32>,
    submerged: f32,
}

// GhostSums::used_matrix: axis k of the system a run solves (x and z in 2D).
fn used_axis(k: u32) -> u32 {
    if DIM3 || k < 2u {
        return k;
    }
    return 3u;
}

// The ∞-norm of the leading n×n block of a row-major matrix.
fn norm_inf(m: ptr<function, array<vec4<f32>, 4>>, n: u32) -> f32 {
    var best = 0.0;
    for (var r = 0u; r < n; r++) {
        var s = 0.0;
        for (var c = 0u; c < n; c++) {
            s += abs((*m)[r][c]);
        }
        best = max(best, s);
    }
    return best;
}

// GhostSums::ghost_density − ρ0: the first-order density at the node when the used block of A
// is invertible (mdbc::invert, Gauss–Jordan with partial pivoting) and well conditioned; the
// Shepard value `shepard` (also − ρ0) otherwise.
fn ghost_density(s: GhostNodeSums, shepard: f32) -> f32 {
    let n = select(3u, 4u, DIM3);
    var m: array<vec4<f32>, 4>;
    var inv: array<vec4<f32>, 4>;
    var b = vec4<f32>(0.0);
    for (var r = 0u; r < n; r++) {
        for (var c = 0u; c < n; c++) {
            // s.a is column-major: s.a[column][row].
            m[r][c] = s.a[used_axis(c)][used_axis(r)];
        }
        inv[r] = vec4<f32>(0.0);
        inv[r][r] = 1.0;
        b[r] = s.rhs[used_axis(r)];
    }
    let norm_a = norm_inf(&m, n);
    var det = 1.0;
    for (var col = 0u; col < n; col++) {
        var pivot = col;
        for (var r = col + 1u; r < n; r++) {
            if abs(m[r][col]) >= abs(m[pivot][col]) {
                pivot = r;
            }
        }
        if m[pivot][col] == 0.0 {
            return shepard;
        }
        if pivot != col {
            let t = m[pivot];
            m[pivot] = m[col];
            m[col] = t;
            let u = inv[pivot];
            inv[pivot] = inv[col];
            inv[col] = u;
            det = -det;
        }
        let p = m[col][col];
        det *= p;
        m[col] /= p;
        inv[col] /= p;
        for (var r = 0u; r < n; r++) {
            if r != col {
                let f = m[r][col];
                m[r] -= f * m[col];
                inv[r] -= f * inv[col];
            }
        }
    }
    if abs(det) < DETERMINANT_LIMIT || DP * DP * norm_a * norm_inf(&inv, n) > CONDITION_LIMIT {
        return shepard;
    }
    return dot(inv[0], b);
}

// The part of v along the wall, for the unit normal nrm.
fn tangential(v: vec3<f32>, nrm: vec3<f32>) -> vec3<f32> {
    return v - dot(v, nrm) * nrm;
}

@compute @workgroup_size(WG)
fn mdbc2_pass(
    @builtin(local_invocation_index) lid: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let i = linear_index(wid, nwg, lid);
    if i >= P.nb {
        return;
    }
    let id = idp[i];
    let off = ghost[id].xyz;
    let motion_vel = velp[i].xyz;
    if all(off == vec3<f32>(0.0)) {
        wall[id] = vec4<f32>(motion_vel, P.mass_bound);
        return;
    }
    let s = ghost_sums(periodic_wrap(posr[i].xyz + off));
    // mdbc::wall_state.
    let len = length(off);
    let nrm = off / len;
    let a00 = s.a[0].x;
    if s.submerged <= 0.0 || a00 <= 0.0 {
        posr[i].w = P.rho0;
        wall[id] = vec4<f32>(tangential(motion_vel, nrm), 0.0);
        return;
    }
    // ρ_g − ρ0, Shepard's and the first-order fit's.
    let shepard = s.rhs.x / a00;
    var ghost_excess = max(shepard, 0.0);
    if a00 >= KERNEL_SUM_LIMIT {
        ghost_excess = ghost_density(s, shepard);
    }
    // Pressure cloning along the normal: (r_b − g)·n̂ = −|ghost|.
    let normal_force = P.rho0 * dot(P.gravity.xyz - mace[id].xyz, nrm);
    let c2 = CS0 * CS0;
    let press = c2 * ghost_excess - normal_force * len;
    let vg = s.vel / a00;
    var wall_vel = 2.0 * motion_vel - vg;
    if SLIP == SLIP_FREE {
        wall_vel = vg;
    }
    posr[i].w = P.rho0 + press / c2;
    wall[id] = vec4<f32>(tangential(wall_vel, nrm), P.mass_bound);
}
