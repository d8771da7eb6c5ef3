//! A certificate beside a study: which certified box holds which point the seeded search
//! found, and what each missed.

use nalgebra::SVector;
use nullspace_runtime::{Enclose, JointKind, PlanarArm};

use super::{
    CertifyOptions, SystemCertificate, certify_algorithmic_points, certify_critical_points,
};
use crate::{AnalysisError, Study};

/// One system's certificate, matched with the points the study's search found.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Matched {
    /// The certificate.
    pub system: SystemCertificate,
    /// Per certified box, the study's point (by index into its list) inside it, or
    /// `None` where the search missed it.
    pub found_by_search: Vec<Option<usize>>,
    /// The study's points in no certified box although inside the certified domain and
    /// outside its band (a contradiction: such a point is not a solution to the search's
    /// tolerance, or the certificate is wrong; always empty so far).
    pub unexplained: Vec<usize>,
    /// The points the search missed, added to the study's list from their boxes (by
    /// index into it: after the search's own).
    pub found_by_certificate: Vec<usize>,
}

impl Matched {
    /// How many certified solutions the search missed.
    pub fn missed_by_search(&self) -> usize {
        self.found_by_search.iter().filter(|f| f.is_none()).count()
    }

    /// Whether it proves the search found every solution (outside the band, if any):
    /// the certificate is complete, every box holds a point of the search and every
    /// point lies in a box.
    pub fn proves_the_search_complete(&self) -> bool {
        self.system.is_complete() && self.missed_by_search() == 0 && self.unexplained.is_empty()
    }

    /// The boxes no point of the search lies in.
    fn missed(&self) -> impl Iterator<Item = &super::CertifiedBox> {
        self.system
            .boxes
            .iter()
            .zip(&self.found_by_search)
            .filter(|(_, f)| f.is_none())
            .map(|(b, _)| b)
    }

    /// Matches `found` (θ2…θn of each point) with the boxes of `system`.
    fn of(
        system: SystemCertificate,
        found: &[Vec<f64>],
        kinds: &[JointKind],
        det_jjt: impl Fn(&[f64]) -> f64,
    ) -> Self {
        let holder = |q: &[f64]| {
            (0..system.boxes.len())
                .find(|&k| inside(q, &system.boxes[k].lo, &system.boxes[k].hi, kinds))
        };
        let in_domain = |q: &[f64]| {
            q.iter()
                .zip(&system.domain)
                .zip(&kinds[1..])
                .all(|((v, d), k)| *k == JointKind::Revolute || (d.0 <= *v && *v <= d.1))
        };
        let mut found_by_search = vec![None; system.boxes.len()];
        let mut unexplained = Vec::new();
        for (i, q) in found.iter().enumerate() {
            match holder(q) {
                Some(k) => {
                    found_by_search[k].get_or_insert(i);
                }
                None if in_domain(q)
                    && system.is_complete()
                    && system.band_threshold.is_none_or(|d| det_jjt(q) >= d) =>
                {
                    unexplained.push(i)
                }
                None => {}
            }
        }
        Matched {
            system,
            found_by_search,
            unexplained,
            found_by_certificate: Vec::new(),
        }
    }
}

/// The certificates of a study: its critical points, and its algorithmic singular
/// points where the study has them (position tasks, revolute base).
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
/// let c = study.certify(&arm, &CertifyOptions { singular_band: 1e-3, ..Default::default() }).unwrap();
/// assert!(c.critical.proves_the_search_complete());
/// assert_eq!(c.critical.found_by_search.len(), c.critical.system.boxes.len());
/// let a = c.algorithmic.clone().unwrap();
/// assert!(a.system.is_complete());
/// // the coarse map's search missed some algorithmic singular points: they joined its list
/// assert!(!a.found_by_certificate.is_empty());
/// assert_eq!(study.algorithmic.len(), a.system.boxes.len());
/// ```
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct StudyCertificate {
    /// System (a): the critical points at the study's target.
    pub critical: Matched,
    /// System (b): the algorithmic singular points, for every target at once; `None` for a
    /// pose task, which it does not cover.
    pub algorithmic: Option<Matched>,
}

/// Whether θ2…θn `q` lie in the box `lo..hi` (angles modulo 2π).
fn inside(q: &[f64], lo: &[f64], hi: &[f64], kinds: &[JointKind]) -> bool {
    q.iter().enumerate().all(|(j, v)| {
        let (l, h) = (lo[j], hi[j]);
        match kinds[j + 1] {
            JointKind::Prismatic => l <= *v && *v <= h,
            JointKind::Revolute => l + (v - l).rem_euclid(core::f64::consts::TAU) <= h,
        }
    })
}

impl<const N: usize> Study<N> {
    /// Proves the critical points at the study's target ([`certify_critical_points`])
    /// and, for a position task, the algorithmic singular points
    /// ([`certify_algorithmic_points`]), each within `options.seconds`, and matches them
    /// with the points the search found; kept in [`Study::certificate`] and printed with
    /// the study.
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
        let kinds = self.joint_kinds;
        let points: Vec<Vec<f64>> = self
            .points
            .iter()
            .map(|p| p.theta.as_slice()[1..].to_vec())
            .collect();
        // D at θ1 = 0, θ2…θn = q: whether a point lies outside a band
        let det_jjt = |q: &[f64]| {
            arm.det_jjt(&SVector::<f64, N>::from_fn(|k, _| {
                if k == 0 { 0.0 } else { q[k - 1] }
            }))
        };
        let system = certify_critical_points(arm, &x, options)?;
        let mut critical = Matched::of(system, &points, &kinds, det_jjt);
        // what the search missed joins its list, refined and classified like its own
        let seeds: Vec<SVector<f64, N>> = critical
            .missed()
            .map(|b| SVector::from_iterator(b.theta.iter().copied()))
            .collect();
        if !seeds.is_empty() {
            let o = &self.options;
            let added = crate::critical_points_from(
                arm,
                &x,
                &seeds,
                o.classification_rel_tol,
                &o.tolerances,
            )?;
            let new = self.points.len()..self.points.len() + added.len();
            critical.found_by_certificate = new.clone().collect();
            self.points.extend(added);
            crate::critical::mark_global_maxima(&mut self.points);
            // and is a start like the others: its invertible workspace and its two runs
            // (one workspace entry per point for a position task, as the study keeps them;
            // a certificate's base is revolute)
            for i in new {
                if M == 2 {
                    self.workspaces.push(None);
                }
                let c = &self.points[i];
                if self.options.tracks(c) {
                    let (workspace, runs) = crate::study::runs_from(
                        arm,
                        &self.options,
                        i,
                        &c.theta,
                        &self.options.track,
                    )?;
                    if let Some(w) = self.workspaces.get_mut(i) {
                        *w = workspace;
                    }
                    self.runs.extend(runs);
                }
            }
        }
        // a pose task's algorithmic set has no certificate yet: said, not hidden
        let algorithmic = if M == 2 {
            let found: Vec<Vec<f64>> = self.algorithmic.iter().map(|p| p.theta.clone()).collect();
            let system = certify_algorithmic_points(arm, options)?;
            let mut algorithmic = Matched::of(system, &found, &kinds, det_jjt);
            let added: Vec<crate::AlgorithmicPoint> = algorithmic
                .missed()
                .map(|b| crate::AlgorithmicPoint {
                    theta: b.theta[1..].to_vec(),
                    radius: b.radius,
                    heading: None,
                })
                .collect();
            algorithmic.found_by_certificate =
                (self.algorithmic.len()..self.algorithmic.len() + added.len()).collect();
            self.algorithmic.extend(added);
            Some(algorithmic)
        } else {
            None
        };
        Ok(self.certificate.insert(StudyCertificate {
            critical,
            algorithmic,
        }))
    }
}

/// The certificates in words, as the study prints them: what was proven, and what was not.
pub(crate) fn in_words(c: &StudyCertificate) -> String {
    let mut t = system_in_words(&c.critical, "critical point", true);
    t += "\n";
    match &c.algorithmic {
        Some(a) => t += &system_in_words(a, "algorithmic singular point", false),
        None => {
            t += &format!(
                "No certificate of the algorithmic singular points: {}.",
                super::ALGORITHMIC_POSE
            )
        }
    }
    t
}

fn plural(n: usize, what: &str) -> String {
    format!("{n} {what}{}", if n == 1 { "" } else { "s" })
}

fn system_in_words(m: &Matched, what: &str, indices: bool) -> String {
    let s = &m.system;
    let mut t = format!(
        "Certificate of the {what}s (interval branch-and-prune, Krawczyk test, checked again): {}",
        match s.boxes.len() {
            0 => format!("no {what} proven"),
            n => format!("{}, each proven alone in its box", plural(n, what)),
        }
    );
    if indices {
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
        t += &format!(
            "; Morse index proven for {proven}{}",
            if counts.is_empty() {
                String::new()
            } else {
                format!(" ({})", counts.join(", "))
            }
        );
    }
    let whole: f64 = s.domain.iter().map(|(lo, hi)| hi - lo).product();
    let elsewhere = match &s.band {
        Some(band) => format!(
            "the rest of the θ1-quotient outside the band {band} ({:.1e} of it)",
            s.band_volume / whole
        ),
        None => "the rest of the θ1-quotient".into(),
    };
    if let Some(why) = &s.verified {
        t += &format!("; NOT a certificate: the separate check failed ({why})");
    } else if s.is_complete() {
        t += &format!(
            "; {elsewhere} proven free of them ({} boxes, {:.2} s)",
            s.boxes_processed, s.seconds
        );
    } else {
        t += &format!(
            "; {} boxes ({:.2e} of the quotient's volume) left undecided: there may be {what}s the list lacks ({} boxes, {:.2} s)",
            s.undecided_boxes,
            s.undecided_volume / whole,
            s.boxes_processed,
            s.seconds
        );
    }
    let missed = m.missed_by_search();
    t += &format!(
        ".\nThe search found {} of the {} certified{}",
        s.boxes.len() - missed,
        s.boxes.len(),
        if m.proves_the_search_complete() {
            match &s.band {
                Some(_) => ": its list is proven complete outside the band".to_string(),
                None => ": its list is proven complete".to_string(),
            }
        } else if missed > 0 {
            format!(
                "; it missed {missed}, and {} of them {} now in its list (found by the certificate)",
                m.found_by_certificate.len(),
                if m.found_by_certificate.len() == 1 {
                    "is"
                } else {
                    "are"
                }
            )
        } else {
            String::new()
        }
    );
    if !m.unexplained.is_empty() {
        t += &format!("; its points {:?} lie in no certified box", m.unexplained);
    }
    t + "."
}
