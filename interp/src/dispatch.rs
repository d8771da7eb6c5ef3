//! From a spec's run-time (n, m) to the static dimensions of the analysis: the list of
//! shapes is written once, and the macro makes the match, [`SUPPORTED`] and the checks.

use nullspace_codegen::spec::ArmSpec;

use crate::Interpreted;

/// Work on an arm whose dimensions are type parameters: what [`with_arm`] runs once the
/// spec's (n, m) picks the instantiation.
pub trait ArmWork {
    /// What the work returns (a `Result` where it can fail).
    type Output;
    /// Does the work on the arm.
    fn on<const N: usize, const M: usize, const R: usize>(
        self,
        arm: &Interpreted<N, M, R>,
    ) -> Self::Output;
}

/// Why [`with_arm`] could not build the arm.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum DispatchError {
    /// No instantiation for this shape ([`supports`]).
    #[error(
        "arms of {n} joints and {m} task coordinates are not supported: up to {MAX_INTERPRETED_JOINTS} joints, position (m = 2) or pose (m = 3)"
    )]
    Unsupported {
        /// Joints.
        n: usize,
        /// Task coordinates.
        m: usize,
    },
    /// Not one value per parameter of the spec.
    #[error(
        "{given} parameter values for {expected} parameters: give one value per parameter, in the order of the spec's `params`"
    )]
    Parameters {
        /// Values given.
        given: usize,
        /// Parameters the spec names.
        expected: usize,
    },
}

macro_rules! shapes {
    ($(($n:literal, $m:literal, $r:literal)),* $(,)?) => {
        $(const _: () = assert!($n == $m + $r);)*

        /// Every (n, m) [`with_arm`] is instantiated for: the arm's dimensions are type
        /// parameters of the analysis, so each shape is compiled once.
        pub const SUPPORTED: &[(usize, usize)] = &[$(($n, $m)),*];

        /// Builds the interpreted arm of `spec` with its dimensions as type parameters and
        /// runs `work` on it.
        ///
        /// # Errors
        /// [`DispatchError::Unsupported`] for a shape not in [`SUPPORTED`],
        /// [`DispatchError::Parameters`] without one value per parameter.
        pub fn with_arm<W: ArmWork>(spec: &ArmSpec, params: Vec<f64>, work: W) -> Result<W::Output, DispatchError> {
            let (n, m) = (spec.n(), spec.m());
            if params.len() != spec.params.len() {
                return Err(DispatchError::Parameters { given: params.len(), expected: spec.params.len() });
            }
            match (n, m) {
                $(($n, $m) => Interpreted::<$n, $m, $r>::new(spec, params)
                    .map(|arm| work.on(&arm))
                    .ok_or(DispatchError::Unsupported { n, m }),)*
                _ => Err(DispatchError::Unsupported { n, m }),
            }
        }
    };
}

shapes!(
    (3, 2, 1),
    (4, 2, 2),
    (5, 2, 3),
    (6, 2, 4),
    (7, 2, 5),
    (4, 3, 1),
    (5, 3, 2),
    (6, 3, 3),
    (7, 3, 4),
);

/// The most joints of an interpreted arm (of a shape in [`SUPPORTED`]); the derive takes
/// more (`nullspace_runtime::MAX_JOINTS`), since it compiles each arm on its own.
///
/// # Example
/// ```
/// assert_eq!(nullspace_interp::MAX_INTERPRETED_JOINTS, 7);
/// ```
pub const MAX_INTERPRETED_JOINTS: usize = {
    let mut max = 0;
    let mut k = 0;
    while k < SUPPORTED.len() {
        if SUPPORTED[k].0 > max {
            max = SUPPORTED[k].0;
        }
        k += 1;
    }
    max
};

/// Whether [`with_arm`] takes arms of `n` joints and `m` task coordinates, without
/// building anything.
///
/// # Example
/// ```
/// use nullspace_interp::supports;
/// assert!(supports(3, 2) && supports(7, 3));
/// assert!(!supports(8, 2) && !supports(3, 3)); // too long; not redundant
/// ```
pub const fn supports(n: usize, m: usize) -> bool {
    let mut k = 0;
    while k < SUPPORTED.len() {
        if SUPPORTED[k].0 == n && SUPPORTED[k].1 == m {
            return true;
        }
        k += 1;
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;
    use nullspace_runtime::{Joint, Task};

    struct Dims;
    impl ArmWork for Dims {
        type Output = (usize, usize, usize);
        fn on<const N: usize, const M: usize, const R: usize>(
            self,
            _: &Interpreted<N, M, R>,
        ) -> Self::Output {
            (N, M, R)
        }
    }

    /// Each listed shape reaches its own instantiation; the next longer arm, a parameter
    /// count that does not fit and a non-redundant arm do not.
    #[test]
    fn every_supported_shape_dispatches_to_itself() {
        for &(n, m) in SUPPORTED {
            let task = if m == 2 { Task::Position } else { Task::Pose };
            let spec = ArmSpec::of_joints(task, &vec![Joint::revolute(0.5); n]);
            assert_eq!(with_arm(&spec, vec![], Dims), Ok((n, m, n - m)));
        }
        let long = ArmSpec::of_joints(
            Task::Position,
            &[Joint::revolute(0.5); MAX_INTERPRETED_JOINTS + 1],
        );
        assert_eq!(
            with_arm(&long, vec![], Dims),
            Err(DispatchError::Unsupported {
                n: MAX_INTERPRETED_JOINTS + 1,
                m: 2
            })
        );
        let three = ArmSpec::of_joints(Task::Pose, &[Joint::revolute(0.5); 3]);
        assert!(!supports(3, 3) && with_arm(&three, vec![], Dims).is_err());
        let paper = ArmSpec::of_joints(Task::Position, &[Joint::revolute(0.5); 3]);
        assert_eq!(
            with_arm(&paper, vec![1.0], Dims),
            Err(DispatchError::Parameters {
                given: 1,
                expected: 0
            })
        );
    }
}
