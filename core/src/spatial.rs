//! Spatial algebra on fixed-size nalgebra types (Featherstone, *Rigid Body Dynamics Algorithms*, ch. 2).
//!
//! Conventions (those of Pinocchio): a [`Motion`] is `[v; ω]` with the linear part first, a [`Force`] is
//! `[f; n]`; both are expressed in some frame at that frame's origin. An [`Se3`] `aMb = (R, p)` maps
//! coordinates of frame `b` into frame `a`: `x_a = R x_b + p`.
//!
//! Real-time: everything here is allocation-free (stack-only fixed-size types).

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};
use serde::{Deserialize, Serialize};

/// Skew-symmetric matrix `[a]×` with `[a]× b = a × b`.
#[inline(always)]
pub fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// Rigid transform `aMb = (R, p)`: `x_a = R x_b + p`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Se3 {
    /// Rotation `aRb`.
    pub rotation: Matrix3<f64>,
    /// Translation: origin of `b` in `a` (m).
    pub translation: Vector3<f64>,
}

impl Default for Se3 {
    fn default() -> Self {
        Self::identity()
    }
}

impl Se3 {
    /// The identity transform.
    #[inline]
    pub fn identity() -> Self {
        Self { rotation: Matrix3::identity(), translation: Vector3::zeros() }
    }

    /// Transform from a rotation and a translation.
    #[inline]
    pub fn new(rotation: Matrix3<f64>, translation: Vector3<f64>) -> Self {
        Self { rotation, translation }
    }

    /// URDF `<origin xyz rpy>`: `R = Rz(yaw) · Ry(pitch) · Rx(roll)`.
    pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Self {
        let (sr, cr) = rpy[0].sin_cos();
        let (sp, cp) = rpy[1].sin_cos();
        let (sy, cy) = rpy[2].sin_cos();
        let rotation = Matrix3::new(
            cy * cp,
            cy * sp * sr - sy * cr,
            cy * sp * cr + sy * sr,
            sy * cp,
            sy * sp * sr + cy * cr,
            sy * sp * cr - cy * sr,
            -sp,
            cp * sr,
            cp * cr,
        );
        Self { rotation, translation: Vector3::new(xyz[0], xyz[1], xyz[2]) }
    }

    /// Composition `aMc = aMb · bMc`.
    #[inline(always)]
    pub fn compose(&self, b_m_c: &Se3) -> Se3 {
        Se3 {
            rotation: self.rotation * b_m_c.rotation,
            translation: self.rotation * b_m_c.translation + self.translation,
        }
    }

    /// Inverse `bMa`.
    #[inline]
    pub fn inverse(&self) -> Se3 {
        let rt = self.rotation.transpose();
        Se3 { rotation: rt, translation: -(rt * self.translation) }
    }

    /// Point in `b` coordinates to `a` coordinates.
    #[inline(always)]
    pub fn transform_point(&self, p_b: &Vector3<f64>) -> Vector3<f64> {
        self.rotation * p_b + self.translation
    }

    /// Motion expressed in `b` to the same motion expressed in `a`: `ω_a = R ω_b`, `v_a = R v_b + p × ω_a`.
    #[inline(always)]
    pub fn act_motion(&self, m: &Motion) -> Motion {
        let ang = self.rotation * m.ang;
        Motion { lin: self.rotation * m.lin + self.translation.cross(&ang), ang }
    }

    /// Motion expressed in `a` to `b`: `ω_b = Rᵀ ω_a`, `v_b = Rᵀ (v_a − p × ω_a)`.
    #[inline(always)]
    pub fn act_inv_motion(&self, m: &Motion) -> Motion {
        Motion {
            lin: self.rotation.tr_mul(&(m.lin - self.translation.cross(&m.ang))),
            ang: self.rotation.tr_mul(&m.ang),
        }
    }

    /// Force expressed in `b` to `a`: `f_a = R f_b`, `n_a = R n_b + p × f_a`.
    #[inline(always)]
    pub fn act_force(&self, f: &Force) -> Force {
        let lin = self.rotation * f.lin;
        Force { lin, ang: self.rotation * f.ang + self.translation.cross(&lin) }
    }

    /// The 6×6 matrix of [`Se3::act_motion`] (linear rows first).
    pub fn motion_matrix(&self) -> Matrix6<f64> {
        let mut x = Matrix6::zeros();
        let pr = skew(&self.translation) * self.rotation;
        x.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rotation);
        x.fixed_view_mut::<3, 3>(0, 3).copy_from(&pr);
        x.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.rotation);
        x
    }

    /// Homogeneous 4×4 matrix, row-major nested arrays.
    pub fn to_homogeneous_rows(&self) -> [[f64; 4]; 4] {
        let r = &self.rotation;
        let p = &self.translation;
        [
            [r[(0, 0)], r[(0, 1)], r[(0, 2)], p.x],
            [r[(1, 0)], r[(1, 1)], r[(1, 2)], p.y],
            [r[(2, 0)], r[(2, 1)], r[(2, 2)], p.z],
            [0.0, 0.0, 0.0, 1.0],
        ]
    }
}

/// Spatial motion vector `[v; ω]` (m/s, rad/s or their derivatives).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Motion {
    /// Linear part `v` of the frame origin.
    pub lin: Vector3<f64>,
    /// Angular part `ω`.
    pub ang: Vector3<f64>,
}

impl Motion {
    /// The zero motion.
    #[inline(always)]
    pub fn zero() -> Self {
        Self { lin: Vector3::zeros(), ang: Vector3::zeros() }
    }

    /// Motion from its parts.
    #[inline(always)]
    pub fn new(lin: Vector3<f64>, ang: Vector3<f64>) -> Self {
        Self { lin, ang }
    }

    /// Motion cross product `m₁ × m₂ = [ω₁ × v₂ + v₁ × ω₂; ω₁ × ω₂]`.
    #[inline(always)]
    pub fn cross(&self, m: &Motion) -> Motion {
        Motion { lin: self.ang.cross(&m.lin) + self.lin.cross(&m.ang), ang: self.ang.cross(&m.ang) }
    }

    /// Dual cross product `m ×* f = [ω × f; ω × n + v × f]`.
    #[inline(always)]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force { lin: self.ang.cross(&f.lin), ang: self.ang.cross(&f.ang) + self.lin.cross(&f.lin) }
    }

    /// `m · s` scaled sum helper: `self + s · k`.
    #[inline(always)]
    pub fn add_scaled(&self, s: &Motion, k: f64) -> Motion {
        Motion { lin: self.lin + s.lin * k, ang: self.ang + s.ang * k }
    }

    /// Dual pairing `mᵀ f` (power, W).
    #[inline(always)]
    pub fn dot(&self, f: &Force) -> f64 {
        self.lin.dot(&f.lin) + self.ang.dot(&f.ang)
    }

    /// As a 6-vector `[v; ω]`.
    #[inline(always)]
    pub fn to_vector(&self) -> Vector6<f64> {
        Vector6::new(self.lin.x, self.lin.y, self.lin.z, self.ang.x, self.ang.y, self.ang.z)
    }

    /// From a 6-vector `[v; ω]`.
    #[inline(always)]
    pub fn from_vector(v: &Vector6<f64>) -> Self {
        Self { lin: Vector3::new(v[0], v[1], v[2]), ang: Vector3::new(v[3], v[4], v[5]) }
    }
}

impl std::ops::Add for Motion {
    type Output = Motion;
    #[inline(always)]
    fn add(self, o: Motion) -> Motion {
        Motion { lin: self.lin + o.lin, ang: self.ang + o.ang }
    }
}

impl std::ops::Sub for Motion {
    type Output = Motion;
    #[inline(always)]
    fn sub(self, o: Motion) -> Motion {
        Motion { lin: self.lin - o.lin, ang: self.ang - o.ang }
    }
}

/// Spatial force vector `[f; n]` (N, N·m).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Force {
    /// Linear part: force (N).
    pub lin: Vector3<f64>,
    /// Angular part: moment about the frame origin (N·m).
    pub ang: Vector3<f64>,
}

impl Force {
    /// The zero force.
    #[inline(always)]
    pub fn zero() -> Self {
        Self { lin: Vector3::zeros(), ang: Vector3::zeros() }
    }

    /// As a 6-vector `[f; n]`.
    #[inline(always)]
    pub fn to_vector(&self) -> Vector6<f64> {
        Vector6::new(self.lin.x, self.lin.y, self.lin.z, self.ang.x, self.ang.y, self.ang.z)
    }

    /// From a 6-vector `[f; n]`.
    #[inline(always)]
    pub fn from_vector(v: &Vector6<f64>) -> Self {
        Self { lin: Vector3::new(v[0], v[1], v[2]), ang: Vector3::new(v[3], v[4], v[5]) }
    }
}

impl std::ops::Add for Force {
    type Output = Force;
    #[inline(always)]
    fn add(self, o: Force) -> Force {
        Force { lin: self.lin + o.lin, ang: self.ang + o.ang }
    }
}

impl std::ops::AddAssign for Force {
    #[inline(always)]
    fn add_assign(&mut self, o: Force) {
        self.lin += o.lin;
        self.ang += o.ang;
    }
}

/// Spatial inertia of a rigid body about a frame origin, held in the additive form
/// `(m, h = m c, I_o)`: mass (kg), first moment (kg·m) and rotational inertia about the origin (kg·m²),
/// `I_o = I_c − m [c]×²`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Inertia {
    /// Mass `m` (kg).
    pub mass: f64,
    /// First moment of mass `h = m c` (kg·m).
    pub h: Vector3<f64>,
    /// Rotational inertia about the frame origin (kg·m²), symmetric.
    pub i_o: Matrix3<f64>,
}

impl Default for Inertia {
    fn default() -> Self {
        Self::zero()
    }
}

impl Inertia {
    /// The inertia of nothing.
    #[inline(always)]
    pub fn zero() -> Self {
        Self { mass: 0.0, h: Vector3::zeros(), i_o: Matrix3::zeros() }
    }

    /// From mass, centre of mass `c` and rotational inertia `I_c` about the centre of mass.
    pub fn from_com(mass: f64, com: Vector3<f64>, i_c: Matrix3<f64>) -> Self {
        let i_o = i_c + (Matrix3::identity() * com.norm_squared() - com * com.transpose()) * mass;
        Self { mass, h: com * mass, i_o }
    }

    /// Centre of mass (m); the origin for a massless body.
    pub fn com(&self) -> Vector3<f64> {
        if self.mass > 0.0 {
            self.h / self.mass
        } else {
            Vector3::zeros()
        }
    }

    /// Rotational inertia about the centre of mass, `I_c = I_o + m [c]×²`.
    pub fn inertia_about_com(&self) -> Matrix3<f64> {
        let c = self.com();
        self.i_o - (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * self.mass
    }

    /// Momentum `I m = [m v − h × ω; I_o ω + h × v]`.
    #[inline(always)]
    pub fn apply(&self, m: &Motion) -> Force {
        Force { lin: m.lin * self.mass - self.h.cross(&m.ang), ang: self.i_o * m.ang + self.h.cross(&m.lin) }
    }

    /// The same body's inertia expressed in frame `a`, given `aMb` (`self` is expressed in `b`):
    /// `h_a = R h + m p`, `I_a = R I_o Rᵀ − ([Rh]×[p]× + [p]×[Rh]×) − m [p]×²`.
    #[inline(always)]
    pub fn transformed(&self, a_m_b: &Se3) -> Inertia {
        let r = &a_m_b.rotation;
        let p = &a_m_b.translation;
        let m = self.mass;
        let rh = r * self.h;
        let ri = r * self.i_o;
        // I_a = R I_o Rᵀ − (p (Rh)ᵀ + (Rh) pᵀ) − m p pᵀ + (2 p·Rh + m |p|²) 1, only 6 entries (symmetric)
        let diag = 2.0 * p.dot(&rh) + m * p.norm_squared();
        let entry = |a: usize, b: usize| -> f64 {
            let rir = ri[(a, 0)] * r[(b, 0)] + ri[(a, 1)] * r[(b, 1)] + ri[(a, 2)] * r[(b, 2)];
            rir - p[a] * rh[b] - rh[a] * p[b] - m * p[a] * p[b]
        };
        let (xx, yy, zz) = (entry(0, 0) + diag, entry(1, 1) + diag, entry(2, 2) + diag);
        let (xy, xz, yz) = (entry(0, 1), entry(0, 2), entry(1, 2));
        Inertia { mass: m, h: rh + p * m, i_o: Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz) }
    }

    /// 6×6 matrix `[[m 1, −[h]×], [[h]×, I_o]]` (linear rows first).
    pub fn matrix(&self) -> Matrix6<f64> {
        let mut out = Matrix6::zeros();
        let hx = skew(&self.h);
        out.fixed_view_mut::<3, 3>(0, 0).copy_from(&(Matrix3::identity() * self.mass));
        out.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-hx));
        out.fixed_view_mut::<3, 3>(3, 0).copy_from(&hx);
        out.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.i_o);
        out
    }

    /// Pinocchio's dynamic parameters `[m, h_x, h_y, h_z, I_xx, I_xy, I_yy, I_xz, I_yz, I_zz]` (inertia
    /// about the frame origin).
    pub fn to_dynamic_params(&self) -> [f64; 10] {
        let i = &self.i_o;
        [self.mass, self.h.x, self.h.y, self.h.z, i[(0, 0)], i[(0, 1)], i[(1, 1)], i[(0, 2)], i[(1, 2)], i[(2, 2)]]
    }

    /// Inverse of [`Inertia::to_dynamic_params`].
    pub fn from_dynamic_params(p: &[f64; 10]) -> Self {
        Self {
            mass: p[0],
            h: Vector3::new(p[1], p[2], p[3]),
            i_o: Matrix3::new(p[4], p[5], p[7], p[5], p[6], p[8], p[7], p[8], p[9]),
        }
    }
}

impl std::ops::Add for Inertia {
    type Output = Inertia;
    #[inline(always)]
    fn add(self, o: Inertia) -> Inertia {
        Inertia { mass: self.mass + o.mass, h: self.h + o.h, i_o: self.i_o + o.i_o }
    }
}

impl std::ops::AddAssign for Inertia {
    #[inline(always)]
    fn add_assign(&mut self, o: Inertia) {
        self.mass += o.mass;
        self.h += o.h;
        self.i_o += o.i_o;
    }
}

/// `f ×̄` : the matrix with `(f ×̄) m = m ×* f` (skew-symmetric), used by the Coriolis factorization.
#[inline(always)]
pub fn force_cross_bar(f: &Force) -> Matrix6<f64> {
    let fx = skew(&f.lin);
    let nx = skew(&f.ang);
    let mut out = Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-fx));
    out.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-fx));
    out.fixed_view_mut::<3, 3>(3, 3).copy_from(&(-nx));
    out
}

/// Matrix of `m ×` (motion cross product, linear rows first).
#[inline(always)]
pub fn motion_cross_matrix(m: &Motion) -> Matrix6<f64> {
    let wx = skew(&m.ang);
    let vx = skew(&m.lin);
    let mut out = Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&wx);
    out.fixed_view_mut::<3, 3>(0, 3).copy_from(&vx);
    out.fixed_view_mut::<3, 3>(3, 3).copy_from(&wx);
    out
}

/// Matrix of `m ×*` (dual cross product): `−(m ×)ᵀ`.
#[inline(always)]
pub fn force_cross_matrix(m: &Motion) -> Matrix6<f64> {
    -motion_cross_matrix(m).transpose()
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn sample_se3() -> Se3 {
        Se3::from_xyz_rpy([0.3, -0.2, 0.5], [0.4, -1.1, 2.3])
    }

    #[test]
    fn rotation_is_orthonormal() {
        let m = sample_se3();
        assert_relative_eq!(m.rotation * m.rotation.transpose(), Matrix3::identity(), epsilon = 1e-14);
        assert_relative_eq!(m.rotation.determinant(), 1.0, epsilon = 1e-14);
    }

    #[test]
    fn act_inverse_round_trip_and_matrix_form() {
        let x = sample_se3();
        let m = Motion::new(Vector3::new(1.0, 2.0, -0.5), Vector3::new(-0.3, 0.7, 1.1));
        let back = x.act_inv_motion(&x.act_motion(&m));
        assert_relative_eq!(back.to_vector(), m.to_vector(), epsilon = 1e-13);
        assert_relative_eq!(x.motion_matrix() * m.to_vector(), x.act_motion(&m).to_vector(), epsilon = 1e-13);
    }

    #[test]
    fn power_is_frame_invariant() {
        let x = sample_se3();
        let m = Motion::new(Vector3::new(1.0, 2.0, -0.5), Vector3::new(-0.3, 0.7, 1.1));
        let f = Force { lin: Vector3::new(0.2, -1.0, 3.0), ang: Vector3::new(1.5, 0.1, -0.4) };
        assert_relative_eq!(x.act_motion(&m).dot(&x.act_force(&f)), m.dot(&f), epsilon = 1e-12);
    }

    #[test]
    fn inertia_transform_matches_matrix_congruence() {
        let x = sample_se3();
        let i = Inertia::from_com(
            2.5,
            Vector3::new(0.1, -0.05, 0.2),
            Matrix3::new(0.03, 0.001, -0.002, 0.001, 0.04, 0.003, -0.002, 0.003, 0.05),
        );
        // I_a = X*  I_b  X⁻¹ with X* the force transform = X⁻ᵀ.
        let xm_inv = x.inverse().motion_matrix();
        let expected = xm_inv.transpose() * i.matrix() * xm_inv;
        assert_relative_eq!(i.transformed(&x).matrix(), expected, epsilon = 1e-12);
        let m = Motion::new(Vector3::new(0.4, 0.1, -0.2), Vector3::new(0.3, -0.6, 0.9));
        assert_relative_eq!(i.apply(&m).to_vector(), i.matrix() * m.to_vector(), epsilon = 1e-13);
    }

    #[test]
    fn cross_matrices_agree_with_operators() {
        let a = Motion::new(Vector3::new(1.0, 2.0, -0.5), Vector3::new(-0.3, 0.7, 1.1));
        let b = Motion::new(Vector3::new(0.2, -0.1, 0.3), Vector3::new(0.5, 0.4, -0.2));
        let f = Force { lin: Vector3::new(0.2, -1.0, 3.0), ang: Vector3::new(1.5, 0.1, -0.4) };
        assert_relative_eq!(motion_cross_matrix(&a) * b.to_vector(), a.cross(&b).to_vector(), epsilon = 1e-14);
        assert_relative_eq!(force_cross_matrix(&a) * f.to_vector(), a.cross_force(&f).to_vector(), epsilon = 1e-14);
        let fb = force_cross_bar(&f);
        assert_relative_eq!(fb * a.to_vector(), a.cross_force(&f).to_vector(), epsilon = 1e-14);
        assert_relative_eq!(fb + fb.transpose(), Matrix6::zeros(), epsilon = 1e-15);
    }

    #[test]
    fn dynamic_params_round_trip() {
        let i =
            Inertia::from_com(1.2, Vector3::new(0.1, 0.2, 0.3), Matrix3::from_diagonal(&Vector3::new(0.1, 0.2, 0.25)));
        let back = Inertia::from_dynamic_params(&i.to_dynamic_params());
        assert_relative_eq!(back.matrix(), i.matrix(), epsilon = 1e-15);
        assert_relative_eq!(
            i.inertia_about_com(),
            Matrix3::from_diagonal(&Vector3::new(0.1, 0.2, 0.25)),
            epsilon = 1e-14
        );
    }
}
