//! Many configurations as one numpy-shaped table, the rows filled in parallel.

use nullspace_runtime::{PlanarArm, Quantity, SVector};

use super::quantities::{Quantities, dims, names, put_bundle, reason, row};
use super::{Request, with_described_arm};
use crate::error::Error;
use nullspace_interp::description::Description;
use nullspace_interp::{ArmWork, Interpreted};

/// The quantities at k configurations as one table: each row the entries of every
/// quantity in turn (row-major, NaN where undefined), as a numpy caller wants them.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// Each quantity's name and array shape ([`Entry::dims`](super::Entry::dims)), in column order.
    pub columns: Vec<(&'static str, Vec<usize>)>,
    /// k rows of the columns' total size, row-major.
    pub values: Vec<f64>,
    /// Each row's reason for what is undefined there.
    pub reasons: Vec<Option<String>>,
}

impl Table {
    /// The length of a row: the columns' total size.
    pub fn width(&self) -> usize {
        self.columns
            .iter()
            .map(|(_, d)| d.iter().product::<usize>())
            .sum()
    }
}

/// `table`'s work: each row written into its place in one buffer.
struct Fill<'a>(Request<'a>);

impl ArmWork for Fill<'_> {
    type Output = Result<Table, Error>;
    fn on<const N: usize, const M: usize, const R: usize>(
        self,
        arm: &Interpreted<N, M, R>,
    ) -> Self::Output {
        let r = self.0;
        let at = |i: usize| {
            let (q, qd) = r.row(N, i);
            row(arm, q, qd, r.quantities)
        };
        let first = at(0);
        let columns: Vec<(&'static str, Vec<usize>)> = first
            .entries
            .iter()
            .map(|e| (e.name, e.dims.clone()))
            .collect();
        let width: usize = columns
            .iter()
            .map(|(_, d)| d.iter().product::<usize>())
            .sum();
        let put = |row: Quantities, out: &mut [f64]| {
            let mut start = 0;
            for e in row.entries {
                let size: usize = e.dims.iter().product();
                let cell = &mut out[start..start + size];
                match e.values {
                    Some(v) => cell.copy_from_slice(&v),
                    None => cell.fill(f64::NAN),
                }
                start += size;
            }
            row.reason
        };
        let k = r.q.len() / N;
        check_rows(k, width, 0)?;
        let mut values = vec![0.0; k * width];
        let mut reasons = vec![None; k];
        // Bundle quantities only: each row straight from `evaluate` into its place, the
        // same numbers without a vector per entry.
        let bundle: Option<Vec<(Quantity, usize)>> = first
            .entries
            .iter()
            .map(|e| {
                let q = Quantity::ALL.into_iter().find(|q| q.name() == e.name)?;
                q.in_bundle().then(|| (q, e.dims.iter().product()))
            })
            .collect();
        // (with every quantity asked for, the analysis's are too: `bundle` is None)
        if let Some(bundle) = bundle
            && width > 0
        {
            blocks(&mut values, &mut reasons, width, &|i, out, reason| {
                let q = SVector::<f64, N>::from_column_slice(r.row(N, i).0);
                let e = arm.evaluate(&q);
                let mut start = 0;
                for &(k, size) in &bundle {
                    put_bundle(&e, k, &mut out[start..start + size]);
                    start += size;
                }
                *reason = self::reason(arm, &q, &e);
            })?;
        } else if width > 0 {
            reasons[0] = put(first, &mut values[..width]);
            blocks(
                &mut values[width..],
                &mut reasons[1..],
                width,
                &|i, out, reason| {
                    *reason = put(at(i + 1), out);
                },
            )?;
        }
        Ok(Table {
            columns,
            values,
            reasons,
        })
    }
}

/// Rows per block: the flag a caller may raise (Ctrl-C in Python) is read between blocks,
/// so a table of fewer rows is not worth watching.
pub const ROWS_PER_BLOCK: usize = 4096;

/// Writes row `i`'s values and its reason (why a value is undefined, if one is).
type FillRow<'a> = dyn Fn(usize, &mut [f64], &mut Option<String>) + Sync + 'a;

/// `fill(i, row i's values, row i's reason)` for every row, in parallel within blocks of
/// [`ROWS_PER_BLOCK`] rows; `Err(Interrupted)` between blocks once the caller's flag is
/// raised. (`fill` behind `dyn`: rayon's generics compiled once, not per arm shape.)
fn blocks(
    values: &mut [f64],
    reasons: &mut [Option<String>],
    width: usize,
    fill: &FillRow<'_>,
) -> Result<(), Error> {
    use rayon::prelude::*;
    let chunks = values
        .chunks_mut(ROWS_PER_BLOCK * width)
        .zip(reasons.chunks_mut(ROWS_PER_BLOCK));
    for (b, (values, reasons)) in chunks.enumerate() {
        nullspace_analysis::interrupt::check()?;
        values
            .par_chunks_mut(width)
            .zip(reasons.par_iter_mut())
            .enumerate()
            .for_each(|(i, (out, reason))| fill(b * ROWS_PER_BLOCK + i, out, reason));
    }
    Ok(())
}

/// The quantities at k configurations as one [`Table`], the rows computed in parallel;
/// the request as for [`at`](super::at).
///
/// # Errors
/// As [`at`](super::at).
///
/// # Example
/// ```
/// let d = nullspace_commands::load(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/paper.toml"))).unwrap();
/// use nullspace_commands::eval::{Request, table};
/// let q = [0.0, 1.0, -0.5, 0.0, 0.0, 0.0];
/// let t = table(&d, "paper.toml", &Request { q: &q, qd: None, quantities: Some(&["jacobian", "lambda"]) }).unwrap();
/// assert_eq!(t.columns, vec![("jacobian", vec![2, 3]), ("lambda", vec![2])]);
/// assert_eq!(t.values.len(), 2 * t.width());
/// assert!(t.values[8 + 6].is_nan() && t.reasons[1].is_some()); // λ at a singularity
/// ```
pub fn table(d: &Description, file: &str, request: &Request) -> Result<Table, Error> {
    request.check(d.spec.n())?;
    with_described_arm(d, file, Fill(*request))
}

/// [`Error::TooLarge`] (`q`) when a table of `rows` × `width` values, with `extra` bytes
/// more per row, does not fit in memory.
fn check_rows(rows: usize, width: usize, extra: usize) -> Result<(), Error> {
    // the values and each row's reason
    let per_row = (width * size_of::<f64>() + size_of::<Option<String>>() + extra) as u64;
    crate::resources::check("q", (rows as u64).saturating_mul(per_row), |available| {
        format!(
            "{rows} rows of {width} values; give at most {} rows at a time, or fewer quantities",
            available / per_row
        )
    })
}

/// Refuses a table of `rows` configurations of the described arm (with `qd` when
/// `with_qd`, only `quantities` when some are named) whose values, with a copy of the
/// configurations, do not fit in memory: for a caller (Python) that would copy `rows`
/// configurations first. The size comes from the quantities' shapes: no arm is built.
///
/// # Errors
/// [`Error::TooLarge`] (`q`); [`Error::Invalid`] for an unknown quantity.
///
/// # Example
/// ```
/// let d = nullspace_commands::load(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/paper.toml"))).unwrap();
/// use nullspace_commands::eval::check_rows_fit;
/// assert!(check_rows_fit(&d, 1000, false, None).is_ok());
/// if nullspace_commands::resources::available().is_some() {
///     let e = check_rows_fit(&d, 1 << 40, false, None).unwrap_err();
///     assert!(e.to_string().contains("1099511627776 rows of 74 values"), "{e}");
/// }
/// ```
pub fn check_rows_fit(
    d: &Description,
    rows: usize,
    with_qd: bool,
    quantities: Option<&[&str]>,
) -> Result<(), Error> {
    let (n, m) = (d.spec.n(), d.spec.m());
    let zeros = vec![0.0; n];
    Request {
        q: &zeros,
        qd: with_qd.then_some(&zeros[..]),
        quantities,
    }
    .check(n)?;
    let width: usize = names(with_qd)
        .into_iter()
        .filter(|name| quantities.is_none_or(|w| w.contains(name)))
        .map(|name| dims(name, n, m).iter().product::<usize>())
        .sum();
    check_rows(
        rows,
        width,
        n * size_of::<f64>() * (1 + usize::from(with_qd)),
    )
}
