//! The `tilepoly` command: tile maps in, collision geometry out.
//!
//! Exit status: 0 success, 1 bad input or failed processing (message on
//! standard error naming the file and the cause), 2 usage error.

mod args;
mod edits;
mod progress;
mod run;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = match args::Args::try_parse().and_then(|a| a.check().map(|()| a)) {
        Ok(args) => args,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match run::run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            // A closed pipe (`tilepoly map.txt | head`) is not a failure.
            if err.chain().any(|c| {
                c.downcast_ref::<std::io::Error>()
                    .is_some_and(|e| e.kind() == std::io::ErrorKind::BrokenPipe)
            }) {
                return ExitCode::SUCCESS;
            }
            eprintln!("tilepoly: {err:#}");
            let usage = err.downcast_ref::<run::Usage>().is_some();
            ExitCode::from(if usage { 2 } else { 1 })
        }
    }
}
