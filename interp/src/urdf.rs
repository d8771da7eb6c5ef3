//! Planar arms from URDF. The chain of joints from a base link to a tip link becomes an
//! arm when it moves in one plane: every revolute (or continuous) joint's axis along one
//! direction n and every prismatic axis normal to n, read at the zero configuration after
//! composing the joints' and links' origins. Offsets along n (links side by side) stay out
//! of the plane, and the tip's is reported ([`Plane::normal_offset`]): every point moves in
//! a plane normal to n. Fixed joints fold into the next joint's `a` and `theta`.
//!
//! The plane's coordinates ([`Plane`]): the origin is the first moving joint (a
//! translation before it is taken into the task frame, and [`Plane`] says so), x is the
//! base link's first axis not along n, projected onto the plane, and y = n × x. For a pose
//! task, φ is the angle of the tip link's x axis in that plane, less [`Plane::phi_offset`].
//!
//! Anything else is refused with the joint named and why: an axis not parallel (or
//! opposite: a joint that turns the other way), a prismatic axis out of the plane, a
//! mimic, floating or planar joint, a prismatic joint whose next joint is not along its axis. Errors are
//! [`DescriptionError`]s at the element's line and column.

use nalgebra::{Matrix3, Rotation3, Vector3};
use nullspace_runtime::wrap;

use crate::description::{Description, DescriptionError};
use crate::parts::{self, Field, JointParts, Number, Parts};

/// What to read from a URDF file.
#[derive(Clone, Debug, Default)]
pub struct UrdfOptions {
    /// The link the chain starts at; `None`: the root link.
    pub base: Option<String>,
    /// The link the chain ends at; `None`: the one leaf below the base.
    pub tip: Option<String>,
    /// `"position"` (`None`) or `"pose"`.
    pub task: Option<String>,
}

/// Where the arm's plane lies in the base link's frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Plane {
    /// The base link.
    pub base: String,
    /// The tip link.
    pub tip: String,
    /// The moving joints, base to tip (the arm's joints 1..n).
    pub joints: Vec<String>,
    /// The task frame's origin: the first moving joint, in the base frame.
    pub origin: [f64; 3],
    /// The plane's x axis, in the base frame.
    pub x: [f64; 3],
    /// The plane's y axis (n × x), in the base frame.
    pub y: [f64; 3],
    /// The revolute axis n, in the base frame.
    pub normal: [f64; 3],
    /// The tip link's angle at the zero configuration less the arm's: φ of the tip link's
    /// x axis is the task's φ plus this.
    pub phi_offset: f64,
    /// How far along the normal the tip lies from the task plane (through the first
    /// joint): the same at every configuration, since every point moves in a plane
    /// normal to n.
    pub normal_offset: f64,
}

impl std::fmt::Display for Plane {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let v = |a: &[f64; 3]| format!("({:.6}, {:.6}, {:.6})", a[0], a[1], a[2]);
        write!(
            f,
            "chain `{}` → `{}` ({}); the task frame, in `{}`'s: origin {} (the first joint), x along {}, y along {}, normal {}",
            self.base,
            self.tip,
            self.joints.join(", "),
            self.base,
            v(&self.origin),
            v(&self.x),
            v(&self.y),
            v(&self.normal),
        )?;
        if self.normal_offset != 0.0 {
            write!(
                f,
                "; the tip is {:.6} along the normal from it",
                self.normal_offset
            )?;
        }
        if self.phi_offset != 0.0 {
            write!(
                f,
                "; the tip link's angle is φ + {:.6} rad",
                self.phi_offset
            )?;
        }
        Ok(())
    }
}

/// Below this a length, a sine or an offset counts as zero (URDF numbers are written to
/// a few digits; the tests' are exact).
const TOLERANCE: f64 = 1e-9;

struct Joint<'a> {
    node: roxmltree::Node<'a, 'a>,
    name: String,
    kind: String,
    parent: String,
    child: String,
    rotation: Matrix3<f64>,
    translation: Vector3<f64>,
    axis: Vector3<f64>,
    limits: Option<(f64, f64)>,
    /// The joint it mimics: refused on the chain, harmless off it (a gripper's fingers).
    mimic: Option<String>,
}

/// Reads the arm between `options.base` and `options.tip` of the URDF `text` (the
/// contents of `file`).
///
/// # Errors
/// A [`DescriptionError`] at the offending element: XML that does not parse, a link that
/// is not there, a chain that is not planar (with the joint and why).
///
/// # Example
/// ```
/// use nullspace_interp::urdf::{parse, UrdfOptions};
/// let link = |n: &str| format!("<link name=\"{n}\"/>");
/// let joint = |n: &str, p: &str, c: &str, x: f64| format!(
///     "<joint name=\"{n}\" type=\"continuous\"><parent link=\"{p}\"/><child link=\"{c}\"/>\
///      <origin xyz=\"{x} 0 0\"/><axis xyz=\"0 0 1\"/></joint>");
/// let text = format!("<robot name=\"three\">{}{}{}{}{}{}{}</robot>",
///     link("base"), link("l1"), link("l2"), link("tip"),
///     joint("j1", "base", "l1", 0.0), joint("j2", "l1", "l2", 1.0), joint("j3", "l2", "tip", 0.8))
///     + "";
/// // the tip link sits on the last joint: its link length is 0
/// let (d, plane) = parse("three.urdf", &text, &UrdfOptions::default()).unwrap();
/// assert_eq!((d.spec.n(), plane.joints.len()), (3, 3));
/// ```
pub fn parse(
    file: &str,
    text: &str,
    options: &UrdfOptions,
) -> Result<(Description, Plane), DescriptionError> {
    let at = |pos: roxmltree::TextPos, message: String| DescriptionError {
        file: file.to_string(),
        line: pos.row as usize,
        column: pos.col as usize,
        message,
    };
    let doc = roxmltree::Document::parse(text).map_err(|e| at(e.pos(), e.to_string()))?;
    let pos = |n: roxmltree::Node| doc.text_pos_at(n.range().start);
    let root = doc.root_element();
    if !root.has_tag_name("robot") {
        return Err(at(
            pos(root),
            format!(
                "the root element is <{}>, not <robot>",
                root.tag_name().name()
            ),
        ));
    }
    let links: Vec<&str> = root
        .children()
        .filter(|n| n.has_tag_name("link"))
        .filter_map(|n| n.attribute("name"))
        .collect();
    let mut joints = Vec::new();
    for n in root.children().filter(|n| n.has_tag_name("joint")) {
        joints.push(joint(n).map_err(|m| at(pos(n), m))?);
    }
    let robot = pos(root);
    let named = |which: &str, name: &Option<String>| -> Result<Option<String>, DescriptionError> {
        match name {
            Some(l) if !links.contains(&l.as_str()) => Err(at(
                robot,
                format!(
                    "no link named `{l}` for the {which} (links: {})",
                    links.join(", ")
                ),
            )),
            other => Ok(other.clone()),
        }
    };
    let base = match named("base", &options.base)? {
        Some(b) => b,
        None => {
            let roots: Vec<&str> = links
                .iter()
                .copied()
                .filter(|l| !joints.iter().any(|j| j.child == *l))
                .collect();
            match roots.as_slice() {
                [one] => one.to_string(),
                _ => {
                    return Err(at(
                        robot,
                        format!(
                            "{} root links ({}): name the base",
                            roots.len(),
                            roots.join(", ")
                        ),
                    ));
                }
            }
        }
    };
    let below = |link: &str| -> Vec<&str> {
        // every link under `link`, depth first
        let mut out = Vec::new();
        let mut stack = vec![link.to_string()];
        while let Some(l) = stack.pop() {
            for j in joints.iter().filter(|j| j.parent == l) {
                out.push(j.child.as_str());
                stack.push(j.child.clone());
            }
        }
        out
    };
    let tip = match named("tip", &options.tip)? {
        Some(t) => t,
        None => {
            // in the file's order
            let under = below(&base);
            let leaves: Vec<&str> = links
                .iter()
                .copied()
                .filter(|l| under.contains(l) && !joints.iter().any(|j| j.parent == *l))
                .collect();
            match leaves.as_slice() {
                [one] => one.to_string(),
                [] => {
                    return Err(at(
                        robot,
                        format!("no link below `{base}`: the chain has no joint"),
                    ));
                }
                _ => {
                    return Err(at(
                        robot,
                        format!(
                            "{} leaf links below `{base}` ({}): name the tip",
                            leaves.len(),
                            leaves.join(", ")
                        ),
                    ));
                }
            }
        }
    };
    // the chain, tip to base through the parents
    let mut chain: Vec<&Joint> = Vec::new();
    let mut link = tip.clone();
    while link != base {
        let Some(j) = joints.iter().find(|j| j.child == link) else {
            return Err(at(robot, format!("`{tip}` is not below `{base}`")));
        };
        if chain.len() > joints.len() {
            return Err(at(pos(j.node), "the joints form a loop".into()));
        }
        chain.push(j);
        link = j.parent.clone();
    }
    chain.reverse();
    planar(&chain, &base, &tip, options, &root, |n, m| at(pos(n), m))
}

/// One `<joint>` element, its origin composed into a rotation and a translation.
fn joint<'a>(n: roxmltree::Node<'a, 'a>) -> Result<Joint<'a>, String> {
    let name = n
        .attribute("name")
        .ok_or("a <joint> without a name")?
        .to_string();
    let kind = n
        .attribute("type")
        .ok_or_else(|| format!("joint `{name}` has no type"))?
        .to_string();
    let child = |tag: &str| n.children().find(|c| c.has_tag_name(tag));
    let link = |tag: &str| {
        child(tag)
            .and_then(|c| c.attribute("link"))
            .map(str::to_string)
            .ok_or_else(|| format!("joint `{name}` has no <{tag} link=…>"))
    };
    let numbers = |tag: &str, attr: &str, default: [f64; 3]| -> Result<[f64; 3], String> {
        let Some(s) = child(tag).and_then(|c| c.attribute(attr)) else {
            return Ok(default);
        };
        let v: Vec<f64> = s
            .split_whitespace()
            .map(str::parse)
            .collect::<Result<_, _>>()
            .map_err(|_| format!("joint `{name}`: <{tag} {attr}=\"{s}\"> is not three numbers"))?;
        match v.as_slice() {
            &[a, b, c] if v.iter().all(|x| x.is_finite()) => Ok([a, b, c]),
            _ => Err(format!(
                "joint `{name}`: <{tag} {attr}=\"{s}\"> is not three finite numbers"
            )),
        }
    };
    let [r, p, y] = numbers("origin", "rpy", [0.0; 3])?;
    let axis = Vector3::from(numbers("axis", "xyz", [1.0, 0.0, 0.0])?);
    // (a fixed joint's axis means nothing; some files write it as zero)
    let axis = if axis.norm() > TOLERANCE {
        axis.normalize()
    } else if kind == "fixed" {
        Vector3::x()
    } else {
        return Err(format!("joint `{name}`: the axis is zero"));
    };
    let limits = match child("limit") {
        Some(l) if kind == "revolute" || kind == "prismatic" => {
            let bound = |a: &str| l.attribute(a).map(str::parse::<f64>).transpose();
            match (bound("lower"), bound("upper")) {
                // lower = upper = 0 is URDF's default for both: no range given (files
                // that only mean to set effort and velocity write it)
                (Ok(Some(lo)), Ok(Some(hi))) if lo == 0.0 && hi == 0.0 => None,
                (Ok(Some(lo)), Ok(Some(hi))) => Some((lo, hi)),
                (Ok(None), Ok(None)) => None,
                _ => {
                    return Err(format!(
                        "joint `{name}`: <limit> needs numbers for lower and upper"
                    ));
                }
            }
        }
        _ => None,
    };
    Ok(Joint {
        node: n,
        name: name.clone(),
        kind,
        parent: link("parent")?,
        child: link("child")?,
        rotation: Rotation3::from_euler_angles(r, p, y).into_inner(),
        translation: Vector3::from(numbers("origin", "xyz", [0.0; 3])?),
        axis,
        limits,
        mimic: child("mimic").map(|m| m.attribute("joint").unwrap_or("?").to_string()),
    })
}

/// The chain's joints in the plane: the checks, then `a` and `theta` of each moving joint.
fn planar(
    chain: &[&Joint],
    base: &str,
    tip: &str,
    options: &UrdfOptions,
    root: &roxmltree::Node,
    at: impl Fn(roxmltree::Node, String) -> DescriptionError,
) -> Result<(Description, Plane), DescriptionError> {
    // world (base-frame) placement of each joint at q = 0
    let (mut rot, mut pos) = (Matrix3::identity(), Vector3::zeros());
    struct Moving<'j> {
        joint: &'j Joint<'j>,
        at: Vector3<f64>,
        axis: Vector3<f64>,
        rotation: Matrix3<f64>,
        /// To the next moving joint (or the tip) in this joint's frame: composed from the
        /// origins between, so that a link written as `0.6 0 0` has length 0.6, not the
        /// difference of two world positions.
        link: Vector3<f64>,
    }
    let mut moving: Vec<Moving> = Vec::new();
    // since the last moving joint, in its frame
    let (mut local_rot, mut local_pos) = (Matrix3::identity(), Vector3::zeros());
    for j in chain {
        if let Some(of) = &j.mimic {
            return Err(at(
                j.node,
                format!(
                    "joint `{}` mimics `{of}`: a mimic joint is not an independent joint variable",
                    j.name
                ),
            ));
        }
        pos += rot * j.translation;
        rot *= j.rotation;
        local_pos += local_rot * j.translation;
        local_rot *= j.rotation;
        if let Some(last) = moving.last_mut() {
            last.link = local_pos;
        }
        match j.kind.as_str() {
            "fixed" => {}
            "revolute" | "continuous" | "prismatic" => {
                moving.push(Moving {
                    joint: j,
                    at: pos,
                    axis: rot * j.axis,
                    rotation: rot,
                    link: Vector3::zeros(),
                });
                (local_rot, local_pos) = (Matrix3::identity(), Vector3::zeros());
            }
            "floating" | "planar" => {
                return Err(at(
                    j.node,
                    format!(
                        "joint `{}` is {}: it moves in more than one direction; a chain of revolute, continuous, prismatic and fixed joints is an arm",
                        j.name, j.kind
                    ),
                ));
            }
            other => {
                return Err(at(
                    j.node,
                    format!("joint `{}` has the unknown type `{other}`", j.name),
                ));
            }
        }
    }
    let (tip_at, tip_x) = (pos, rot * Vector3::x());
    let Some(first_revolute) = moving.iter().find(|m| m.joint.kind != "prismatic") else {
        return Err(at(
            *root,
            format!("the chain `{base}` → `{tip}` has no revolute joint: its plane is not defined"),
        ));
    };
    let n = first_revolute.axis;
    let name = |m: &Moving| m.joint.name.clone();
    for m in &moving {
        let along = m.axis.dot(&n);
        if m.joint.kind == "prismatic" {
            if along.abs() > TOLERANCE {
                return Err(at(
                    m.joint.node,
                    format!(
                        "joint `{}`: the prismatic axis leaves the plane (its component along the revolute axis is {along:.3e})",
                        name(m)
                    ),
                ));
            }
        } else if along < -1.0 + TOLERANCE {
            return Err(at(
                m.joint.node,
                format!(
                    "joint `{}`: the axis is opposite to `{}`'s, so the joint turns the other way: flip its <axis> (and its limits)",
                    name(m),
                    first_revolute.joint.name
                ),
            ));
        } else if along < 1.0 - TOLERANCE {
            return Err(at(
                m.joint.node,
                format!(
                    "joint `{}`: the axis is not parallel to `{}`'s (angle {:.3e} rad): the arm is not planar",
                    name(m),
                    first_revolute.joint.name,
                    along.clamp(-1.0, 1.0).acos()
                ),
            ));
        }
    }
    // Offsets along n (links side by side, as real arms are built) change nothing in the
    // plane: every point moves in a plane normal to n. The tip's is reported.
    let normal_offset = (tip_at - moving[0].at).dot(&n);
    // the plane's axes: the base frame's first axis not along n, projected
    let e = [Vector3::x(), Vector3::y(), Vector3::z()]
        .into_iter()
        .find(|e| e.dot(&n).abs() < 0.9)
        .unwrap_or_else(Vector3::x);
    let x = (e - n * e.dot(&n)).normalize();
    let y = n.cross(&x);
    let origin = moving[0].at;
    let angle = |v: Vector3<f64>| v.dot(&y).atan2(v.dot(&x));
    // Θ_k, the absolute angle of link k at q = 0; θ_k = Θ_k − Θ_{k−1}
    let mut before = 0.0;
    let mut joints = Vec::new();
    for (k, m) in moving.iter().enumerate() {
        let d = m.rotation * m.link;
        let (dx, dy) = (d.dot(&x), d.dot(&y));
        let (a, link) = if m.joint.kind == "prismatic" {
            let u = angle(m.axis);
            let across = dy * u.cos() - dx * u.sin();
            if across.abs() > TOLERANCE {
                let next = moving.get(k + 1).map_or(format!("the tip `{tip}`"), |n| {
                    format!("`{}`", n.joint.name)
                });
                return Err(at(
                    m.joint.node,
                    format!(
                        "joint `{}`: {next} is {across:.3e} across the prismatic axis; an arm's prismatic joint slides its link along it",
                        name(m)
                    ),
                ));
            }
            (dx * u.cos() + dy * u.sin(), u)
        } else if dx.hypot(dy) > TOLERANCE {
            // the link's length in the plane, from its own frame's numbers (a link written
            // `0.6 0 0` is 0.6, without the rounding of world coordinates)
            let normal = m.rotation.transpose() * n;
            ((m.link - normal * m.link.dot(&normal)).norm(), dy.atan2(dx))
        } else if k + 1 == moving.len() {
            // a tip on the last joint: its angle is the tip link's
            (0.0, angle(tip_x))
        } else {
            (0.0, before)
        };
        joints.push(JointParts {
            kind: if m.joint.kind == "prismatic" {
                "prismatic"
            } else {
                "revolute"
            }
            .into(),
            a: Number::Value(a),
            theta: Some(Number::Value(wrap(link - before))),
            limits: m.joint.limits.map(|(lo, hi)| vec![lo, hi]),
        });
        before = link;
    }
    let robot = root.attribute("name").unwrap_or("Arm");
    let name = if nullspace_codegen::is_identifier(robot) {
        robot.to_string()
    } else {
        "Arm".to_string()
    };
    let parts = Parts {
        name: Some(name),
        task: options.task.clone(),
        joints,
        parameters: Vec::new(),
        criterion: None,
    };
    let d = parts::build(&parts).map_err(|e| {
        let node = match e.field {
            Field::Kind(k) | Field::A(k) | Field::Theta(k) | Field::Limits(k) | Field::Joint(k) => {
                moving.get(k).map_or(*root, |m| m.joint.node)
            }
            _ => *root,
        };
        at(node, e.message)
    })?;
    let phi_offset = wrap(angle(tip_x) - before);
    let v = |a: Vector3<f64>| [a.x, a.y, a.z];
    Ok((
        d,
        Plane {
            base: base.to_string(),
            tip: tip.to_string(),
            joints: moving.iter().map(|m| m.joint.name.clone()).collect(),
            origin: v(origin),
            x: v(x),
            y: v(y),
            normal: v(n),
            phi_offset: if phi_offset.abs() < TOLERANCE {
                0.0
            } else {
                phi_offset
            },
            normal_offset: if normal_offset.abs() < TOLERANCE {
                0.0
            } else {
                normal_offset
            },
        },
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(
        file: &str,
        tip: Option<&str>,
        task: Option<&str>,
    ) -> Result<(Description, Plane), DescriptionError> {
        let path = format!("{}/../examples/urdf/{file}", env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(&path).unwrap();
        let options = UrdfOptions {
            base: None,
            tip: tip.map(str::to_string),
            task: task.map(str::to_string),
        };
        parse(file, &text, &options)
    }

    fn text(file: &str) -> String {
        std::fs::read_to_string(format!(
            "{}/../examples/urdf/{file}",
            env!("CARGO_MANIFEST_DIR")
        ))
        .unwrap()
    }

    /// The 3R file is the TOML description it reads as, to the digit.
    #[test]
    fn a_plain_chain_is_its_toml_description() {
        let (d, plane) = read("three_r.urdf", None, None).unwrap();
        let toml = "name = \"ThreeR\"\n[[joint]]\nkind = \"revolute\"\na = 1.0\nlimits = [-2.5, 2.5]\n\
                    [[joint]]\nkind = \"revolute\"\na = 0.8\nlimits = [-2.8, 2.8]\n\
                    [[joint]]\nkind = \"revolute\"\na = 0.6\n";
        assert_eq!(d, crate::description::parse("three_r.toml", toml).unwrap());
        assert_eq!(plane.joints, ["shoulder", "elbow", "wrist"]);
        assert_eq!(
            (plane.origin, plane.x, plane.normal, plane.phi_offset),
            ([0.0; 3], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0], 0.0)
        );
    }

    /// Everything that is not a planar chain is refused at its element, with why.
    #[test]
    fn what_is_not_planar_is_refused_at_the_joint() {
        let three = text("three_r.urdf");
        let elbow_line = three
            .lines()
            .position(|l| l.contains("name=\"elbow\""))
            .unwrap()
            + 1;
        let wrist_line = three
            .lines()
            .position(|l| l.contains("name=\"wrist\""))
            .unwrap()
            + 1;
        let cases: Vec<(String, usize, &str)> = vec![
            (
                three.replacen(
                    "<origin xyz=\"1.0 0 0\"/><axis xyz=\"0 0 1\"/>",
                    "<origin xyz=\"1.0 0 0\"/><axis xyz=\"0 1 0\"/>",
                    1,
                ),
                elbow_line,
                "joint `elbow`: the axis is not parallel to `shoulder`'s",
            ),
            (
                three.replacen(
                    "<origin xyz=\"1.0 0 0\"/><axis xyz=\"0 0 1\"/>",
                    "<origin xyz=\"1.0 0 0\"/><axis xyz=\"0 0 -1\"/>",
                    1,
                ),
                elbow_line,
                "the axis is opposite to `shoulder`'s",
            ),
            (
                three.replacen(
                    "name=\"wrist\" type=\"continuous\"",
                    "name=\"wrist\" type=\"floating\"",
                    1,
                ),
                wrist_line,
                "joint `wrist` is floating: it moves in more than one direction",
            ),
            (
                three.replacen(
                    "name=\"wrist\" type=\"continuous\"",
                    "name=\"wrist\" type=\"planar\"",
                    1,
                ),
                wrist_line,
                "joint `wrist` is planar",
            ),
            (
                three.replacen(
                    "<parent link=\"fore\"/>",
                    "<mimic joint=\"elbow\"/><parent link=\"fore\"/>",
                    1,
                ),
                wrist_line,
                "joint `wrist` mimics `elbow`",
            ),
            (
                three.replacen("<origin xyz=\"0.8 0 0\"/>", "<origin xyz=\"0.8 0 x\"/>", 1),
                wrist_line,
                "is not three numbers",
            ),
            (
                three.replacen(
                    "lower=\"-2.8\" upper=\"2.8\"",
                    "lower=\"2.8\" upper=\"-2.8\"",
                    1,
                ),
                elbow_line,
                "limits",
            ),
        ];
        for (text, line, says) in &cases {
            let e = parse("arm.urdf", text, &UrdfOptions::default()).unwrap_err();
            assert_eq!(e.line, *line, "{e}");
            assert!(e.message.contains(says), "{e}\nshould say: {says}");
        }
        // links side by side along the axis: the same planar arm, the tip's offset said
        let lifted = three.replacen(
            "<origin xyz=\"1.0 0 0\"/>",
            "<origin xyz=\"1.0 0 0.2\"/>",
            1,
        );
        let (d, plane) = parse("arm.urdf", &lifted, &UrdfOptions::default()).unwrap();
        assert_eq!(d, read("three_r.urdf", None, None).unwrap().0);
        assert!(
            (plane.normal_offset - 0.2).abs() < 1e-15
                && plane
                    .to_string()
                    .contains("the tip is 0.200000 along the normal"),
            "{plane}"
        );
        // a prismatic axis out of the plane
        let rprr = text("rprr.urdf").replacen("<axis xyz=\"1 0 0\"/>", "<axis xyz=\"1 0 1\"/>", 1);
        let e = parse("rprr.urdf", &rprr, &UrdfOptions::default()).unwrap_err();
        assert!(
            e.message
                .contains("joint `extend`: the prismatic axis leaves the plane"),
            "{e}"
        );
        // a prismatic joint whose next joint is off its axis
        let rprr = text("rprr.urdf").replacen(
            "<origin xyz=\"0.5 0 0\"/>",
            "<origin xyz=\"0.5 0.1 0\"/>",
            1,
        );
        let e = parse("rprr.urdf", &rprr, &UrdfOptions::default()).unwrap_err();
        assert!(
            e.message
                .contains("joint `extend`: `j3` is 1.000e-1 across the prismatic axis"),
            "{e}"
        );
        // a branch needs its tip named; links that are not there are named as such
        let e = read("four_r_offsets.urdf", None, None).unwrap_err();
        assert!(
            e.message
                .contains("2 leaf links below `world` (flange, camera): name the tip"),
            "{e}"
        );
        let e = read("four_r_offsets.urdf", Some("gripper"), None).unwrap_err();
        assert!(
            e.message.starts_with("no link named `gripper` for the tip"),
            "{e}"
        );
        // a mimic joint off the chain (as a gripper's are) does not matter
        let mimic = text("four_r_offsets.urdf").replacen(
            "<parent link=\"camera_mount\"/>",
            "<mimic joint=\"j1\"/><parent link=\"camera_mount\"/>",
            1,
        );
        let options = UrdfOptions {
            tip: Some("flange".into()),
            ..UrdfOptions::default()
        };
        assert_eq!(
            parse("arm.urdf", &mimic, &options).unwrap(),
            read("four_r_offsets.urdf", Some("flange"), None).unwrap()
        );
        let e = read("four_r_offsets.urdf", Some("camera"), None).unwrap_err();
        assert!(
            e.message
                .contains("joint `camera_pan`: the axis is not parallel"),
            "{e}"
        );
        // not XML, not a robot, not redundant
        let e = parse(
            "x.urdf",
            "<robot>\n  <link name=\"a\">\n</robot>",
            &UrdfOptions::default(),
        )
        .unwrap_err();
        assert_eq!(e.line, 3, "{e}");
        let e = parse("x.urdf", "<world/>", &UrdfOptions::default()).unwrap_err();
        assert!(e.message.contains("not <robot>"), "{e}");
        let e = read("three_r.urdf", None, Some("pose")).unwrap_err();
        assert!(e.message.contains("a pose task has 3 coordinates"), "{e}");
    }
}
