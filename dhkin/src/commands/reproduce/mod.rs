//! `dhkin reproduce`: the paper's experiments 4.1 (inverse kinematics along a line) and 4.2
//! (singularity avoidance along a vertical line), with PNG figures, `summary.md` and
//! `summary.json` in the output folder.

mod exp41;
mod exp42;
mod section;

use std::fmt::Write as _;
use std::io::Write;
use std::path::PathBuf;

use serde_json::Value;

use crate::error::Error;
use section::progress;

/// Options of `dhkin reproduce`.
#[derive(Debug, Clone, clap::Args)]
pub struct ReproduceArgs {
    /// Output folder (created if missing).
    #[arg(long, default_value = "dhkin-out")]
    pub out: PathBuf,
    /// Experiment 4.2 with closed-loop error feedback (`x' = x_d' + gain e`) instead of the
    /// paper's open-loop rates.
    #[arg(long, value_name = "GAIN")]
    pub closed_loop: Option<f64>,
}

/// Runs both experiments, writes the figures and summaries, prints the summary tables.
pub fn run(args: &ReproduceArgs, out: &mut dyn Write) -> Result<(), Error> {
    std::fs::create_dir_all(&args.out)
        .map_err(|e| Error::io(format!("cannot create {}", args.out.display()), e))?;
    let mut md = String::from("# dhkin reproduce: the paper's experiments\n\n");
    let mut summary = serde_json::Map::new();
    let mut figures = Vec::new();

    progress("experiment 4.1: inverse kinematics along +y, analytic and numerical");
    let (e41_md, e41_json, mut f41) = exp41::experiment_4_1(&args.out)?;
    md.push_str(&e41_md);
    summary.insert("experiment_4_1".into(), e41_json);
    figures.append(&mut f41);

    progress("experiment 4.2: +z then -z through the singular region, four strategies");
    let (e42_md, e42_json, mut f42) = exp42::experiment_4_2(args.closed_loop, &args.out)?;
    figures.append(&mut f42);
    md.push_str(&e42_md);
    summary.insert("experiment_4_2".into(), e42_json);

    md.push_str("\n## Figures\n\n");
    for f in &figures {
        let name = f
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let _ = writeln!(md, "- ![{name}]({name})");
    }
    let write = |name: &str, text: &str| {
        let path = args.out.join(name);
        std::fs::write(&path, text)
            .map_err(|e| Error::io(format!("cannot write {}", path.display()), e))
    };
    write("summary.md", &md)?;
    let json = serde_json::to_string_pretty(&Value::Object(summary))
        .map_err(|e| Error::Failure(e.to_string()))?;
    write("summary.json", &format!("{json}\n"))?;
    progress(&format!(
        "wrote {} figures, summary.md and summary.json to {}",
        figures.len(),
        args.out.display()
    ));
    out.write_all(md.split("\n## Figures").next().unwrap_or("").as_bytes())
        .map_err(Error::stdout)?;
    Ok(())
}
