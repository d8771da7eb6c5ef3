//! The design gradient of `start_h`, H at the two-stage start, for the gradient method.
//!
//! At the start θ* (the global maximum of H on the self-motion manifold f(θ, p) = x0) the
//! Lagrangian H − λᵀ(f − x0) is stationary in θ (Eqs. 6–9: Jᵀλ = ∇H), so the envelope
//! theorem gives dH*/dp = ∂H/∂p − λᵀ ∂f/∂p at fixed θ*. Each ∂/∂p is one forward pass of
//! the arm's tape in num-dual's `Dual64` with the parameter seeded
//! ([`Interpreted::parameter_derivative`]).

use nullspace_codegen::spec::Value;
use nullspace_interp::description::Description;
use nullspace_interp::{ArmWork, Interpreted};
use nullspace_runtime::{PlanarArm, Quantity, multiplier};

use super::objective::global_maximum;
use super::{Knob, Request, Task, Term, Variable};
use crate::analyze::with_described_arm;
use crate::error::Error;

/// The description with every variable a parameter at its value, and each variable's
/// parameter index: what the tape differentiates with respect to.
fn as_parameters(
    d: &Description,
    vars: &[Variable],
    x: &[f64],
) -> Result<(Description, Vec<usize>), Error> {
    let mut out = super::apply(d, vars, x)?;
    let mut index = Vec::new();
    for (v, &value) in vars.iter().zip(x) {
        let new = |out: &mut Description| {
            out.spec.params.push(format!("{}__design", v.name));
            out.values.push(Some(value));
            let k = out.spec.params.len() - 1;
            u16::try_from(k)
                .map(|p| (k, p))
                .map_err(|_| Error::invalid("vary", "too many parameters for the design gradient"))
        };
        index.push(match v.knob {
            Knob::Parameter(k) => k,
            Knob::Length(j) => {
                let (k, p) = new(&mut out)?;
                out.spec.joints[j].a = Value::Param(p);
                k
            }
            Knob::Offset(j) => {
                let (k, p) = new(&mut out)?;
                out.spec.joints[j].theta = Value::Param(p);
                k
            }
        });
    }
    Ok((out, index))
}

/// H* and dH*/dp for each parameter in `index`, on the arm's type.
struct Work<'a> {
    task: &'a Task,
    index: &'a [usize],
}

impl ArmWork for Work<'_> {
    type Output = Result<(f64, Vec<f64>), Error>;
    fn on<const N: usize, const M: usize, const R: usize>(
        self,
        arm: &Interpreted<N, M, R>,
    ) -> Self::Output {
        let start = global_maximum(arm, self.task)?;
        let lambda = multiplier(&arm.evaluate(&start.theta));
        let grad = self
            .index
            .iter()
            .map(|&p| {
                let dh = arm.parameter_derivative(Quantity::Criterion, &start.theta, p)[0].1;
                let df = arm.parameter_derivative(Quantity::Position, &start.theta, p);
                dh - lambda.iter().zip(&df).map(|(l, (_, d))| l * d).sum::<f64>()
            })
            .collect();
        Ok((start.h, grad))
    }
}

/// The request's objective and its gradient in the variables at `x`, for an objective
/// of `start_h` terms only (the one differentiable objective).
///
/// # Errors
/// [`Error::Invalid`] (`method`) for an objective with another term; as
/// [`with_described_arm`] and the analysis for a design that cannot be evaluated.
///
/// # Example
/// ```
/// use nullspace_commands::optimize::{Objective, Request, Variable, gradient_at};
/// let d = nullspace_commands::load(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/paper.toml"))).unwrap();
/// let request = Request {
///     vary: vec![Variable::parse(&d, "a3=1.5:3").unwrap()],
///     objective: Objective::parse("start_h").unwrap(),
///     ..Request::default()
/// };
/// let (h, g) = gradient_at(&d, "paper.toml", &request, &[2.0]).unwrap();
/// assert!((h - 8.6625).abs() < 1e-4); // Section IV's global maximum
/// assert!(g[0] > 0.0); // a longer third link raises it
/// ```
pub fn gradient_at(
    d: &Description,
    file: &str,
    request: &Request,
    x: &[f64],
) -> Result<(f64, Vec<f64>), Error> {
    let weight = smooth_weight(request)?;
    let (design, index) = as_parameters(d, &request.vary, x)?;
    let work = Work {
        task: &request.task,
        index: &index,
    };
    let (h, grad) = with_described_arm(&design, file, work)?;
    Ok((weight * h, grad.into_iter().map(|g| weight * g).collect()))
}

/// Σ w over the objective's terms, all of which must be `start_h`.
pub(crate) fn smooth_weight(request: &Request) -> Result<f64, Error> {
    if let Some((_, t)) = request
        .objective
        .terms
        .iter()
        .find(|(_, t)| *t != Term::StartH)
    {
        return Err(Error::invalid(
            "method",
            format!(
                "the gradient method needs a differentiable objective (start_h); {} is not: \
                 use the Nelder–Mead method for it",
                t.name()
            ),
        ));
    }
    Ok(request.objective.terms.iter().map(|(w, _)| w).sum())
}
