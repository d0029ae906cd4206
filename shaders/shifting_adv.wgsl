// Advanced shifting (Shifting=4; composed after common.wgsl and pair.wgsl), dispatched by
// src/backend/gpu/shifting_adv.rs: line for line interact::{fs_detect_pass, umbrella_pass,
// preloop_pass, adv_force_pass} with physics::shifting_adv::{DetectSums, umbrella_hit,
// PreloopSums, ShiftingAdv::shift_velocity, provisional_type, ale_pair, NcPressSums} in f32.
// Gather only: every thread writes its own particle's slots, and no pass reads of a neighbour
// what that pass writes (the detection and the umbrella test write fsn[i], the pre-loop reads
// fsn and writes fstype and adv_vel, the force pass reads adv_vel and fstype[i] and writes ace
// and fstype[i]).
//
// Types (FsType): 0 internal, 1 near the surface, 2 on the surface, 3 isolated.

// 0 Wendland, 1 cubic spline.
override KERNEL: u32 = 0u;
// 3D (true) or the x–z plane.
override DIM3: bool = true;
// mDBC2 walls: a boundary neighbour's mass comes from its wall slot (as forces.wgsl).
override WALLS: bool = false;
// ShiftAdvALE: the ALE terms in the forces, tangential shifting at the surface.
override ALE: bool = false;
// ShiftAdvNCPress: the non-conservative pressure gradient inside the fluid in the force pass.
override NCPRESS: bool = false;
// The force pass of the symplectic corrector: it also sets the provisional types.
override CORRECTOR: bool = false;
// h, dp and ShiftAdvCoef.
override H: f32 = 1.0;
override DP: f32 = 1.0;
override COEF: f32 = -0.01;

const KERNEL_CUBIC: u32 = 1u;
const FS_INTERNAL: u32 = 0u;
const FS_NEAR: u32 = 1u;
const FS_SURFACE: u32 = 2u;
const FS_ISOLATED: u32 = 3u;
// shifting_adv::NC_PRESS_MIN_POU.
const NC_PRESS_MIN_POU: f32 = 0.95;
// shifting_adv::MAX_ARCCOS [rad].
const MAX_ARCCOS: f32 = 0.52;
const PI: f32 = 3.14159265358979;

// The values of one step (GpuStep in src/backend/gpu/mod.rs): dt is the step's Δt.
struct Step {
    dt: f32,
    dt_vel: f32,
    euler: u32,
    _pad: u32,
}

@group(0) @binding(1) var<storage, read> posr: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> velp: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> starts: array<u32>;
@group(0) @binding(4) var<storage, read_write> ace: array<vec4<f32>>;
@group(0) @binding(8) var<storage, read> idp: array<u32>;
@group(0) @binding(12) var<storage, read> wall: array<vec4<f32>>;
// The type of every particle (sorted with it): provisional after a corrector, final after a
// pre-loop.
@group(0) @binding(13) var<storage, read_write> fstype: array<u32>;
// Scratch of the pre-loop: the outward normal (xyz) and the type (w) after the detection and
// the umbrella test.
@group(0) @binding(14) var<storage, read_write> fsn: array<vec4<f32>>;
// The shifting velocity δu of every particle (xyz; sorted with it).
@group(0) @binding(15) var<storage, read_write> adv_vel: array<vec4<f32>>;
@group(0) @binding(16) var<uniform> S: Step;

// The mass of boundary neighbour j (forces.wgsl's bound_mass).
fn bound_mass(j: u32) -> f32 {
    if WALLS {
        return wall[idp[j]].w;
    }
    return P.mass_bound;
}

fn kernel_consts() -> KernelConsts {
    return KernelConsts(P.k_inv_h, P.k_a, P.k_b);
}

// KernelFn::fac of the scheme's kernel.
fn kernel_fac(rr2: f32) -> f32 {
    if KERNEL == KERNEL_CUBIC {
        return cubic_fac(kernel_consts(), rr2);
    }
    return wendland_fac(kernel_consts(), rr2);
}

// KernelFn::w_fac of the scheme's kernel: (W, F).
fn kernel_w_fac(rr2: f32) -> vec2<f32> {
    if KERNEL == KERNEL_CUBIC {
        return cubic_w_fac(kernel_consts(), rr2);
    }
    return wendland_w_fac(kernel_consts(), rr2);
}

// The (surface, isolated) thresholds of ∇·r (shifting_adv::thresholds).
fn thresholds() -> vec2<f32> {
    if DIM3 {
        return vec2<f32>(2.75, 1.8);
    }
    return vec2<f32>(1.7, 1.1);
}

// shifting_adv::provisional_type.
fn provisional_type(div: f32) -> u32 {
    let th = thresholds();
    if div < th.y {
        return FS_ISOLATED;
    }
    if div < th.x {
        return FS_SURFACE;
    }
    return FS_INTERNAL;
}

// Whether x is finite, from its bits (the compiler may assume finite floats).
fn finite(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7f800000u) != 0x7f800000u;
}

// shifting_adv::unit: a scaled to unit length, zero when a is zero or not finite.
fn unit(a: vec3<f32>) -> vec3<f32> {
    let n = sqrt(dot(a, a));
    if n > 0.0 && finite(n) {
        return a / n;
    }
    return vec3<f32>(0.0);
}

// shifting_adv::solve: L⁻¹·g for L with rows r0, r1, r2 (the x–z block in 2D), zero when L is
// singular.
fn solve(r0: vec3<f32>, r1: vec3<f32>, r2: vec3<f32>, g: vec3<f32>) -> vec3<f32> {
    if !DIM3 {
        let det = r0.x * r2.z - r0.z * r2.x;
        if det == 0.0 {
            return vec3<f32>(0.0);
        }
        return vec3<f32>((r2.z * g.x - r0.z * g.z) / det, 0.0, (-r2.x * g.x + r0.x * g.z) / det);
    }
    // cof(a, b, c, d) = m[a][c]·m[b][d] − m[a][d]·m[b][c], named cABCD.
    let c1212 = r1.y * r2.z - r1.z * r2.y;
    let c1202 = r1.x * r2.z - r1.z * r2.x;
    let c1201 = r1.x * r2.y - r1.y * r2.x;
    let c0212 = r0.y * r2.z - r0.z * r2.y;
    let c0202 = r0.x * r2.z - r0.z * r2.x;
    let c0201 = r0.x * r2.y - r0.y * r2.x;
    let c0112 = r0.y * r1.z - r0.z * r1.y;
    let c0102 = r0.x * r1.z - r0.z * r1.x;
    let c0101 = r0.x * r1.y - r0.y * r1.x;
    let det = r0.x * c1212 - r0.y * c1202 + r0.z * c1201;
    if det == 0.0 {
        return vec3<f32>(0.0);
    }
    // The adjugate (transposed cofactors) over the determinant.
    let i0 = vec3<f32>(c1212, -c0212, c0112);
    let i1 = vec3<f32>(-c1202, c0202, -c0102);
    let i2 = vec3<f32>(c1201, -c0201, c0101);
    return vec3<f32>(dot(i0, g), dot(i1, g), dot(i2, g)) / det;
}

// The particle range [b, e) of row (x, y) of the neighbour cells `r` in group g (0 boundary,
// 1 fluid), cut to the support (row of cells.wgsl).
fn row_range(g: u32, r: Around, x: u32, y: u32) -> vec2<u32> {
    return row(r, x, y, g * P.ncells);
}

// The mass of neighbour j of group g.
fn mass_of(g: u32, j: u32) -> f32 {
    if g == 0u {
        return bound_mass(j);
    }
    return P.mass_fluid;
}

// Detection (fs_detect_pass, DetectSums::classify): the type and outward normal of every fluid
// particle whose provisional type is not internal, over all its neighbours, into fsn.
@compute @workgroup_size(WG)
fn fs_detect(
    @builtin(local_invocation_index) lid: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let i = P.nb + linear_index(wid, nwg, lid);
    if i >= P.n {
        return;
    }
    if fstype[i] == FS_INTERNAL {
        fsn[i] = vec4<f32>(0.0, 0.0, 0.0, f32(FS_INTERNAL));
        return;
    }
    let pi = posr[i].xyz;
    var grad = vec3<f32>(0.0);
    var div = 0.0;
    var count = 0u;
    var m0 = vec3<f32>(0.0);
    var m1 = vec3<f32>(0.0);
    var m2 = vec3<f32>(0.0);
    let nim = image_count(pi);
    for (var g = 0u; g < 2u; g++) {
        for (var im = 0u; im < nim; im++) {
            let q = image(pi, im);
            let r = around(q);
            for (var x = r.lo.x; x <= r.hi.x; x++) {
                for (var y = r.lo.y; y <= r.hi.y; y++) {
                    let be = row_range(g, r, x, y);
                    for (var j = be.x; j < be.y; j++) {
                        let pj = posr[j];
                        let dr = q - pj.xyz;
                        let rr2 = dot(dr, dr);
                        if rr2 > P.support2 || rr2 < 1e-18 {
                            continue;
                        }
                        let fr = kernel_fac(rr2) * dr;
                        let vol = mass_of(g, j) / pj.w;
                        // DetectSums::add.
                        grad += vol * fr;
                        m0 -= vol * dr.x * fr;
                        m1 -= vol * dr.y * fr;
                        m2 -= vol * dr.z * fr;
                        div -= vol * dot(dr, fr);
                        count += 1u;
                    }
                }
            }
        }
    }
    // DetectSums::classify.
    let th = thresholds();
    let ks2 = 4.0 * H * H;
    var n0 = PI * ks2 / (DP * DP);
    if DIM3 {
        n0 = 4.0 / 3.0 * PI * ks2 * ks2 / (DP * DP * DP);
    }
    var t = FS_INTERNAL;
    if div < th.x {
        t = FS_SURFACE;
    }
    if div < th.y && n0 < 0.4 * f32(count) {
        t = FS_ISOLATED;
    }
    let n = unit(-solve(m0, m1, m2, grad));
    fsn[i] = vec4<f32>(n, f32(t));
}

// shifting_adv::umbrella_hit: whether the neighbour at r_ij = dr lies in the umbrella region of
// a surface particle with outward normal n.
fn umbrella_hit(dr: vec3<f32>, n: vec3<f32>) -> bool {
    let rr2 = dot(dr, dr);
    let q = -dr - n * H;
    if rr2 > 2.0 * H * H {
        return sqrt(dot(q, q)) < H;
    }
    if !DIM3 {
        let normal = length(vec2<f32>(q.x * n.x, q.z * n.z));
        let tangent = length(vec2<f32>(q.x * n.z, q.z * n.x));
        return normal + tangent < H;
    }
    let c = clamp(-dot(dr, n) / sqrt(rr2), -1.0, 1.0);
    return acos(c) < PI / 4.0;
}

// The umbrella test (umbrella_pass): a surface particle with any neighbour in its umbrella
// region becomes internal (fsn[i].w, in place; the normal stays).
@compute @workgroup_size(WG)
fn fs_umbrella(
    @builtin(local_invocation_index) lid: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let i = P.nb + linear_index(wid, nwg, lid);
    if i >= P.n {
        return;
    }
    let me = fsn[i];
    if u32(me.w) != FS_SURFACE {
        return;
    }
    let pi = posr[i].xyz;
    var hit = false;
    let nim = image_count(pi);
    for (var g = 0u; g < 2u; g++) {
        for (var im = 0u; im < nim; im++) {
            let q = image(pi, im);
            let r = around(q);
            for (var x = r.lo.x; x <= r.hi.x; x++) {
                for (var y = r.lo.y; y <= r.hi.y; y++) {
                    let be = row_range(g, r, x, y);
                    for (var j = be.x; j < be.y; j++) {
                        let dr = q - posr[j].xyz;
                        let rr2 = dot(dr, dr);
                        if rr2 > P.support2 || rr2 < 1e-18 {
                            continue;
                        }
                        hit = hit || umbrella_hit(dr, me.xyz);
                    }
                }
            }
        }
    }
    if hit {
        fsn[i].w = f32(FS_INTERNAL);
    }
}

// The pre-loop (preloop_pass, PreloopSums, finish) and the shifting velocity
// (ShiftingAdv::shift_velocity over the step's Δt): the final type into fstype, δu into
// adv_vel.
@compute @workgroup_size(WG)
fn fs_preloop(
    @builtin(local_invocation_index) lid: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let i = P.nb + linear_index(wid, nwg, lid);
    if i >= P.n {
        return;
    }
    let pi = posr[i].xyz;
    let me = fsn[i];
    let ti = u32(me.w);
    var grad = vec3<f32>(0.0);
    var near_fs = false;
    var min_dist = 2.0 * H;
    var pou_fs = 0.0;
    var normal_sum = vec3<f32>(0.0);
    var bound = false;
    var max_arccos = 0.0;
    let nim = image_count(pi);
    for (var g = 0u; g < 2u; g++) {
        for (var im = 0u; im < nim; im++) {
            let q = image(pi, im);
            let r = around(q);
            for (var x = r.lo.x; x <= r.hi.x; x++) {
                for (var y = r.lo.y; y <= r.hi.y; y++) {
                    let be = row_range(g, r, x, y);
                    for (var j = be.x; j < be.y; j++) {
                        let pj = posr[j];
                        let dr = q - pj.xyz;
                        let rr2 = dot(dr, dr);
                        if rr2 > P.support2 || rr2 < 1e-18 {
                            continue;
                        }
                        let wf = kernel_w_fac(rr2);
                        let fr = wf.y * dr;
                        let vol = mass_of(g, j) / pj.w;
                        grad += vol * fr;
                        if g == 0u {
                            // PreloopSums::add_bound.
                            bound = true;
                            continue;
                        }
                        // PreloopSums::add_fluid.
                        let other = fsn[j];
                        let tj = u32(other.w);
                        if tj == FS_SURFACE {
                            near_fs = true;
                            min_dist = min(min_dist, sqrt(rr2));
                            pou_fs += wf.x * vol;
                            normal_sum += other.xyz * wf.x * vol;
                        }
                        if ti > FS_NEAR && tj > FS_NEAR {
                            let angle = acos(clamp(dot(me.xyz, other.xyz), -1.0, 1.0));
                            max_arccos = max(max_arccos, angle);
                        }
                    }
                }
            }
        }
    }
    // PreloopSums::finish.
    var t = ti;
    var normal = me.xyz;
    if ti == FS_INTERNAL && near_fs {
        if pou_fs > 1e-6 {
            normal = unit(normal_sum);
        }
        t = select(FS_NEAR, FS_ISOLATED, bound);
    }
    if ti == FS_SURFACE && (bound || max_arccos > MAX_ARCCOS) {
        grad = vec3<f32>(0.0);
    }
    // ShiftingAdv::shift_velocity.
    let dt = S.dt;
    let d = min_dist;
    let theta = clamp((2.0 * H - d) / H, 0.0, 1.0);
    let normal_part = dot(normal, grad);
    var s = vec3<f32>(0.0);
    if t == FS_INTERNAL {
        s = grad;
    } else if ALE && (t == FS_NEAR || t == FS_SURFACE) {
        s = grad - theta * normal * normal_part;
    }
    if !DIM3 {
        s.y = 0.0;
    }
    let reach = min(H, d);
    // The density-change limiter |ε/(2Δt·δρ)| (ε = 1e-5), infinite when δρ is zero.
    let rho_var = abs(dot(grad, s)) * reach;
    var coef = COEF * H / dt;
    if rho_var > 0.0 {
        coef = min(coef, abs(1e-5 / (2.0 * dt * rho_var)));
    }
    let umagn = coef * reach * dt;
    let cap = 0.1 * DP;
    adv_vel[i] = vec4<f32>(clamp(umagn * s, vec3<f32>(-cap), vec3<f32>(cap)) / dt, 0.0);
    fstype[i] = t;
}

// Advanced shifting in the forces (adv_force_pass): ∇·r over all neighbours and, with ALE, the
// ALE terms (ale_pair) added to ace; in the corrector, the provisional type from ∇·r.
@compute @workgroup_size(WG)
fn adv_forces(
    @builtin(local_invocation_index) lid: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let i = P.nb + linear_index(wid, nwg, lid);
    if i >= P.n {
        return;
    }
    let pi = posr[i];
    let vi = velp[i].xyz;
    let ui = adv_vel[i].xyz;
    let rho0 = P.rho0;
    var a = vec3<f32>(0.0);
    var ar = 0.0;
    var div_r = 0.0;
    var nc = NcPressSums(
        vec3<f32>(0.0),
        vec3<f32>(0.0),
        vec3<f32>(0.0),
        vec3<f32>(0.0),
        vec3<f32>(0.0),
        kernel_w_fac(0.0).x * P.mass_fluid / pi.w,
    );
    let nim = image_count(pi.xyz);
    for (var g = 0u; g < 2u; g++) {
        for (var im = 0u; im < nim; im++) {
            let q = image(pi.xyz, im);
            let r = around(q);
            for (var x = r.lo.x; x <= r.hi.x; x++) {
                for (var y = r.lo.y; y <= r.hi.y; y++) {
                    let be = row_range(g, r, x, y);
                    for (var j = be.x; j < be.y; j++) {
                        let pj = posr[j];
                        let dr = q - pj.xyz;
                        let rr2 = dot(dr, dr);
                        if rr2 > P.support2 || rr2 < 1e-18 {
                            continue;
                        }
                        let fr = kernel_fac(rr2) * dr;
                        let mj = mass_of(g, j);
                        let vol = mj / pj.w;
                        div_r -= vol * dot(dr, fr);
                        if ALE {
                            // shifting_adv::ale_pair.
                            var uj = vec3<f32>(0.0);
                            if g == 1u {
                                uj = adv_vel[j].xyz;
                            }
                            let vj = velp[j].xyz;
                            let scale = vol * rho0 / pi.w;
                            let div_i = dot(ui, fr) * scale;
                            let div_j = dot(uj, fr) * scale;
                            let du_fr = vol * dot(ui - uj, fr);
                            a += vi * div_i + vj * div_j + vi * du_fr;
                            let flux = pi.w * ui + pj.w * uj;
                            ar += vol * dot(flux, fr) + pi.w * du_fr;
                        }
                        if NCPRESS {
                            nc_press_pair(&nc, velp[i].w, pi.w, velp[j].w, pj.w, mj, rr2, dr, fr);
                        }
                    }
                }
            }
        }
    }
    if NCPRESS {
        a += nc_press_correction(nc, fstype[i]);
    }
    if ALE || NCPRESS {
        ace[i] += vec4<f32>(a, ar);
    }
    if CORRECTOR {
        fstype[i] = provisional_type(div_r);
    }
}

// shifting_adv::NcPressSums: the conservative and non-conservative pressure sums, the rows of
// the moment matrix L and the Shepard sum.
struct NcPressSums {
    sym: vec3<f32>,
    asym: vec3<f32>,
    l0: vec3<f32>,
    l1: vec3<f32>,
    l2: vec3<f32>,
    pou: f32,
}

// interact::nc_press_pair: NcPressSums::add of the pair (i, j) with pressures pi, pj, densities
// rhoi, rhoj, mass mj at r_ij = dr (rr2 = |dr|², ∇W = fr), the conservative coefficient as the
// fluid pass computes it.
fn nc_press_pair(
    nc: ptr<function, NcPressSums>,
    pi: f32,
    rhoi: f32,
    pj: f32,
    rhoj: f32,
    mj: f32,
    rr2: f32,
    dr: vec3<f32>,
    fr: vec3<f32>,
) {
    let w = kernel_w_fac(rr2).x;
    var tensile = 0.0;
    if KERNEL == KERNEL_CUBIC {
        tensile = cubic_tensile(w * P.inv_wdp, pi, rhoi, pj, rhoj);
    }
    let vol = mj / rhoj;
    (*nc).sym += pressure(mj, pi, rhoi, pj, rhoj, tensile) * fr;
    // shifting_adv::nc_pressure.
    (*nc).asym += -mj * ((pj - pi) / (rhoi * rhoj)) * fr;
    (*nc).l0 -= vol * dr.x * fr;
    (*nc).l1 -= vol * dr.y * fr;
    (*nc).l2 -= vol * dr.z * fr;
    (*nc).pou += vol * w;
}

// NcPressSums::correction for a particle of type t: L⁻¹·asym − sym for an internal particle with
// a complete support, zero otherwise.
fn nc_press_correction(nc: NcPressSums, t: u32) -> vec3<f32> {
    if t == FS_INTERNAL && nc.pou > NC_PRESS_MIN_POU {
        return solve(nc.l0, nc.l1, nc.l2, nc.asym) - nc.sym;
    }
    return vec3<f32>(0.0);
}
