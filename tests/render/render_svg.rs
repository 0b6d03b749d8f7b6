//! SVG pictures parse as XML and carry the legend.

use crate::render_support;

use jam::sinks::render::{self, RenderInput, RenderOptions};
use render_support::{MODES, prediction, scene, texts};

#[test]
fn svg_parses_and_has_the_legend() {
    let scene = scene(true, true, true);
    let modes = prediction(&scene);
    let input = RenderInput::from_scene(&scene, Some(&modes));
    let svg = render::render_svg(&input, &RenderOptions::default()).unwrap();
    let doc = roxmltree::Document::parse(&svg).expect("the SVG is well-formed XML");
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg");
    assert_eq!(root.attribute("width"), Some("800"));
    assert_eq!(root.attribute("height"), Some("800"));
    let texts = texts(&doc);
    // The name has XML's special characters: they must come back intact.
    assert!(
        texts.iter().any(|t| t == "synthetic <pair> & crossing"),
        "{texts:?}"
    );
    for rank in 1..=MODES {
        let p = modes.modes[rank - 1].probability;
        let row = format!("mode {rank}  p = {p:.3}");
        assert!(
            texts.contains(&row),
            "legend row {row:?} missing from {texts:?}"
        );
    }
    assert!(texts.iter().any(|t| t == "ground truth"));
    let shapes = doc
        .descendants()
        .filter(|n| n.has_tag_name("polyline") || n.has_tag_name("polygon"))
        .count();
    assert!(shapes > 20, "only {shapes} shapes");
}

#[test]
fn svg_of_an_empty_input_parses() {
    let svg = render::render_svg(&RenderInput::default(), &RenderOptions::default()).unwrap();
    let doc = roxmltree::Document::parse(&svg).expect("the SVG is well-formed XML");
    assert!(!texts(&doc).iter().any(|t| t.starts_with("mode")));
}
