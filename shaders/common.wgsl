// Shared by the particle kernels (grid, forces, reduce, integrate, bodies): the run's constants,
// the linear index of a 2D dispatch and the cell grid of src/solver/grid.rs.
//
// Positions are f32 relative to the domain origin (the grid's corner), so the cell of a
// particle is floor(p / 2h) with no large offset in the subtraction.

// Threads per workgroup of every particle kernel.
const WG: u32 = 128u;

// The ∇·r of a particle whose shift a boundary neighbour cancelled (ShiftSums::cancelled).
const SHIFT_CANCELLED: f32 = -3.0e38;

// The constants of a run (GpuParams in src/backend/gpu/mod.rs, field for field).
struct Params {
    n: u32,
    nb: u32,
    ncells: u32,
    nx: u32,
    ny: u32,
    nz: u32,
    two_d: u32,
    nbody_ids: u32,
    inv_cell: f32,
    support2: f32,
    eta2: f32,
    mass_bound: f32,
    mass_fluid: f32,
    visc_fluid: f32,
    visc_bound: f32,
    nu_fluid: f32,
    ddt_2h_cs0: f32,
    ddt_h_cs0: f32,
    rho0: f32,
    inv_gamma: f32,
    gz: f32,
    inv_wdp: f32,
    b_tait: f32,
    gamma: f32,
    k_inv_h: f32,
    k_a: f32,
    k_b: f32,
    move_lim: f32,
    rhop_min: f32,
    rhop_max: f32,
    sps_smag: f32,
    sps_blin: f32,
    reach: u32,
    pad0: u32,
    pad1: u32,
    pad2: u32,
    gravity: vec4<f32>,
    domain_hi: vec4<f32>,
    // Per periodic axis (solver::periodic): the shift of a particle leaving through the upper
    // side in xyz, the kernel support in w; and (lower side, upper side, axis, 0).
    peri_inc: array<vec4<f32>, 3>,
    peri_range: array<vec4<f32>, 3>,
}

// The number of periodic axes of the run: with 0 the image loops of the neighbour passes
// collapse to the particle itself.
override PERI: u32 = 0u;

@group(0) @binding(0) var<uniform> P: Params;

// The particle (or cell) index of a thread in a dispatch of (x, y) workgroups.
fn linear_index(wid: vec3<u32>, nwg: vec3<u32>, lid: u32) -> u32 {
    return (wid.x + wid.y * nwg.x) * WG + lid;
}

// CellGrid::coords: the cell of a position, clamped into the grid (y is 0 in 2D: ny = 1).
fn cell_coords(p: vec3<f32>) -> vec3<u32> {
    let hi = vec3<f32>(f32(P.nx - 1u), f32(P.ny - 1u), f32(P.nz - 1u));
    let v = clamp(floor(p * P.inv_cell), vec3<f32>(0.0), hi);
    return min(vec3<u32>(v), vec3<u32>(P.nx - 1u, P.ny - 1u, P.nz - 1u));
}

// CellGrid::key: z fastest.
fn cell_key(c: vec3<u32>) -> u32 {
    return (c.x * P.ny + c.y) * P.nz + c.z;
}

// -1 when p lies within the support of the lower side of periodic axis a, +1 of its upper side,
// 0 otherwise (the tests of Periodic::images).
fn seam_side(p: vec3<f32>, a: u32) -> f32 {
    let r = P.peri_range[a];
    let v = p[u32(r.z)];
    let reach = P.peri_inc[a].w;
    if v > r.y - reach {
        return 1.0;
    }
    if v < r.x + reach {
        return -1.0;
    }
    return 0.0;
}

// How many positions a particle at p searches neighbours from (Periodic::images' count).
fn image_count(p: vec3<f32>) -> u32 {
    var n = 1u;
    for (var a = 0u; a < PERI; a++) {
        if seam_side(p, a) != 0.0 {
            n *= 2u;
        }
    }
    return n;
}

// Image k of p in Periodic::images' order: bit b of k shifts across the b-th seam p is near.
fn image(p: vec3<f32>, k: u32) -> vec3<f32> {
    var q = p;
    var bit = 0u;
    for (var a = 0u; a < PERI; a++) {
        let s = seam_side(p, a);
        if s != 0.0 {
            if ((k >> bit) & 1u) == 1u {
                q += s * P.peri_inc[a].xyz;
            }
            bit += 1u;
        }
    }
    return q;
}

// Periodic::wrap: a position that left through a periodic side comes back in.
fn periodic_wrap(p: vec3<f32>) -> vec3<f32> {
    var q = p;
    for (var a = 0u; a < PERI; a++) {
        let r = P.peri_range[a];
        let v = q[u32(r.z)];
        if v >= r.y {
            q += P.peri_inc[a].xyz;
        } else if v < r.x {
            q -= P.peri_inc[a].xyz;
        }
    }
    return q;
}

// Whether axis k (0 x, 1 y, 2 z) is periodic.
fn is_periodic(k: u32) -> bool {
    for (var a = 0u; a < PERI; a++) {
        if u32(P.peri_range[a].z) == k {
            return true;
        }
    }
    return false;
}
