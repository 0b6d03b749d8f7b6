//! PNG pictures: size, colours where the agents are, and degenerate scenes.

use crate::render_support;

use glam::Vec2;
use jam::sinks::render::{self, AGENT_0, AGENT_1, RenderInput, RenderOptions};
use render_support::{AGENT_1_AT, prediction, scene};

/// Decodes a PNG into (width, height, RGB bytes).
fn decode(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = decoder.read_info().expect("a PNG header");
    let mut buf = vec![0; reader.output_buffer_size().expect("a buffer size")];
    let info = reader.next_frame(&mut buf).expect("a PNG frame");
    assert_eq!(info.color_type, png::ColorType::Rgb, "8-bit RGB expected");
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

fn pixel(rgb: &[u8], width: u32, (x, y): (i32, i32)) -> (u8, u8, u8) {
    let i = (y as usize * width as usize + x as usize) * 3;
    (rgb[i], rgb[i + 1], rgb[i + 2])
}

/// Where scene point `p` lands: fixed scale, +y up, the pair's midpoint at the centre.
fn pixel_of(p: Vec2, centre: Vec2, options: &RenderOptions) -> (i32, i32) {
    let d = (p - centre) * options.pixels_per_metre;
    (
        (options.width as f32 / 2.0 + d.x).round() as i32,
        (options.height as f32 / 2.0 - d.y).round() as i32,
    )
}

fn rgb(c: plotters::style::RGBColor) -> (u8, u8, u8) {
    (c.0, c.1, c.2)
}

#[test]
fn png_has_the_requested_size() {
    let scene = scene(true, true, true);
    let modes = prediction(&scene);
    let input = RenderInput::from_scene(&scene, Some(&modes));
    let options = RenderOptions {
        width: 640,
        height: 480,
        ..RenderOptions::default()
    };
    let bytes = render::render_png(&input, &options).unwrap();
    let (w, h, data) = decode(&bytes);
    assert_eq!((w, h), (640, 480));
    assert_eq!(data.len(), 640 * 480 * 3);
}

#[test]
fn target_agents_are_drawn_in_their_colours_at_their_box_centres() {
    let scene = scene(true, true, true);
    let modes = prediction(&scene);
    let input = RenderInput::from_scene(&scene, Some(&modes));
    let options = RenderOptions::default();
    let bytes = render::render_png(&input, &options).unwrap();
    let (w, _, data) = decode(&bytes);

    let centre = Vec2::new(AGENT_1_AT.0, AGENT_1_AT.1) / 2.0;
    let at0 = pixel_of(Vec2::ZERO, centre, &options);
    let at1 = pixel_of(Vec2::new(AGENT_1_AT.0, AGENT_1_AT.1), centre, &options);
    assert_eq!(
        pixel(&data, w, at0),
        rgb(AGENT_0),
        "agent 0's box centre at {at0:?}"
    );
    assert_eq!(
        pixel(&data, w, at1),
        rgb(AGENT_1),
        "agent 1's box centre at {at1:?}"
    );
}

#[test]
fn view_centre_option_moves_the_picture() {
    let scene = scene(false, false, false);
    let input = RenderInput::from_scene(&scene, None);
    let options = RenderOptions {
        centre: Some(Vec2::new(-20.0, 10.0)),
        pixels_per_metre: 8.0,
        ..RenderOptions::default()
    };
    let (w, _, data) = decode(&render::render_png(&input, &options).unwrap());
    let at0 = pixel_of(Vec2::ZERO, Vec2::new(-20.0, 10.0), &options);
    assert_eq!(pixel(&data, w, at0), rgb(AGENT_0), "agent 0 at {at0:?}");
}

#[test]
fn scene_without_neighbours_or_map_renders() {
    let scene = scene(false, false, false);
    let input = RenderInput::from_scene(&scene, None);
    assert!(input.map.features.is_empty() && input.map.signals.is_empty());
    assert_eq!(input.agents.len(), 2, "only the two target agents");
    let (w, h, data) = decode(&render::render_png(&input, &RenderOptions::default()).unwrap());
    assert_eq!((w, h), (800, 800));
    let centre = Vec2::new(AGENT_1_AT.0, AGENT_1_AT.1) / 2.0;
    let at0 = pixel_of(Vec2::ZERO, centre, &RenderOptions::default());
    assert_eq!(pixel(&data, w, at0), rgb(AGENT_0));
}

#[test]
fn scene_with_neighbours_but_no_map_renders_with_prediction() {
    let scene = scene(true, false, true);
    let modes = prediction(&scene);
    let input = RenderInput::from_scene(&scene, Some(&modes));
    assert!(input.map.features.is_empty());
    let bytes = render::render_png(&input, &RenderOptions::default()).unwrap();
    let (_, _, data) = decode(&bytes);
    let white = data
        .chunks_exact(3)
        .filter(|p| p == &[255, 255, 255])
        .count();
    assert!(
        white < data.len() / 3,
        "something besides the background is drawn"
    );
}

#[test]
fn an_empty_input_renders_the_background() {
    let bytes = render::render_png(&RenderInput::default(), &RenderOptions::default()).unwrap();
    let (w, h, data) = decode(&bytes);
    assert_eq!((w, h), (800, 800));
    // Only the scale bar and its label are drawn on the white background.
    let white = data
        .chunks_exact(3)
        .filter(|p| p == &[255, 255, 255])
        .count();
    assert!(white > data.len() / 3 * 99 / 100);
}

#[test]
fn bad_options_are_errors() {
    let input = RenderInput::default();
    for options in [
        RenderOptions {
            width: 0,
            ..RenderOptions::default()
        },
        RenderOptions {
            pixels_per_metre: f32::NAN,
            ..RenderOptions::default()
        },
        RenderOptions {
            pixels_per_metre: -1.0,
            ..RenderOptions::default()
        },
    ] {
        assert!(render::render_png(&input, &options).is_err(), "{options:?}");
        assert!(render::render_svg(&input, &options).is_err(), "{options:?}");
    }
}

#[test]
fn save_picks_the_format_by_extension() {
    let dir = std::env::temp_dir().join(format!("jam_render_save_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = scene(true, true, true);
    let modes = prediction(&scene);
    let input = RenderInput::from_scene(&scene, Some(&modes));
    let options = RenderOptions::default();
    render::save(&input, &options, dir.join("a.png")).unwrap();
    render::save(&input, &options, dir.join("a.SVG")).unwrap();
    let png = std::fs::read(dir.join("a.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    let svg = std::fs::read_to_string(dir.join("a.SVG")).unwrap();
    assert!(svg.trim_start().starts_with("<svg"));
    assert!(render::save(&input, &options, dir.join("a.jpg")).is_err());
    if let Ok(path) = std::env::var("JAM_RENDER_KEEP") {
        std::fs::copy(dir.join("a.png"), path).unwrap();
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
