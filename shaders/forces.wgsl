// The neighbour passes of one force evaluation (composed after common.wgsl and pair.wgsl),
// dispatched by src/backend/gpu/mod.rs; line for line src/backend/cpu/interact.rs. Gather only:
// every thread writes its own particle's slot.
//
// Which terms exist is fixed per pipeline by the override constants below, as the CPU fixes
// them by generic parameters: branches on them are folded away when the pipeline is compiled.

// 0 Wendland, 1 cubic spline.
override KERNEL: u32 = 0u;
// 0 artificial (VISC_ARTIFICIAL), 1 laminar (VISC_LAMINAR), 2 laminar + SPS (VISC_LAMINAR_SPS).
override VISC: u32 = 0u;
// 0 none, 1 Molteni, 2 Fourtakas, 3 Fourtakas full, 4 δ-SPH renormalised, 5 Molteni over
// boundary pairs too (mDBC) (DDT_* of interact.rs).
override DDT: u32 = 0u;
// 3D (true) or the x–z plane.
override DIM3: bool = true;
// γ when it is a small integer (the pressure is then expanded exactly), 0 for powf.
override GAMMA_INT: u32 = 7u;
// mDBC2 walls (SlipMode 2, 3): a boundary neighbour's mass and viscous velocity come from its
// wall slot (interact::WallPair), written by mdbc2_pass.
override WALLS: bool = false;

const KERNEL_CUBIC: u32 = 1u;
const VISC_ARTIFICIAL: u32 = 0u;
const VISC_LAMINAR_SPS: u32 = 2u;
const DDT_MOLTENI: u32 = 1u;
const DDT_FOURTAKAS: u32 = 2u;
const DDT_FOURTAKAS_FULL: u32 = 3u;
const DDT_RENORMALISED: u32 = 4u;
const DDT_MOLTENI_ALL: u32 = 5u;

@group(0) @binding(1) var<storage, read> posr: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read_write> velp: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> starts: array<u32>;
@group(0) @binding(4) var<storage, read_write> ace: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read_write> visc: array<f32>;
@group(0) @binding(6) var<storage, read_write> grad: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read_write> pairs: array<vec2<u32>>;
@group(0) @binding(8) var<storage, read> idp: array<u32>;
// Per boundary id under WALLS: the tangential wall velocity (xyz) and the mass (w).
@group(0) @binding(12) var<storage, read> wall: array<vec4<f32>>;

// The mass of boundary neighbour j in the pair terms (0 for a dry mDBC2 wall particle).
fn bound_mass(j: u32) -> f32 {
    if WALLS {
        return wall[idp[j]].w;
    }
    return P.mass_bound;
}

// The velocity the viscous terms see of boundary neighbour j (the tangential wall velocity
// under mDBC2).
fn bound_visc_vel(j: u32) -> vec3<f32> {
    if WALLS {
        return wall[idp[j]].xyz;
    }
    return velp[j].xyz;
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

// KernelFn::w of the scheme's kernel.
fn kernel_w(rr2: f32) -> f32 {
    if KERNEL == KERNEL_CUBIC {
        return cubic_w(kernel_consts(), rr2);
    }
    return wendland_w(kernel_consts(), rr2);
}

// Tait's pressure B((ρ/ρ0)^γ − 1) (Tait::pressure). For an integer γ it is expanded as
// x·Σ C(γ,k)·x^(k−1) with x = (ρ − ρ0)/ρ0: ρ − ρ0 is exact in f32 and no 1 is subtracted from a
// number close to 1, so the relative error is a few ulp of p instead of ulp(1)/(p/B).
fn tait_pressure(rho: f32) -> f32 {
    let x = (rho - P.rho0) / P.rho0;
    if GAMMA_INT >= 1u && GAMMA_INT <= 12u {
        // Horner on (1 + x)^γ − 1 = Σ_{k=1..γ} C(γ, k) x^k.
        var c = 1.0;
        var poly = 0.0;
        // Coefficients from the highest power down: C(γ, γ) = 1, C(γ, k−1) = C(γ, k)·k/(γ−k+1).
        for (var k = GAMMA_INT; k >= 1u; k--) {
            poly = poly * x + c;
            c = c * f32(k) / f32(GAMMA_INT - k + 1u);
        }
        return P.b_tait * x * poly;
    }
    return P.b_tait * (pow(rho / P.rho0, P.gamma) - 1.0);
}

// Pressures of every particle, into velp.w.
@compute @workgroup_size(WG)
fn pressure_pass(
    @builtin(local_invocation_index) lid: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let i = linear_index(wid, nwg, lid);
    if i >= P.n {
        return;
    }
    velp[i].w = tait_pressure(posr[i].w);
}

// The accumulators of fluid_rate.
struct FluidAcc {
    ace: vec3<f32>,
    ar: f32,
    visc: f32,
    delta: f32,
    cancel: bool,
}

// The data of particle i that its pairs read.
struct Me {
    pos: vec3<f32>,
    rho: f32,
    vel: vec3<f32>,
    press: f32,
    grad: vec3<f32>,
    // τ/ρ² (xx, xy, xz, yy) and (yz, zz, –, –) for the SPS term.
    tau_a: vec4<f32>,
    tau_b: vec4<f32>,
}

// The `visit` closure of fluid_rate.
fn visit_fluid(acc: ptr<function, FluidAcc>, me: Me, j: u32, bound: bool) {
    let pj = posr[j];
    let dr = me.pos - pj.xyz;
    let rr2 = dot(dr, dr);
    if rr2 > P.support2 || rr2 < 1e-18 {
        return;
    }
    // Read only for a neighbour within the support: most candidates are not.
    let vj = velp[j];
    let fac = kernel_fac(rr2);
    let fr = fac * dr;
    var mj = P.mass_fluid;
    if bound {
        mj = bound_mass(j);
    }
    var tensile = 0.0;
    if KERNEL == KERNEL_CUBIC {
        tensile = cubic_tensile(kernel_w(rr2) * P.inv_wdp, me.press, me.rho, vj.w, pj.w);
    }
    let pc = pressure(mj, me.press, me.rho, vj.w, pj.w, tensile);
    var dv = me.vel - vj.xyz;
    let dv_fr = dot(dv, fr);
    (*acc).ar += continuity(mj, dv_fr, me.rho, pj.w);
    // mDBC2: the viscous terms see the wall's tangential velocity, continuity its motion.
    if WALLS && bound {
        dv = me.vel - bound_visc_vel(j);
    }
    let dv_dr = dot(dv, dr);
    (*acc).visc = max((*acc).visc, visc_dt(dv_dr, rr2, P.eta2));
    let dr_fr = fac * rr2;
    var coef_fr = pc;
    if VISC == VISC_LAMINAR_SPS {
        // sps::acceleration with τ_i + τ_j (a boundary neighbour has none).
        var ta = me.tau_a;
        var tb = me.tau_b;
        if !bound {
            ta += tau[2u * (j - P.nb)];
            tb += tau[2u * (j - P.nb) + 1u];
        }
        (*acc).ace += mj * vec3<f32>(
            ta.x * fr.x + ta.y * fr.y + ta.z * fr.z,
            ta.y * fr.x + ta.w * fr.y + tb.x * fr.z,
            ta.z * fr.x + tb.x * fr.y + tb.y * fr.z,
        );
    }
    if VISC == VISC_ARTIFICIAL {
        let a = select(P.visc_fluid, P.visc_bound, bound);
        coef_fr += artificial_viscosity(mj, a, dv_dr, rr2, P.eta2, me.rho, pj.w);
    } else {
        let nu = select(P.nu_fluid, P.visc_bound, bound);
        let cv = laminar_viscosity(mj, nu, dr_fr, rr2, P.eta2, me.rho, pj.w);
        (*acc).ace += cv * dv;
    }
    (*acc).ace += coef_fr * fr;
    if (DDT == DDT_MOLTENI || DDT == DDT_FOURTAKAS) && bound {
        (*acc).cancel = true;
    } else if DDT == DDT_MOLTENI || DDT == DDT_MOLTENI_ALL {
        (*acc).delta += ddt_molteni(P.ddt_2h_cs0, me.rho, pj.w, dr_fr, rr2, P.eta2, mj);
    } else if (DDT == DDT_FOURTAKAS || DDT == DDT_FOURTAKAS_FULL) && !bound {
        (*acc).delta += ddt_fourtakas(P.ddt_2h_cs0, P.rho0, P.inv_gamma, P.gz, dr.z, me.rho, pj.w, dr_fr, rr2, P.eta2, mj);
    } else if DDT == DDT_RENORMALISED && !bound {
        let gsum = me.grad + grad[j].xyz;
        (*acc).delta += ddt_renormalised(P.ddt_h_cs0, me.rho, pj.w, dr_fr, rr2, dot(gsum, fr), mj / pj.w);
    }
}

// The fluid pass (fluid_pass / fluid_rate): ace.xyz = acceleration with gravity, ace.w = Dρ/dt,
// visc = max (dv·dr)/(r²+η²).
@compute @workgroup_size(WG)
fn fluid_pass(
    @builtin(local_invocation_index) lid: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let i = P.nb + linear_index(wid, nwg, lid);
    if i >= P.n {
        return;
    }
    let pi = posr[i];
    let vi = velp[i];
    var me = Me(pi.xyz, pi.w, vi.xyz, vi.w, vec3<f32>(0.0), vec4<f32>(0.0), vec4<f32>(0.0));
    if VISC == VISC_LAMINAR_SPS {
        me.tau_a = tau[2u * (i - P.nb)];
        me.tau_b = tau[2u * (i - P.nb) + 1u];
    }
    if DDT == DDT_RENORMALISED {
        me.grad = grad[i].xyz;
    }
    var acc = FluidAcc(vec3<f32>(0.0), 0.0, 0.0, 0.0, false);
    let nim = image_count(pi.xyz);
    for (var im = 0u; im < nim; im++) {
        var mi = me;
        mi.pos = image(pi.xyz, im);
        let r = around(mi.pos);
        for (var x = r.lo.x; x <= r.hi.x; x++) {
            for (var y = r.lo.y; y <= r.hi.y; y++) {
                let js = row(r, x, y, 0u);
                for (var j = js.x; j < js.y; j++) {
                    visit_fluid(&acc, mi, j, true);
                }
            }
        }
    }
    for (var im = 0u; im < nim; im++) {
        var mi = me;
        mi.pos = image(pi.xyz, im);
        let r = around(mi.pos);
        for (var x = r.lo.x; x <= r.hi.x; x++) {
            for (var y = r.lo.y; y <= r.hi.y; y++) {
                let js = row(r, x, y, P.ncells);
                for (var j = js.x; j < js.y; j++) {
                    visit_fluid(&acc, mi, j, false);
                }
            }
        }
    }
    if !acc.cancel {
        acc.ar += acc.delta;
    }
    ace[i] = vec4<f32>(acc.ace + P.gravity.xyz, acc.ar);
    visc[i] = acc.visc;
}

// The boundary pass (bound_pass, DBC): ace.w = Dρ/dt and visc of every boundary particle from
// its fluid neighbours only.
@compute @workgroup_size(WG)
fn bound_pass(
    @builtin(local_invocation_index) lid: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let i = linear_index(wid, nwg, lid);
    if i >= P.nb {
        return;
    }
    let pi = posr[i];
    let vi = velp[i];
    var ar = 0.0;
    var vmax = 0.0;
    let nim = image_count(pi.xyz);
    for (var im = 0u; im < nim; im++) {
        let q = image(pi.xyz, im);
        let r = around(q);
        for (var x = r.lo.x; x <= r.hi.x; x++) {
            for (var y = r.lo.y; y <= r.hi.y; y++) {
                let js = row(r, x, y, P.ncells);
                for (var j = js.x; j < js.y; j++) {
                    let pj = posr[j];
                    let dr = q - pj.xyz;
                    let rr2 = dot(dr, dr);
                    if rr2 > P.support2 || rr2 < 1e-18 {
                        continue;
                    }
                    let fac = kernel_fac(rr2);
                    let fr = fac * dr;
                    let dv = vi.xyz - velp[j].xyz;
                    ar += continuity(P.mass_fluid, dot(dv, fr), pi.w, pj.w);
                    vmax = max(vmax, visc_dt(dot(dv, dr), rr2, P.eta2));
                }
            }
        }
    }
    ace[i] = vec4<f32>(0.0, 0.0, 0.0, ar);
    visc[i] = vmax;
}

// The moment matrix and raw gradient sums of gradient_pass.
struct GradAcc {
    m0: vec3<f32>,
    m1: vec3<f32>,
    m2: vec3<f32>,
    g: vec3<f32>,
}

// The `add` closure of gradient_pass.
fn add_gradient(acc: ptr<function, GradAcc>, pi: vec4<f32>, j: u32, mj: f32) {
    let pj = posr[j];
    let dr = pi.xyz - pj.xyz;
    let rr2 = dot(dr, dr);
    if rr2 > P.support2 || rr2 < 1e-18 {
        return;
    }
    let fac = kernel_fac(rr2);
    let vj = mj / pj.w;
    let fr = fac * dr * vj;
    (*acc).m0 -= dr.x * fr;
    (*acc).m1 -= dr.y * fr;
    (*acc).m2 -= dr.z * fr;
    (*acc).g += (pj.w - pi.w) * fr;
}

// The renormalised density gradient pass (gradient_pass, δ-SPH only): grad.xyz of every fluid
// particle over all its neighbours.
@compute @workgroup_size(WG)
fn gradient_pass(
    @builtin(local_invocation_index) lid: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let i = P.nb + linear_index(wid, nwg, lid);
    if i >= P.n {
        return;
    }
    let pi = posr[i];
    var acc = GradAcc(vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0));
    let nim = image_count(pi.xyz);
    for (var im = 0u; im < nim; im++) {
        let q = vec4<f32>(image(pi.xyz, im), pi.w);
        let r = around(q.xyz);
        for (var x = r.lo.x; x <= r.hi.x; x++) {
            for (var y = r.lo.y; y <= r.hi.y; y++) {
                let js = row(r, x, y, 0u);
                for (var j = js.x; j < js.y; j++) {
                    add_gradient(&acc, q, j, bound_mass(j));
                }
            }
        }
    }
    for (var im = 0u; im < nim; im++) {
        let q = vec4<f32>(image(pi.xyz, im), pi.w);
        let r = around(q.xyz);
        for (var x = r.lo.x; x <= r.hi.x; x++) {
            for (var y = r.lo.y; y <= r.hi.y; y++) {
                let js = row(r, x, y, P.ncells);
                for (var j = js.x; j < js.y; j++) {
                    add_gradient(&acc, q, j, P.mass_fluid);
                }
            }
        }
    }
    grad[i] = vec4<f32>(renormalised_gradient(acc.m0, acc.m1, acc.m2, acc.g, DIM3), 0.0);
}

// count_pairs: (candidates visited, pairs within the support) of every fluid particle.
@compute @workgroup_size(WG)
fn count_pairs(
    @builtin(local_invocation_index) lid: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let i = P.nb + linear_index(wid, nwg, lid);
    if i >= P.n {
        return;
    }
    let pi = posr[i];
    var checked = 0u;
    var real = 0u;
    let nim = image_count(pi.xyz);
    for (var group = 0u; group < 2u; group++) {
        for (var im = 0u; im < nim; im++) {
            let q = image(pi.xyz, im);
            let r = around(q);
            for (var x = r.lo.x; x <= r.hi.x; x++) {
                for (var y = r.lo.y; y <= r.hi.y; y++) {
                    let js = row(r, x, y, group * P.ncells);
                    for (var j = js.x; j < js.y; j++) {
                        checked += 1u;
                        let dr = q - posr[j].xyz;
                        let rr2 = dot(dr, dr);
                        if rr2 <= P.support2 && rr2 >= 1e-18 {
                            real += 1u;
                        }
                    }
                }
            }
        }
    }
    pairs[i - P.nb] = vec2<u32>(checked, real);
}

// ---- Particle shifting (physics/shifting.rs, interact::shift_pass) ----

// 0 none, 1 NoBound, 2 NoFixed, 3 Full (ShiftMode).
override SHIFT: u32 = 0u;
const SHIFT_NOBOUND: u32 = 1u;
const SHIFT_NOFIXED: u32 = 2u;

@group(0) @binding(9) var<storage, read> body_of: array<u32>;
@group(0) @binding(10) var<storage, read_write> shift: array<vec4<f32>>;

// Shifting::cancels for boundary particle j.
fn shift_cancels(j: u32) -> bool {
    if SHIFT == SHIFT_NOBOUND {
        return true;
    }
    if SHIFT == SHIFT_NOFIXED {
        let id = idp[j];
        return !(id < P.nbody_ids && body_of[id] != 0xffffffffu);
    }
    return false;
}

// ShiftSums of every fluid particle: shift[i] = (∇C, ∇·r), w = SHIFT_CANCELLED when a
// neighbour of the mode's cancelling kind was met.
@compute @workgroup_size(WG)
fn shift_pass(
    @builtin(local_invocation_index) lid: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let i = P.nb + linear_index(wid, nwg, lid);
    if i >= P.n {
        return;
    }
    let pi = posr[i];
    var grad = vec3<f32>(0.0);
    var div = 0.0;
    var cancelled = false;
    let nim = image_count(pi.xyz);
    for (var g = 0u; g < 2u; g++) {
        let base = g * P.ncells;
        let mass = select(P.mass_fluid, P.mass_bound, g == 0u);
        for (var im = 0u; im < nim; im++) {
            let q = image(pi.xyz, im);
            let r = around(q);
            for (var x = r.lo.x; x <= r.hi.x; x++) {
                for (var y = r.lo.y; y <= r.hi.y; y++) {
                    let js = row(r, x, y, base);
                    for (var j = js.x; j < js.y; j++) {
                        let pj = posr[j];
                        let dr = q - pj.xyz;
                        let rr2 = dot(dr, dr);
                        if rr2 > P.support2 || rr2 < 1e-18 {
                            continue;
                        }
                        if g == 0u && shift_cancels(j) {
                            cancelled = true;
                            continue;
                        }
                        let fr = kernel_fac(rr2) * dr;
                        var vol = mass / pj.w;
                        if g == 0u {
                            vol = bound_mass(j) / pj.w;
                        }
                        grad += vol * fr;
                        div -= vol * dot(dr, fr);
                    }
                }
            }
        }
    }
    shift[i] = vec4<f32>(grad, select(div, SHIFT_CANCELLED, cancelled));
}

// ---- The SPS turbulence term (physics/sps.rs, interact::sps_pass) ----

@group(0) @binding(11) var<storage, read_write> tau: array<vec4<f32>>;

// τ/ρ² of every fluid particle from its two strain over fluid and boundary neighbours,
// into tau[2(i − nb)] = (xx, xy, xz, yy) and tau[2(i − nb) + 1] = (yz, zz, 0, 0).
@compute @workgroup_size(WG)
fn sps_pass(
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
    // (xx, xy, xz) and (yy, yz, zz).
    var s0 = vec3<f32>(0.0);
    var s1 = vec3<f32>(0.0);
    let nim = image_count(pi.xyz);
    for (var g = 0u; g < 2u; g++) {
        let base = g * P.ncells;
        let mass = select(P.mass_fluid, P.mass_bound, g == 0u);
        for (var im = 0u; im < nim; im++) {
            let q = image(pi.xyz, im);
            let r = around(q);
            for (var x = r.lo.x; x <= r.hi.x; x++) {
                for (var y = r.lo.y; y <= r.hi.y; y++) {
                    let js = row(r, x, y, base);
                    for (var j = js.x; j < js.y; j++) {
                        let pj = posr[j];
                        let dr = q - pj.xyz;
                        let rr2 = dot(dr, dr);
                        if rr2 > P.support2 || rr2 < 1e-18 {
                            continue;
                        }
                        let fr = kernel_fac(rr2) * dr;
                        var mj = mass;
                        var vj = velp[j].xyz;
                        if g == 0u {
                            mj = bound_mass(j);
                            vj = bound_visc_vel(j);
                        }
                        // sps::add_strain.
                        let dv = (vi - vj) * (-mj / pj.w);
                        s0 += vec3<f32>(dv.x * fr.x, dv.x * fr.y + dv.y * fr.x, dv.x * fr.z + dv.z * fr.x);
                        s1 += vec3<f32>(dv.y * fr.y, dv.y * fr.z + dv.z * fr.y, dv.z * fr.z);
                    }
                }
            }
        }
    }
    // Sps::tau_over_rho2.
    let diag2 = s0.x * s0.x + s1.x * s1.x + s1.z * s1.z;
    let prr = s0.y * s0.y + s0.z * s0.z + s1.y * s1.y + 2.0 * diag2;
    let nu_t = P.sps_smag * sqrt(prr);
    let sum = -(nu_t * (s0.x + s1.x + s1.z) + P.sps_blin * prr);
    let one_rho = 1.0 / pi.w;
    let k = 2u * (i - P.nb);
    tau[k] = one_rho * vec4<f32>(2.0 * nu_t * s0.x + sum, nu_t * s0.y, nu_t * s0.z, 2.0 * nu_t * s1.x + sum);
    tau[k + 1u] = one_rho * vec4<f32>(nu_t * s1.y, 2.0 * nu_t * s1.z + sum, 0.0, 0.0);
}

// ---- mDBC2's no-penetration correction (physics::mdbc::NoPenSums, interact::nopen_pass) ----

// dp (the reach 1.25·dp and the layer test 1.75·dp).
override NOPEN_DP: f32 = 1.0;

// The ghost offset 2·BoundNor of every boundary id (the mDBC pass's).
@group(0) @binding(13) var<storage, read> ghost: array<vec4<f32>>;
// Per particle: the velocity correction of each axis (0: none), read by the update.
@group(0) @binding(14) var<storage, read_write> nopen: array<vec4<f32>>;

// NoPenSums of every fluid particle over its boundary neighbours within 1.25·dp, into
// nopen[i].xyz as NoPenSums::correction.
@compute @workgroup_size(WG)
fn nopen_pass(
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
    let dp = NOPEN_DP;
    let reach2 = (1.25 * dp) * (1.25 * dp);
    var shift = vec3<f32>(0.0);
    var count = vec3<f32>(0.0);
    let nim = image_count(pi.xyz);
    for (var im = 0u; im < nim; im++) {
        let q = image(pi.xyz, im);
        let r = around(q);
        for (var x = r.lo.x; x <= r.hi.x; x++) {
            for (var y = r.lo.y; y <= r.hi.y; y++) {
                let js = row(r, x, y, 0u);
                for (var j = js.x; j < js.y; j++) {
                    let dr = q - posr[j].xyz;
                    if dot(dr, dr) >= reach2 {
                        continue;
                    }
                    let n = 0.5 * ghost[idp[j]].xyz;
                    let norm = length(n);
                    if norm == 0.0 || norm >= 1.75 * dp {
                        continue;
                    }
                    let u = n / norm;
                    if dot(u, dr) >= 0.75 * norm {
                        continue;
                    }
                    let dv = vi - velp[j].xyz;
                    for (var c = 0u; c < 3u; c++) {
                        if dr[c] * u[c] < 0.75 && abs(u[c]) > 0.001 * dp && dv[c] * u[c] < 0.0 {
                            let ratio = max(abs(dr[c] / u[c]), 0.25);
                            let factor = 3.0 - 4.0 * ratio;
                            count[c] += 1.0;
                            shift[c] -= factor * dv[c] * u[c] * u[c];
                        }
                    }
                }
            }
        }
    }
    nopen[i] = vec4<f32>(select(vec3<f32>(0.0), shift / max(count, vec3<f32>(1.0)), count > vec3<f32>(0.0)), 0.0);
}
