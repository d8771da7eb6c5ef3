//! The two readers under structure-aware random mutation: valid descriptions and URDF
//! files with lines deleted, duplicated, swapped and inserted, values retyped, made huge
//! or nested deep, the text truncated and bytes that are not UTF-8 put in. Each mutant
//! must give a description or an error placed inside the text (file:line:column), never a
//! panic. 1000 cases per reader always, 10⁵ with `NULLSPACE_LONG_TESTS=1`; the error
//! classes reached and the slowest case are printed (`-- --nocapture`).

use std::collections::BTreeMap;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use proptest::prelude::*;

use crate::description::{self, DescriptionError};
use crate::urdf::{self, UrdfOptions};

/// The valid documents the mutants start from.
const TOML: &[&str] = &[
    include_str!("../../examples/paper.toml"),
    include_str!("../../examples/four_r.toml"),
    include_str!("../../examples/five_r.toml"),
    include_str!("../../examples/paper_inverse_condition.toml"),
    include_str!("../../examples/paper_joint_limits.toml"),
    include_str!("../../examples/paper_joint_limit_barrier.toml"),
];
/// URDF files with the tip each needs.
const URDF: &[(&str, Option<&str>)] = &[
    (include_str!("../../examples/urdf/three_r.urdf"), None),
    (
        include_str!("../../examples/urdf/four_r_offsets.urdf"),
        Some("flange"),
    ),
    (include_str!("../../examples/urdf/rprr.urdf"), None),
    (include_str!("../../examples/urdf/xz_plane.urdf"), None),
];

/// A value put where a TOML value was: every type, the edges of f64, names and
/// expressions the criterion reads, and the huge.
fn toml_values() -> Vec<String> {
    let mut v: Vec<String> = [
        "\"revolute\"",
        "\"prismatic\"",
        "\"pose\"",
        "\"position\"",
        "1.0",
        "-2.5",
        "0",
        "-0.0",
        "1e-300",
        "1e308",
        "1e999",
        "nan",
        "-inf",
        "99999999999999999999",
        "true",
        "[1.0]",
        "[2.0, 1.0]",
        "[-1.0, 1.0, 2.0]",
        "[nan, 1.0]",
        "{ a = 1 }",
        "1979-05-27T07:32:00Z",
        "\"l2\"",
        "\"q[0]\"",
        "\"q[99]\"",
        "\"manipulability\"",
        "\"joint_limits\"",
        "\"inverse_condition.ln() + q[1].powi(2)\"",
        "\"\"",
        "\"a b\"",
        "'''multi\nline'''",
    ]
    .map(String::from)
    .to_vec();
    v.push(format!("\"{}\"", "x".repeat(100_000)));
    v.push(format!("\"{}q[0]{}\"", "(".repeat(5000), ")".repeat(5000)));
    v.push(format!("\"{}q[0]\"", "-".repeat(5000)));
    v.push(format!("\"{}\"", "q[0] + ".repeat(20_000) + "1"));
    v.push(format!("1{}", "0".repeat(400)));
    v.push(format!("1.{}e5", "9".repeat(400)));
    v
}

/// A line put into a TOML description.
const TOML_LINES: &[&str] = &[
    "[[joint]]",
    "kind = \"revolute\"",
    "kind = \"prismatic\"",
    "a = 1.0",
    "theta = 0.3",
    "limits = [0.0, 1.0]",
    "[parameters]",
    "l2 = 2.0",
    "task = \"pose\"",
    "criterion = \"manipulability\"",
    "name = \"X\"",
    "[joint]",
    "joint = 3",
    "= 1",
    "[[",
    "\"unterminated",
    "a.b.c = 1",
    "\u{feff}",
    "\t\r",
];

/// An attribute value put where a URDF attribute's was.
fn urdf_values() -> Vec<String> {
    let mut v: Vec<String> = [
        "",
        "nan",
        "inf",
        "1e999",
        "-1e308",
        "0 0",
        "1 2 3 4",
        "0 0 1",
        "0 0 -1",
        "1 0 0",
        "0 1e-17 1",
        "a",
        "revolute",
        "prismatic",
        "continuous",
        "fixed",
        "floating",
        "planar",
        "base",
        "tip",
        "&amp;",
        "&bogus;",
        "&#0;",
        "<",
    ]
    .map(String::from)
    .to_vec();
    v.push("1 ".repeat(100_000));
    v.push(format!("1{} 0 0", "0".repeat(400)));
    v
}

/// A line put into a URDF file.
const URDF_LINES: &[&str] = &[
    "<link name=\"x\"/>",
    "<link name=\"l1\"/>",
    "<joint name=\"j\" type=\"revolute\"><parent link=\"base\"/><child link=\"x\"/></joint>",
    "<joint name=\"loop\" type=\"revolute\"><parent link=\"tip\"/><child link=\"base\"/></joint>",
    "<mimic joint=\"j1\"/>",
    "<axis xyz=\"1 0 0\"/>",
    "<origin xyz=\"0 0 0\" rpy=\"0 1.57 0\"/>",
    "<!-- -->",
    "<![CDATA[x]]>",
    "</robot>",
    "<robot name=\"r\">",
    "<limit lower=\"1\" upper=\"-1\"/>",
    "<?xml version=\"1.0\"?>",
    "<!DOCTYPE robot [<!ENTITY a \"aaaaaaaaaa\"><!ENTITY b \"&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;\"><!ENTITY c \"&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;\"><!ENTITY d \"&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;\"><!ENTITY e \"&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;\">]>",
    "<link name=\"&e;\"/>",
];

/// One change to a document; the indices are taken modulo what the document has.
#[derive(Clone, Debug)]
enum Mutation {
    Delete(usize),
    Duplicate(usize),
    Swap(usize, usize),
    Insert(usize, usize),
    Retype(usize, usize),
    Truncate(f64),
    NotUtf8(f64, usize),
    Nest(usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        1 => any::<usize>().prop_map(Mutation::Delete),
        1 => any::<usize>().prop_map(Mutation::Duplicate),
        1 => (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::Swap(a, b)),
        1 => (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::Insert(a, b)),
        3 => (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::Retype(a, b)),
        1 => (0.0..1.0f64).prop_map(Mutation::Truncate),
        1 => (0.0..1.0f64, any::<usize>()).prop_map(|(a, b)| Mutation::NotUtf8(a, b)),
        1 => (1usize..20_000).prop_map(Mutation::Nest),
    ]
}

/// Bytes that are not UTF-8: a lone continuation, a truncated sequence, a surrogate,
/// an overlong encoding, and 0xff.
const NOT_UTF8: &[&[u8]] = &[b"\x80", b"\xc3", b"\xed\xa0\x80", b"\xc0\xaf", b"\xff"];

/// Which syntax a document has: where its values are and how it nests.
#[derive(Clone, Copy)]
enum Syntax {
    Toml,
    Urdf,
}

fn apply(syntax: Syntax, text: &str, mutations: &[Mutation]) -> Vec<u8> {
    let (values, inserts) = match syntax {
        Syntax::Toml => (toml_values(), TOML_LINES),
        Syntax::Urdf => (urdf_values(), URDF_LINES),
    };
    let mut lines: Vec<Vec<u8>> = text.lines().map(|l| l.as_bytes().to_vec()).collect();
    let mut tail: Vec<u8> = Vec::new();
    let mut cut: Option<f64> = None;
    for m in mutations {
        let len = lines.len().max(1);
        match *m {
            Mutation::Delete(i) if !lines.is_empty() => {
                lines.remove(i % len);
            }
            Mutation::Duplicate(i) if !lines.is_empty() => {
                let l = lines[i % len].clone();
                lines.insert(i % len, l);
            }
            Mutation::Swap(a, b) if !lines.is_empty() => lines.swap(a % len, b % len),
            Mutation::Insert(i, k) => lines.insert(
                i % (len + 1),
                inserts[k % inserts.len()].as_bytes().to_vec(),
            ),
            Mutation::Retype(i, k) if !lines.is_empty() => {
                let line = &mut lines[i % len];
                let value = values[k % values.len()].as_bytes();
                retype(syntax, line, value);
            }
            Mutation::Truncate(f) => cut = Some(cut.map_or(f, |c| c.min(f))),
            Mutation::NotUtf8(f, k) if !lines.is_empty() => {
                let line = &mut lines[(f * len as f64) as usize % len];
                let at = k % (line.len() + 1);
                let bytes = NOT_UTF8[k % NOT_UTF8.len()];
                line.splice(at..at, bytes.iter().copied());
            }
            Mutation::Nest(depth) => match syntax {
                Syntax::Toml => {
                    tail.extend(b"deep = ");
                    tail.extend(std::iter::repeat_n(b'[', depth));
                    tail.extend(std::iter::repeat_n(b']', depth));
                    tail.push(b'\n');
                }
                Syntax::Urdf => {
                    // just inside <robot ...>: every element below it nested `depth` deep
                    if let Some(at) = lines.iter().position(|l| l.starts_with(b"<robot")) {
                        lines.insert(at + 1, b"<g>".repeat(depth));
                        lines.push(b"</g>".repeat(depth));
                    }
                }
            },
            _ => {}
        }
    }
    let mut out: Vec<u8> = Vec::new();
    for l in &lines {
        out.extend(l);
        out.push(b'\n');
    }
    // a table after the document's last one is still read (TOML), text after </robot> too
    out.extend(tail);
    if let Some(f) = cut {
        out.truncate((f * out.len() as f64) as usize);
    }
    out
}

/// Replaces the value on `line`: after the first `=` (TOML) or inside the first quoted
/// attribute value (URDF); a line without one is left alone.
fn retype(syntax: Syntax, line: &mut Vec<u8>, value: &[u8]) {
    match syntax {
        Syntax::Toml => {
            if let Some(eq) = line.iter().position(|&b| b == b'=') {
                line.truncate(eq + 1);
                line.push(b' ');
                line.extend(value);
            }
        }
        Syntax::Urdf => {
            let quotes: Vec<usize> = line
                .iter()
                .enumerate()
                .filter(|(_, b)| **b == b'"')
                .map(|(i, _)| i)
                .collect();
            if let [open, close, ..] = quotes[..] {
                line.splice(open + 1..close, value.iter().copied());
            }
        }
    }
}

/// The error is inside the text: its line exists and its column is on it (one past the
/// end for an error at the end of a line), and it says something.
fn located(e: &DescriptionError, file: &str, bytes: &[u8]) -> Result<(), String> {
    // the line and column count the text before the first byte that is not UTF-8
    let valid = match std::str::from_utf8(bytes) {
        Ok(t) => t,
        Err(u) => std::str::from_utf8(&bytes[..u.valid_up_to()]).unwrap_or_default(),
    };
    let lines: Vec<&str> = valid.split('\n').collect();
    if e.file != file || e.message.trim().is_empty() {
        return Err(format!("not placed or not said: {e:?}"));
    }
    let Some(line) = e.line.checked_sub(1).and_then(|k| lines.get(k)) else {
        return Err(format!("line {} of {}: {e}", e.line, lines.len()));
    };
    if e.column == 0 || e.column > line.chars().count() + 1 {
        return Err(format!(
            "column {} of a line of {}: {e}",
            e.column,
            line.chars().count()
        ));
    }
    Ok(())
}

/// What the readers gave over a run: error classes (the message up to its first number
/// or quote) and the slowest mutant.
#[derive(Default)]
struct Record {
    cases: usize,
    accepted: usize,
    classes: BTreeMap<String, usize>,
    slowest: (Duration, usize),
}

impl Record {
    fn add(&mut self, took: Duration, size: usize, error: Option<&DescriptionError>) {
        self.cases += 1;
        if took > self.slowest.0 {
            self.slowest = (took, size);
        }
        match error {
            None => self.accepted += 1,
            Some(e) => {
                let class: String = e
                    .message
                    .split(|c: char| c.is_ascii_digit() || c == '`' || c == '"' || c == '(')
                    .next()
                    .unwrap_or("")
                    .chars()
                    .take(48)
                    .collect();
                *self.classes.entry(class.trim().to_string()).or_default() += 1;
            }
        }
    }

    fn print(&self, what: &str) {
        println!(
            "{what}: {} mutants, {} accepted, {} refused in {} classes; slowest {:.1?} ({} bytes)",
            self.cases,
            self.accepted,
            self.cases - self.accepted,
            self.classes.len(),
            self.slowest.0,
            self.slowest.1
        );
        for (class, count) in &self.classes {
            println!("  {count:>6}  {class}");
        }
    }
}

fn cases() -> u32 {
    if std::env::var_os("NULLSPACE_LONG_TESTS").is_some() {
        100_000
    } else {
        1000
    }
}

/// One mutant through the TOML reader: a description that reads back from its own TOML,
/// or a located error.
fn read_toml(bytes: &[u8], record: &Mutex<Record>) -> Result<(), String> {
    let started = Instant::now();
    let read =
        description::decode("arm.toml", bytes).and_then(|t| description::parse("arm.toml", t));
    let took = started.elapsed();
    match &read {
        Ok(d) => {
            let again = description::parse("again.toml", &description::to_toml(d));
            if again.as_ref() != Ok(d) {
                return Err(format!("accepted, but its TOML reads as {again:?}"));
            }
        }
        Err(e) => located(e, "arm.toml", bytes)?,
    }
    record
        .lock()
        .unwrap()
        .add(took, bytes.len(), read.as_ref().err());
    Ok(())
}

/// One mutant through the URDF reader: an arm whose plane names each of its joints, or
/// a located error.
fn read_urdf(bytes: &[u8], tip: Option<&str>, record: &Mutex<Record>) -> Result<(), String> {
    let options = UrdfOptions {
        tip: tip.map(str::to_string),
        ..UrdfOptions::default()
    };
    let started = Instant::now();
    let read =
        description::decode("arm.urdf", bytes).and_then(|t| urdf::parse("arm.urdf", t, &options));
    let took = started.elapsed();
    match &read {
        Ok((d, plane)) => {
            if plane.joints.len() != d.spec.n() || d.spec.n() <= d.spec.m() {
                return Err(format!("accepted as {d:?} with joints {:?}", plane.joints));
            }
        }
        Err(e) => located(e, "arm.urdf", bytes)?,
    }
    record
        .lock()
        .unwrap()
        .add(took, bytes.len(), read.as_ref().err());
    Ok(())
}

#[test]
fn mutated_descriptions_are_read_or_refused_at_a_place() {
    let record = Mutex::new(Record::default());
    let config = ProptestConfig {
        cases: cases(),
        failure_persistence: None,
        ..ProptestConfig::default()
    };
    proptest!(config, |(source in 0..TOML.len(), mutations in prop::collection::vec(mutation(), 1..5))| {
        let bytes = apply(Syntax::Toml, TOML[source], &mutations);
        read_toml(&bytes, &record).map_err(TestCaseError::fail)?;
    });
    let record = record.into_inner().unwrap();
    record.print("TOML");
    // the mutations reach the reader's own checks, not only the TOML syntax's
    assert!(record.accepted > 0 && record.classes.len() >= 10);
}

#[test]
fn mutated_urdf_files_are_read_or_refused_at_a_place() {
    let record = Mutex::new(Record::default());
    let config = ProptestConfig {
        cases: cases(),
        failure_persistence: None,
        ..ProptestConfig::default()
    };
    proptest!(config, |(source in 0..URDF.len(), mutations in prop::collection::vec(mutation(), 1..5))| {
        let (text, tip) = URDF[source];
        let bytes = apply(Syntax::Urdf, text, &mutations);
        read_urdf(&bytes, tip, &record).map_err(TestCaseError::fail)?;
    });
    let record = record.into_inner().unwrap();
    record.print("URDF");
    assert!(record.accepted > 0 && record.classes.len() >= 10);
}

/// The documents the random mutants reach only by chance, each on its own: nesting
/// deeper than any parser's stack, an entity expansion of 10⁵ characters, an empty file.
#[test]
fn the_extremes_are_refused_at_a_place() {
    let record = Mutex::new(Record::default());
    for depth in [1_000, 5_000, 100_000] {
        let deep = format!("x = {}{}\n", "[".repeat(depth), "]".repeat(depth));
        read_toml(deep.as_bytes(), &record).unwrap();
        let deep = format!(
            "criterion = \"{}q[0]{}\"\n",
            "(".repeat(depth),
            ")".repeat(depth)
        );
        read_toml(deep.as_bytes(), &record).unwrap();
        // a link length or a name given as a string is a parameter name: not an identifier
        // (balanced, so that it is a token stream: the recursion was in building syn's buffer)
        let parens = format!("\"{}q{}\"", "(".repeat(depth), ")".repeat(depth));
        let deep = TOML[0].replace("a = 3.0", &format!("a = {parens}"));
        read_toml(deep.as_bytes(), &record).unwrap();
        let deep = TOML[0].replace("name = \"PaperArm\"", &format!("name = {parens}"));
        read_toml(deep.as_bytes(), &record).unwrap();
        let deep = format!(
            "<robot name=\"r\">{}{}</robot>",
            "<g>".repeat(depth),
            "</g>".repeat(depth)
        );
        read_urdf(deep.as_bytes(), None, &record).unwrap();
    }
    let laughs = format!(
        "{}\n<robot name=\"r\">{}</robot>",
        URDF_LINES[13], URDF_LINES[14]
    );
    read_urdf(laughs.as_bytes(), None, &record).unwrap();
    read_toml(b"", &record).unwrap();
    read_urdf(b"", None, &record).unwrap();
    read_toml(b"\xff", &record).unwrap();
    let record = record.into_inner().unwrap();
    assert_eq!((record.cases, record.accepted), (19, 0));
}
