//! The gauge VTK files, as DualSPHysics 5.4's `JGaugeSystem::SaveVtkInitPoints` and the
//! `SaveVtkResult` of each `JGaugeItem` write them (legacy point clouds, [`crate::io::vtk`]):
//!
//! - `CfgGauge_InitPoints.vtk` in the output directory, once at the start, for every gauge
//!   whatever its `savevtkpart`: the points that define each gauge with `Idx` (the gauge's
//!   order, `unsigned_int`), `Type` (0 Vel, 1 SWL, 2 MaxZ, 3 Mesh, 4 Force, `unsigned_int`) and
//!   `Out` (1 outside the domain `[MapPosMin, MapPosMax)`, y not checked in 2D, as the gauges'
//!   own domain test; `unsigned_char`). Vel: its point; SWL: its check points;
//!   MaxZ: point0 upwards to point0 + height in steps of about half a cell (the cell taken as
//!   the kernel size 2h, DualSPHysics' default cell mode); Force: the centre of the bounding box
//!   of the mkbound particles at the start.
//! - `gaugesvtks/Gauges{Vel|SWL|MaxZ|Force}_<name>_XXXX.vtk` at every PART XXXX of a gauge with
//!   `savevtkpart` on, holding its last measurement as one point: Vel — the point with `Vel`;
//!   SWL — the surface point; MaxZ — (point0.x, point0.y, zmax) with `Height` = zmax − point0.z;
//!   Force — the mkbound centre with `Force`.

use std::path::Path;

use crate::io::vtk::{write_points_file, Field, FieldData, PointCloud};

use super::measure::{Measure, Reading};
use super::row::type_name;

/// The folder of the per-PART gauge VTK files, in the output directory.
pub const DIR: &str = "gaugesvtks";

/// The file of the initial gauge points, in the output directory.
pub const INIT_POINTS: &str = "CfgGauge_InitPoints.vtk";

/// The per-PART VTK file name of gauge `name` at PART `cpart` (in [`DIR`]).
pub fn file_name(m: &Measure, name: &str, cpart: u32) -> String {
    format!("Gauges{}_{name}_{cpart:04}.vtk", type_name(m))
}

/// DualSPHysics' `TpGauge` value of a gauge (the `Type` of the initial points).
fn type_code(m: &Measure) -> u32 {
    match m {
        Measure::Velocity { .. } => 0,
        Measure::Swl { .. } => 1,
        Measure::MaxZ { .. } => 2,
        Measure::Force { .. } => 4,
    }
}

fn f32x3(p: [f64; 3]) -> [f32; 3] {
    p.map(|x| x as f32)
}

/// The points defining gauge `m` (`center`: a force gauge's mkbound centre; `cell`: the cell
/// size for MaxZ's spacing).
pub fn definition_points(m: &Measure, center: [f64; 3], cell: f64) -> Vec<[f64; 3]> {
    match m {
        Measure::Velocity { point } => vec![*point],
        Measure::Swl {
            point0,
            step,
            steps,
            ..
        } => (0..=*steps)
            .map(|k| [0, 1, 2].map(|c| point0[c] + step[c] * k as f64))
            .collect(),
        Measure::MaxZ { point0, height, .. } => {
            let dp0 = cell / 2.0;
            let mut n = (height / dp0).floor().max(0.0) as usize;
            if height - dp0 * n as f64 >= 0.1 * dp0 {
                n += 1;
            }
            let n = n.max(1);
            let dz = height / n as f64;
            (0..=n)
                .map(|k| [point0[0], point0[1], point0[2] + dz * k as f64])
                .collect()
        }
        Measure::Force { .. } => vec![center],
    }
}

/// One gauge of the initial points: its measure and force centre.
pub struct InitGauge<'a> {
    /// The measurement.
    pub measure: &'a Measure,
    /// A force gauge's mkbound centre (unused by the others).
    pub center: [f64; 3],
}

/// The domain `[min, max)` the initial points are checked against (`planar`: y not checked).
#[derive(Debug, Clone, Copy)]
pub struct Domain {
    /// Lower corner [m].
    pub min: [f64; 3],
    /// Upper corner [m] (excluded).
    pub max: [f64; 3],
    /// A 2D case.
    pub planar: bool,
}

/// The point cloud of `CfgGauge_InitPoints.vtk` for `gauges` in domain `d`.
pub fn init_points(gauges: &[InitGauge], cell: f64, d: Domain) -> PointCloud {
    let (mut points, mut idx, mut ty, mut out) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (i, g) in gauges.iter().enumerate() {
        for p in definition_points(g.measure, g.center, cell) {
            let p = f32x3(p);
            let inside = (0..3)
                .filter(|&c| !(d.planar && c == 1))
                .all(|c| f64::from(p[c]) >= d.min[c] && f64::from(p[c]) < d.max[c]);
            points.push(p);
            idx.push(i as u32);
            ty.push(type_code(g.measure));
            out.push(u8::from(!inside));
        }
    }
    PointCloud {
        points,
        fields: vec![
            field("Idx", FieldData::Uint(idx)),
            field("Type", FieldData::Uint(ty)),
            field("Out", FieldData::Uchar(out)),
        ],
    }
}

fn field(name: &str, data: FieldData) -> Field {
    Field {
        name: name.into(),
        data,
    }
}

/// The one-point cloud of a gauge's reading `r` (`center`: a force gauge's mkbound centre).
pub fn reading_cloud(r: &Reading, center: [f64; 3]) -> PointCloud {
    let (point, fields) = match r {
        Reading::Velocity { vel, point } => (
            *point,
            vec![field("Vel", FieldData::Float3(vec![f32x3(*vel)]))],
        ),
        Reading::Swl { surface, .. } => (*surface, Vec::new()),
        Reading::MaxZ { zmax, point0 } => {
            // DualSPHysics stores zmax and point0 as floats and subtracts them in float.
            let (z, z0) = (*zmax as f32, point0[2] as f32);
            (
                [point0[0], point0[1], f64::from(z)],
                vec![field("Height", FieldData::Float(vec![z - z0]))],
            )
        }
        Reading::Force { force } => (
            center,
            vec![field("Force", FieldData::Float3(vec![f32x3(*force)]))],
        ),
    };
    PointCloud {
        points: vec![f32x3(point)],
        fields,
    }
}

/// Writes `cloud` to `path` atomically, creating its folder.
pub fn write(path: &Path, cloud: &PointCloud) -> anyhow::Result<()> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)
            .map_err(|e| anyhow::anyhow!("creating {}: {e}", dir.display()))?;
    }
    write_points_file(path, cloud)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn maxz_definition_points_are_half_cell_apart() {
        let m = Measure::MaxZ {
            point0: [0.1, 0.0, 0.0],
            height: 0.35,
            distlimit: 0.01,
        };
        // cell 0.04 → dp0 0.02: 17 whole steps, the 0.01 left is ≥ 0.1·dp0 → 18 steps.
        let p = definition_points(&m, [0.0; 3], 0.04);
        assert_eq!(p.len(), 19);
        assert_eq!(p[0], [0.1, 0.0, 0.0]);
        assert!((p[18][2] - 0.35).abs() < 1e-12);
    }

    #[test]
    fn part_file_names_carry_the_part_number() {
        let m = Measure::Velocity { point: [0.0; 3] };
        assert_eq!(file_name(&m, "V1", 7), "GaugesVel_V1_0007.vtk");
    }
}
