//! The command line's parsers: what they take and what they refuse, through clap as the
//! binary parses them.

use clap::{CommandFactory, Parser};
use nullspace_cli::args::{Cli, Command};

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
    let analyze = |flag: &str, value: &str| {
        Cli::try_parse_from([
            "nullspace",
            "analyze",
            "arm.toml",
            "--out",
            "o",
            flag,
            value,
        ])
    };
    assert!(analyze("--circle", "1,3").is_ok());
    for (flag, bad) in [
        ("--circle", "-1,3"),
        ("--circle", "1,inf"),
        ("--circle", "1"),
    ] {
        assert!(analyze(flag, bad).is_err(), "{flag} {bad}");
    }
}

#[test]
fn the_command_line_is_consistent() {
    Cli::command().debug_assert();
}
