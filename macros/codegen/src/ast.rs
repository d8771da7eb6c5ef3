//! The derive input as a typed model: the struct, its attributes and fields,
//! validated into an [`ArmSpec`]. Every problem is reported, spanned, at once.

use syn::{Data, DeriveInput, Fields, Ident, Type};

use crate::attr::{self, ArmAttr, DhAttr, ValueAttr};
use crate::ctxt::Ctxt;
use crate::spec::{ArmSpec, JointSpec, MAX_JOINTS, Task, Value};

/// What emission needs beyond the spec: the struct and its parameter fields.
pub struct Input<'a> {
    /// The struct's name.
    pub ident: &'a Ident,
    /// The validated description.
    pub spec: ArmSpec,
    /// The field read for each runtime parameter, in index order, with its type.
    pub param_fields: Vec<(&'a Ident, &'a Type)>,
    /// The struct's one type parameter, the scalar its solvers compute in (`f64` if none).
    pub scalar: Option<&'a Ident>,
}

/// What could be learnt from an input with errors, for the fallback impl.
pub struct Shape {
    /// n, if the `#[dh]` attributes could be counted.
    pub n: usize,
    /// The task.
    pub task: Task,
}

impl<'a> Input<'a> {
    /// Parses and validates; on failure returns every error and, when the
    /// dimensions are known and valid, the shape of the arm for a fallback impl.
    pub fn from_syn(input: &'a DeriveInput) -> Result<Self, (syn::Error, Option<Shape>)> {
        let cx = Ctxt::default();
        let fields = struct_fields(&cx, input);

        let mut arm = ArmAttr::default();
        let mut arm_seen = false;
        let mut dh = Vec::new();
        for a in &input.attrs {
            if a.path().is_ident("arm") {
                if arm_seen {
                    cx.error_spanned_by(
                        a,
                        "duplicate #[arm] attribute: give `task = ...` in one #[arm]",
                    );
                }
                arm_seen = true;
                attr::parse_arm(&cx, a, &mut arm);
            } else if a.path().is_ident("dh") {
                dh.push(attr::parse_dh(&cx, a));
            }
        }
        for f in fields.iter().flat_map(|f| f.iter()) {
            for a in &f.attrs {
                if a.path().is_ident("dh") || a.path().is_ident("arm") {
                    cx.error_spanned_by(a, "#[dh] and #[arm] go on the struct, not on a field: one #[dh(...)] per joint, base to tip, above the struct");
                }
            }
        }
        let scalar = scalar_param(&cx, &input.generics);

        let task = arm.task.map_or(Task::Position, |(t, _)| t);
        let task_span = arm.task.map_or_else(|| input.ident.span(), |(_, s)| s);
        let n = dh.len();
        let m = task.dim();
        if fields.is_none() {
            // an enum or union: already reported, and counting joints would only add noise
        } else if n == 0 {
            cx.error_spanned_by(&input.ident, "#[derive(PlanarArm)] needs one #[dh(revolute | prismatic, a = ...)] attribute per joint, base to tip");
        } else if n <= m {
            let task_name = if task == Task::Position {
                "position"
            } else {
                "pose"
            };
            cx.push(syn::Error::new(
                task_span,
                format!("a {task_name} task has {m} coordinates, so the arm needs at least {} joints to be redundant: found {n} #[dh] attribute{}", m + 1, if n == 1 { "" } else { "s" }),
            ));
        } else if n > MAX_JOINTS {
            cx.error_spanned_by(
                dh[MAX_JOINTS].original,
                format!("at most {MAX_JOINTS} joints are supported (found {n}): the generated code grows like n³ and its compile time with it"),
            );
        }

        let mut params: Vec<(&'a Ident, &'a Type)> = Vec::new();
        let mut joints = Vec::new();
        for d in &dh {
            joints.push(joint(&cx, d, fields, scalar, &mut params));
        }
        if task == Task::Pose
            && !dh.is_empty()
            && dh
                .iter()
                .all(|d| matches!(d.kind, Some((crate::spec::JointKind::Prismatic, _))))
        {
            cx.push(syn::Error::new(task_span, "a pose task needs at least one revolute joint: with prismatic joints only, the orientation never changes"));
        }

        // A fallback impl needs valid dimensions, and a struct it can name without generics.
        let shape_ok =
            n > m && n <= MAX_JOINTS && fields.is_some() && input.generics.params.is_empty();
        if let Err(e) = cx.check() {
            return Err((e, shape_ok.then_some(Shape { n, task })));
        }
        let spec = ArmSpec {
            task,
            joints: joints.into_iter().map(Option::unwrap).collect(),
            params: params.iter().map(|(i, _)| i.to_string()).collect(),
        };
        Ok(Input {
            ident: &input.ident,
            spec,
            param_fields: params,
            scalar,
        })
    }
}

/// The scalar type parameter: none, or exactly one type parameter without a where
/// clause (`struct Arm<T>`); anything else is reported.
fn scalar_param<'a>(cx: &Ctxt, generics: &'a syn::Generics) -> Option<&'a Ident> {
    let mut types = generics.type_params();
    let first = types.next();
    let only_types = generics
        .params
        .iter()
        .all(|p| matches!(p, syn::GenericParam::Type(_)));
    if !only_types || types.next().is_some() || generics.where_clause.is_some() {
        cx.error_spanned_by(generics, "#[derive(PlanarArm)] takes at most one generic parameter, a type: the scalar the solvers compute in (`struct Arm<T> { l1: T }`, used as `Arm<f64>`, `Arm<f32>` or `Arm<Dual64>`)");
        return None;
    }
    first.map(|t| &t.ident)
}

/// The named fields (empty for unit structs); errors for enums and unions.
fn struct_fields<'a>(cx: &Ctxt, input: &'a DeriveInput) -> Option<&'a Fields> {
    match &input.data {
        Data::Struct(s) => Some(&s.fields),
        Data::Enum(e) => {
            cx.error_spanned_by(
                e.enum_token,
                "#[derive(PlanarArm)] works on structs, not enums: describe one arm per struct",
            );
            None
        }
        Data::Union(u) => {
            cx.error_spanned_by(
                u.union_token,
                "#[derive(PlanarArm)] works on structs, not unions",
            );
            None
        }
    }
}

/// One joint: its kind, and `a` and `theta` resolved to constants or parameters.
fn joint<'a>(
    cx: &Ctxt,
    d: &DhAttr,
    fields: Option<&'a Fields>,
    scalar: Option<&Ident>,
    params: &mut Vec<(&'a Ident, &'a Type)>,
) -> Option<JointSpec> {
    let kind = match d.kind {
        Some((k, _)) => Some(k),
        None if d.reported => None,
        None => {
            cx.error_spanned_by(
                d.original,
                "missing joint kind in #[dh]: start with `revolute` or `prismatic`",
            );
            None
        }
    };
    let a = match &d.a {
        Some(v) => resolve(cx, v, fields, scalar, params),
        None if d.reported => None,
        None => {
            cx.error_spanned_by(
                d.original,
                "missing link length in #[dh]: add `a = <number or f64 field>`",
            );
            None
        }
    };
    let theta = match &d.theta {
        Some(v) => resolve(cx, v, fields, scalar, params),
        None => Some(Value::Const(0.0)),
    };
    Some(JointSpec {
        kind: kind?,
        a: a?,
        theta: theta?,
    })
}

fn resolve<'a>(
    cx: &Ctxt,
    v: &ValueAttr,
    fields: Option<&'a Fields>,
    scalar: Option<&Ident>,
    params: &mut Vec<(&'a Ident, &'a Type)>,
) -> Option<Value> {
    match v {
        ValueAttr::Number(x) => Some(Value::Const(*x)),
        ValueAttr::Field(name) => {
            let field = fields?.iter().find(|f| f.ident.as_ref() == Some(name));
            let Some(field) = field else {
                cx.error_spanned_by(name, format!("no field `{name}` in this struct: a field named in #[dh] must exist and have type f64"));
                return None;
            };
            let ident = field.ident.as_ref().unwrap();
            if let Some(t) = scalar {
                let is_scalar =
                    matches!(&field.ty, Type::Path(p) if p.qself.is_none() && p.path.is_ident(t));
                if !is_scalar {
                    cx.error_spanned_by(&field.ty, format!("field `{name}` is a link length or angle in #[dh] of an arm generic over `{t}`, so its type must be `{t}`"));
                    return None;
                }
            } else if let Some(found) = wrong_primitive(&field.ty) {
                cx.error_spanned_by(&field.ty, format!("field `{name}` is a link length or angle in #[dh], so it must be `f64`, not `{found}`"));
                return None;
            }
            let index = match params.iter().position(|(i, _)| *i == ident) {
                Some(k) => k,
                None => {
                    params.push((ident, &field.ty));
                    params.len() - 1
                }
            };
            Some(Value::Param(index as u16))
        }
    }
}

/// The name of a primitive type other than f64 (aliases are checked by the compiler
/// instead, at a span on the field's type).
fn wrong_primitive(ty: &Type) -> Option<String> {
    const OTHERS: [&str; 14] = [
        "f32", "i8", "i16", "i32", "i64", "i128", "isize", "u8", "u16", "u32", "u64", "u128",
        "usize", "bool",
    ];
    match ty {
        Type::Path(p) if p.qself.is_none() => {
            let id = p.path.get_ident()?.to_string();
            OTHERS.contains(&id.as_str()).then_some(id)
        }
        Type::Reference(_) | Type::Array(_) | Type::Tuple(_) | Type::Slice(_) | Type::Ptr(_) => {
            Some(quote::ToTokens::to_token_stream(ty).to_string())
        }
        _ => None,
    }
}
