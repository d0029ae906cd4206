//! The CPU backend: rayon over cell-sorted particles, f64 throughout.
//!
//! A step sorts the particles by cell, computes pressures, runs the neighbour passes of
//! [`interact`] (monomorphised for the scheme's kernel, viscosity and diffusion, chosen once in
//! [`CpuBackend::new`]), picks Δt, integrates with [`crate::physics::integrate`], moves the bodies
//! and removes the fluid particles that leave the run.

pub mod interact;

use std::time::{Duration, Instant};

use rayon::prelude::*;

use super::{Backend, PoseSource, StepReport};
use crate::motion::acc_terms;
use crate::physics::integrate;
use crate::physics::kernels::{Dim, KernelKind};
use crate::physics::mdbc::WallConsts;
use crate::physics::pair::{CubicFn, KernelFn, WendlandFn};
use crate::physics::scheme::{Diffusion, Integrator, Scheme, Viscosity};
use crate::physics::shifting::{ShiftMode, ShiftSums};
use crate::physics::shifting_adv::{provisional_type, FsType, Preloop};
use crate::solver::grid::{CellGrid, CellLayout};
use crate::solver::state::{Excluded, MovingBody, OutReason, ParticleState};
use interact::{AdvTerms, FluidRate, NearPos, Packed, PairConsts, PassInput, WallInput, WallPair};

/// Time spent per phase since the backend was built (for `deltasph bench`).
#[derive(Debug, Clone, Copy, Default)]
pub struct PhaseTimes {
    /// Cell sort and reorder.
    pub sort: Duration,
    /// Neighbour passes (forces).
    pub forces: Duration,
    /// Integration, motion and exclusion.
    pub update: Duration,
}

/// The variables of the integrator that live beside the state.
#[derive(Debug, Clone, Default)]
struct Aux {
    /// Verlet: vⁿ⁻¹; symplectic: vⁿ (the predictor's start).
    vel: Vec<[f64; 3]>,
    /// Verlet: ρⁿ⁻¹; symplectic: ρⁿ.
    rho: Vec<f64>,
    /// Symplectic: xⁿ.
    pos: Vec<[f64; 3]>,
}

/// Which force evaluation of a step runs: advanced shifting does different work in each.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Stage {
    /// The symplectic predictor: the free-surface pre-loop and the shifting velocities first.
    Predictor,
    /// The symplectic corrector: the provisional surface types after the forces.
    Corrector,
    /// Any other evaluation (Verlet, pair counts).
    Other,
}

/// The per-particle state of advanced shifting (`Shifting=4`), fluid particles in sorted order.
#[derive(Debug, Clone, Default)]
struct AdvShift {
    /// The free-surface type: provisional after a corrector, final after a pre-loop.
    fstype: Vec<FsType>,
    /// The shifting velocity δu of the current step (zero in the first step).
    shift_vel: Vec<[f64; 3]>,
    /// ∇·r of the last force evaluation.
    div: Vec<f64>,
    /// Whether a corrector has set the provisional types (DualSPHysics skips the pre-loop in
    /// the first step).
    primed: bool,
}

/// The rates of one force evaluation.
#[derive(Debug, Clone, Default)]
struct Rates {
    fluid: Vec<FluidRate>,
    bound: Vec<(f64, f64)>,
    grad: Vec<[f64; 3]>,
    /// Shifting sums of the fluid particles (empty without shifting).
    shift: Vec<ShiftSums>,
    /// Whether each boundary particle (sorted order) moves, for `Shifting=2`.
    moving: Vec<bool>,
    /// τ/ρ² of the fluid particles for the SPS term (empty without it).
    tau: Vec<crate::physics::sps::Sym>,
    /// mDBC2's no-penetration velocity corrections of the fluid particles (empty without
    /// `NoPenetration`; 0 on an axis that needs none).
    nopen: Vec<[f64; 3]>,
}

/// The CPU backend.
pub struct CpuBackend {
    scheme: Scheme,
    consts: PairConsts,
    state: ParticleState,
    aux: Aux,
    bodies: Vec<MovingBody>,
    /// Body index of every boundary particle that moves (by id), `u32::MAX` otherwise.
    body_of_idp: Vec<u32>,
    domain: ([f64; 3], [f64; 3]),
    grid: CellGrid,
    rates: Rates,
    packed: Vec<Packed>,
    /// The f32 positions of the neighbour filter, refilled with `packed`.
    near: NearPos,
    verlet_step: u32,
    symplectic_dt: f64,
    /// The time at the start of the current step (the accinputs are evaluated there).
    step_time: f64,
    /// mDBC: the current ghost-node offset of every boundary particle by id (rotated with its
    /// body); empty under DBC.
    ghost_of_idp: Vec<[f64; 3]>,
    /// mDBC2: the acceleration of every boundary particle's prescribed motion by id (zero for
    /// fixed ones); empty otherwise.
    motion_ace_of_idp: Vec<[f64; 3]>,
    /// mDBC2: what the fluid pass reads of every boundary particle (sorted order), refitted
    /// with the densities; empty otherwise.
    walls: Vec<WallPair>,
    /// Advanced shifting's state (`None` without `Shifting=4`).
    adv: Option<AdvShift>,
    /// Time per phase.
    pub times: PhaseTimes,
}

impl CpuBackend {
    /// A backend for `state` under `scheme`, with its moving bodies and the simulation domain
    /// (particles outside it leave the run).
    pub fn new(
        scheme: Scheme,
        state: ParticleState,
        bodies: Vec<MovingBody>,
        domain: ([f64; 3], [f64; 3]),
    ) -> Self {
        let consts = pair_consts(&scheme);
        // Cells of 2h: the pair loop's vectorised batch filter makes candidates cheap and
        // ranges dear, so cells of h measured slower here (see docs/ARCHITECTURE.md).
        let layout = CellLayout::new(domain.0, domain.1, 2.0 * scheme.h, 1, scheme.dim);
        let grid = CellGrid::with_layout(domain.0, layout, scheme.dim);
        let nmax = bodies
            .iter()
            .map(|b| b.idp_begin as usize + b.pos0.len())
            .max()
            .unwrap_or(0);
        let mut body_of_idp = vec![u32::MAX; nmax];
        for (k, b) in bodies.iter().enumerate() {
            for i in 0..b.pos0.len() {
                body_of_idp[b.idp_begin as usize + i] = k as u32;
            }
        }
        let aux = Aux {
            vel: state.vel.clone(),
            rho: state.rho.clone(),
            pos: state.pos.clone(),
        };
        let symplectic_dt = scheme.fixed_dt(0.0).unwrap_or(scheme.dt_ini);
        let ghost_of_idp = scheme
            .mdbc
            .as_ref()
            .map(|m| m.ghost0.clone())
            .unwrap_or_default();
        let motion_ace_of_idp = match &scheme.mdbc {
            Some(m) if m.is_mdbc2() => vec![[0.0; 3]; state.nb],
            _ => Vec::new(),
        };
        let adv = scheme.shifting_adv.map(|_| {
            let nf = state.nfluid();
            AdvShift {
                fstype: vec![FsType::Isolated; nf],
                shift_vel: vec![[0.0; 3]; nf],
                div: vec![0.0; nf],
                primed: false,
            }
        });
        CpuBackend {
            adv,
            scheme,
            consts,
            state,
            aux,
            bodies,
            body_of_idp,
            domain,
            grid,
            rates: Rates::default(),
            packed: Vec::new(),
            near: NearPos::default(),
            verlet_step: 0,
            symplectic_dt,
            step_time: 0.0,
            ghost_of_idp,
            motion_ace_of_idp,
            walls: Vec::new(),
            times: PhaseTimes::default(),
        }
    }

    /// Sorts particles (and the integrator's variables) by cell.
    fn sort(&mut self) {
        let t0 = Instant::now();
        let perm = self.grid.sort(&self.state.pos, self.state.nb);
        let s = &mut self.state;
        s.idp = perm.iter().map(|&i| s.idp[i as usize]).collect();
        s.pos = perm.iter().map(|&i| s.pos[i as usize]).collect();
        s.vel = perm.iter().map(|&i| s.vel[i as usize]).collect();
        s.rho = perm.iter().map(|&i| s.rho[i as usize]).collect();
        let a = &mut self.aux;
        a.vel = perm.iter().map(|&i| a.vel[i as usize]).collect();
        a.rho = perm.iter().map(|&i| a.rho[i as usize]).collect();
        if self.scheme.integrator == Integrator::Symplectic {
            a.pos = perm.iter().map(|&i| a.pos[i as usize]).collect();
        }
        if self.walls.len() == s.nb {
            let w = &self.walls;
            self.walls = perm[..s.nb].iter().map(|&i| w[i as usize]).collect();
        }
        if let Some(adv) = &mut self.adv {
            let nb = s.nb;
            let fluid = |i: &u32| *i as usize - nb;
            adv.fstype = perm[nb..].iter().map(|i| adv.fstype[fluid(i)]).collect();
            adv.shift_vel = perm[nb..].iter().map(|i| adv.shift_vel[fluid(i)]).collect();
        }
        self.times.sort += t0.elapsed();
    }

    /// One force evaluation on the current (sorted) state; `correct_walls`: run the mDBC
    /// correction of the boundary densities first (when the scheme has mDBC); `stage`: which
    /// evaluation of the step this is (advanced shifting's passes depend on it).
    fn forces(&mut self, correct_walls: bool, stage: Stage) {
        let t0 = Instant::now();
        let s = &self.state;
        let sc = &self.scheme;
        let (b, rho0, gamma) = (sc.b, sc.rho0, sc.gamma);
        self.packed.resize(s.len(), Packed::default());
        self.packed
            .par_iter_mut()
            .enumerate()
            .with_min_len(1024)
            .for_each(|(i, p)| {
                *p = Packed {
                    pos: s.pos[i],
                    rho: s.rho[i],
                    vel: s.vel[i],
                    press: b * ((s.rho[i] / rho0).powf(gamma) - 1.0),
                };
            });
        self.near.fill(self.domain.0, &self.packed);
        let nf = self.state.nfluid();
        if correct_walls && sc.mdbc.is_some() {
            let (kind, dim, h) = (sc.kernel, sc.dim, sc.h);
            match kind {
                KernelKind::Wendland => self.correct_walls(WendlandFn::new(dim, h)),
                KernelKind::CubicSpline => self.correct_walls(CubicFn::new(dim, h)),
            }
        }
        let sc = &self.scheme;
        let nb = self.state.nb;
        self.rates.fluid.resize(nf, FluidRate::default());
        self.rates.bound.resize(nb, (0.0, 0.0));
        let (kind, dim, h) = (sc.kernel, sc.dim, sc.h);
        if self.adv.is_some() {
            match kind {
                KernelKind::Wendland => self.adv_preloop(WendlandFn::new(dim, h), stage),
                KernelKind::CubicSpline => self.adv_preloop(CubicFn::new(dim, h), stage),
            }
        }
        match kind {
            KernelKind::Wendland => self.passes(WendlandFn::new(dim, h)),
            KernelKind::CubicSpline => self.passes(CubicFn::new(dim, h)),
        }
        if self.adv.is_some() {
            match kind {
                KernelKind::Wendland => self.adv_forces(WendlandFn::new(dim, h), stage),
                KernelKind::CubicSpline => self.adv_forces(CubicFn::new(dim, h), stage),
            }
        }
        self.add_accinputs();
        self.times.forces += t0.elapsed();
    }

    /// Adds the accelerations of `<accinputs>` at the step's start time to the fluid rates (as
    /// DualSPHysics does after the interaction, before Δt is chosen).
    fn add_accinputs(&mut self) {
        if self.scheme.accinputs.is_empty() {
            return;
        }
        let terms = acc_terms(&self.scheme.accinputs, self.step_time);
        if terms.is_empty() {
            return;
        }
        let s = &self.state;
        let nb = s.nb;
        let gravity = self.scheme.gravity;
        self.rates
            .fluid
            .par_iter_mut()
            .enumerate()
            .with_min_len(1024)
            .for_each(|(f, r)| {
                let i = nb + f;
                for term in terms.iter().filter(|t| t.ids.contains(&s.idp[i])) {
                    let extra = term.state.extra_acceleration(s.pos[i], s.vel[i], gravity);
                    for (a, e) in r.ace.iter_mut().zip(extra) {
                        *a += e;
                    }
                }
            });
    }

    /// mDBC: refits the density of every boundary particle with a ghost node, in the state and
    /// in the packed data the force passes read.
    fn correct_walls<K: KernelFn>(&mut self, kernel: K) {
        let nb = self.state.nb;
        let ghosts: Vec<[f64; 3]> = self.state.idp[..nb]
            .iter()
            .map(|&id| {
                self.ghost_of_idp
                    .get(id as usize)
                    .copied()
                    .unwrap_or([0.0; 3])
            })
            .collect();
        let mut rho = self.state.rho[..nb].to_vec();
        let mut walls = std::mem::take(&mut self.walls);
        // `self.walls` is taken: the fit reads no wall data.
        let inp = self.pass_input(kernel);
        let sc = &self.scheme;
        match &sc.mdbc {
            Some(m) if m.is_mdbc2() => {
                let motion_ace: Vec<[f64; 3]> = self.state.idp[..nb]
                    .iter()
                    .map(|&id| self.motion_ace_of_idp[id as usize])
                    .collect();
                let walls_in = WallInput {
                    ghosts: &ghosts,
                    motion_ace: &motion_ace,
                    consts: WallConsts {
                        dim: sc.dim,
                        rho0: sc.rho0,
                        cs0: sc.cs0,
                        dp: sc.dp,
                        gravity: sc.gravity,
                        slip: m.slip,
                    },
                };
                walls.resize(nb, WallPair::default());
                interact::mdbc2_pass(&inp, &walls_in, &mut rho, &mut walls);
            }
            _ => interact::mdbc_pass(&inp, sc.dim, &ghosts, &mut rho),
        }
        self.walls = walls;
        let (b, rho0, gamma) = (self.scheme.b, self.scheme.rho0, self.scheme.gamma);
        for (i, r) in rho.into_iter().enumerate() {
            self.state.rho[i] = r;
            self.packed[i].rho = r;
            self.packed[i].press = b * ((r / rho0).powf(gamma) - 1.0);
        }
    }

    /// The neighbour passes' input over the current sorted state (no density gradients and no
    /// SPS stresses: the passes that read them set them).
    fn pass_input<K: KernelFn>(&self, kernel: K) -> PassInput<'_, K> {
        PassInput {
            kernel,
            grid: &self.grid,
            packed: &self.packed,
            nb: self.state.nb,
            c: self.consts,
            grad: &[],
            tau: &[],
            peri: &self.scheme.periodic,
            near: &self.near,
            walls: &self.walls,
        }
    }

    fn passes<K: KernelFn>(&mut self, kernel: K) {
        use interact::*;
        let nb = self.state.nb;
        let renorm = self.scheme.diffusion == Diffusion::Renormalised;
        // The rates are written while the passes read the rest of the backend.
        let mut rates = std::mem::take(&mut self.rates);
        if renorm {
            rates.grad.resize(self.state.nfluid(), [0.0; 3]);
            gradient_pass(&self.pass_input(kernel), self.scheme.dim, &mut rates.grad);
        }
        if let Some(sps) = self.scheme.sps {
            rates.tau.resize(self.state.nfluid(), [0.0; 6]);
            sps_pass(&self.pass_input(kernel), &sps, &mut rates.tau);
        }
        let inp = PassInput {
            grad: &rates.grad,
            tau: &rates.tau,
            ..self.pass_input(kernel)
        };
        let out = &mut rates.fluid;
        let ddt = match self.scheme.diffusion {
            Diffusion::None => DDT_NONE,
            Diffusion::Molteni if self.scheme.mdbc.is_some() => DDT_MOLTENI_ALL,
            Diffusion::Molteni => DDT_MOLTENI,
            Diffusion::Fourtakas => DDT_FOURTAKAS,
            Diffusion::FourtakasFull => DDT_FOURTAKAS_FULL,
            Diffusion::Renormalised => DDT_RENORMALISED,
        };
        match self.scheme.viscosity {
            Viscosity::Laminar { .. } if self.scheme.sps.is_some() => {
                fluid_pass_ddt::<K, VISC_LAMINAR_SPS>(ddt, &inp, out)
            }
            Viscosity::Laminar { .. } => fluid_pass_ddt::<K, VISC_LAMINAR>(ddt, &inp, out),
            Viscosity::Artificial { .. } => fluid_pass_ddt::<K, VISC_ARTIFICIAL>(ddt, &inp, out),
        }
        bound_pass(&inp, &mut rates.bound);
        if let Some(shifting) = self.scheme.shifting {
            let moving = &mut rates.moving;
            moving.clear();
            if shifting.mode == ShiftMode::NoFixed {
                let body = &self.body_of_idp;
                moving.extend(
                    self.state.idp[..nb]
                        .iter()
                        .map(|&id| body.get(id as usize).is_some_and(|&b| b != u32::MAX)),
                );
            }
            rates
                .shift
                .resize(self.state.nfluid(), ShiftSums::default());
            shift_pass(&inp, &shifting, moving, &mut rates.shift);
        }
        if self.scheme.mdbc.as_ref().is_some_and(|m| m.no_penetration) {
            // BoundNor = ghost offset / 2, in the current pose, sorted order.
            let normals: Vec<[f64; 3]> = self.state.idp[..nb]
                .iter()
                .map(|&id| {
                    let g = self.ghost_of_idp.get(id as usize).copied();
                    g.unwrap_or([0.0; 3]).map(|v| 0.5 * v)
                })
                .collect();
            rates.nopen.resize(self.state.nfluid(), [0.0; 3]);
            nopen_pass(&inp, &normals, self.scheme.dp, &mut rates.nopen);
        }
        self.rates = rates;
    }

    /// Advanced shifting before the forces of the predictor: the shifting velocities are reset
    /// and, once a corrector has given the provisional types, recomputed by the free-surface
    /// detection, the umbrella test and the pre-loop (`PreLoopProcedure`) over the step's Δt.
    fn adv_preloop<K: KernelFn>(&mut self, kernel: K, stage: Stage) {
        let Some(mut adv) = self.adv.take() else {
            return;
        };
        if stage == Stage::Predictor {
            adv.shift_vel.iter_mut().for_each(|u| *u = [0.0; 3]);
        }
        if stage == Stage::Predictor && adv.primed {
            let sc = &self.scheme;
            let inp = self.pass_input(kernel);
            let nf = adv.fstype.len();
            let mut fs = vec![(FsType::Internal, [0.0; 3]); nf];
            interact::fs_detect_pass(&inp, (sc.dim, sc.h, sc.dp), &adv.fstype, &mut fs);
            interact::umbrella_pass(&inp, (sc.dim, sc.h), &mut fs);
            let mut pre = vec![Preloop::default(); nf];
            interact::preloop_pass(&inp, sc.h, &fs, &mut pre);
            let (dt, h, dp, dim) = (self.symplectic_dt, sc.h, sc.dp, sc.dim);
            if let Some(cfg) = sc.shifting_adv {
                adv.shift_vel
                    .par_iter_mut()
                    .zip(adv.fstype.par_iter_mut())
                    .zip(pre.par_iter())
                    .for_each(|((u, t), p)| {
                        *u = cfg.shift_velocity(p, dt, h, dp, dim);
                        *t = p.fstype;
                    });
            }
        }
        self.adv = Some(adv);
    }

    /// Advanced shifting in the forces: the ALE terms (with `ShiftAdvALE`), the non-conservative
    /// pressure gradient (with `ShiftAdvNCPress`, by the types of the last pre-loop) and ∇·r;
    /// after the corrector's forces, the provisional types of the next step (`ComputeFsType`).
    fn adv_forces<K: KernelFn>(&mut self, kernel: K, stage: Stage) {
        let (Some(mut adv), Some(cfg)) = (self.adv.take(), self.scheme.shifting_adv) else {
            return;
        };
        if cfg.ale || cfg.nc_press || stage == Stage::Corrector {
            let mut fluid = std::mem::take(&mut self.rates.fluid);
            let inp = self.pass_input(kernel);
            let terms = AdvTerms {
                ale: cfg.ale.then_some(&adv.shift_vel[..]),
                nc_press: cfg.nc_press.then_some((&adv.fstype[..], self.scheme.dim)),
            };
            interact::adv_force_pass(&inp, terms, &mut fluid, &mut adv.div);
            self.rates.fluid = fluid;
        }
        if stage == Stage::Corrector {
            let dim = self.scheme.dim;
            adv.fstype
                .par_iter_mut()
                .zip(adv.div.par_iter())
                .for_each(|(t, &d)| *t = provisional_type(d, dim));
            adv.primed = true;
        }
        self.adv = Some(adv);
    }

    /// The shifting displacements of the fluid particles over `dt` with their current
    /// velocities (empty without shifting).
    fn shifts(&self, dt: f64) -> Vec<[f64; 3]> {
        let Some(s) = &self.scheme.shifting else {
            return Vec::new();
        };
        let sc = &self.scheme;
        let vel = &self.state.vel[self.state.nb..];
        self.rates
            .shift
            .par_iter()
            .zip(vel.par_iter())
            .map(|(sums, &v)| s.displacement(sums, v, dt, sc.h, sc.dp, sc.dim))
            .collect()
    }

    /// Δt from the current rates (or `DtFixed`).
    fn dt(&self) -> (f64, bool) {
        if let Some(dt) = self.scheme.fixed_dt(self.step_time) {
            return (dt, false);
        }
        let nb = self.state.nb;
        let ace_max = self
            .rates
            .fluid
            .par_iter()
            .map(|r| norm(r.ace))
            .reduce(|| 0.0, f64::max);
        let vel_max = self.state.vel[nb..]
            .par_iter()
            .map(|&v| norm(v))
            .reduce(|| 0.0, f64::max);
        let visc_max = self
            .rates
            .fluid
            .par_iter()
            .map(|r| r.visc)
            .chain(self.rates.bound.par_iter().map(|r| r.1))
            .reduce(|| 0.0, f64::max);
        let sc = &self.scheme;
        integrate::variable_dt(sc.cfl, sc.h, sc.cs0, ace_max, vel_max, visc_max, sc.dt_min)
    }

    /// The Verlet step: forces, Δt, update.
    fn step_verlet(&mut self, steps: u32) -> (f64, bool) {
        self.forces(true, Stage::Other);
        let (dt, floored) = self.dt();
        let t0 = Instant::now();
        let (euler, dt_vel) = super::verlet_substep(&mut self.verlet_step, steps, dt);
        let nb = self.state.nb;
        let rho0 = self.scheme.rho0;
        let shifts = self.shifts(dt);
        let nopen = &self.rates.nopen;
        let s = &mut self.state;
        let a = &mut self.aux;
        let fluid = &self.rates.fluid;
        (
            &mut s.pos[nb..],
            &mut s.vel[nb..],
            &mut s.rho[nb..],
            &mut a.vel[nb..],
            &mut a.rho[nb..],
        )
            .into_par_iter()
            .zip(fluid.par_iter())
            .enumerate()
            .for_each(|(f, ((pos, vel, rho, vold, rold), r))| {
                let (vo, ro) = if euler { (*vel, *rho) } else { (*vold, *rold) };
                let (mut dx, mut vn, rn) =
                    integrate::verlet_fluid(*vel, vo, ro, r.ace, r.ar, dt, dt_vel);
                let mut shift = shifts.get(f).copied().unwrap_or([0.0; 3]);
                // mDBC2 no-penetration: a corrected axis moves at vⁿ + δv, unshifted.
                if let Some(dv) = nopen.get(f) {
                    for k in 0..3 {
                        if dv[k] != 0.0 {
                            vn[k] = vel[k] + dv[k];
                            dx[k] = vn[k] * dt;
                            shift[k] = 0.0;
                        }
                    }
                }
                *vold = *vel;
                *rold = *rho;
                *vel = vn;
                *rho = rn;
                for k in 0..3 {
                    pos[k] += dx[k] + shift[k];
                }
            });
        for i in 0..nb {
            let ro = if euler { s.rho[i] } else { a.rho[i] };
            a.rho[i] = s.rho[i];
            s.rho[i] = integrate::boundary_density(ro, self.rates.bound[i].0, dt_vel, rho0);
        }
        self.times.update += t0.elapsed();
        (dt, floored)
    }

    /// The symplectic step: predictor and corrector force evaluations.
    fn step_symplectic(&mut self) -> (f64, bool) {
        let dt = self.symplectic_dt;
        let nb = self.state.nb;
        let rho0 = self.scheme.rho0;
        // Predictor.
        self.sort();
        self.forces(true, Stage::Predictor);
        let (dt_p, floored_p) = self.dt();
        let t0 = Instant::now();
        let shifts = self.shifts(0.5 * dt);
        {
            let s = &mut self.state;
            let a = &mut self.aux;
            a.pos.clone_from(&s.pos);
            a.vel.clone_from(&s.vel);
            a.rho.clone_from(&s.rho);
            let half = 0.5 * dt;
            for (f, r) in self.rates.fluid.iter().enumerate() {
                let i = nb + f;
                let shift = shifts.get(f).copied().unwrap_or([0.0; 3]);
                for (k, sh) in shift.iter().enumerate() {
                    s.pos[i][k] = a.pos[i][k] + half * a.vel[i][k] + sh;
                    s.vel[i][k] = a.vel[i][k] + half * r.ace[k];
                }
                s.rho[i] = a.rho[i] + half * r.ar;
            }
            for i in 0..nb {
                s.rho[i] = integrate::boundary_density(a.rho[i], self.rates.bound[i].0, half, rho0);
            }
        }
        self.times.update += t0.elapsed();
        // Corrector.
        self.sort();
        let corrector_walls = self.scheme.mdbc.as_ref().is_some_and(|m| m.corrector);
        self.forces(corrector_walls, Stage::Corrector);
        let (dt_c, floored_c) = self.dt();
        let t0 = Instant::now();
        let shifts = self.shifts(dt);
        let adv_vel = self.adv.as_ref().map(|a| &a.shift_vel[..]).unwrap_or(&[]);
        let nopen = &self.rates.nopen;
        {
            let s = &mut self.state;
            let a = &self.aux;
            let half = 0.5 * dt;
            for (f, r) in self.rates.fluid.iter().enumerate() {
                let i = nb + f;
                let shift = shifts.get(f).copied().unwrap_or([0.0; 3]);
                let adv = adv_vel.get(f).copied().unwrap_or([0.0; 3]);
                let dv = nopen.get(f).copied().unwrap_or([0.0; 3]);
                for (k, sh) in shift.iter().enumerate() {
                    let mut vn = a.vel[i][k] + dt * r.ace[k];
                    let mut dx = half * (a.vel[i][k] + vn);
                    // mDBC2 no-penetration: a corrected axis moves at vⁿ + δv.
                    if dv[k] != 0.0 {
                        vn = a.vel[i][k] + dv[k];
                        dx = vn * dt;
                    }
                    s.pos[i][k] = a.pos[i][k] + dx + sh + adv[k] * dt;
                    s.vel[i][k] = vn;
                }
                s.rho[i] = integrate::symplectic_density(a.rho[i], s.rho[i], r.ar, dt);
            }
            for i in 0..nb {
                let rn =
                    integrate::symplectic_density(a.rho[i], s.rho[i], self.rates.bound[i].0, dt);
                s.rho[i] = rn.max(rho0);
            }
        }
        self.symplectic_dt = self
            .scheme
            .fixed_dt(self.step_time)
            .unwrap_or(dt_p.min(dt_c));
        self.times.update += t0.elapsed();
        (dt, floored_p || floored_c)
    }

    /// Places every moving boundary particle at its pose at `t`; velocity = displacement/Δt.
    fn move_bodies(&mut self, t: f64, dt: f64, motion: &mut dyn PoseSource) {
        if self.bodies.is_empty() {
            return;
        }
        let poses = motion.poses(t);
        let mut pose_of_body = vec![None; self.bodies.len()];
        for p in poses {
            if p.body < pose_of_body.len() {
                pose_of_body[p.body] = Some(p);
            }
        }
        let s = &mut self.state;
        for i in 0..s.nb {
            let id = s.idp[i] as usize;
            let Some(&body) = self.body_of_idp.get(id) else {
                continue;
            };
            if body == u32::MAX {
                continue;
            }
            let b = &self.bodies[body as usize];
            let x0 = b.pos0[id - b.idp_begin as usize];
            let new = match pose_of_body[body as usize] {
                Some(p) => p.apply(x0),
                None => s.pos[i],
            };
            let old = s.pos[i];
            let vel = [0, 1, 2].map(|k| (new[k] - old[k]) / dt);
            if let Some(ace) = self.motion_ace_of_idp.get_mut(id) {
                *ace = [0, 1, 2].map(|k| (vel[k] - s.vel[i][k]) / dt);
            }
            s.vel[i] = vel;
            s.pos[i] = new;
            if let (Some(m), Some(p)) = (&self.scheme.mdbc, pose_of_body[body as usize]) {
                if let Some(g0) = m.ghost0.get(id) {
                    self.ghost_of_idp[id] = p.rotate(*g0);
                }
            }
        }
    }

    /// Removes the fluid particles that leave the run: non-finite values or a step longer than
    /// 0.9·dp along an axis (movement), outside the domain (position; a periodic axis wraps the
    /// particle back in instead), density out of range (density).
    /// The step's start positions are in `aux.pos` (both integrators keep them there).
    fn exclude(&mut self) -> Vec<Excluded> {
        let nb = self.state.nb;
        let (lo, hi) = self.domain;
        let (rmin, rmax) = self.scheme.rhop_out;
        let lim = self.scheme.move_limit();
        let two_d = self.scheme.dim == Dim::Two;
        let s = &self.state;
        let from = &self.aux.pos;
        let peri = &self.scheme.periodic;
        let reason = |i: usize| -> Option<OutReason> {
            let p = s.pos[i];
            let finite =
                p.iter().chain(s.vel[i].iter()).all(|x| x.is_finite()) && s.rho[i].is_finite();
            if !finite {
                return Some(OutReason::Movement);
            }
            for k in 0..3 {
                if (two_d && k == 1) || peri.is_periodic(k) {
                    continue;
                }
                if p[k] < lo[k] || p[k] > hi[k] {
                    return Some(OutReason::Position);
                }
            }
            if s.rho[i] < rmin || s.rho[i] > rmax {
                return Some(OutReason::Density);
            }
            if (0..3).any(|k| (p[k] - from[i][k]).abs() > lim) {
                return Some(OutReason::Movement);
            }
            None
        };
        let flags: Vec<Option<OutReason>> = (nb..s.len()).into_par_iter().map(reason).collect();
        if !peri.is_empty() {
            self.state.pos[nb..]
                .par_iter_mut()
                .with_min_len(1024)
                .for_each(|p| peri.wrap(p));
        }
        let s = &self.state;
        if flags.iter().all(Option::is_none) {
            return Vec::new();
        }
        let mut out = Vec::new();
        let keep: Vec<bool> = (0..s.len())
            .map(|i| i < nb || flags[i - nb].is_none())
            .collect();
        for (f, r) in flags.iter().enumerate() {
            if let Some(reason) = r {
                let i = nb + f;
                out.push(Excluded {
                    idp: s.idp[i],
                    pos: s.pos[i],
                    vel: s.vel[i],
                    rho: s.rho[i],
                    reason: *reason,
                });
            }
        }
        let s = &mut self.state;
        retain(&mut s.idp, &keep);
        retain(&mut s.pos, &keep);
        retain(&mut s.vel, &keep);
        retain(&mut s.rho, &keep);
        retain(&mut self.aux.vel, &keep);
        retain(&mut self.aux.rho, &keep);
        retain(&mut self.aux.pos, &keep);
        if let Some(adv) = &mut self.adv {
            retain(&mut adv.fstype, &keep[nb..]);
            retain(&mut adv.shift_vel, &keep[nb..]);
            retain(&mut adv.div, &keep[nb..]);
        }
        out
    }

    fn count_pairs(&mut self) -> (u64, u64) {
        self.sort();
        self.forces(false, Stage::Other);
        let sc = &self.scheme;
        match sc.kernel {
            KernelKind::Wendland => {
                interact::count_pairs(&self.pass_input(WendlandFn::new(sc.dim, sc.h)))
            }
            KernelKind::CubicSpline => {
                interact::count_pairs(&self.pass_input(CubicFn::new(sc.dim, sc.h)))
            }
        }
    }
}

fn retain<T: Copy>(v: &mut Vec<T>, keep: &[bool]) {
    let mut k = 0;
    for i in 0..v.len() {
        if keep[i] {
            v[k] = v[i];
            k += 1;
        }
    }
    v.truncate(k);
}

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// The pair constants of a scheme.
pub fn pair_consts(s: &Scheme) -> PairConsts {
    let (visc_fluid, visc_bound, nu_fluid) = match s.viscosity {
        Viscosity::Artificial { alpha } => {
            let a = alpha * s.cs0 * s.h;
            (a, a * s.visco_bound_factor, 0.0)
        }
        Viscosity::Laminar { nu } => (0.0, nu * s.visco_bound_factor, nu),
    };
    let wdp = s.kernel().w(s.dp);
    PairConsts {
        support2: 4.0 * s.h * s.h,
        eta2: s.eta2(),
        mass_bound: s.mass_bound,
        mass_fluid: s.mass_fluid,
        visc_fluid,
        visc_bound,
        nu_fluid,
        ddt_2h_cs0: s.diffusion_delta * 2.0 * s.h * s.cs0,
        ddt_h_cs0: s.diffusion_delta * s.h * s.cs0,
        rho0: s.rho0,
        inv_gamma: 1.0 / s.gamma,
        gz: s.rho0 * s.gravity[2].abs() / s.b,
        inv_wdp: if wdp > 0.0 { 1.0 / wdp } else { 0.0 },
        gravity: s.gravity,
    }
}

impl Backend for CpuBackend {
    fn label(&self) -> String {
        format!(
            "CPU ({} threads, f64, {})",
            rayon::current_num_threads(),
            self.grid.layout().label()
        )
    }

    fn step(&mut self, time: f64, motion: &mut dyn PoseSource) -> anyhow::Result<StepReport> {
        self.step_time = time;
        let (dt, dt_floored) = match self.scheme.integrator {
            Integrator::Verlet { steps } => {
                self.sort();
                // The start of the step, for the movement test (the buffer is reused).
                self.aux.pos.clone_from(&self.state.pos);
                let r = self.step_verlet(steps);
                let t0 = Instant::now();
                self.move_bodies(time + r.0, r.0, motion);
                let excluded = self.exclude();
                self.times.update += t0.elapsed();
                return Ok(StepReport {
                    dt: r.0,
                    dt_floored: r.1,
                    excluded,
                });
            }
            Integrator::Symplectic => self.step_symplectic(),
        };
        let t0 = Instant::now();
        self.move_bodies(time + dt, dt, motion);
        let excluded = self.exclude();
        self.times.update += t0.elapsed();
        Ok(StepReport {
            dt,
            dt_floored,
            excluded,
        })
    }

    fn state(&mut self) -> anyhow::Result<ParticleState> {
        Ok(self.state.clone())
    }

    fn symplectic_dt_pre(&self) -> Option<f64> {
        (self.scheme.integrator == Integrator::Symplectic).then_some(self.symplectic_dt)
    }

    fn phase_times(&self) -> Vec<(String, Duration)> {
        vec![
            ("sort".into(), self.times.sort),
            ("forces".into(), self.times.forces),
            ("update".into(), self.times.update),
        ]
    }

    fn memory_bytes(&self) -> u64 {
        fn bytes<T>(v: &Vec<T>) -> u64 {
            (v.capacity() * std::mem::size_of::<T>()) as u64
        }
        let s = &self.state;
        let a = &self.aux;
        let r = &self.rates;
        bytes(&s.idp)
            + bytes(&s.pos)
            + bytes(&s.vel)
            + bytes(&s.rho)
            + bytes(&a.vel)
            + bytes(&a.rho)
            + bytes(&a.pos)
            + bytes(&r.fluid)
            + bytes(&r.bound)
            + bytes(&r.grad)
            + bytes(&r.shift)
            + bytes(&r.moving)
            + bytes(&r.tau)
            + bytes(&r.nopen)
            + bytes(&self.packed)
            + bytes(&self.grid.bound_starts)
            + bytes(&self.grid.fluid_starts)
            + bytes(&self.grid.cell)
    }

    fn pair_counts(&mut self) -> anyhow::Result<(u64, u64)> {
        Ok(self.count_pairs())
    }
}
