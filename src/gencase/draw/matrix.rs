//! The cumulative transform of the command program (`move`, `scale`, `rotate`, `rotateline`,
//! `matrixsave`/`matrixload`/`matrixreset`).
//!
//! Each transform command post-multiplies the current matrix (OpenGL style): after `move` then
//! `rotate`, a shape is rotated about the origin first and then moved. Shapes are written in
//! local coordinates and drawn at `M·p`.

use crate::case::commands::Xyz;

/// An affine transform: `p' = L·p + t` stored as three rows `[l0 l1 l2 t]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Affine(pub [[f64; 4]; 3]);

impl Default for Affine {
    fn default() -> Self {
        Affine::IDENTITY
    }
}

impl Affine {
    /// The identity.
    pub const IDENTITY: Affine = Affine([
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
    ]);

    /// A translation by `v`.
    pub fn translation(v: Xyz) -> Affine {
        let mut m = Affine::IDENTITY;
        for (r, row) in m.0.iter_mut().enumerate() {
            row[3] = v[r];
        }
        m
    }

    /// A scaling by `s` per axis.
    pub fn scaling(s: Xyz) -> Affine {
        let mut m = Affine::IDENTITY;
        for (r, row) in m.0.iter_mut().enumerate() {
            row[r] = s[r];
        }
        m
    }

    /// A rotation by `deg` degrees about `axis` through the origin (right hand rule).
    pub fn rotation(deg: f64, axis: Xyz) -> Affine {
        let n = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
        if n == 0.0 {
            return Affine::IDENTITY;
        }
        let [x, y, z] = [axis[0] / n, axis[1] / n, axis[2] / n];
        let (s, c) = deg.to_radians().sin_cos();
        let t = 1.0 - c;
        Affine([
            [t * x * x + c, t * x * y - s * z, t * x * z + s * y, 0.0],
            [t * x * y + s * z, t * y * y + c, t * y * z - s * x, 0.0],
            [t * x * z - s * y, t * y * z + s * x, t * z * z + c, 0.0],
        ])
    }

    /// `self · other` (other applied first).
    pub fn then_local(&self, other: &Affine) -> Affine {
        let a = &self.0;
        let b = &other.0;
        let mut out = [[0.0; 4]; 3];
        for (r, row) in out.iter_mut().enumerate() {
            for (c, cell) in row.iter_mut().enumerate() {
                let mut v: f64 = (0..3).map(|k| a[r][k] * b[k][c]).sum();
                if c == 3 {
                    v += a[r][3];
                }
                *cell = v;
            }
        }
        Affine(out)
    }

    /// The image of a point.
    pub fn apply(&self, p: Xyz) -> Xyz {
        std::array::from_fn(|r| {
            let m = &self.0[r];
            m[0] * p[0] + m[1] * p[1] + m[2] * p[2] + m[3]
        })
    }

    /// The length of the image of a unit step along local axis `k`: the matrix' scale along it.
    pub fn axis_scale(&self, k: usize) -> f64 {
        (0..3).map(|r| self.0[r][k].powi(2)).sum::<f64>().sqrt()
    }

    /// The inverse transform, or `None` when the linear part is singular (a zero scale).
    pub fn inverse(&self) -> Option<Affine> {
        let a = &self.0;
        let m = |r: usize, c: usize| a[r][c];
        let cof = |r: usize, c: usize| {
            let (r1, r2) = ((r + 1) % 3, (r + 2) % 3);
            let (c1, c2) = ((c + 1) % 3, (c + 2) % 3);
            m(r1, c1) * m(r2, c2) - m(r1, c2) * m(r2, c1)
        };
        let det: f64 = (0..3).map(|c| m(0, c) * cof(0, c)).sum();
        if det == 0.0 || !det.is_finite() {
            return None;
        }
        let mut out = [[0.0; 4]; 3];
        for (r, row) in out.iter_mut().enumerate() {
            for (c, cell) in row.iter_mut().take(3).enumerate() {
                *cell = cof(c, r) / det;
            }
        }
        for row in out.iter_mut() {
            row[3] = -(0..3).map(|k| row[k] * a[k][3]).sum::<f64>();
        }
        Some(Affine(out))
    }

    /// Whether the linear part is diagonal (translations and scalings only), so boxes stay
    /// axis-aligned.
    pub fn is_axis_aligned(&self) -> bool {
        (0..3).all(|r| (0..3).all(|c| r == c || self.0[r][c] == 0.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_inverse_undoes_a_rotated_scaled_move() {
        let m = Affine::translation([1.0, -2.0, 0.5])
            .then_local(&Affine::rotation(30.0, [1.0, 2.0, 3.0]))
            .then_local(&Affine::scaling([2.0, 0.5, -1.5]));
        let inv = m.inverse().expect("invertible");
        for p in [[0.3, -0.7, 2.0], [0.0; 3], [-5.0, 4.0, 1.0]] {
            let back = inv.apply(m.apply(p));
            assert!(
                (0..3).all(|k| (back[k] - p[k]).abs() < 1e-12),
                "{p:?} → {back:?}"
            );
        }
        assert!((m.axis_scale(0) - 2.0).abs() < 1e-12);
        assert!((m.axis_scale(2) - 1.5).abs() < 1e-12);
        assert_eq!(Affine::scaling([1.0, 0.0, 1.0]).inverse(), None);
    }

    #[test]
    fn post_multiplies_like_opengl() {
        let m = Affine::translation([1.0, 0.0, 0.0])
            .then_local(&Affine::rotation(90.0, [0.0, 0.0, 1.0]));
        let p = m.apply([1.0, 0.0, 0.0]);
        assert!(
            (p[0] - 1.0).abs() < 1e-12 && (p[1] - 1.0).abs() < 1e-12,
            "{p:?}"
        );
        assert!(!m.is_axis_aligned());
        let s = Affine::translation([1.0, 2.0, 3.0]).then_local(&Affine::scaling([2.0, 2.0, 2.0]));
        assert_eq!(s.apply([1.0, 1.0, 1.0]), [3.0, 4.0, 5.0]);
        assert!(s.is_axis_aligned());
    }
}
