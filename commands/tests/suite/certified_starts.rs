//! A critical point the search missed and a certificate added is a start like the
//! others: its invertible workspace and its two runs are in the study. The arm is
//! `examples/paper_joint_limits.toml` (Liégeois's criterion), whose search misses a
//! minimum that the certificate proves.

use nullspace_analysis::{CertifyOptions, StudyOptions, TrackOptions};
use nullspace_commands::analyze::{self, Request, with_described_arm};
use nullspace_commands::error::Error;
use nullspace_interp::{ArmWork, Interpreted};

struct Certified(StudyOptions);

impl ArmWork for Certified {
    type Output = Result<(), Error>;
    fn on<const N: usize, const M: usize, const R: usize>(
        self,
        arm: &Interpreted<N, M, R>,
    ) -> Self::Output {
        let certify = CertifyOptions {
            seconds: 30.0,
            ..CertifyOptions::default()
        };
        let study = analyze::observe(arm, &self.0, Some(&certify), &mut |_| {})?;
        let added = &study
            .certificate
            .as_ref()
            .unwrap()
            .critical
            .found_by_certificate;
        assert!(
            !added.is_empty(),
            "the search found every point: nothing to test"
        );
        for &i in added {
            assert!(study.options.tracks(&study.points[i]));
            let runs: Vec<_> = study.runs.iter().filter(|r| r.start == i).collect();
            assert_eq!(runs.len(), 2, "start #{i}");
            assert!(study.workspaces[i].is_some(), "start #{i}");
        }
        assert_eq!(study.workspaces.len(), study.points.len());
        // the summary lists the added start's runs, as for any start
        let summary = study.summary(None);
        assert!(summary.tracking.iter().any(|r| added.contains(&r.start)));
        Ok(())
    }
}

#[test]
fn a_point_the_certificate_adds_is_tracked() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let d = nullspace_commands::load(&root.join("examples/paper_joint_limits.toml")).unwrap();
    let options = Request {
        grid: 16,
        ..Request::default()
    }
    .options(&d, "paper_joint_limits.toml")
    .unwrap();
    let options = StudyOptions {
        track: TrackOptions {
            rtol: 1e-6,
            atol: 1e-8,
            max_step: 0.05,
            ..options.track
        },
        ..options
    };
    with_described_arm(&d, "paper_joint_limits.toml", Certified(options)).unwrap();
}
