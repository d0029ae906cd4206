//! Modified dynamic boundary conditions (mDBC, `Boundary=2`; English et al. 2021) in DualSPHysics'
//! three slip modes: `SlipMode=1` ("DBC vel=0", `InteractionMdbcCorrectionT2`) and the mDBC2
//! modes 2 (no-slip) and 3 (free-slip) of `InteractionMdbc2CorrectionT2` ([`wall_state`]).
//!
//! Every boundary particle b with a normal gets a ghost node g = r_b + 2·n_b mirrored across the
//! wall into the fluid (n_b = `BoundNor`, from the particle to the wall). A first-order moving
//! least-squares fit over the fluid neighbours j of g gives the density there and its gradient:
//!
//! ```text
//!  ⎡ Σ V W      Σ V W dr     ⎤ ⎡  ρ_g ⎤   ⎡ Σ m W  ⎤      dr = g − r_j, V = m_j/ρ_j,
//!  ⎣ Σ V ∇W     Σ V ∇W ⊗ dr  ⎦ ⎣ −∇ρ_g⎦ = ⎣ Σ m ∇W ⎦      ∇W = F·dr (the gradient at g)
//! ```
//!
//! (3×3 in 2D over x and z, 4×4 in 3D). The boundary particle takes ρ_b = ρ_g + ∇ρ_g·(r_b − g)
//! when |det A| ≥ 10⁻³; else the Shepard value Σ m W / Σ V W when the node has fluid; else ρ0.
//! The correction runs before every force evaluation, except the symplectic corrector's unless
//! `MDBCCorrector=1`; the wall velocity stays the prescribed one (slip mode 1).
//!
//! mDBC2 (slip modes 2, 3) fits the same sums differently:
//! - a node whose kernel support holds no fluid (the submersion measure −Σ V dr·∇W ≤ 0) switches
//!   its particle off: ρ0, and zero mass in every pair term;
//! - the ghost density is the first-order value ρ_g when A is invertible and well conditioned
//!   (dp²·‖A‖∞·‖A⁻¹‖∞ ≤ 50), else Shepard's, or max(ρ0, Shepard) when Σ V W < 0.1;
//! - "pressure cloning" carries it to the particle with the hydrostatic gradient of the body
//!   force seen by the wall: p_b = c0²(ρ_g − ρ0) + ρ0 (g − a_b)·n̂ (r_b − g)·n̂, ρ_b = ρ0 + p_b/c0²;
//! - the Shepard ghost velocity v_g gives the wall velocity v_b = 2·v_motion − v_g (no-slip) or
//!   v_g (free-slip), of which the viscous term sees the tangential part only; the continuity
//!   equation keeps the prescribed motion velocity (DualSPHysics' `MDBC2_KEEPVEL`);
//! - with `NoPenetration=1` ([`NoPenSums`]), a fluid particle that has crossed the wall surface
//!   next to a wall particle while moving into the wall gets its velocity component along
//!   each axis of the normal replaced in the update (v = vⁿ + δv), DualSPHysics'
//!   `ComputeNoPenVel` correction.

use super::kernels::Dim;

/// DualSPHysics' limit on |det A| below which the first-order fit is replaced by Shepard's.
pub const DETERMINANT_LIMIT: f64 = 1e-3;

/// mDBC2's limit on the scaled condition number dp²·‖A‖∞·‖A⁻¹‖∞ of the fit.
pub const CONDITION_LIMIT: f64 = 50.0;

/// mDBC2's kernel sum Σ V W below which the ghost density is max(ρ0, Shepard).
pub const KERNEL_SUM_LIMIT: f64 = 0.1;

/// `SlipMode`: the velocity the walls show the fluid.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SlipMode {
    /// 1, "DBC vel=0": the prescribed wall velocity.
    Vel0,
    /// 2, no-slip (mDBC2): the ghost velocity mirrored, 2·v_motion − v_g.
    NoSlip,
    /// 3, free-slip (mDBC2): the ghost velocity itself.
    FreeSlip,
}

/// The mDBC settings of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Mdbc {
    /// Ghost-node offset 2·n of every boundary particle, indexed by id (zero: no correction, the
    /// particle keeps its DBC density), in the t = 0 pose [m].
    pub ghost0: Vec<[f64; 3]>,
    /// `MDBCCorrector`: also correct before the symplectic corrector's force evaluation.
    pub corrector: bool,
    /// `SlipMode`.
    pub slip: SlipMode,
    /// `NoPenetration` (mDBC2 only): the no-penetration correction of the fluid velocities.
    pub no_penetration: bool,
}

impl Mdbc {
    /// The settings from the file's `BoundNor` vectors (from the particle to the wall), one per
    /// boundary id.
    pub fn from_normals(normals: &[[f64; 3]], corrector: bool, slip: SlipMode) -> Self {
        Mdbc {
            ghost0: normals.iter().map(|n| n.map(|v| 2.0 * v)).collect(),
            corrector,
            slip,
            no_penetration: false,
        }
    }

    /// Whether the slip mode is one of mDBC2's (2, 3).
    pub fn is_mdbc2(&self) -> bool {
        self.slip != SlipMode::Vel0
    }

    /// How many boundary particles have a ghost node.
    pub fn corrected(&self) -> usize {
        self.ghost0.iter().filter(|g| **g != [0.0; 3]).count()
    }
}

/// The sums of the moving least-squares fit at one ghost node.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct GhostSums {
    /// The matrix A, rows (W, ∂x W, ∂y W, ∂z W) × columns (1, dx, dy, dz), volume-weighted.
    pub a: [[f64; 4]; 4],
    /// Σ m W and Σ m ∇W.
    pub rhs: [f64; 4],
}

impl GhostSums {
    /// Adds fluid neighbour j: mass `m`, volume `vol` = m/ρ_j, kernel value `w`, gradient `fr`
    /// (F·dr) and `dr` = g − r_j.
    #[inline(always)]
    pub fn add(&mut self, m: f64, vol: f64, w: f64, fr: [f64; 3], dr: [f64; 3]) {
        let row = [w, fr[0], fr[1], fr[2]];
        let col = [1.0, dr[0], dr[1], dr[2]];
        for (r, rv) in row.iter().enumerate() {
            self.rhs[r] += m * rv;
            for (c, cv) in col.iter().enumerate() {
                self.a[r][c] += rv * cv * vol;
            }
        }
    }

    /// The density of the boundary particle at offset `dpos` = r_b − g from its ghost node.
    pub fn boundary_density(&self, dim: Dim, dpos: [f64; 3], rho0: f64) -> f64 {
        let (a, idx) = self.used_matrix(dim);
        if let Some(inv) = invert(a, idx.len()) {
            // x = A⁻¹·rhs = (ρ_g, −∇ρ_g) over the used axes.
            let x = |r: usize| -> f64 {
                idx.iter()
                    .enumerate()
                    .map(|(c, &ic)| inv[r][c] * self.rhs[ic])
                    .sum()
            };
            let mut rho = x(0);
            for (k, &ik) in idx.iter().enumerate().skip(1) {
                rho -= x(k) * dpos[ik - 1];
            }
            rho
        } else if self.a[0][0] > 0.0 {
            self.rhs[0] / self.a[0][0]
        } else {
            rho0
        }
    }

    /// The block of A over the rows and columns that a `dim` run uses (x and z in 2D), and their
    /// indices.
    fn used_matrix(&self, dim: Dim) -> ([[f64; 4]; 4], &'static [usize]) {
        let idx: &'static [usize] = match dim {
            Dim::Two => &[0, 1, 3],
            Dim::Three => &[0, 1, 2, 3],
        };
        let mut a = [[0.0; 4]; 4];
        for (r, &ir) in idx.iter().enumerate() {
            for (c, &ic) in idx.iter().enumerate() {
                a[r][c] = self.a[ir][ic];
            }
        }
        (a, idx)
    }
}

/// The extra sums of mDBC2 at one ghost node.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SlipSums {
    /// Σ V W v_j.
    pub vel: [f64; 3],
    /// The submersion measure −Σ V (dr·∇W): about the dimension inside the fluid, 0 without fluid.
    pub submerged: f64,
}

impl SlipSums {
    /// Adds fluid neighbour j of volume `vol`, kernel value `w`, gradient `fr`, `dr` = g − r_j,
    /// velocity `vel`.
    #[inline(always)]
    pub fn add(&mut self, vol: f64, w: f64, fr: [f64; 3], dr: [f64; 3], vel: [f64; 3]) {
        let vw = vol * w;
        for (s, v) in self.vel.iter_mut().zip(vel) {
            *s += vw * v;
        }
        self.submerged -= vol * (dr[0] * fr[0] + dr[1] * fr[1] + dr[2] * fr[2]);
    }
}

/// What mDBC2 gives one boundary particle for the next force evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallState {
    /// Density.
    pub rho: f64,
    /// Whether the particle takes part in the pair terms (its ghost node is submerged); an off
    /// particle has zero mass there.
    pub active: bool,
    /// The tangential part of the wall velocity, which the viscous term uses.
    pub tangent_vel: [f64; 3],
}

/// The constants of [`wall_state`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallConsts {
    /// 2D or 3D.
    pub dim: Dim,
    /// ρ0.
    pub rho0: f64,
    /// c0.
    pub cs0: f64,
    /// dp (scales the condition number).
    pub dp: f64,
    /// Gravity.
    pub gravity: [f64; 3],
    /// The slip mode (2 or 3).
    pub slip: SlipMode,
}

/// mDBC2's state of the boundary particle whose ghost node is at offset `ghost` (r_g − r_b) and
/// whose prescribed motion has velocity `motion_vel` and acceleration `motion_ace`.
pub fn wall_state(
    sums: &GhostSums,
    slip: &SlipSums,
    ghost: [f64; 3],
    motion_vel: [f64; 3],
    motion_ace: [f64; 3],
    c: &WallConsts,
) -> WallState {
    let len = (ghost[0] * ghost[0] + ghost[1] * ghost[1] + ghost[2] * ghost[2]).sqrt();
    let normal = ghost.map(|v| v / len);
    let tangential = |v: [f64; 3]| {
        let vn = v[0] * normal[0] + v[1] * normal[1] + v[2] * normal[2];
        [0, 1, 2].map(|k| v[k] - vn * normal[k])
    };
    if slip.submerged <= 0.0 || sums.a[0][0] <= 0.0 {
        return WallState {
            rho: c.rho0,
            active: false,
            tangent_vel: tangential(motion_vel),
        };
    }
    let shepard = sums.rhs[0] / sums.a[0][0];
    let rho_ghost = if sums.a[0][0] < KERNEL_SUM_LIMIT {
        shepard.max(c.rho0)
    } else {
        sums.ghost_density(c.dim, c.dp).unwrap_or(shepard)
    };
    // Pressure cloning along the normal: (r_b − g)·n̂ = −|ghost|.
    let force = [0, 1, 2].map(|k| c.gravity[k] - motion_ace[k]);
    let normal_force =
        c.rho0 * (force[0] * normal[0] + force[1] * normal[1] + force[2] * normal[2]);
    let c2 = c.cs0 * c.cs0;
    let press = c2 * (rho_ghost - c.rho0) - normal_force * len;
    let vg = slip.vel.map(|v| v / sums.a[0][0]);
    let wall_vel = match c.slip {
        SlipMode::FreeSlip => vg,
        _ => [0, 1, 2].map(|k| 2.0 * motion_vel[k] - vg[k]),
    };
    WallState {
        rho: c.rho0 + press / c2,
        active: true,
        tangent_vel: tangential(wall_vel),
    }
}

impl GhostSums {
    /// mDBC2's first-order density at the ghost node itself, when A is invertible
    /// (|det| ≥ [`DETERMINANT_LIMIT`]) and well conditioned (dp²·‖A‖∞·‖A⁻¹‖∞ ≤
    /// [`CONDITION_LIMIT`]).
    pub fn ghost_density(&self, dim: Dim, dp: f64) -> Option<f64> {
        let (a, idx) = self.used_matrix(dim);
        let n = idx.len();
        let inv = invert(a, n)?;
        let norm = |m: &[[f64; 4]; 4]| {
            (0..n)
                .map(|r| (0..n).map(|c| m[r][c].abs()).sum::<f64>())
                .fold(0.0, f64::max)
        };
        if dp * dp * norm(&a) * norm(&inv) > CONDITION_LIMIT {
            return None;
        }
        Some(
            idx.iter()
                .enumerate()
                .map(|(c, &ic)| inv[0][c] * self.rhs[ic])
                .sum(),
        )
    }
}

/// A fluid particle's sums of mDBC2's no-penetration correction (`NoPenetration=1`, DualSPHysics
/// 5.4's `ComputeNoPenVel`) over its boundary neighbours j, per axis: how many neighbours ask for
/// a correction and the sum of their velocity changes.
///
/// Neighbour j counts when it is within 1.25·dp, lies in the first two wall layers
/// (|n_j| < 1.75·dp, n_j = `BoundNor`, from the particle to the wall surface), and the fluid
/// particle lies below 0.75·|n_j| along n̂_j, i.e. it has crossed the wall surface. Then for each axis c with
/// |n̂_c| > 0.001·dp and dr_c·n̂_c < 0.75 (DualSPHysics compares these in metres), if the
/// particle moves into the wall relative to it (dv_c·n̂_c < 0, dv = v_i − v_motion,j), the
/// change −(3 − 4·max(|dr_c/n̂_c|, 0.25))·dv_c·n̂_c² is added and counted: for a particle near its
/// wall particle, −2·dv_c·n̂_c², which mirrors the normal velocity.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct NoPenSums {
    /// Σ of the velocity changes per axis.
    pub shift: [f64; 3],
    /// Neighbours counted per axis.
    pub count: [u32; 3],
}

impl NoPenSums {
    /// Adds boundary neighbour j with normal `n` (`BoundNor`), at dr = r_i − r_j, with the
    /// relative velocity `dv` = v_i − v_motion,j.
    #[inline]
    pub fn add(&mut self, n: [f64; 3], dr: [f64; 3], dv: [f64; 3], dp: f64) {
        let rr = (dr[0] * dr[0] + dr[1] * dr[1] + dr[2] * dr[2]).sqrt();
        let norm = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        if rr >= 1.25 * dp || norm == 0.0 || norm >= 1.75 * dp {
            return;
        }
        let u = n.map(|v| v / norm);
        let normal_dist = u[0] * dr[0] + u[1] * dr[1] + u[2] * dr[2];
        if normal_dist >= 0.75 * norm {
            return;
        }
        for c in 0..3 {
            if dr[c] * u[c] < 0.75 && u[c].abs() > 0.001 * dp && dv[c] * u[c] < 0.0 {
                let ratio = (dr[c] / u[c]).abs().max(0.25);
                let factor = 3.0 - 4.0 * ratio;
                self.count[c] += 1;
                self.shift[c] -= factor * dv[c] * u[c] * u[c];
            }
        }
    }

    /// The velocity change per axis (the mean over the counted neighbours; 0 where none
    /// counted, which leaves that axis to the normal update).
    pub fn correction(&self) -> [f64; 3] {
        [0, 1, 2].map(|c| {
            if self.count[c] > 0 {
                self.shift[c] / f64::from(self.count[c])
            } else {
                0.0
            }
        })
    }
}

/// The inverse of the leading n×n block of `a` by Gauss–Jordan elimination with partial
/// pivoting; `None` when |det| < [`DETERMINANT_LIMIT`].
fn invert(mut a: [[f64; 4]; 4], n: usize) -> Option<[[f64; 4]; 4]> {
    let mut inv = [[0.0; 4]; 4];
    for (k, row) in inv.iter_mut().enumerate().take(n) {
        row[k] = 1.0;
    }
    let mut det = 1.0;
    for col in 0..n {
        let pivot = (col..n).max_by(|&x, &y| a[x][col].abs().total_cmp(&a[y][col].abs()))?;
        if a[pivot][col] == 0.0 {
            return None;
        }
        if pivot != col {
            a.swap(pivot, col);
            inv.swap(pivot, col);
            det = -det;
        }
        let p = a[col][col];
        det *= p;
        for c in 0..n {
            a[col][c] /= p;
            inv[col][c] /= p;
        }
        for r in 0..n {
            if r != col {
                let f = a[r][col];
                for c in 0..n {
                    a[r][c] -= f * a[col][c];
                    inv[r][c] -= f * inv[col][c];
                }
            }
        }
    }
    (det.abs() >= DETERMINANT_LIMIT).then_some(inv)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::kernels::{Kernel, KernelKind};

    /// Sums at a ghost node over a regular lattice of spacing dp carrying the linear density
    /// ρ(r) = ρ0 + k·r and the uniform velocity `vel`, restricted to the half space z ≥ 0 (a wall
    /// below z = 0), with the mDBC2 sums.
    fn lattice_sums(
        dim: Dim,
        g: [f64; 3],
        k: [f64; 3],
        rho0: f64,
        vel: [f64; 3],
    ) -> (GhostSums, SlipSums) {
        let dp = 0.01;
        let h = 2.0 * dp;
        let kernel = Kernel::new(KernelKind::Wendland, dim, h);
        let mut s = GhostSums::default();
        let mut v = SlipSums::default();
        let ny = if dim == Dim::Two { 0 } else { 6 };
        for i in -6..=6 {
            for jy in -ny..=ny {
                for jz in 0..=8 {
                    let r = [i as f64 * dp, jy as f64 * dp, (jz as f64 + 0.5) * dp];
                    let dr = [g[0] - r[0], g[1] - r[1], g[2] - r[2]];
                    let d = (dr[0] * dr[0] + dr[1] * dr[1] + dr[2] * dr[2]).sqrt();
                    if d >= 2.0 * h || d < 1e-12 {
                        continue;
                    }
                    let rho = rho0 + k[0] * r[0] + k[1] * r[1] + k[2] * r[2];
                    let m = rho0 * dp.powi(if dim == Dim::Two { 2 } else { 3 });
                    let fac = kernel.grad_w_factor(d);
                    let fr = dr.map(|x| fac * x);
                    s.add(m, m / rho, kernel.w(d), fr, dr);
                    v.add(m / rho, kernel.w(d), fr, dr, vel);
                }
            }
        }
        (s, v)
    }

    #[test]
    fn a_linear_density_is_extrapolated_exactly_through_the_wall() {
        for dim in [Dim::Two, Dim::Three] {
            let k = [0.0, 0.0, -98.1];
            let g = [0.0, 0.0, 0.5 * 0.01];
            let (s, _) = lattice_sums(dim, g, k, 1000.0, [0.0; 3]);
            let dpos = [0.0, 0.0, -0.01];
            let rho = s.boundary_density(dim, dpos, 1000.0);
            let exact = 1000.0 + k[2] * (g[2] + dpos[2]);
            assert!(
                (rho - exact).abs() < 1e-6 * exact,
                "{dim:?}: {rho} against the exact {exact}"
            );
        }
    }

    fn wall_consts(dim: Dim, slip: SlipMode) -> WallConsts {
        WallConsts {
            dim,
            rho0: 1000.0,
            cs0: 20.0,
            dp: 0.01,
            gravity: [0.0, 0.0, -9.81],
            slip,
        }
    }

    #[test]
    fn mdbc2_clones_the_hydrostatic_pressure_onto_the_wall() {
        // A floor at z = 0, the particle at z = −dp/2, its ghost node at +dp/2; the fluid carries
        // the hydrostatic density ρ0 + ρ0·g·(H − z)/c0² of the linear equation of state.
        for dim in [Dim::Two, Dim::Three] {
            let c = wall_consts(dim, SlipMode::NoSlip);
            let k = [0.0, 0.0, -c.rho0 * 9.81 / (c.cs0 * c.cs0)];
            let g = [0.0, 0.0, 0.005];
            let (s, v) = lattice_sums(dim, g, k, c.rho0, [0.0; 3]);
            let w = wall_state(&s, &v, [0.0, 0.0, 0.01], [0.0; 3], [0.0; 3], &c);
            let exact = c.rho0 + k[2] * (-0.005);
            assert!(w.active, "{dim:?}: a submerged node is active");
            assert!(
                (w.rho - exact).abs() < 1e-6 * exact,
                "{dim:?}: {} against the hydrostatic {exact}",
                w.rho
            );
            // A wall accelerating upward at g doubles the gradient it sees.
            let up = wall_state(&s, &v, [0.0, 0.0, 0.01], [0.0; 3], [0.0, 0.0, 9.81], &c);
            let rho_ghost = c.rho0 + k[2] * 0.005;
            assert!(
                ((up.rho - rho_ghost) - 2.0 * (exact - rho_ghost)).abs() < 1e-6 * c.rho0,
                "{dim:?}: the wall's acceleration enters the cloned gradient"
            );
        }
    }

    #[test]
    fn mdbc2_mirrors_the_velocity_for_no_slip_and_copies_it_for_free_slip() {
        let dim = Dim::Two;
        let g = [0.0, 0.0, 0.005];
        let (s, v) = lattice_sums(dim, g, [0.0; 3], 1000.0, [0.3, 0.0, -0.1]);
        // The fluid moves along the wall at 0.3 m/s and towards it at 0.1 m/s.
        let ghost = [0.0, 0.0, 0.01];
        let motion = [0.05, 0.0, 0.0];
        let no = wall_state(
            &s,
            &v,
            ghost,
            motion,
            [0.0; 3],
            &wall_consts(dim, SlipMode::NoSlip),
        );
        let free = wall_state(
            &s,
            &v,
            ghost,
            motion,
            [0.0; 3],
            &wall_consts(dim, SlipMode::FreeSlip),
        );
        let close = |a: [f64; 3], b: [f64; 3]| (0..3).all(|k| (a[k] - b[k]).abs() < 1e-9);
        assert!(
            close(no.tangent_vel, [2.0 * 0.05 - 0.3, 0.0, 0.0]),
            "{:?}",
            no.tangent_vel
        );
        assert!(
            close(free.tangent_vel, [0.3, 0.0, 0.0]),
            "{:?}",
            free.tangent_vel
        );
    }

    #[test]
    fn mdbc2_switches_off_a_particle_whose_node_has_no_fluid() {
        let c = wall_consts(Dim::Three, SlipMode::NoSlip);
        let w = wall_state(
            &GhostSums::default(),
            &SlipSums::default(),
            [0.01, 0.0, 0.0],
            [0.2, 0.1, 0.3],
            [0.0; 3],
            &c,
        );
        assert!(!w.active);
        assert_eq!(w.rho, c.rho0);
        // The motion velocity without its normal (x) part.
        assert_eq!(w.tangent_vel, [0.0, 0.1, 0.3]);
    }

    #[test]
    fn mdbc2_falls_back_to_shepard_for_an_ill_conditioned_fit() {
        // One neighbour straight above the node: A is singular, the ghost density is Shepard's.
        let mut s = GhostSums::default();
        let mut v = SlipSums::default();
        let (vol, w, fr, dr) = (1e-4, 2.0, [0.0, 0.0, 100.0], [0.0, 0.0, -0.01]);
        s.add(0.1, vol, w, fr, dr);
        v.add(vol, w, fr, dr, [0.0; 3]);
        assert_eq!(s.ghost_density(Dim::Two, 0.01), None);
        let c = wall_consts(Dim::Two, SlipMode::FreeSlip);
        // Σ V W = 2e-4 < 0.1: max(ρ0, Shepard = 1000) cloned down by |ghost| = 0.01.
        let st = wall_state(&s, &v, [0.0, 0.0, 0.01], [0.0; 3], [0.0; 3], &c);
        let exact = c.rho0 + c.rho0 * 9.81 * 0.01 / (c.cs0 * c.cs0);
        assert!((st.rho - exact).abs() < 1e-9, "{} against {exact}", st.rho);
    }

    #[test]
    fn a_node_without_fluid_gets_rho0_and_a_degenerate_one_shepard() {
        let empty = GhostSums::default();
        assert_eq!(empty.boundary_density(Dim::Three, [0.0; 3], 1000.0), 1000.0);
        let mut one = GhostSums::default();
        one.add(1.0, 0.001, 2.0, [0.0; 3], [0.0; 3]);
        // One neighbour: A is singular, the Shepard value Σ m W / Σ V W = ρ_j remains.
        assert!((one.boundary_density(Dim::Two, [0.0; 3], 1.0) - 1000.0).abs() < 1e-9);
    }

    #[test]
    fn no_penetration_mirrors_the_normal_velocity_of_a_particle_past_the_wall() {
        let dp = 0.01;
        // A floor particle with its wall surface dp/2 above it.
        let n = [0.0, 0.0, 0.5 * dp];
        // A fluid particle 0.25 dp above the wall particle (past the surface), moving down at
        // 0.3 m/s and along x at 0.1 m/s.
        let mut s = NoPenSums::default();
        s.add(n, [0.1 * dp, 0.0, 0.25 * dp], [0.1, 0.0, -0.3], dp);
        assert_eq!(s.count, [0, 0, 1]);
        let dv = s.correction();
        assert_eq!(dv[0], 0.0, "no correction along the wall");
        assert!((dv[2] - 0.6).abs() < 1e-12, "−2·dv_z: {}", dv[2]);
        // The same particle moving away from the wall, one above the surface, one too far, and a
        // third-layer wall particle: nothing.
        for (n, dr, dv) in [
            (n, [0.0, 0.0, 0.25 * dp], [0.0, 0.0, 0.3]),
            (n, [0.0, 0.0, 0.6 * dp], [0.0, 0.0, -0.3]),
            (n, [0.0, 0.0, 1.3 * dp], [0.0, 0.0, -0.3]),
            (
                [0.0, 0.0, 2.5 * dp],
                [0.0, 0.0, 0.25 * dp],
                [0.0, 0.0, -0.3],
            ),
        ] {
            let mut s = NoPenSums::default();
            s.add(n, dr, dv, dp);
            assert_eq!(s.count, [0; 3], "n {n:?}, dr {dr:?}, dv {dv:?}");
        }
    }
}
