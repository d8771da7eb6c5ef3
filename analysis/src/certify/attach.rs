//! A certificate beside a study: which certified box holds which point the seeded search
//! found, and what each missed.

use nalgebra::SVector;
use nullspace_runtime::{Enclose, JointKind, PlanarArm};

use super::{CertifyOptions, SystemCertificate, certify_critical_points};
use crate::{AnalysisError, Study};

/// The certificate of a study's critical points, matched with the points its search
/// found.
///
/// # Example
/// ```
/// use nullspace_analysis::{Study, StudyOptions, CertifyOptions};
/// use nullspace_codegen::spec::ArmSpec;
/// use nullspace_interp::Interpreted;
/// use nullspace_runtime::{Joint, Task};
/// let spec = ArmSpec::of_joints(Task::Position, &[Joint::revolute(1.0), Joint::revolute(2.0), Joint::revolute(1.5)]);
/// let arm = Interpreted::<3, 2, 1>::new(&spec, vec![]).unwrap();
/// let mut study = Study::run(&arm, &StudyOptions { target: [2.5, 0.5], map_grid: 16, ..StudyOptions::paper(4.5) }).unwrap();
/// study.certify(&arm, &CertifyOptions::default()).unwrap();
/// let c = study.certificate.as_ref().unwrap();
/// assert!(c.proves_the_search_complete());
/// assert_eq!(c.found_by_search.len(), c.system.boxes.len());
/// ```
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct StudyCertificate {
    /// The certificate of system (a), the critical points.
    pub system: SystemCertificate,
    /// Per certified box, the study's point (by index into `Study::points`) inside it,
    /// or `None` where the search missed it.
    pub found_by_search: Vec<Option<usize>>,
    /// The study's points in no certified box although inside the certified domain (a
    /// contradiction: such a point is not a zero of the system to the search's
    /// tolerance, or the certificate is wrong; always empty so far).
    pub unexplained: Vec<usize>,
}

impl StudyCertificate {
    /// How many certified points the search missed.
    pub fn missed_by_search(&self) -> usize {
        self.found_by_search.iter().filter(|f| f.is_none()).count()
    }

    /// Whether it proves the search found every critical point: the certificate is
    /// complete, and every box holds a point of the search and every point a box.
    pub fn proves_the_search_complete(&self) -> bool {
        self.system.is_complete() && self.missed_by_search() == 0 && self.unexplained.is_empty()
    }
}

/// Whether θ2…θn of `q` lie in the box `lo..hi` (angles modulo 2π).
fn inside<const N: usize>(
    q: &SVector<f64, N>,
    lo: &[f64],
    hi: &[f64],
    kinds: &[JointKind],
) -> bool {
    (1..N).all(|j| {
        let (l, h) = (lo[j - 1], hi[j - 1]);
        match kinds[j] {
            JointKind::Prismatic => l <= q[j] && q[j] <= h,
            JointKind::Revolute => l + (q[j] - l).rem_euclid(core::f64::consts::TAU) <= h,
        }
    })
}

impl<const N: usize> Study<N> {
    /// Proves the critical points at the study's target ([`certify_critical_points`])
    /// and matches them with the points the search found; the result is kept in
    /// [`Study::certificate`] and printed with the study.
    ///
    /// # Errors
    /// [`AnalysisError::NotCertifiable`] for what the certificates do not cover yet (pose
    /// tasks, a prismatic base) and the errors of [`certify_critical_points`].
    pub fn certify<const M: usize, const R: usize, A>(
        &mut self,
        arm: &A,
        options: &CertifyOptions,
    ) -> Result<&StudyCertificate, AnalysisError>
    where
        A: Enclose<N, M, R> + PlanarArm<N, M, R> + Sync,
    {
        let x = SVector::<f64, M>::from_fn(|i, _| match i {
            0 => self.options.target[0],
            1 => self.options.target[1],
            _ => self.options.phi,
        });
        let system = certify_critical_points(arm, &x, options)?;
        let kinds = self.joint_kinds;
        let holder = |q: &SVector<f64, N>| {
            (0..system.boxes.len())
                .find(|&k| inside(q, &system.boxes[k].lo, &system.boxes[k].hi, &kinds))
        };
        let mut found_by_search = vec![None; system.boxes.len()];
        let mut unexplained = Vec::new();
        let in_domain = |q: &SVector<f64, N>| {
            (1..N).all(|j| {
                kinds[j] == JointKind::Revolute
                    || (system.domain[j - 1].0 <= q[j] && q[j] <= system.domain[j - 1].1)
            })
        };
        for (i, p) in self.points.iter().enumerate() {
            match holder(&p.theta) {
                Some(k) => {
                    found_by_search[k].get_or_insert(i);
                }
                None if in_domain(&p.theta) && system.is_complete() => unexplained.push(i),
                None => {}
            }
        }
        Ok(self.certificate.insert(StudyCertificate {
            system,
            found_by_search,
            unexplained,
        }))
    }
}

/// The certificate in words, as the study prints it: what was proven, and what was not.
pub(crate) fn in_words(c: &StudyCertificate) -> String {
    let s = &c.system;
    let proven = s.boxes.iter().filter(|b| b.index.is_some()).count();
    let mut by_index = std::collections::BTreeMap::new();
    for b in &s.boxes {
        if let Some(k) = b.index {
            *by_index.entry(k).or_insert(0usize) += 1;
        }
    }
    let counts: Vec<String> = by_index
        .iter()
        .map(|(k, n)| format!("{n} of index {k}"))
        .collect();
    let mut t = format!(
        "Certificate (interval branch-and-prune, Krawczyk test, checked again): {} critical point{}, each proven alone in its box; Morse index proven for {proven}{}",
        s.boxes.len(),
        if s.boxes.len() == 1 { "" } else { "s" },
        if counts.is_empty() {
            String::new()
        } else {
            format!(" ({})", counts.join(", "))
        },
    );
    if s.is_complete() {
        t += &format!(
            "; the rest of the θ1-quotient proven free of critical points ({} boxes, {:.2} s)",
            s.boxes_processed, s.seconds
        );
    } else if let Some(why) = &s.verified {
        t += &format!("; NOT a certificate: the separate check failed ({why})");
    } else {
        let whole: f64 = s.domain.iter().map(|(lo, hi)| hi - lo).product();
        t += &format!(
            "; {} boxes ({:.2e} of the quotient's volume) left undecided: there may be critical points the list lacks ({} boxes, {:.2} s)",
            s.undecided_boxes,
            s.undecided_volume / whole,
            s.boxes_processed,
            s.seconds
        );
    }
    let missed = c.missed_by_search();
    t += &format!(
        ".\nThe search found {} of the {} certified point{}{}",
        s.boxes.len() - missed,
        s.boxes.len(),
        if s.boxes.len() == 1 { "" } else { "s" },
        if c.proves_the_search_complete() {
            ": its list is proven complete".to_string()
        } else if missed > 0 {
            format!("; it missed {missed}")
        } else {
            String::new()
        }
    );
    if !c.unexplained.is_empty() {
        t += &format!("; its points {:?} lie in no certified box", c.unexplained);
    }
    t + "."
}
