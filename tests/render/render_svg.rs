//! SVG pictures parse as XML and carry the legend.

use crate::render_support;

use jam::sinks::render::motion::{self, AnimationOptions, Timeline};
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
    // Ranks from 0, most probable first, as the HTML viewer and the GIF number them.
    for rank in 0..MODES {
        let p = modes.modes[rank].probability;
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

/// The legend rows that name a mode, in order.
fn mode_rows(svg: &str) -> Vec<String> {
    let doc = roxmltree::Document::parse(svg).expect("the SVG is well-formed XML");
    texts(&doc)
        .into_iter()
        .filter(|t| t.starts_with("mode "))
        .collect()
}

#[test]
fn still_animation_and_viewer_number_modes_alike() {
    let scene = scene(true, true, true);
    let modes = prediction(&scene);
    // Most probable first, ranked from 0: the prediction JSON's order, the viewer's
    // `#modes=0,2` fragment and `AnimationOptions::modes`.
    let expected: Vec<String> = (0..MODES)
        .map(|rank| format!("mode {rank}  p = {:.3}", modes.modes[rank].probability))
        .collect();

    let input = RenderInput::from_scene(&scene, Some(&modes));
    let still = render::render_svg(&input, &RenderOptions::default()).unwrap();
    assert_eq!(mode_rows(&still), expected, "the still picture (PNG/SVG)");

    // The animation's frames (the GIF's pictures), every mode and then modes 0 and 2 only.
    let timeline = Timeline::from_scene(&scene, Some(&modes));
    let mut options = AnimationOptions::default();
    let frame = motion::render_frame_svg(&timeline, &options, 20).unwrap();
    assert_eq!(mode_rows(&frame), expected, "the animation frame");
    options.modes = Some(vec![0, 2]);
    let frame = motion::render_frame_svg(&timeline, &options, 20).unwrap();
    assert_eq!(
        mode_rows(&frame),
        [expected[0].clone(), expected[2].clone()],
        "the animation frame with modes 0 and 2"
    );

    // The HTML viewer labels its toggles with the same rank it reads from `#modes=`.
    let html = motion::render_html(&timeline, &options).unwrap();
    assert!(
        html.contains(r#""mode " + rank + "  p = ""#),
        "the viewer's mode label is not its 0-based rank"
    );
    assert!(
        html.contains(r#""modes_on":[0,2]"#),
        "modes 0 and 2 are the viewer's first and third"
    );
}
