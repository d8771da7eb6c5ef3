//! The derive input as a typed model: the struct, its attributes and fields,
//! validated into an [`ArmSpec`]. Every problem is reported, spanned, at once.

use quote::ToTokens;
use syn::{Attribute, Data, DeriveInput, Fields, Ident, Type};

use crate::attr::{self, ArmAttr, JointAttr, ValueAttr};
use crate::ctxt::Ctxt;
use crate::spec::{
    ArmSpec, Criterion, DhError, JointKind, JointSpec, MAX_JOINTS, Task, Value, check, check_limits,
};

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
pub struct Shape<'a> {
    /// n, the joints counted in `#[joints]`.
    pub n: usize,
    /// The task.
    pub task: Task,
    /// The struct's scalar type parameter, if it has one.
    pub scalar: Option<&'a Ident>,
}

impl<'a> Input<'a> {
    /// Parses and validates; on failure returns every error and, when the
    /// dimensions are known and valid, the shape of the arm for a fallback impl.
    pub fn from_syn(input: &'a DeriveInput) -> Result<Self, (syn::Error, Option<Shape<'a>>)> {
        let cx = Ctxt::default();
        let fields = struct_fields(&cx, input);

        let mut arm = ArmAttr::default();
        let mut arm_seen = false;
        let mut joints_attr: Option<&Attribute> = None;
        let mut joint_attrs = Vec::new();
        let mut readable_syntax = true;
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
            } else if a.path().is_ident("joints") {
                if joints_attr.is_some() {
                    cx.error_spanned_by(a, "duplicate #[joints] attribute: list every joint in one #[joints(...)], base to tip");
                } else {
                    joints_attr = Some(a);
                    match attr::parse_joints(&cx, a) {
                        Some(j) => joint_attrs = j,
                        None => readable_syntax = false,
                    }
                }
            }
        }
        for f in fields.iter().flat_map(|f| f.iter()) {
            for a in &f.attrs {
                if ["joints", "arm"].iter().any(|n| a.path().is_ident(n)) {
                    cx.error_spanned_by(a, "#[joints] and #[arm] go on the struct, not on a field");
                }
            }
        }
        let scalar = scalar_param(&cx, &input.generics);

        let task = arm.task.map_or(Task::Position, |(t, _)| t);
        let mut params: Vec<(&'a Ident, &'a Type)> = Vec::new();
        let joints: Vec<Option<JointSpec>> = joint_attrs
            .iter()
            .map(|j| joint(&cx, j, fields, scalar, &mut params))
            .collect();

        // The shared rules, on what could be read (an unreadable kind counts as revolute,
        // an unreadable value as a parameter, so that nothing is reported twice).
        if fields.is_some() && readable_syntax && (joints_attr.is_some() || cx.len() == 0) {
            let readable: Vec<JointSpec> = joint_attrs
                .iter()
                .zip(&joints)
                .map(|(attr, j)| {
                    j.unwrap_or(JointSpec {
                        kind: attr.kind.unwrap_or(JointKind::Revolute),
                        a: Value::Param(0),
                        theta: Value::Param(0),
                    })
                })
                .collect();
            // Where each error points: the task, the joint or value it names, else the
            // whole #[joints] attribute (or the struct's name when there is none).
            let whole = || {
                joints_attr.map_or_else(|| input.ident.to_token_stream(), ToTokens::to_token_stream)
            };
            check(task, &readable, |e| {
                let span = match &e {
                    DhError::NoJoints => {
                        cx.error_spanned_by(whole(), "#[derive(PlanarArm)] needs the joints, base to tip: `#[joints(revolute { a: 1.0 }, revolute { a: 1.0 }, revolute { a: 1.0 })]`");
                        return;
                    }
                    DhError::NotRedundant { .. } | DhError::OrientationUncontrolled => {
                        arm.task.map(|(_, s)| s)
                    }
                    DhError::TooManyJoints { .. } => Some(joint_attrs[MAX_JOINTS].span),
                    DhError::NonFiniteLength { joint, .. } => {
                        joint_attrs[*joint].a.as_ref().map(|v| v.1)
                    }
                    DhError::NonFiniteAngle { joint, .. } => {
                        joint_attrs[*joint].theta.as_ref().map(|v| v.1)
                    }
                    _ => None,
                };
                match span {
                    Some(span) => cx.push(syn::Error::new(span, e)),
                    None => cx.error_spanned_by(whole(), e),
                }
            });
        }

        let (criterion, limits) =
            criterion_and_limits(&cx, &arm, &joint_attrs, fields, scalar, &mut params);

        // A fallback impl needs valid dimensions.
        let n = joints.len();
        let m = task.dim();
        let shape_ok = n > m && n <= MAX_JOINTS && fields.is_some() && scalar_ok(&input.generics);
        if let Err(e) = cx.check() {
            return Err((e, shape_ok.then_some(Shape { n, task, scalar })));
        }
        let spec = ArmSpec {
            task,
            joints: joints.into_iter().map(Option::unwrap).collect(),
            params: params.iter().map(|(i, _)| i.to_string()).collect(),
            criterion,
            limits,
        };
        Ok(Input {
            ident: &input.ident,
            spec,
            param_fields: params,
            scalar,
        })
    }
}

/// The joints' limits (empty when none has any) and the criterion, read and checked:
/// names in the criterion are measures or fields (which become parameters).
fn criterion_and_limits<'a>(
    cx: &Ctxt,
    arm: &ArmAttr,
    joints: &[JointAttr],
    fields: Option<&'a Fields>,
    scalar: Option<&Ident>,
    params: &mut Vec<(&'a Ident, &'a Type)>,
) -> (Criterion, Vec<Option<(f64, f64)>>) {
    let mut limits: Vec<Option<(f64, f64)>> =
        joints.iter().map(|j| j.limits.map(|l| l.0)).collect();
    let limits_ok = match check_limits(&limits) {
        Err(e @ DhError::BadLimits { joint, .. }) => {
            cx.push(syn::Error::new(joints[joint].limits.unwrap().1, e));
            false
        }
        _ => true,
    };
    if limits.iter().all(Option::is_none) {
        limits.clear();
    }
    let Some(expr) = &arm.criterion else {
        return (Criterion::default(), limits);
    };
    let names: Vec<String> = fields
        .iter()
        .flat_map(|f| f.iter())
        .filter_map(|f| f.ident.as_ref().map(ToString::to_string))
        .collect();
    let mut field = |id: &Ident| -> Option<usize> {
        fields?.iter().find(|f| f.ident.as_ref() == Some(id))?;
        // a field of the wrong type is reported by `resolve`; 0 stands in
        let role = "a parameter of the criterion";
        match resolve(
            cx,
            role,
            &ValueAttr::Field(id.clone()),
            fields,
            scalar,
            params,
        ) {
            Some(Value::Param(k)) => Some(k as usize),
            _ => Some(0),
        }
    };
    match crate::criterion::parse(expr, joints.len(), &mut field, &names) {
        Ok(c) => {
            let n = joints.len();
            // (limits already reported are not reported again through the criterion)
            let checked = if limits_ok {
                c.check(n, &limits, usize::MAX)
            } else {
                Ok(())
            };
            if let Err(e) = checked {
                cx.error_spanned_by(expr, e);
            }
            (c, limits)
        }
        Err(errors) => {
            for e in errors {
                cx.push(e);
            }
            (Criterion::default(), limits)
        }
    }
}

/// Whether the generics are none or one plain type parameter (what [`scalar_param`] accepts).
fn scalar_ok(generics: &syn::Generics) -> bool {
    generics.where_clause.is_none()
        && generics.params.len() <= 1
        && generics
            .params
            .iter()
            .all(|p| matches!(p, syn::GenericParam::Type(t) if t.bounds.is_empty()))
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
    d: &JointAttr,
    fields: Option<&'a Fields>,
    scalar: Option<&Ident>,
    params: &mut Vec<(&'a Ident, &'a Type)>,
) -> Option<JointSpec> {
    let a = match &d.a {
        Some((v, _)) => resolve(cx, JOINT_VALUE, v, fields, scalar, params),
        None if d.reported => None,
        None => {
            cx.push(syn::Error::new(
                d.span,
                "missing link length: add `a: <number or field>` to this joint",
            ));
            None
        }
    };
    let theta = match &d.theta {
        Some((v, _)) => resolve(cx, JOINT_VALUE, v, fields, scalar, params),
        None => Some(Value::Const(0.0)),
    };
    Some(JointSpec {
        kind: d.kind?,
        a: a?,
        theta: theta?,
    })
}

fn resolve<'a>(
    cx: &Ctxt,
    role: &str,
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
                cx.error_spanned_by(name, format!("no field `{name}` in this struct: a value named in #[joints] is read from a field of the scalar type (f64, or `T` for `Arm<T>`)"));
                return None;
            };
            let ident = field.ident.as_ref().unwrap();
            if let Some(t) = scalar {
                let is_scalar =
                    matches!(&field.ty, Type::Path(p) if p.qself.is_none() && p.path.is_ident(t));
                if !is_scalar {
                    cx.error_spanned_by(&field.ty, format!("field `{name}` is {role} of an arm generic over `{t}`, so its type must be `{t}`"));
                    return None;
                }
            } else if let Some(found) = wrong_primitive(&field.ty) {
                cx.error_spanned_by(&field.ty, format!("field `{name}` is {role}, so it must be `f64`, not `{found}` (or make the arm generic: `struct Arm<T>` with `{name}: T`)"));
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

/// What a field read by `#[joints]` is, for errors.
const JOINT_VALUE: &str = "a link length or angle in #[joints]";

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
