//! `nfnav`: the command-line front end of neurofuzzy-nav.

mod cli;

fn main() -> std::process::ExitCode {
    cli::main()
}
