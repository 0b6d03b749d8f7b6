//! `jam preprocess`: a WOMD scenario TFRecord → one reference-format `.npz` per agent pair.

use jam::scene::{PairMode, SceneBuilder};
use jam::{Error, Result};
use std::path::PathBuf;

/// Arguments of `jam preprocess`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// TFRecord file of `waymo.open_dataset.Scenario` protos.
    pub scenario: PathBuf,
    /// Output folder (created if missing); files are named
    /// `<scenario>_<a>_<b>_<interest|r>.npz` like the reference's.
    #[arg(long)]
    pub out: PathBuf,
    /// Write only the test-style pair (no ground truth), like the reference's `--test`.
    #[arg(long)]
    pub test_mode: bool,
}

/// Runs `jam preprocess`. Errors for one record, scenario or pair (a record skipped for a bad
/// checksum included) are reported on stderr and the others are still written; the command
/// fails when anything failed. Warnings (the builder's rules for non-finite values) are
/// reported on stderr and do not fail it.
pub fn run(args: Args) -> Result<()> {
    let mode = if args.test_mode {
        PairMode::Test
    } else {
        PairMode::Training
    };
    std::fs::create_dir_all(&args.out).map_err(|e| Error::io(&args.out, e))?;
    let (mut written, mut failed) = (0usize, 0usize);
    for scenario in jam::sources::womd::read_scenarios(&args.scenario)? {
        let scenario = match scenario {
            Ok(s) => {
                for warning in s.warnings() {
                    eprintln!("warning: {warning}");
                }
                s
            }
            Err(e) => {
                eprintln!("error: {e}");
                failed += 1;
                continue;
            }
        };
        let built = SceneBuilder::new(&scenario).and_then(|b| b.build_all(mode));
        let built = match built {
            Ok(built) => built,
            Err(e) => {
                eprintln!("error: {e}");
                failed += 1;
                continue;
            }
        };
        for (pair, arrays) in built {
            let result = arrays.and_then(|arrays| {
                let path = args.out.join(format!("{}.npz", arrays.name));
                arrays.write_npz(&path).map(|()| path)
            });
            match result {
                Ok(path) => {
                    println!("{}", path.display());
                    written += 1;
                }
                Err(e) => {
                    eprintln!("error: {}: {e}", pair.file_stem(&scenario.scenario_id));
                    failed += 1;
                }
            }
        }
    }
    eprintln!("{written} pair files written, {failed} failures");
    if failed > 0 {
        return Err(Error::Invalid(format!(
            "{failed} scenario(s) or pair(s) could not be preprocessed (see above); \
             {written} pair files were written"
        )));
    }
    Ok(())
}
