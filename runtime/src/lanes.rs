//! Four configurations per call: [`Real`] for [`F64x4`] (`wide::f64x4`), so that an arm
//! derived with a generic scalar (`#[arm(scalar = T)]`) and instantiated at `F64x4`
//! evaluates four configurations, or four designs, in one straight-line body with
//! vectorised `sin_cos`; [`pack`] and [`lane`] move between lanes and `f64`.
//!
//! Accuracy: wide's `sin_cos` documents none, so it was measured against `f64::sin_cos`
//! (4·10⁶ points over |x| ≤ 8π, 10⁶ each over |x| ≤ 10³, 10⁶, 10⁷, 10⁸): at most 2 ulp
//! everywhere up to 10⁸; at 10⁹ its range reduction breaks down (errors of 6·10⁻⁸).
//! Lanes are therefore computed by wide only while every |x| ≤ [`VECTOR_SIN_COS_LIMIT`];
//! otherwise (or for a NaN) each lane takes the scalar `sin_cos`. `tests/suite/lanes.rs` checks
//! both the bound and the generated bodies lane by lane against the scalar path.
//!
//! # Example
//! ```
//! use nullspace_runtime::Real;
//! use nullspace_runtime::lanes::{F64x4, lane, pack};
//! let x = pack([0.1, 0.2, 0.3, 1e9]);
//! let (s, _) = x.sin_cos();
//! for i in 0..4 {
//!     assert!((lane(s, i) - [0.1f64, 0.2, 0.3, 1e9][i].sin()).abs() < 1e-15);
//! }
//! ```

use crate::arm::MapCell;
use crate::real::Real;

pub use wide::f64x4 as F64x4;

/// The largest |x| for which wide's vectorised `sin_cos` is used (measured within 2 ulp).
pub const VECTOR_SIN_COS_LIMIT: f64 = 1e8;

/// Four values in lanes 0..4.
///
/// # Example
/// ```
/// use nullspace_runtime::lanes::{lane, pack};
/// assert_eq!(lane(pack([1.0, 2.0, 3.0, 4.0]), 2), 3.0);
/// ```
#[inline(always)]
pub fn pack(v: [f64; 4]) -> F64x4 {
    // `From`, which every wide 1.x has (1.8 renamed `new` to `from_array`)
    F64x4::from(v)
}

/// Lane `i` of `x`.
///
/// # Example
/// ```
/// use nullspace_runtime::lanes::{F64x4, lane};
/// assert_eq!(lane(F64x4::splat(0.5), 3), 0.5);
/// ```
#[inline(always)]
pub fn lane(x: F64x4, i: usize) -> f64 {
    x.to_array()[i]
}

impl Real for F64x4 {
    #[inline(always)]
    fn from_f64(c: f64) -> Self {
        F64x4::splat(c)
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let v = self.to_array();
        if v.iter().all(|x| x.abs() <= VECTOR_SIN_COS_LIMIT) {
            F64x4::sin_cos(self)
        } else {
            let sc = v.map(crate::math::sin_cos);
            (pack(sc.map(|p| p.0)), pack(sc.map(|p| p.1)))
        }
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        F64x4::sqrt(self)
    }
    #[inline(always)]
    fn powi(self, k: i32) -> Self {
        crate::math::repeated_squaring(self, k, F64x4::ONE)
    }
    // lane by lane through the scalar functions, so that a map's cells equal the scalar
    // methods' values bit for bit
    #[inline(always)]
    fn exp(self) -> Self {
        pack(self.to_array().map(crate::math::exp))
    }
    #[inline(always)]
    fn ln(self) -> Self {
        pack(self.to_array().map(crate::math::ln))
    }
}

/// The four `f64` cells in the lanes of `cell` (what derived `map_cells4` returns).
///
/// # Example
/// ```
/// use nullspace_runtime::{MapCell, SMatrix, SVector};
/// use nullspace_runtime::lanes::{F64x4, pack, unpack_cell};
/// let cell: MapCell<3, 2, 1, F64x4> = MapCell {
///     position: SVector::from([pack([1.0, 2.0, 3.0, 4.0]), F64x4::splat(0.0)]),
///     jacobian: SMatrix::from_element(F64x4::splat(1.0)),
///     det_jjt: pack([0.5, 0.6, 0.7, 0.8]),
///     optimality_constraint: SVector::from([F64x4::splat(0.0)]),
///     adjugate_reduced_hessian: SMatrix::from_element(F64x4::splat(-1.0)),
/// };
/// assert_eq!(unpack_cell(&cell)[2].det_jjt, 0.7);
/// ```
pub fn unpack_cell<const N: usize, const M: usize, const R: usize>(
    cell: &MapCell<N, M, R, F64x4>,
) -> [MapCell<N, M, R>; 4] {
    core::array::from_fn(|i| MapCell {
        position: cell.position.map(|x| lane(x, i)),
        jacobian: cell.jacobian.map(|x| lane(x, i)),
        det_jjt: lane(cell.det_jjt, i),
        optimality_constraint: cell.optimality_constraint.map(|x| lane(x, i)),
        adjugate_reduced_hessian: cell.adjugate_reduced_hessian.map(|x| lane(x, i)),
    })
}
