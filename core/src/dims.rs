//! The compile-time check that `N`, `M` and `R` describe a redundant planar arm.

/// Marker whose associated constant fails to evaluate, at compile time, unless
/// `M` is 2 (position) or 3 (pose), `R ≥ 1` and `N = M + R`.
///
/// Every generic entry point of the runtime evaluates [`Dims::CHECK`], so a
/// mismatched `PlanarArm<N, M, R>` is rejected when it is monomorphised, not at
/// run time.
///
/// # Example
/// ```
/// use nullspace_core::Dims;
/// let () = Dims::<3, 2, 1>::CHECK; // three joints, planar position task
/// ```
/// ```compile_fail
/// use nullspace_core::Dims;
/// let () = Dims::<3, 2, 2>::CHECK; // R ≠ N − M: rejected by the compiler
/// ```
pub struct Dims<const N: usize, const M: usize, const R: usize>;

impl<const N: usize, const M: usize, const R: usize> Dims<N, M, R> {
    /// Evaluates to `()` for a valid triple; a compile error otherwise.
    ///
    /// # Example
    /// ```
    /// use nullspace_core::Dims;
    /// let () = Dims::<4, 3, 1>::CHECK; // a pose arm with one redundant joint
    /// ```
    pub const CHECK: () = {
        assert!(
            M == 2 || M == 3,
            "M must be 2 (position task) or 3 (pose task)"
        );
        assert!(R >= 1, "a redundant arm needs R = N - M >= 1");
        assert!(N == M + R, "N must equal M + R");
    };
}

/// The largest number of joints an arm may have.
///
/// The bundle's size grows like n³ (∇²H); at 16 joints the generated code has
/// tens of thousands of operations, past which compile times stop being reasonable
/// and joint dependency sets no longer fit the 64-bit masks with room to spare.
///
/// # Example
/// ```
/// use nullspace_core::{DhError, Joint, MAX_JOINTS, Task, validate};
/// let arm = [Joint::revolute(1.0); MAX_JOINTS + 1];
/// assert_eq!(validate(Task::Position, &arm), Err(DhError::TooManyJoints { joints: 17 }));
/// assert_eq!(validate(Task::Position, &arm[..MAX_JOINTS]), Ok(()));
/// ```
pub const MAX_JOINTS: usize = 16;
