//! The command line's parsers: what they take and what they refuse, through clap as the
//! binary parses them.

use clap::{CommandFactory, Parser};
use nullspace_cli::args::{Cli, Command};

fn analyze(flag: &str, value: &str) -> Result<Cli, clap::Error> {
    Cli::try_parse_from([
        "nullspace",
        "analyze",
        "arm.toml",
        "--out",
        "o",
        flag,
        value,
    ])
}

fn sweep(link: &str) -> Result<Cli, clap::Error> {
    Cli::try_parse_from([
        "nullspace",
        "sweep",
        "arm.toml",
        "--link",
        link,
        "--out",
        "s.csv",
    ])
}

#[test]
fn link_ranges_parse_and_reject() {
    let Command::Sweep { links, .. } = sweep("2=1.5:3.5:5").unwrap().command else {
        panic!("not a sweep")
    };
    assert_eq!(links[0].values(), vec![1.5, 2.0, 2.5, 3.0, 3.5]);
    for bad in [
        "0=1:2:3",
        "1=2:1:3",
        "1=1:2:0",
        "1=1:2",
        "x=1:2:3",
        "1=1:nan:2",
        "1=1:2:1",
    ] {
        assert!(sweep(bad).is_err(), "{bad}");
    }
    // negative numbers are values, not flags
    let eval = Cli::try_parse_from([
        "nullspace",
        "eval",
        "arm.toml",
        "--q",
        "-1,0,0.5",
        "--qd",
        "-2,0,0",
    ]);
    assert!(eval.is_ok(), "{eval:?}");
    for (flag, ok) in [
        ("--circle", "1,3"),
        ("--circle", "1,-3"),
        ("--target", "-2,0"),
        ("--line", "-1,0,-2,1"),
    ] {
        assert!(analyze(flag, ok).is_ok(), "{flag} {ok}");
    }
    for (flag, bad) in [
        ("--circle", "1,inf"),
        ("--circle", "1"),
        ("--line", "1,2,3"),
        ("--slice", "2"),
        ("--grid", "-4"),
    ] {
        assert!(analyze(flag, bad).is_err(), "{flag} {bad}");
    }
    // a value out of range parses: the request checks it, once, for Python too
    // (commands/src/analyze.rs), and the binary says so with exit 64 (tests/suite/commands.rs)
    for (flag, value) in [("--circle", "-1,3"), ("--grid", "2"), ("--slice", "1,1")] {
        let cli = analyze(flag, value).unwrap();
        let request = nullspace_cli::analyze_request(&cli.command, "test".into()).unwrap();
        let d = nullspace_commands::load(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../examples/four_r.toml"
        )))
        .unwrap();
        let field = match request.options(&d, "four_r.toml") {
            Err(nullspace_commands::Error::Invalid { field, .. }) => field,
            other => panic!("{flag} {value}: {other:?}"),
        };
        assert_eq!(format!("--{field}"), flag);
    }
}

#[test]
fn the_command_line_is_consistent() {
    Cli::command().debug_assert();
}

/// Flags not given are the request's defaults, whichever way clap writes them in `--help`
/// (its `default_value_t`s are read from the requests, not written twice).
#[test]
fn flags_not_given_are_the_requests_defaults() {
    let cli = Cli::try_parse_from(["nullspace", "analyze", "arm.toml", "--out", "o"]).unwrap();
    let request = nullspace_cli::analyze_request(&cli.command, "test".into()).unwrap();
    let defaults = nullspace_commands::analyze::Request::default();
    assert_eq!(request.target, defaults.target);
    assert_eq!(request.path, defaults.path);
    assert_eq!(request.grid, defaults.grid);
    assert_eq!(request.slice, defaults.slice);
    assert_eq!(request.starts, defaults.starts);
    assert_eq!(request.basis, defaults.basis);
    assert_eq!(request.animations, defaults.animations);
    assert!(request.certify.is_none() && defaults.certify.is_none());

    let cli = sweep("1=1:2:2").unwrap();
    let Command::Sweep {
        circle, phi, grid, ..
    } = cli.command
    else {
        panic!("a sweep");
    };
    let defaults = nullspace_commands::sweep::Request::default();
    assert_eq!((circle.0, circle.1), (defaults.circle.r, defaults.circle.c));
    assert_eq!((phi, grid), (defaults.phi, defaults.grid));
}

/// `--starts` and `--basis` offer exactly the names of the requests' tables, which Python
/// checks its keywords against, and each name means the table's value.
#[test]
fn starts_and_basis_names_are_the_requests_tables() {
    use clap::ValueEnum;
    use nullspace_cli::args::{BasisArg, StartsArg};
    use nullspace_commands::analyze::{BASES, Request, STARTS};
    fn names<V: ValueEnum>() -> Vec<String> {
        let values = V::value_variants().iter().map(|v| v.to_possible_value());
        values.map(|p| p.unwrap().get_name().to_string()).collect()
    }
    fn table<T>(t: &[(&str, T, &str)]) -> Vec<String> {
        t.iter().map(|(n, _, _)| n.to_string()).collect()
    }
    assert_eq!(names::<StartsArg>(), table(STARTS));
    assert_eq!(names::<BasisArg>(), table(BASES));
    let request = |flag: &str, name: &str| -> Request {
        let cli = analyze(flag, name).unwrap();
        nullspace_cli::analyze_request(&cli.command, "test".into()).unwrap()
    };
    for &(name, value, _) in STARTS {
        assert_eq!(request("--starts", name).starts, value, "{name}");
    }
    for &(name, value, _) in BASES {
        assert_eq!(request("--basis", name).basis, value, "{name}");
    }
}
