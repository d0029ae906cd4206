//! `redraw`, `redrawbox`, `redrawnear` and `redrawnearbox`: repaint nodes with the current mk.
//!
//! `redraw` repaints every node, void ones included, or with `mkfluid`/`mkbound` only the
//! fluid/boundary nodes of that mk, with the current mk (void included: `<setmkvoid/><redraw/>`
//! erases everything drawn so far). Evidence: CaseWavesFrCylinder draws its "actual" geometry
//! at dp/2 for the shapes, then `setmkvoid` + `redraw` before the particle geometry; GenCase's
//! counts have none of those nodes. RedrawComplex (GenCase4 v4.0 with its `cellsout` files)
//! starts with `setmkbound` + `redraw` on an empty lattice, and its first `MkCells` file holds
//! one boundary rectangle covering the whole domain: the void nodes are repainted too.
//!
//! `redrawbox` and `redrawnearbox` do the same as `redraw` and `redrawnear` on the nodes of a
//! box only (for `redrawnearbox`: the target nodes repainted must be in the box; the border
//! nodes may lie anywhere). The box's node range is `fillbox`'s ([`super::fill::Region::of_box`]):
//! its bounds snapped like `drawbox`'s, without the border nodes under `setboxlimitmode`
//! `inner` (the default). Applying `setboxlimitmode` to these boxes is deltasph's choice: the
//! only cases that use them (RedrawComplex, RedrawComplexPeriodic) have boxes whose border
//! nodes lie away from the letters they repaint, so they do not separate `inner` from `full`.
//! RedrawComplex's `MkCells` files (GenCase's lattice after each stage) match ours node for
//! node, the `redrawbox` and `redrawnearbox` stages included, and its per-mk counts are those of
//! its processed `<particles>` (`tests/gencase_redraw.rs`).
//!
//! `redrawnear` repaints the nodes of one type that touch nodes of another. Rules (checked
//! against GenCase v5.0 counts):
//! - A pass repaints, with the current mk, every node of type `targettp` (and mk `targetmk`
//!   when given) that has one of its 26 neighbours (8 in 2D: faces, edges and corners) of type
//!   `bordertp` (and mk `bordermk` when given); the neighbours are read before the pass, so a
//!   pass grows one layer. `times` runs that many passes. Evidence: CaseSurfaceTension_LiquidGas
//!   (2D) fills a box of 401 × 401 nodes with fluid, then `redrawnear targettp="void"
//!   bordertp="fluid"` and `times="3" … bordertp="bound"` give GenCase's 6480 boundary nodes
//!   = the four square rings 1608 + 1616 + 1624 + 1632 (face neighbours only would leave out
//!   the corners).
//! - `<dirfilter>` (deltasph's choice: GenCase's documentation only shows the keywords) keeps
//!   only the face neighbours on the named sides of the border node: a target node is repainted
//!   only when it is the border node's neighbour one node towards one of the filter's faces
//!   (`bottom` = −z, `top` = +z, `left` = −x, `right` = +x, `front` = −y, `back` = +y). So
//!   `<dirfilter>bottom</dirfilter>` with `times="3"` thickens a sea bed by three nodes straight
//!   down, as the bathymetry corpus cases ask; diagonal neighbours are left out because on a
//!   slope steeper than 1 they would climb above the bed.

use super::fill::Region;
use super::Painter;
use crate::case::commands::{Faces, MkOverride, NodeType, RedrawNear};

/// Whether `sel` (the `mkfluid`/`mkbound` of `redraw` or `cellsout`) selects a node of type
/// `t` and mk `mk`: every node without them, else the fluid or boundary nodes of that mk.
pub(super) fn selects(sel: &MkOverride, t: NodeType, mk: u16) -> bool {
    match (t, sel.mkfluid, sel.mkbound) {
        (_, None, None) => true,
        (NodeType::Void, ..) => false,
        (NodeType::Fluid, f, _) => f == Some(u32::from(mk)),
        (NodeType::Bound, _, b) => b == Some(u32::from(mk)),
    }
}

/// Runs `redraw` (`region` = `None`) or `redrawbox` with the painter's paint: every node `sel`
/// selects in the region is repainted.
pub(super) fn redraw(p: &mut Painter<'_>, sel: &MkOverride, region: Option<&Region>) {
    for idx in 0..p.lat.len() {
        if selects(sel, p.lat.node_type(idx), p.lat.mk(idx))
            && region.is_none_or(|r| r.contains(p.lat, p.lat.node(idx)))
        {
            p.paint_index(idx);
        }
    }
}

/// Runs `redrawnear` (`region` = `None`) or `redrawnearbox` `r` with the painter's paint: only
/// target nodes in the region are repainted.
pub(super) fn redraw_near(p: &mut Painter<'_>, r: &RedrawNear, region: Option<&Region>) {
    let d = p.lat.dims;
    let matches = |lat: &crate::gencase::lattice::Lattice, idx: usize, t, mk: Option<u32>| {
        lat.node_type(idx) == t && mk.is_none_or(|m| u32::from(lat.mk(idx)) == m)
    };
    for _ in 0..r.times {
        let mut hits = Vec::new();
        for idx in 0..p.lat.len() {
            if !matches(p.lat, idx, r.border, r.bordermk) {
                continue;
            }
            let n = p.lat.node(idx);
            let range = |a: usize| n[a].saturating_sub(1)..=(n[a] + 1).min(d[a] - 1);
            for i in range(0) {
                for j in range(1) {
                    for k in range(2) {
                        let q = p.lat.index([i, j, k]);
                        let toward = toward_filter(r.dirfilter, n, [i, j, k]);
                        let inside = region.is_none_or(|g| g.contains(p.lat, [i, j, k]));
                        if q != idx && toward && inside && matches(p.lat, q, r.target, r.targetmk) {
                            hits.push(q);
                        }
                    }
                }
            }
        }
        for idx in hits {
            p.paint_index(idx);
        }
    }
}

/// Whether the neighbour `to` of border node `from` passes `filter` (`None`: every neighbour):
/// it must be the face neighbour towards one of the filter's faces.
fn toward_filter(filter: Option<Faces>, from: [usize; 3], to: [usize; 3]) -> bool {
    let Some(f) = filter else {
        return true;
    };
    let moved: Vec<usize> = (0..3).filter(|&a| to[a] != from[a]).collect();
    let [a] = moved[..] else {
        return false;
    };
    let (lo, hi) = [
        (Faces::LEFT, Faces::RIGHT),
        (Faces::FRONT, Faces::BACK),
        (Faces::BOTTOM, Faces::TOP),
    ][a];
    (f.contains(lo) && to[a] < from[a]) || (f.contains(hi) && to[a] > from[a])
}
