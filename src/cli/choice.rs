//! `--params` and `--rules`: a named preset or a RON file.

use std::path::Path;

use clap::Args;
use neurofuzzy_nav::fuzzy::{Controller, Params, RuleBase};
use neurofuzzy_nav::ron_file::RonFile;

#[derive(Args, Clone, Debug)]
pub struct ControllerArgs {
    /// Parameter set: `paper-tuned` (eq 20, default), `paper-initial` (eq 15) or a RON file.
    #[arg(long, default_value = "paper-tuned", value_name = "paper-initial|paper-tuned|FILE.ron")]
    pub params: String,
    /// Rule set: `all` (Table I, default), `paper38` (without the starred rules) or a RON file.
    #[arg(long, default_value = "all", value_name = "all|paper38|FILE.ron")]
    pub rules: String,
}

impl ControllerArgs {
    pub fn params(&self) -> Result<Params, Box<dyn std::error::Error>> {
        Ok(match self.params.as_str() {
            "paper-tuned" | "paper_tuned" => Params::paper_tuned(),
            "paper-initial" | "paper_initial" => Params::paper_initial(),
            file => Params::load(Path::new(file))?,
        })
    }

    pub fn rules(&self) -> Result<RuleBase, Box<dyn std::error::Error>> {
        Ok(match self.rules.as_str() {
            "all" => RuleBase::paper_all(),
            "paper38" => RuleBase::paper38(),
            file => RuleBase::load(Path::new(file))?,
        })
    }

    pub fn controller(&self) -> Result<Controller, Box<dyn std::error::Error>> {
        Ok(Controller::new(self.params()?, self.rules()?))
    }
}
