//! `nfnav infer`: the controller as a CSV filter, for probing it from a shell.

use std::io::{BufRead, BufWriter, Write};

use neurofuzzy_nav::fuzzy::Inputs;

use super::CliResult;
use super::choice::ControllerArgs;

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    controller: ControllerArgs,
}

pub fn run(args: Args) -> CliResult {
    let controller = args.controller.controller()?;
    let stdin = std::io::stdin().lock();
    let mut out = BufWriter::new(std::io::stdout().lock());
    for (index, line) in stdin.lines().enumerate() {
        let line_no = index + 1;
        let line = line.map_err(|e| format!("<stdin>:{line_no}: cannot read: {e}"))?;
        let text = line.trim();
        if text.is_empty() {
            continue;
        }
        match parse_row(text) {
            Ok(inputs) => {
                let a = controller.infer(&inputs);
                writeln!(out, "{},{}", a.left, a.right)?;
            }
            // A first line that is not numbers is a header; echo the output's own header.
            Err(_) if line_no == 1 && text.chars().next().is_some_and(|c| c.is_alphabetic()) => {
                writeln!(out, "a_left,a_right")?;
            }
            Err(e) => return Err(format!("<stdin>:{line_no}: {e}").into()),
        }
    }
    out.flush()?;
    Ok(())
}

fn parse_row(text: &str) -> Result<Inputs, String> {
    let fields: Vec<&str> = text.split(',').map(str::trim).collect();
    if fields.len() != 5 {
        return Err(format!(
            "expected 5 comma-separated values d_left,d_front,d_right,theta,speed, found {}",
            fields.len()
        ));
    }
    let mut v = [0.0; 5];
    const NAMES: [&str; 5] = ["d_left", "d_front", "d_right", "theta", "speed"];
    for (i, f) in fields.iter().enumerate() {
        v[i] = f.parse::<f64>().map_err(|_| format!("{} is not a number: {f:?}", NAMES[i]))?;
    }
    Ok(Inputs { d_left: v[0], d_front: v[1], d_right: v[2], target_bearing: v[3], speed: v[4] })
}
