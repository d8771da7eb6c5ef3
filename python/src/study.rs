//! `nullspace._native.Study`: one analysis of one arm, kept with its arm so that its
//! files can be written later, as the CLI writes them.

use std::path::Path;

use nullspace_analysis as analysis;
use nullspace_commands::Error;
use nullspace_commands::analyze::{self, Outputs, Request};
use nullspace_interp::description::Description;
use nullspace_interp::{ArmWork, Interpreted};
use pyo3::prelude::*;

use crate::error::to_py;

/// A study of an arm of one static shape, and its arm.
trait Kept: Send + Sync {
    fn write(&self, out: &Path, outputs: &Outputs<'_>) -> Result<Vec<String>, Error>;
}

struct Held<const N: usize, const M: usize, const R: usize> {
    arm: Interpreted<N, M, R>,
    study: analysis::Study<N>,
}

impl<const N: usize, const M: usize, const R: usize> Kept for Held<N, M, R> {
    fn write(&self, out: &Path, outputs: &Outputs<'_>) -> Result<Vec<String>, Error> {
        let done = analyze::write(&self.arm, &self.study, out, outputs)?;
        Ok(done.figures)
    }
}

/// One analysis: what `nullspace analyze` prints and writes.
#[pyclass(frozen, module = "nullspace._native", name = "Study")]
pub struct Study {
    kept: Box<dyn Kept>,
    json: String,
    tables: String,
    command: String,
}

/// The step a study is at, for a progress bar: what, how many done of how many (0, 0
/// where there is no count). Written by the study's thread, read by the caller's.
pub type Progress = std::sync::Arc<std::sync::Mutex<Option<(String, usize, usize)>>>;

/// The study's work on the arm's static shape.
struct Run {
    options: analysis::StudyOptions,
    certify: Option<analysis::CertifyOptions>,
    command: String,
    progress: Progress,
}

impl ArmWork for Run {
    type Output = Result<Study, Error>;
    fn on<const N: usize, const M: usize, const R: usize>(
        self,
        arm: &Interpreted<N, M, R>,
    ) -> Self::Output {
        let progress = &self.progress;
        let study = analyze::observe(arm, &self.options, self.certify.as_ref(), &mut |step| {
            if let Ok(mut latest) = progress.lock() {
                let (what, count) = step.describe();
                let (done, total) = count.unwrap_or((0, 0));
                *latest = Some((what, done, total));
            }
        })?;
        let summary = analyze::summary(arm, &study)?;
        let json = serde_json::to_string_pretty(&summary).map_err(|e| Error::Internal {
            step: "serialising study.json",
            detail: e.to_string(),
        })?;
        let tables = analyze::tables(&summary, &study);
        Ok(Study {
            // the arm kept with its study, to draw the figures from later
            kept: Box::new(Held {
                arm: arm.clone(),
                study,
            }),
            json,
            tables,
            command: self.command,
        })
    }
}

impl Study {
    /// Runs the study `request` asks for on the described arm.
    pub fn run(
        d: &Description,
        file: &str,
        request: Request,
        progress: Progress,
    ) -> Result<Self, Error> {
        let options = request.options(d, file)?;
        let (command, certify) = (request.provenance, request.certify);
        analyze::with_described_arm(
            d,
            file,
            Run {
                options,
                certify,
                command,
                progress,
            },
        )
    }
}

#[pymethods]
impl Study {
    /// `study.json`, as the CLI writes it.
    fn summary_json(&self) -> &str {
        &self.json
    }

    /// The tables, as the CLI prints them.
    fn tables(&self) -> &str {
        &self.tables
    }

    /// Writes `study.json`, and with `figures`, `report` and `animations` (frames per
    /// run) the figures, `report.html` and the GIFs, to `out` (GIL released); the
    /// figures' stems.
    #[pyo3(signature = (out, figures=true, report=true, animations=None))]
    fn write(
        &self,
        py: Python<'_>,
        out: std::path::PathBuf,
        figures: bool,
        report: bool,
        animations: Option<usize>,
    ) -> PyResult<Vec<String>> {
        let outputs = Outputs {
            figures,
            report,
            animations,
            provenance: &self.command,
        };
        let kept = &self.kept;
        py.detach(|| kept.write(&out, &outputs))
            .map_err(|e| to_py(py, e))
    }
}
