//! `jam._jam`, the extension module of the `jam` Python package: the crate's predictor, WOMD
//! reader and preprocessing, SUMO networks and floating-car data, metrics, challenge
//! submissions, and pictures and animations, for Python. The public modules (`jam`,
//! `jam.womd`, `jam.sumo`, `jam.metrics`) and the result classes that
//! display themselves in Jupyter (`jam.Prediction`, `jam.SessionPrediction`) are in
//! `python/jam/`; `python/README.md` documents them.

// The modules, each using only those below it (no import cycles; `module_order` below checks
// it against the `crate::` paths of each file):
//
//   session      jam.Session
//   submit       jam.submit
//   render       jam.render
//   predictor    jam.Predictor
//   display      jam.Prediction, jam.SessionPrediction (their pictures)
//   womd         jam.womd
//   sumo         jam.sumo
//   interaction  jam.read_tracks
//   metrics      jam.metrics
//   pictures     stills and animations in the format asked for
//   convert      frames <-> dicts, the lock
//   arrays       numpy in and out
//   errors       jam::Error -> jam's exceptions
mod arrays;
mod convert;
mod display;
mod errors;
mod interaction;
mod metrics;
mod pictures;
mod predictor;
mod render;
mod session;
mod submit;
mod sumo;
mod womd;

use pyo3::prelude::*;

#[pymodule]
fn _jam(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<predictor::PyPredictor>()?;
    m.add_class::<session::PySession>()?;
    m.add_class::<display::PredictionDisplay>()?;
    m.add_class::<display::SessionDisplay>()?;
    m.add_class::<womd::PyScenario>()?;
    m.add_class::<womd::PyTrack>()?;
    m.add_class::<womd::ScenarioIterator>()?;
    m.add_class::<womd::PairIterator>()?;
    m.add_function(wrap_pyfunction!(womd::scenarios, m)?)?;
    m.add_function(wrap_pyfunction!(womd::pair_stream, m)?)?;
    m.add_class::<sumo::PyNetwork>()?;
    m.add_class::<sumo::PyTracks>()?;
    m.add_function(wrap_pyfunction!(sumo::read_network, m)?)?;
    m.add_function(wrap_pyfunction!(sumo::read_fcd, m)?)?;
    m.add_class::<metrics::PyAccumulator>()?;
    m.add_function(wrap_pyfunction!(metrics::breakdown_names, m)?)?;
    m.add_function(wrap_pyfunction!(metrics::challenge_config_json, m)?)?;
    m.add_function(wrap_pyfunction!(metrics::checked_config_json, m)?)?;
    m.add_function(wrap_pyfunction!(submit::submit, m)?)?;
    m.add_function(wrap_pyfunction!(submit::submit_check, m)?)?;
    m.add_function(wrap_pyfunction!(render::render, m)?)?;
    m.add_function(wrap_pyfunction!(interaction::read_tracks, m)?)?;
    Ok(())
}

#[cfg(test)]
mod module_order {
    /// The modules in the order of the comment above: each may use only those after it.
    const ORDER: [&str; 13] = [
        "session",
        "submit",
        "render",
        "predictor",
        "display",
        "womd",
        "sumo",
        "interaction",
        "metrics",
        "pictures",
        "convert",
        "arrays",
        "errors",
    ];

    /// The modules a file's text names as `crate::<module>` (also inside `use crate::{...}`).
    fn uses(text: &str) -> Vec<String> {
        let mut out = Vec::new();
        for (i, _) in text.match_indices("crate::") {
            let rest = &text[i + "crate::".len()..];
            let names: Vec<&str> = match rest.strip_prefix('{') {
                Some(group) => group
                    .split('}')
                    .next()
                    .unwrap_or_default()
                    .split(',')
                    .collect(),
                None => vec![rest],
            };
            for name in names {
                let name: String = name
                    .trim()
                    .chars()
                    .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                    .collect();
                if !name.is_empty() && !out.contains(&name) {
                    out.push(name);
                }
            }
        }
        out
    }

    /// Every module of `src/` is in the order, and each uses only modules after it (so they
    /// form no cycle); `lib.rs` itself is used by none.
    #[test]
    fn the_modules_form_a_dag_in_the_documented_order() {
        let src = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
        let mut seen = Vec::new();
        for entry in std::fs::read_dir(&src).unwrap() {
            let path = entry.unwrap().path();
            let name = path.file_stem().unwrap().to_str().unwrap().to_string();
            if name == "lib" {
                continue;
            }
            let Some(rank) = ORDER.iter().position(|m| *m == name) else {
                panic!("src/{name}.rs is not in lib.rs's module order");
            };
            let text = std::fs::read_to_string(&path).unwrap();
            for used in uses(&text) {
                let Some(used_rank) = ORDER.iter().position(|m| *m == used) else {
                    panic!("src/{name}.rs uses crate::{used}, which is not a module in the order");
                };
                assert!(
                    used_rank > rank,
                    "src/{name}.rs uses crate::{used}, which is above it in lib.rs's order"
                );
            }
            seen.push(name);
        }
        assert_eq!(seen.len(), ORDER.len(), "modules: {seen:?}");
    }

    /// The parser sees plain paths, grouped imports and nested uses.
    #[test]
    fn uses_reads_paths_and_groups() {
        let text = "use crate::errors::{IntoPy, invalid};\nuse crate::{convert, arrays::output};\n\
                    let d = crate::display::x(1);";
        assert_eq!(uses(text), ["errors", "convert", "arrays", "display"]);
    }
}
