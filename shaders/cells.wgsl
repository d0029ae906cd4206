// The neighbour search over the cell grid (composed after common.wgsl into the modules that
// visit neighbours: forces, mdbc, shifting_adv, each declaring `starts`), the twin of
// CellGrid::for_neighbour_ranges in src/solver/grid.rs.

// The x, y, z bounds of the neighbour cells of the cell of p (CellGrid::for_neighbour_ranges),
// and p, from which row() cuts each column to the cells the support reaches.
struct Around {
    lo: vec3<u32>,
    hi: vec3<u32>,
    p: vec3<f32>,
}

fn around(p: vec3<f32>) -> Around {
    let c = cell_coords(p);
    let lo = c - min(c, vec3<u32>(P.reach));
    let hi = min(c + vec3<u32>(P.reach), vec3<u32>(P.nx - 1u, P.ny - 1u, P.nz - 1u));
    return Around(lo, hi, p);
}

// The gap from coordinate v to cell k of an axis of n cells of side `cell` (0 inside it); the
// first and last cells reach to infinity, since positions beyond the grid are clamped into them.
fn cell_gap(v: f32, k: u32, n: u32, cell: f32) -> f32 {
    var gap = 0.0;
    if k > 0u {
        gap = max(gap, f32(k) * cell - v);
    }
    if k + 1u < n {
        gap = max(gap, v - f32(k + 1u) * cell);
    }
    return gap;
}

// The particle range [b, e) of column (x, y) of `r` in the key block at `base` (0 boundaries,
// P.ncells fluid), its z cells cut to those within the support of r.p
// (CellGrid::for_neighbour_ranges): the column's horizontal gap d leaves a half-height
// sqrt(support² − d²), widened by 1e-5 of the support against rounding. Empty (0, 0) when the
// column lies beyond the support.
fn row(r: Around, x: u32, y: u32, base: u32) -> vec2<u32> {
    let cell = 1.0 / P.inv_cell;
    let gx = cell_gap(r.p.x, x, P.nx, cell);
    var gy = 0.0;
    if P.two_d == 0u {
        gy = cell_gap(r.p.y, y, P.ny, cell);
    }
    let d2 = gx * gx + gy * gy;
    let reach = sqrt(P.support2) * 1.00001;
    if d2 >= reach * reach {
        return vec2<u32>(0u, 0u);
    }
    let s = sqrt(reach * reach - d2);
    let top = f32(P.nz - 1u);
    let zlo = max(r.lo.z, u32(clamp(floor((r.p.z - s) * P.inv_cell), 0.0, top)));
    let zhi = min(r.hi.z, u32(clamp(floor((r.p.z + s) * P.inv_cell), 0.0, top)));
    if zlo > zhi {
        return vec2<u32>(0u, 0u);
    }
    return vec2<u32>(
        starts[base + cell_key(vec3<u32>(x, y, zlo))],
        starts[base + cell_key(vec3<u32>(x, y, zhi)) + 1u],
    );
}
