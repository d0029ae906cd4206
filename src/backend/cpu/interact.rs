//! The neighbour passes of one force evaluation on the CPU (rayon, gather only): the fluid pass
//! (momentum, continuity, density diffusion), the boundary pass (DBC continuity), the mDBC ghost
//! node pass, for δ-SPH the renormalised density gradient pass and, for advanced shifting, its
//! free-surface passes. Every pair term is a call into
//! [`crate::physics::pair`]; which terms exist is fixed by the generic parameters, chosen once per
//! run by [`super::dispatch`].

use rayon::prelude::*;

use crate::physics::kernels::Dim;
use crate::physics::mdbc::{self, GhostSums, NoPenSums, SlipSums, WallConsts};
use crate::physics::pair::{self, KernelFn};
use crate::physics::shifting::{ShiftSums, Shifting};
use crate::physics::shifting_adv::{
    ale_pair, nc_pressure, umbrella_hit, DetectSums, FsType, NcPressSums, Preloop, PreloopSums,
};
use crate::physics::sps::{self, Sps, Sym};
use crate::solver::grid::CellGrid;
use crate::solver::periodic::Periodic;

/// The data of one particle that its neighbours read, packed into one 64-byte cache line.
#[derive(Debug, Clone, Copy, Default)]
#[repr(C, align(64))]
pub struct Packed {
    /// Position [m].
    pub pos: [f64; 3],
    /// Density [kg/m³].
    pub rho: f64,
    /// Velocity [m/s].
    pub vel: [f64; 3],
    /// Pressure [Pa].
    pub press: f64,
}

/// Constants of the pair terms, precomputed once per run.
#[derive(Debug, Clone, Copy)]
pub struct PairConsts {
    /// (2h)².
    pub support2: f64,
    /// η² = 0.01h².
    pub eta2: f64,
    /// Boundary particle mass.
    pub mass_bound: f64,
    /// Fluid particle mass.
    pub mass_fluid: f64,
    /// α·c0·h for fluid pairs (artificial viscosity).
    pub visc_fluid: f64,
    /// α·c0·h·ViscoBoundFactor (or ν·ViscoBoundFactor for laminar) for boundary pairs.
    pub visc_bound: f64,
    /// ν for fluid pairs (laminar).
    pub nu_fluid: f64,
    /// δ·2h·c0 (DualSPHysics diffusion).
    pub ddt_2h_cs0: f64,
    /// δ·h·c0 (δ-SPH).
    pub ddt_h_cs0: f64,
    /// ρ0.
    pub rho0: f64,
    /// 1/γ.
    pub inv_gamma: f64,
    /// ρ0|g_z|/B (Fourtakas).
    pub gz: f64,
    /// 1/W(dp) (cubic tensile correction).
    pub inv_wdp: f64,
    /// Gravity.
    pub gravity: [f64; 3],
}

/// Viscosity variants of the fluid pass.
pub const VISC_ARTIFICIAL: u8 = 0;
/// Laminar viscosity.
pub const VISC_LAMINAR: u8 = 1;
/// Laminar viscosity and the SPS turbulence term.
pub const VISC_LAMINAR_SPS: u8 = 2;
/// No density diffusion.
pub const DDT_NONE: u8 = 0;
/// Molteni.
pub const DDT_MOLTENI: u8 = 1;
/// Fourtakas.
pub const DDT_FOURTAKAS: u8 = 2;
/// Fourtakas full.
pub const DDT_FOURTAKAS_FULL: u8 = 3;
/// δ-SPH renormalised.
pub const DDT_RENORMALISED: u8 = 4;
/// Molteni over boundary neighbours too (mDBC: the wall densities are fitted, not cancelled).
pub const DDT_MOLTENI_ALL: u8 = 5;

/// The rates of a fluid particle.
#[derive(Debug, Clone, Copy, Default)]
pub struct FluidRate {
    /// Acceleration (gravity included) [m/s²].
    pub ace: [f64; 3],
    /// Dρ/dt [kg/m³/s].
    pub ar: f64,
    /// max (dv·dr)/(r²+η²) over its pairs [1/s].
    pub visc: f64,
}

/// The inputs of a pass.
pub struct PassInput<'a, K: KernelFn> {
    /// The kernel.
    pub kernel: K,
    /// The sorted grid.
    pub grid: &'a CellGrid,
    /// Packed particle data in sorted order.
    pub packed: &'a [Packed],
    /// Number of boundary particles.
    pub nb: usize,
    /// Pair constants.
    pub c: PairConsts,
    /// Renormalised density gradients of the fluid particles (index − nb), or empty.
    pub grad: &'a [[f64; 3]],
    /// τ/ρ² of the fluid particles (index − nb) for the SPS term, or empty.
    pub tau: &'a [Sym],
    /// The periodic axes of the domain (empty: none).
    pub peri: &'a Periodic,
    /// The f32 positions of the neighbour filter.
    pub near: &'a NearPos,
    /// mDBC2: the pair data of every boundary particle (sorted order), or empty.
    pub walls: &'a [WallPair],
}

/// What a fluid particle's pair terms read of a boundary neighbour under mDBC2 (slip modes 2, 3).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct WallPair {
    /// Its mass in the pair terms: the boundary mass, or 0 when its ghost node is dry.
    pub mass: f64,
    /// The velocity the viscous terms see (the tangential wall velocity).
    pub visc_vel: [f64; 3],
}

/// Candidates tested per batch of the branch-free distance filter.
const BATCH: usize = 64;

/// The positions of the particles (sorted order) in f32 relative to an origin, one array per
/// axis, for the neighbour filter only: the filter then runs four to eight candidates per
/// instruction, and every pair it passes is computed again in f64 from [`Packed`]. A rounding
/// of the relative position (≤ 1e-7 of the domain size) can only move pairs at r = 2h across
/// the support edge, where every kernel and its gradient vanish.
#[derive(Debug, Clone, Default)]
pub struct NearPos {
    origin: [f64; 3],
    x: Vec<f32>,
    y: Vec<f32>,
    z: Vec<f32>,
}

impl NearPos {
    /// Refills the arrays from `packed` relative to `origin`.
    pub fn fill(&mut self, origin: [f64; 3], packed: &[Packed]) {
        self.origin = origin;
        let rel = |k: usize| packed.iter().map(move |p| (p.pos[k] - origin[k]) as f32);
        self.x.clear();
        self.x.extend(rel(0));
        self.y.clear();
        self.y.extend(rel(1));
        self.z.clear();
        self.z.extend(rel(2));
    }

    /// A position relative to the origin, in f32.
    #[inline(always)]
    fn relative(&self, p: [f64; 3]) -> [f32; 3] {
        [
            (p[0] - self.origin[0]) as f32,
            (p[1] - self.origin[1]) as f32,
            (p[2] - self.origin[2]) as f32,
        ]
    }
}

/// Calls `f(j)` for every particle j of `b..e` within the support of `pos`. The squared
/// distances of a batch are computed first in one vectorisable loop, then the indices within
/// the support are compacted without branches (an index is written, and the count advances by
/// the test's outcome), so the pair loop that follows sees only real neighbours: the
/// misprediction of a ~20%-taken branch on every candidate is what this avoids.
#[inline(always)]
fn for_near(
    near: &NearPos,
    b: usize,
    e: usize,
    pos: [f64; 3],
    support2: f64,
    mut f: impl FnMut(usize),
) {
    let [px, py, pz] = near.relative(pos);
    let s2 = support2 as f32;
    let mut d2 = [0f32; BATCH];
    let mut buf = [0u32; BATCH];
    let mut start = b;
    while start < e {
        let end = (start + BATCH).min(e);
        let len = end - start;
        let (xs, ys, zs) = (
            &near.x[start..end],
            &near.y[start..end],
            &near.z[start..end],
        );
        for k in 0..len {
            let (dx, dy, dz) = (px - xs[k], py - ys[k], pz - zs[k]);
            d2[k] = dx * dx + dy * dy + dz * dz;
        }
        let mut n = 0;
        for (k, &r2) in d2[..len].iter().enumerate() {
            // n ≤ k < BATCH, so the mask only spares the bounds check.
            buf[n & (BATCH - 1)] = (start + k) as u32;
            n += usize::from(r2 <= s2 && r2 > 0.0);
        }
        for &j in &buf[..n] {
            f(j as usize);
        }
        start = end;
    }
}

/// Calls `f(b, e, q)` for every candidate range of one group (its cell `starts`) around `pos`
/// and, in a periodic domain, around each periodic image q of `pos` near a seam; a neighbour j
/// found from q is at dr = q − r_j.
#[inline(always)]
fn for_ranges<K: KernelFn>(
    inp: &PassInput<K>,
    pos: [f64; 3],
    starts: &[u32],
    mut f: impl FnMut(usize, usize, [f64; 3]),
) {
    if inp.peri.is_empty() {
        inp.grid
            .for_neighbour_ranges(pos, starts, |b, e| f(b, e, pos));
        return;
    }
    let (images, n) = inp.peri.images(pos, inp.c.support2.sqrt());
    for &q in &images[..n] {
        inp.grid.for_neighbour_ranges(q, starts, |b, e| f(b, e, q));
    }
}

/// Calls `f(j, m_j, bound, dr)` for every boundary neighbour, then every fluid neighbour, of the
/// particle at `pos` (within the support; the particle itself excluded), dr = r − r_j (through
/// the periodic seams).
#[inline(always)]
fn for_each_neighbour<K: KernelFn>(
    inp: &PassInput<K>,
    pos: [f64; 3],
    mut f: impl FnMut(usize, f64, bool, [f64; 3]),
) {
    let c = &inp.c;
    for_ranges(inp, pos, &inp.grid.bound_starts, |b, e, q| {
        if inp.walls.is_empty() {
            for_near(inp.near, b, e, q, c.support2, |j| {
                f(j, c.mass_bound, true, sub(q, inp.packed[j].pos))
            });
        } else {
            for_near(inp.near, b, e, q, c.support2, |j| {
                f(j, inp.walls[j].mass, true, sub(q, inp.packed[j].pos))
            });
        }
    });
    for_ranges(inp, pos, &inp.grid.fluid_starts, |b, e, q| {
        for_near(inp.near, b, e, q, c.support2, |j| {
            f(j, c.mass_fluid, false, sub(q, inp.packed[j].pos))
        });
    });
}

#[inline(always)]
fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[inline(always)]
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The fluid pass with the density diffusion variant `ddt` (one of the `DDT_*` codes) chosen
/// once here, so that the pair loop itself carries no branch on it.
pub fn fluid_pass_ddt<K: KernelFn, const VISC: u8>(
    ddt: u8,
    inp: &PassInput<K>,
    out: &mut [FluidRate],
) {
    if !inp.walls.is_empty() {
        return fluid_pass_walls::<K, VISC>(ddt, inp, out);
    }
    match ddt {
        DDT_MOLTENI => fluid_pass::<K, VISC, DDT_MOLTENI, false>(inp, out),
        DDT_FOURTAKAS => fluid_pass::<K, VISC, DDT_FOURTAKAS, false>(inp, out),
        DDT_FOURTAKAS_FULL => fluid_pass::<K, VISC, DDT_FOURTAKAS_FULL, false>(inp, out),
        DDT_RENORMALISED => fluid_pass::<K, VISC, DDT_RENORMALISED, false>(inp, out),
        DDT_MOLTENI_ALL => fluid_pass::<K, VISC, DDT_MOLTENI_ALL, false>(inp, out),
        _ => fluid_pass::<K, VISC, DDT_NONE, false>(inp, out),
    }
}

/// [`fluid_pass_ddt`] with mDBC2 walls ([`PassInput::walls`]): a boundary neighbour's mass and
/// viscous velocity come from its [`WallPair`].
fn fluid_pass_walls<K: KernelFn, const VISC: u8>(
    ddt: u8,
    inp: &PassInput<K>,
    out: &mut [FluidRate],
) {
    match ddt {
        DDT_FOURTAKAS => fluid_pass::<K, VISC, DDT_FOURTAKAS, true>(inp, out),
        DDT_FOURTAKAS_FULL => fluid_pass::<K, VISC, DDT_FOURTAKAS_FULL, true>(inp, out),
        DDT_RENORMALISED => fluid_pass::<K, VISC, DDT_RENORMALISED, true>(inp, out),
        DDT_MOLTENI | DDT_MOLTENI_ALL => fluid_pass::<K, VISC, DDT_MOLTENI_ALL, true>(inp, out),
        _ => fluid_pass::<K, VISC, DDT_NONE, true>(inp, out),
    }
}

/// The mDBC pass ([`crate::physics::mdbc`]): the density of every boundary particle i with a
/// ghost offset `ghosts[i]` (sorted order; zero = keep `rho[i]`) from the fluid around its ghost
/// node. Boundary–boundary pairs are not visited.
pub fn mdbc_pass<K: KernelFn>(inp: &PassInput<K>, dim: Dim, ghosts: &[[f64; 3]], rho: &mut [f64]) {
    rho.par_iter_mut()
        .zip(ghosts.par_iter())
        .enumerate()
        .with_min_len(256)
        .for_each(|(i, (r, off))| {
            if *off == [0.0; 3] {
                return;
            }
            let c = &inp.c;
            let pb = inp.packed[i].pos;
            let mut sums = GhostSums::default();
            for_ghost_fluid(inp, pb, *off, |pj, dr, w, fr| {
                sums.add(c.mass_fluid, c.mass_fluid / pj.rho, w, fr, dr);
            });
            *r = sums.boundary_density(dim, off.map(|v| -v), c.rho0);
        });
}

/// Calls `f(p_j, dr, W, ∇W)` for every fluid particle j within the support of the ghost node
/// `pos + off` (wrapped into a periodic domain), dr = r_g − r_j.
#[inline(always)]
fn for_ghost_fluid<K: KernelFn>(
    inp: &PassInput<K>,
    pos: [f64; 3],
    off: [f64; 3],
    mut f: impl FnMut(&Packed, [f64; 3], f64, [f64; 3]),
) {
    let mut g = [pos[0] + off[0], pos[1] + off[1], pos[2] + off[2]];
    inp.peri.wrap(&mut g);
    let support2 = inp.c.support2;
    for_ranges(inp, g, &inp.grid.fluid_starts, |b, e, q| {
        for pj in &inp.packed[b..e] {
            let dr = sub(q, pj.pos);
            let rr2 = dot(dr, dr);
            if rr2 > support2 {
                continue;
            }
            let (w, fac) = inp.kernel.w_fac(rr2);
            f(pj, dr, w, [fac * dr[0], fac * dr[1], fac * dr[2]]);
        }
    });
}

/// The per-particle inputs of [`mdbc2_pass`], sorted order (boundary particles).
pub struct WallInput<'a> {
    /// Ghost-node offsets r_g − r_b (zero: no normal, the particle stays a DBC particle).
    pub ghosts: &'a [[f64; 3]],
    /// Accelerations of the prescribed motion.
    pub motion_ace: &'a [[f64; 3]],
    /// The constants of the fit.
    pub consts: WallConsts,
}

/// The mDBC2 pass ([`mdbc::wall_state`]): the density of every boundary particle with a ghost
/// node and its [`WallPair`] for the fluid pass; a particle without one keeps its density, its
/// mass and its motion velocity.
pub fn mdbc2_pass<K: KernelFn>(
    inp: &PassInput<K>,
    walls_in: &WallInput,
    rho: &mut [f64],
    walls: &mut [WallPair],
) {
    rho.par_iter_mut()
        .zip(walls.par_iter_mut())
        .enumerate()
        .with_min_len(256)
        .for_each(|(i, (r, w))| {
            let c = &inp.c;
            let pb = &inp.packed[i];
            let off = walls_in.ghosts[i];
            *w = WallPair {
                mass: c.mass_bound,
                visc_vel: pb.vel,
            };
            if off == [0.0; 3] {
                return;
            }
            let mut sums = GhostSums::default();
            let mut slip = SlipSums::default();
            for_ghost_fluid(inp, pb.pos, off, |pj, dr, wk, fr| {
                let vol = c.mass_fluid / pj.rho;
                sums.add(c.mass_fluid, vol, wk, fr, dr);
                slip.add(vol, wk, fr, dr, pj.vel);
            });
            let st = mdbc::wall_state(
                &sums,
                &slip,
                off,
                pb.vel,
                walls_in.motion_ace[i],
                &walls_in.consts,
            );
            *r = st.rho;
            *w = WallPair {
                mass: if st.active { c.mass_bound } else { 0.0 },
                visc_vel: st.tangent_vel,
            };
        });
}

/// mDBC2's no-penetration pass ([`NoPenSums`]): the velocity correction of every fluid particle
/// (0 on an axis that needs none) from its boundary neighbours within 1.25·dp, whose wall normals
/// (`BoundNor`, sorted order) are `normals` and whose motion velocities are their velocities.
pub fn nopen_pass<K: KernelFn>(
    inp: &PassInput<K>,
    normals: &[[f64; 3]],
    dp: f64,
    out: &mut [[f64; 3]],
) {
    let reach2 = (1.25 * dp) * (1.25 * dp);
    out.par_iter_mut()
        .enumerate()
        .with_min_len(256)
        .for_each(|(f, o)| {
            let pi = inp.packed[inp.nb + f];
            let mut sums = NoPenSums::default();
            for_ranges(inp, pi.pos, &inp.grid.bound_starts, |b, e, q| {
                for_near(inp.near, b, e, q, reach2, |j| {
                    let pj = &inp.packed[j];
                    sums.add(normals[j], sub(q, pj.pos), sub(pi.vel, pj.vel), dp);
                });
            });
            *o = sums.correction();
        });
}

/// The fluid pass: the rates of every fluid particle.
pub fn fluid_pass<K: KernelFn, const VISC: u8, const DDT: u8, const WALLS: bool>(
    inp: &PassInput<K>,
    out: &mut [FluidRate],
) {
    out.par_iter_mut()
        .enumerate()
        .with_min_len(256)
        .for_each(|(f, o)| *o = fluid_rate::<K, VISC, DDT, WALLS>(inp, inp.nb + f));
}

/// The running sums of one fluid particle over its neighbours in the fluid pass.
#[derive(Default)]
struct FluidSums {
    ace: [f64; 3],
    ar: f64,
    visc: f64,
    delta: f64,
    cancel: bool,
}

/// The particle i of the fluid pass, as its pair terms read it.
struct FluidSelf {
    i: usize,
    p: Packed,
    grad: [f64; 3],
}

#[inline(always)]
fn fluid_rate<K: KernelFn, const VISC: u8, const DDT: u8, const WALLS: bool>(
    inp: &PassInput<K>,
    i: usize,
) -> FluidRate {
    let c = &inp.c;
    let me = FluidSelf {
        i,
        p: inp.packed[i],
        grad: if DDT == DDT_RENORMALISED {
            inp.grad[i - inp.nb]
        } else {
            [0.0; 3]
        },
    };
    let mut s = FluidSums::default();
    for_ranges(inp, me.p.pos, &inp.grid.bound_starts, |b, e, q| {
        for_near(inp.near, b, e, q, c.support2, |j| {
            fluid_pair::<K, VISC, DDT, true, WALLS>(inp, &me, j, q, &mut s)
        });
    });
    for_ranges(inp, me.p.pos, &inp.grid.fluid_starts, |b, e, q| {
        for_near(inp.near, b, e, q, c.support2, |j| {
            fluid_pair::<K, VISC, DDT, false, false>(inp, &me, j, q, &mut s)
        });
    });
    if !s.cancel {
        s.ar += s.delta;
    }
    FluidRate {
        ace: [
            s.ace[0] + c.gravity[0],
            s.ace[1] + c.gravity[1],
            s.ace[2] + c.gravity[2],
        ],
        ar: s.ar,
        visc: s.visc,
    }
}

/// One pair (i, j) of the fluid pass, j a boundary particle when `BOUND` (an mDBC2 wall when
/// `WALLS`): every term is chosen at compile time, so each neighbour group gets its own
/// branch-free copy of the loop body.
#[inline(always)]
fn fluid_pair<K: KernelFn, const VISC: u8, const DDT: u8, const BOUND: bool, const WALLS: bool>(
    inp: &PassInput<K>,
    me: &FluidSelf,
    j: usize,
    q: [f64; 3],
    s: &mut FluidSums,
) {
    let c = &inp.c;
    let pi = &me.p;
    let pj = &inp.packed[j];
    let dr = sub(q, pj.pos);
    let rr2 = dot(dr, dr);
    let (fac, tensile) = if K::TENSILE {
        let (w, fac) = inp.kernel.w_fac(rr2);
        let t = pair::cubic_tensile(w * c.inv_wdp, pi.press, pi.rho, pj.press, pj.rho);
        (fac, t)
    } else {
        (inp.kernel.fac(rr2), 0.0)
    };
    let fr = [fac * dr[0], fac * dr[1], fac * dr[2]];
    let mj = match (BOUND, WALLS) {
        (true, true) => inp.walls[j].mass,
        (true, false) => c.mass_bound,
        _ => c.mass_fluid,
    };
    let pc = pair::pressure(mj, pi.press, pi.rho, pj.press, pj.rho, tensile);
    let dv = sub(pi.vel, pj.vel);
    let dv_fr = dot(dv, fr);
    s.ar += pair::continuity(mj, dv_fr, pi.rho, pj.rho);
    // mDBC2: the viscous terms see the wall's tangential velocity, continuity its motion.
    let dv = if WALLS {
        sub(pi.vel, inp.walls[j].visc_vel)
    } else {
        dv
    };
    let dv_dr = dot(dv, dr);
    s.visc = s.visc.max(pair::visc_dt(dv_dr, rr2, c.eta2));
    let dr_fr = fac * rr2;
    let mut coef_fr = pc;
    if VISC == VISC_LAMINAR_SPS {
        let ti = &inp.tau[me.i - inp.nb];
        let mut sum = *ti;
        if !BOUND {
            for (t, tj) in sum.iter_mut().zip(&inp.tau[j - inp.nb]) {
                *t += tj;
            }
        }
        let a = sps::acceleration(mj, &sum, fr);
        for (acc, ak) in s.ace.iter_mut().zip(a) {
            *acc += ak;
        }
    }
    if VISC == VISC_ARTIFICIAL {
        let a = if BOUND { c.visc_bound } else { c.visc_fluid };
        coef_fr += pair::artificial_viscosity(mj, a, dv_dr, rr2, c.eta2, pi.rho, pj.rho);
    } else {
        let nu = if BOUND { c.visc_bound } else { c.nu_fluid };
        let cv = pair::laminar_viscosity(mj, nu, dr_fr, rr2, c.eta2, pi.rho, pj.rho);
        for (acc, dvk) in s.ace.iter_mut().zip(dv) {
            *acc += cv * dvk;
        }
    }
    for (acc, frk) in s.ace.iter_mut().zip(fr) {
        *acc += coef_fr * frk;
    }
    match DDT {
        DDT_MOLTENI | DDT_FOURTAKAS if BOUND => s.cancel = true,
        DDT_MOLTENI | DDT_MOLTENI_ALL => {
            s.delta += pair::ddt_molteni(c.ddt_2h_cs0, pi.rho, pj.rho, dr_fr, rr2, c.eta2, mj)
        }
        DDT_FOURTAKAS | DDT_FOURTAKAS_FULL if !BOUND => {
            s.delta += pair::ddt_fourtakas(
                c.ddt_2h_cs0,
                c.rho0,
                c.inv_gamma,
                c.gz,
                dr[2],
                pi.rho,
                pj.rho,
                dr_fr,
                rr2,
                c.eta2,
                mj,
            )
        }
        DDT_RENORMALISED if !BOUND => {
            let gj = inp.grad[j - inp.nb];
            let g = me.grad;
            let gsum = [g[0] + gj[0], g[1] + gj[1], g[2] + gj[2]];
            s.delta += pair::ddt_renormalised(
                c.ddt_h_cs0,
                pi.rho,
                pj.rho,
                dr_fr,
                rr2,
                dot(gsum, fr),
                mj / pj.rho,
            )
        }
        _ => {}
    }
}

/// The boundary pass (DBC): Dρ/dt and the viscous dt measure of every boundary particle, from its
/// fluid neighbours only (boundary–boundary pairs are never computed).
pub fn bound_pass<K: KernelFn>(inp: &PassInput<K>, out: &mut [(f64, f64)]) {
    out.par_iter_mut()
        .enumerate()
        .with_min_len(256)
        .for_each(|(i, o)| {
            let c = &inp.c;
            let pi = inp.packed[i];
            let mut ar = 0.0;
            let mut visc: f64 = 0.0;
            for_ranges(inp, pi.pos, &inp.grid.fluid_starts, |b, e, q| {
                for_near(inp.near, b, e, q, c.support2, |j| {
                    let pj = &inp.packed[j];
                    let dr = sub(q, pj.pos);
                    let rr2 = dot(dr, dr);
                    let fac = inp.kernel.fac(rr2);
                    let fr = [fac * dr[0], fac * dr[1], fac * dr[2]];
                    let dv = sub(pi.vel, pj.vel);
                    ar += pair::continuity(c.mass_fluid, dot(dv, fr), pi.rho, pj.rho);
                    visc = visc.max(pair::visc_dt(dot(dv, dr), rr2, c.eta2));
                });
            });
            *o = (ar, visc);
        });
}

/// The renormalised density gradient of every fluid particle over all its neighbours, boundary
/// particles included so that the moment matrix stays close to the identity next to walls
/// (δ-SPH's extra pass).
pub fn gradient_pass<K: KernelFn>(inp: &PassInput<K>, dim: Dim, out: &mut [[f64; 3]]) {
    out.par_iter_mut()
        .enumerate()
        .with_min_len(256)
        .for_each(|(f, o)| {
            let c = &inp.c;
            let i = inp.nb + f;
            let pi = inp.packed[i];
            let mut m = [[0.0; 3]; 3];
            let mut g = [0.0; 3];
            let mut add = |pj: &Packed, mj: f64, q: [f64; 3]| {
                let dr = sub(q, pj.pos);
                let rr2 = dot(dr, dr);
                if rr2 > c.support2 || rr2 < 1e-18 {
                    return;
                }
                let fac = inp.kernel.fac(rr2);
                let vj = mj / pj.rho;
                let fr = [fac * dr[0] * vj, fac * dr[1] * vj, fac * dr[2] * vj];
                for a in 0..3 {
                    for b2 in 0..3 {
                        m[a][b2] -= dr[a] * fr[b2];
                    }
                    g[a] += (pj.rho - pi.rho) * fr[a];
                }
            };
            for_ranges(inp, pi.pos, &inp.grid.bound_starts, |b, e, q| {
                for (j, pj) in inp.packed.iter().enumerate().take(e).skip(b) {
                    add(pj, inp.walls.get(j).map_or(c.mass_bound, |w| w.mass), q);
                }
            });
            for_ranges(inp, pi.pos, &inp.grid.fluid_starts, |b, e, q| {
                inp.packed[b..e]
                    .iter()
                    .for_each(|pj| add(pj, c.mass_fluid, q));
            });
            *o = pair::renormalised_gradient(m, g, dim);
        });
}

/// Counts the candidate pairs visited and the pairs within the support, over fluid particles
/// (for `deltasph bench`; never called in a run).
pub fn count_pairs<K: KernelFn>(inp: &PassInput<K>) -> (u64, u64) {
    (inp.nb..inp.packed.len())
        .into_par_iter()
        .map(|i| {
            let pi = inp.packed[i];
            let mut checked = 0u64;
            let mut real = 0u64;
            for starts in [&inp.grid.bound_starts, &inp.grid.fluid_starts] {
                for_ranges(inp, pi.pos, starts, |b, e, q| {
                    for pj in &inp.packed[b..e] {
                        checked += 1;
                        let dr = sub(q, pj.pos);
                        let rr2 = dot(dr, dr);
                        if rr2 <= inp.c.support2 && rr2 >= 1e-18 {
                            real += 1;
                        }
                    }
                });
            }
            (checked, real)
        })
        .reduce(|| (0, 0), |a, b| (a.0 + b.0, a.1 + b.1))
}

/// The shifting pass: the concentration gradient and position divergence of every fluid particle
/// ([`crate::physics::shifting`]). `moving[j]` tells whether boundary particle j (sorted order)
/// belongs to a moving body, for the `NoFixed` mode.
pub fn shift_pass<K: KernelFn>(
    inp: &PassInput<K>,
    shifting: &Shifting,
    moving: &[bool],
    out: &mut [ShiftSums],
) {
    out.par_iter_mut()
        .enumerate()
        .with_min_len(256)
        .for_each(|(f, o)| {
            let pi = inp.packed[inp.nb + f];
            let mut sums = ShiftSums::default();
            let mut cancelled = false;
            for_each_neighbour(inp, pi.pos, |j, mass, bound, dr| {
                if bound && shifting.cancels(moving.get(j).copied().unwrap_or(false)) {
                    cancelled = true;
                    return;
                }
                let pj = &inp.packed[j];
                let fac = inp.kernel.fac(dot(dr, dr));
                sums.add(mass / pj.rho, dr, [fac * dr[0], fac * dr[1], fac * dr[2]]);
            });
            sums.cancelled = cancelled;
            *o = sums;
        });
}

/// The SPS strain pass: τ/ρ² of every fluid particle from the velocity gradient over its fluid
/// and boundary neighbours ([`crate::physics::sps`]).
pub fn sps_pass<K: KernelFn>(inp: &PassInput<K>, sps: &Sps, out: &mut [Sym]) {
    out.par_iter_mut()
        .enumerate()
        .with_min_len(256)
        .for_each(|(f, o)| {
            let pi = inp.packed[inp.nb + f];
            let mut strain = [0.0; 6];
            for_each_neighbour(inp, pi.pos, |j, mass, bound, dr| {
                let pj = &inp.packed[j];
                let fac = inp.kernel.fac(dot(dr, dr));
                let fr = [fac * dr[0], fac * dr[1], fac * dr[2]];
                let vj = match inp.walls.get(j) {
                    Some(w) if bound => w.visc_vel,
                    _ => pj.vel,
                };
                sps::add_strain(&mut strain, mass / pj.rho, sub(pi.vel, vj), fr);
            });
            *o = sps.tau_over_rho2(&strain, pi.rho);
        });
}

/// Advanced shifting, detection ([`crate::physics::shifting_adv::DetectSums`]): the type and
/// outward normal of every fluid particle whose provisional type `types[f]` is not internal, over
/// all its neighbours; the others are internal with no normal.
pub fn fs_detect_pass<K: KernelFn>(
    inp: &PassInput<K>,
    (dim, h, dp): (Dim, f64, f64),
    types: &[FsType],
    out: &mut [(FsType, [f64; 3])],
) {
    out.par_iter_mut()
        .zip(types.par_iter())
        .enumerate()
        .with_min_len(256)
        .for_each(|(f, (o, &t))| {
            if t == FsType::Internal {
                *o = (FsType::Internal, [0.0; 3]);
                return;
            }
            let pi = inp.packed[inp.nb + f];
            let mut sums = DetectSums::default();
            for_each_neighbour(inp, pi.pos, |j, mass, _, dr| {
                let fac = inp.kernel.fac(dot(dr, dr));
                let fr = [fac * dr[0], fac * dr[1], fac * dr[2]];
                sums.add(mass / inp.packed[j].rho, dr, fr);
            });
            *o = sums.classify(dim, h, dp);
        });
}

/// Advanced shifting, umbrella test ([`crate::physics::shifting_adv::umbrella_hit`]): a surface
/// particle of `fs` with any neighbour in its umbrella region becomes internal (in place).
pub fn umbrella_pass<K: KernelFn>(
    inp: &PassInput<K>,
    (dim, h): (Dim, f64),
    fs: &mut [(FsType, [f64; 3])],
) {
    let hits: Vec<bool> = fs
        .par_iter()
        .enumerate()
        .with_min_len(256)
        .map(|(f, &(t, n))| {
            if t != FsType::Surface {
                return false;
            }
            let pi = inp.packed[inp.nb + f];
            let mut hit = false;
            for_each_neighbour(inp, pi.pos, |_, _, _, dr| {
                hit |= umbrella_hit(dr, n, h, dim);
            });
            hit
        })
        .collect();
    for (o, hit) in fs.iter_mut().zip(hits) {
        if hit {
            o.0 = FsType::Internal;
        }
    }
}

/// Advanced shifting, pre-loop ([`crate::physics::shifting_adv::PreloopSums`]): the final type,
/// normal, surface distance and concentration gradient of every fluid particle, from the types and
/// normals `fs` after the umbrella test.
pub fn preloop_pass<K: KernelFn>(
    inp: &PassInput<K>,
    h: f64,
    fs: &[(FsType, [f64; 3])],
    out: &mut [Preloop],
) {
    let nb = inp.nb;
    out.par_iter_mut()
        .enumerate()
        .with_min_len(256)
        .for_each(|(f, o)| {
            let pi = inp.packed[nb + f];
            let mut sums = PreloopSums::new(h);
            for_each_neighbour(inp, pi.pos, |j, mass, bound, dr| {
                let rr2 = dot(dr, dr);
                let (w, fac) = inp.kernel.w_fac(rr2);
                let fr = [fac * dr[0], fac * dr[1], fac * dr[2]];
                let vol = mass / inp.packed[j].rho;
                if bound {
                    sums.add_bound(vol, fr);
                } else {
                    sums.add_fluid(vol, rr2.sqrt(), w, fr, fs[f], fs[j - nb]);
                }
            });
            *o = sums.finish(fs[f].0, fs[f].1);
        });
}

/// What [`adv_force_pass`] adds beside ∇·r: the ALE terms with the shifting velocities
/// (fluid order; `None` without `ShiftAdvALE`) and, with `ShiftAdvNCPress`, the
/// non-conservative pressure gradient by the types (fluid order) the forces see.
#[derive(Clone, Copy)]
pub struct AdvTerms<'a> {
    /// The shifting velocities of the ALE terms.
    pub ale: Option<&'a [[f64; 3]]>,
    /// The types of the non-conservative pressure gradient, and the dimension.
    pub nc_press: Option<(&'a [FsType], Dim)>,
}

/// Advanced shifting in the force evaluation: the position divergence ∇·r of every fluid
/// particle over all its neighbours (`div`, for the provisional types), the ALE terms
/// ([`crate::physics::shifting_adv::ale_pair`]) and the non-conservative pressure correction
/// ([`crate::physics::shifting_adv::NcPressSums::correction`], which replaces the fluid pass's
/// conservative pressure term where it applies) added to the rates, as `terms` asks.
pub fn adv_force_pass<K: KernelFn>(
    inp: &PassInput<K>,
    terms: AdvTerms,
    rates: &mut [FluidRate],
    div: &mut [f64],
) {
    let nb = inp.nb;
    rates
        .par_iter_mut()
        .zip(div.par_iter_mut())
        .enumerate()
        .with_min_len(256)
        .for_each(|(f, (r, d))| {
            let pi = inp.packed[nb + f];
            let mut div_r = 0.0;
            let mut nc = NcPressSums::new(inp.kernel.w(0.0) * inp.c.mass_fluid / pi.rho);
            for_each_neighbour(inp, pi.pos, |j, mass, bound, dr| {
                let pj = &inp.packed[j];
                let rr2 = dot(dr, dr);
                let fac = inp.kernel.fac(rr2);
                let fr = [fac * dr[0], fac * dr[1], fac * dr[2]];
                let vol = mass / pj.rho;
                div_r -= vol * dot(dr, fr);
                if let Some(u) = terms.ale {
                    let uj = if bound { [0.0; 3] } else { u[j - nb] };
                    let (a, ar) = ale_pair(
                        inp.c.rho0,
                        vol,
                        fr,
                        (pi.rho, pi.vel, u[f]),
                        (pj.rho, pj.vel, uj),
                    );
                    add(&mut r.ace, a);
                    r.ar += ar;
                }
                if terms.nc_press.is_some() {
                    nc_press_pair(inp, (&pi, pj), mass, (rr2, dr, fr), &mut nc);
                }
            });
            if let Some((types, dim)) = terms.nc_press {
                add(&mut r.ace, nc.correction(types[f], dim));
            }
            *d = div_r;
        });
}

/// Adds the pressure terms of the pair (i, j) of mass `mj` at r_ij = `dr` (rr2 = |dr|²,
/// ∇W = `fr`) to `nc`, the conservative coefficient exactly as the fluid pass computes it.
#[inline(always)]
fn nc_press_pair<K: KernelFn>(
    inp: &PassInput<K>,
    (pi, pj): (&Packed, &Packed),
    mj: f64,
    (rr2, dr, fr): (f64, [f64; 3], [f64; 3]),
    nc: &mut NcPressSums,
) {
    let w = inp.kernel.w(rr2);
    let tensile = if K::TENSILE {
        pair::cubic_tensile(w * inp.c.inv_wdp, pi.press, pi.rho, pj.press, pj.rho)
    } else {
        0.0
    };
    let sym = pair::pressure(mj, pi.press, pi.rho, pj.press, pj.rho, tensile);
    let asym = nc_pressure(mj, pi.press, pi.rho, pj.press, pj.rho);
    nc.add(mj / pj.rho, w, dr, fr, (sym, asym));
}

/// a += b.
#[inline(always)]
fn add(a: &mut [f64; 3], b: [f64; 3]) {
    for (x, y) in a.iter_mut().zip(b) {
        *x += y;
    }
}
