//! Spatial (6-D) vectors in world coordinates about the world origin:
//! motions `(ω, v)` and forces `(n, f)`, angular part first. A motion and a
//! force pair by the plain dot product `ω·n + v·f`.

use manip_kinematics::Vec3;
use nalgebra::{Matrix3, Matrix6, Vector6};

/// A spatial motion or force, angular part in rows 0..3.
pub(crate) type Spatial = Vector6<f64>;

#[inline]
pub(crate) fn spatial(angular: Vec3, linear: Vec3) -> Spatial {
    Vector6::new(
        angular.x, angular.y, angular.z, linear.x, linear.y, linear.z,
    )
}

#[inline]
pub(crate) fn angular(x: &Spatial) -> Vec3 {
    Vec3::new(x[0], x[1], x[2])
}

#[inline]
pub(crate) fn linear(x: &Spatial) -> Vec3 {
    Vec3::new(x[3], x[4], x[5])
}

/// `a × b` of two motions: `(ω_a × ω_b, ω_a × v_b + v_a × ω_b)`.
#[inline]
pub(crate) fn cross_motion(a: &Spatial, b: &Spatial) -> Spatial {
    let (wa, va, wb, vb) = (angular(a), linear(a), angular(b), linear(b));
    spatial(wa.cross(&wb), wa.cross(&vb) + va.cross(&wb))
}

/// `a ×* f` of a motion and a force: `(ω × n + v × f, ω × f)`.
#[inline]
pub(crate) fn cross_force(a: &Spatial, f: &Spatial) -> Spatial {
    let (w, v, n, fl) = (angular(a), linear(a), angular(f), linear(f));
    spatial(w.cross(&n) + v.cross(&fl), w.cross(&fl))
}

/// The skew matrix `[x]×` with `[x]× y = x × y`.
#[inline]
pub(crate) fn skew(x: &Vec3) -> Matrix3<f64> {
    Matrix3::new(0.0, -x.z, x.y, x.z, 0.0, -x.x, -x.y, x.x, 0.0)
}

/// The matrix of `m ↦ a × m` on motions.
/// (The definitions the block forms are tested against.)
#[cfg(test)]
pub(crate) fn cross_motion_matrix(a: &Spatial) -> Matrix6<f64> {
    let (w, v) = (skew(&angular(a)), skew(&linear(a)));
    let mut out = Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&w);
    out.fixed_view_mut::<3, 3>(3, 0).copy_from(&v);
    out.fixed_view_mut::<3, 3>(3, 3).copy_from(&w);
    out
}

/// The matrix of `f ↦ a ×* f` on forces (`−(a×)ᵀ`).
/// (The definitions the block forms are tested against.)
#[cfg(test)]
pub(crate) fn cross_force_matrix(a: &Spatial) -> Matrix6<f64> {
    let (w, v) = (skew(&angular(a)), skew(&linear(a)));
    let mut out = Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&w);
    out.fixed_view_mut::<3, 3>(0, 3).copy_from(&v);
    out.fixed_view_mut::<3, 3>(3, 3).copy_from(&w);
    out
}

/// The matrix of `m ↦ m ×* f` on motions, for a fixed force `f`.
/// (The definitions the block forms are tested against.)
#[cfg(test)]
pub(crate) fn force_cross_matrix(f: &Spatial) -> Matrix6<f64> {
    let (n, fl) = (skew(&angular(f)), skew(&linear(f)));
    let mut out = Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&(-n));
    out.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-fl));
    out.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-fl));
    out
}

/// The spatial inertia of a rigid body (or of several) about the world
/// origin: mass `m`, first moment `h = m c` and rotational inertia `I_o`
/// about the origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SpatialInertia {
    pub mass: f64,
    pub first_moment: Vec3,
    pub rotational: Matrix3<f64>,
}

impl SpatialInertia {
    pub const ZERO: SpatialInertia = SpatialInertia {
        mass: 0.0,
        first_moment: Vec3::new(0.0, 0.0, 0.0),
        rotational: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };

    /// The momentum `I m`: `(I_o ω + h × v, m v − h × ω)`.
    #[inline]
    pub fn apply(&self, m: &Spatial) -> Spatial {
        let (w, v) = (angular(m), linear(m));
        let h = self.first_moment;
        spatial(
            self.rotational * w + h.cross(&v),
            self.mass * v - h.cross(&w),
        )
    }

    /// The force `I (0, a)` of a pure linear acceleration `a` (gravity).
    #[inline]
    pub fn apply_linear(&self, a: &Vec3) -> Spatial {
        spatial(self.first_moment.cross(a), self.mass * a)
    }

    #[inline]
    pub fn add(&mut self, other: &SpatialInertia) {
        self.mass += other.mass;
        self.first_moment += other.first_moment;
        self.rotational += other.rotational;
    }

    /// The symmetric 6 × 6 matrix `[[I_o, [h]×], [−[h]×, m 1]]`.
    pub fn matrix(&self) -> Matrix6<f64> {
        let h = skew(&self.first_moment);
        let mut out = Matrix6::zeros();
        out.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rotational);
        out.fixed_view_mut::<3, 3>(0, 3).copy_from(&h);
        out.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-h));
        out.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&Matrix3::from_diagonal_element(self.mass));
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> (Spatial, Spatial, Spatial) {
        let a = Spatial::from_column_slice(&[0.3, -1.2, 0.7, 2.0, 0.1, -0.4]);
        let b = Spatial::from_column_slice(&[-0.5, 0.8, 1.1, -0.3, 0.9, 0.2]);
        let f = Spatial::from_column_slice(&[1.5, -0.2, 0.6, 0.4, -1.1, 0.8]);
        (a, b, f)
    }

    #[test]
    fn matrices_match_the_vector_operations() {
        let (a, b, f) = sample();
        assert!((cross_motion_matrix(&a) * b - cross_motion(&a, &b)).norm() < 1e-15);
        assert!((cross_force_matrix(&a) * f - cross_force(&a, &f)).norm() < 1e-15);
        assert!((force_cross_matrix(&f) * a - cross_force(&a, &f)).norm() < 1e-15);
        assert!((cross_force_matrix(&a) + cross_motion_matrix(&a).transpose()).norm() < 1e-15);
        let inertia = SpatialInertia {
            mass: 2.0,
            first_moment: Vec3::new(0.2, -0.4, 0.6),
            rotational: Matrix3::new(0.9, 0.1, -0.05, 0.1, 1.2, 0.02, -0.05, 0.02, 0.7),
        };
        assert!((inertia.matrix() * a - inertia.apply(&a)).norm() < 1e-15);
        let m = inertia.matrix();
        assert!((m - m.transpose()).norm() == 0.0);
    }

    #[test]
    fn power_of_a_force_is_invariant_under_cross_products() {
        // (a × b)·f = −b·(a ×* f): the duality the algorithms rely on.
        let (a, b, f) = sample();
        let lhs = cross_motion(&a, &b).dot(&f);
        let rhs = -b.dot(&cross_force(&a, &f));
        assert!((lhs - rhs).abs() < 1e-14);
    }
}

/// The 6 × 6 matrices `B = ½ (v×* I − I v× + (I v)×̄)` (the Coriolis
/// factor of one body) and `İ = v×* I − I v×`, in their block form. With
/// `v = (ω, u)`, `I v = (n, f)`, `X = [ω]× I_o` and
/// `Q = X + Xᵀ − (h uᵀ + u hᵀ) + 2 (u·h) 1`:
/// `B = [[½ (Q − [n]×), 0], [−[f]×, 0]]`, `İ = [[Q, [f]×], [−[f]×, 0]]`.
/// Sums of bodies add block by block.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct InertiaRates {
    /// `Q` (symmetric).
    pub q: Matrix3<f64>,
    /// `[n]×`'s vector `n`, the angular momentum.
    pub n: Vec3,
    /// `f`, the linear momentum.
    pub f: Vec3,
}

impl InertiaRates {
    pub const ZERO: InertiaRates = InertiaRates {
        q: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        n: Vec3::new(0.0, 0.0, 0.0),
        f: Vec3::new(0.0, 0.0, 0.0),
    };

    /// The rates of `inertia` moving with velocity `v`.
    pub fn new(inertia: &SpatialInertia, v: &Spatial) -> InertiaRates {
        let (w, u) = (angular(v), linear(v));
        let h = inertia.first_moment;
        let x = skew(&w) * inertia.rotational;
        let uh = u.dot(&h);
        let q = x + x.transpose() - (h * u.transpose() + u * h.transpose())
            + Matrix3::from_diagonal_element(2.0 * uh);
        let momentum = inertia.apply(v);
        InertiaRates {
            q,
            n: angular(&momentum),
            f: linear(&momentum),
        }
    }

    #[inline]
    pub fn add(&mut self, other: &InertiaRates) {
        self.q += other.q;
        self.n += other.n;
        self.f += other.f;
    }

    /// `B m`.
    #[inline]
    pub fn coriolis_apply(&self, m: &Spatial) -> Spatial {
        let a = angular(m);
        spatial(0.5 * (self.q * a - self.n.cross(&a)), -self.f.cross(&a))
    }

    /// `Bᵀ m` (no linear part).
    #[inline]
    pub fn coriolis_transpose_apply(&self, m: &Spatial) -> Spatial {
        let (a, l) = (angular(m), linear(m));
        spatial(
            0.5 * (self.q * a + self.n.cross(&a)) + self.f.cross(&l),
            Vec3::zeros(),
        )
    }

    /// `İ m`.
    #[inline]
    pub fn rate_apply(&self, m: &Spatial) -> Spatial {
        let (a, l) = (angular(m), linear(m));
        spatial(self.q * a + self.f.cross(&l), -self.f.cross(&a))
    }
}

#[cfg(test)]
mod rate_tests {
    use super::*;

    #[test]
    fn block_forms_equal_the_matrix_definitions() {
        let inertia = SpatialInertia {
            mass: 2.0,
            first_moment: Vec3::new(0.2, -0.4, 0.6),
            rotational: Matrix3::new(0.9, 0.1, -0.05, 0.1, 1.2, 0.02, -0.05, 0.02, 0.7),
        };
        let v = Spatial::from_column_slice(&[0.3, -1.2, 0.7, 2.0, 0.1, -0.4]);
        let m = Spatial::from_column_slice(&[-0.5, 0.8, 1.1, -0.3, 0.9, 0.2]);
        let matrix = inertia.matrix();
        let rate = cross_force_matrix(&v) * matrix - matrix * cross_motion_matrix(&v);
        let b = 0.5 * (rate + force_cross_matrix(&inertia.apply(&v)));
        let blocks = InertiaRates::new(&inertia, &v);
        assert!((blocks.coriolis_apply(&m) - b * m).norm() < 1e-14);
        assert!((blocks.coriolis_transpose_apply(&m) - b.transpose() * m).norm() < 1e-14);
        assert!((blocks.rate_apply(&m) - rate * m).norm() < 1e-14);
    }
}
