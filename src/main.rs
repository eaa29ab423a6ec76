//! The command line (README, "Command line"): parses the arguments into a verb's options,
//! runs it from [`relief::verbs`], and turns its failure into lines on stderr and the exit
//! code. Everything a verb does is in the library.

#![deny(unsafe_code)]

#[allow(unsafe_code)]
mod process;

mod cli;

use clap::{CommandFactory, Parser};
use cli::{Cli, LabVerb, Verb};
use relief::verbs::{self, Failure};
use std::path::PathBuf;
use std::process::ExitCode;

fn run(cli: Cli) -> Result<(), Failure> {
    let roots = cli.common.root;
    let testing = matches!(cli.verb, Some(Verb::Test(_)));
    if roots.len() > 1 && !testing {
        return Err(verbs::usage(
            "--root given more than once: only relief test takes several workspaces",
        ));
    }
    let root = roots.first().cloned().unwrap_or_else(|| PathBuf::from("."));
    let out = &mut std::io::stdout();
    let err = &mut std::io::stderr();
    match cli.verb {
        None => verbs::window(
            &root,
            cli.script,
            &cli.scene.options(),
            Box::new(std::io::stderr()),
        ),
        // The process ends right after (exit_now in main), context and all.
        Some(Verb::Shot(args)) => verbs::shot(&args.options(root)?, out, err).map(std::mem::forget),
        Some(Verb::Check { paths }) => verbs::check(&root, &paths, out, err),
        Some(Verb::Record(args)) => verbs::record(&args.options(root), err),
        Some(Verb::Test(args)) => {
            let roots = if roots.is_empty() { vec![root] } else { roots };
            let options = args.options(roots, err)?;
            verbs::test(&options, out, err)
        }
        Some(Verb::Transpile { script }) => verbs::transpile(&script, out),
        Some(Verb::Init { dir, lab }) => verbs::lab::init(&dir, lab.as_deref(), out),
        Some(Verb::Lab { verb }) => match verb {
            LabVerb::Export { lab, dir } => verbs::lab::export(&lab, &dir, out),
            LabVerb::Check {
                lab,
                json,
                max_mutants,
                jobs,
            } => {
                let jobs = jobs.map_or_else(verbs::default_jobs, |n| n as usize);
                verbs::lab::check(&lab, json, max_mutants, jobs, out, err)
            }
        },
        Some(Verb::Completions { shell }) => {
            let mut text = Vec::new();
            clap_complete::generate(shell, &mut Cli::command(), "relief", &mut text);
            write_out(out, &text)
        }
        Some(Verb::Man) => {
            let mut text = Vec::new();
            // The release alone, not the commit: the page the archives ship (share/man/) is
            // the same at every commit of a release.
            let command = Cli::command().version(env!("CARGO_PKG_VERSION"));
            clap_mangen::Man::new(command)
                .render(&mut text)
                .map_err(|e| verbs::io("man", e))?;
            write_out(out, &text)
        }
    }
}

/// `text` on standard output; a closed or full output is one line, not a panic.
fn write_out(out: &mut dyn std::io::Write, text: &[u8]) -> Result<(), Failure> {
    out.write_all(text)
        .and_then(|()| out.flush())
        .map_err(|e| verbs::io("cannot write to standard output", e))
}

fn main() -> ExitCode {
    process::keep_driver_heap();
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    std::panic::set_hook(Box::new(|info| {
        eprintln!("relief: internal error (please report): {info}");
    }));
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
                let _ = e.print();
                return ExitCode::SUCCESS;
            }
            // One clear line: clap's first line, without the usage block.
            let text = e.render().to_string();
            let first = text
                .lines()
                .find(|l| !l.trim().is_empty())
                .unwrap_or("bad usage");
            eprintln!("relief: {}", first.trim_start_matches("error: "));
            return ExitCode::from(2);
        }
    };
    let code = match run(cli) {
        Ok(()) => 0,
        Err(failure) => {
            for line in failure.to_string().lines() {
                if line.starts_with("relief") {
                    eprintln!("{line}");
                } else {
                    eprintln!("relief: {line}");
                }
            }
            failure.code()
        }
    };
    // Every verb has closed its files; the driver's exit handlers would only cost time.
    process::exit_now(code)
}
