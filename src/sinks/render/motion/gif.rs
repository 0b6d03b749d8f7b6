//! [`render_gif`]: a [`Timeline`] as an animated GIF.
//!
//! Each frame is drawn with plotters into an RGB buffer (the static map drawn once and copied
//! under every frame), mapped onto one fixed palette built from the style's colours (so that
//! every mode colour is an exact palette entry and stays distinct), and encoded with the `gif`
//! crate; after the first frame only the rectangle that changed is stored, its unchanged
//! pixels transparent.

use super::{AnimationOptions, Timeline, draw};
use crate::error::{Error, Result};
use crate::sinks::render::{font, style};
use plotters::prelude::{BitMapBackend, IntoDrawingArea, RGBColor};
use rayon::prelude::*;
use std::borrow::Cow;
use std::sync::OnceLock;

/// The palette index that marks a pixel unchanged from the previous frame.
const TRANSPARENT: u8 = 255;
/// Frames drawn and compressed in parallel at a time (fewer for frames over 4 Mpx, so that a
/// batch's buffers stay under about 64 MB).
const BATCH: usize = 16;
/// Opacities at which each style colour's blend over the white background is in the palette.
const BLENDS: [f32; 5] = [0.2, 0.35, 0.5, 0.65, 0.8];

/// The animation of `timeline` as a GIF file's bytes: one frame per timeline frame, each
/// shown for [`AnimationOptions::delay_centiseconds`], looping forever.
pub fn render_gif(timeline: &Timeline, options: &AnimationOptions) -> Result<Vec<u8>> {
    options.check()?;
    timeline.validate()?;
    font::register()?;
    let (w, h) = (options.picture.width, options.picture.height);
    let (gw, gh) = (
        u16::try_from(w).map_err(|_| too_wide(w, h))?,
        u16::try_from(h).map_err(|_| too_wide(w, h))?,
    );
    let view = draw::view(timeline, options);
    let mut base = vec![0u8; w as usize * h as usize * 3];
    {
        let area = BitMapBackend::with_buffer(&mut base, (w, h)).into_drawing_area();
        draw::draw_base(&area, &view, timeline)?;
        area.present()
            .map_err(crate::sinks::render::draw::render_error)?;
    }

    let palette = Palette::get();
    let gif_error = |e: gif::EncodingError| Error::Render(format!("GIF encoding: {e}"));
    let (wu, hu) = (w as usize, h as usize);
    let mut bytes = Vec::new();
    {
        let mut encoder = gif::Encoder::new(&mut bytes, gw, gh, &palette.rgb).map_err(gif_error)?;
        encoder
            .set_repeat(gif::Repeat::Infinite)
            .map_err(gif_error)?;
        // Frames are drawn, mapped and compressed in parallel, a batch at a time (bounded
        // memory), and written in order.
        let mut previous: Option<Vec<u8>> = None;
        let n = timeline.frames.len();
        let batch_len = (BATCH * (1 << 22) / (wu * hu).max(1)).clamp(1, BATCH);
        for start in (0..n).step_by(batch_len) {
            let batch: Vec<usize> = (start..(start + batch_len).min(n)).collect();
            let indexed = batch
                .par_iter()
                .map_init(
                    || Lut::new(palette),
                    |lut, &f| -> Result<Vec<u8>> {
                        let mut rgb = base.clone();
                        {
                            let area =
                                BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
                            draw::draw_frame(&area, &view, timeline, f, options)?;
                            area.present()
                                .map_err(crate::sinks::render::draw::render_error)?;
                        }
                        Ok(lut.map(&rgb))
                    },
                )
                .collect::<Result<Vec<Vec<u8>>>>()?;
            let delay = options.delay_centiseconds();
            let encoded: Vec<gif::Frame<'static>> = (0..indexed.len())
                .into_par_iter()
                .map(|i| {
                    let prev = match i {
                        0 => previous.as_deref(),
                        i => Some(&indexed[i - 1][..]),
                    };
                    let mut frame = match prev {
                        None => gif::Frame::from_indexed_pixels(gw, gh, indexed[i].clone(), None),
                        Some(prev) => delta_frame(prev, &indexed[i], wu, hu),
                    };
                    frame.delay = delay;
                    frame.dispose = gif::DisposalMethod::Keep;
                    frame.make_lzw_pre_encoded();
                    frame
                })
                .collect();
            for frame in &encoded {
                encoder
                    .write_lzw_pre_encoded_frame(frame)
                    .map_err(gif_error)?;
            }
            previous = indexed.into_iter().last();
        }
    }
    Ok(bytes)
}

fn too_wide(w: u32, h: u32) -> Error {
    Error::Invalid(format!(
        "GIF size {w} × {h} px: each side must be at most {}",
        u16::MAX
    ))
}

/// The rectangle of `next` that differs from `prev`, unchanged pixels in it transparent (one
/// transparent pixel when nothing changed).
fn delta_frame(prev: &[u8], next: &[u8], w: usize, h: usize) -> gif::Frame<'static> {
    let (mut x0, mut y0, mut x1, mut y1) = (w, h, 0, 0);
    for y in 0..h {
        let (a, b) = (&prev[y * w..(y + 1) * w], &next[y * w..(y + 1) * w]);
        if a == b {
            continue;
        }
        let first = a.iter().zip(b).position(|(p, q)| p != q).unwrap_or(0);
        let last = w
            - 1
            - a.iter()
                .rev()
                .zip(b.iter().rev())
                .position(|(p, q)| p != q)
                .unwrap_or(0);
        x0 = x0.min(first);
        x1 = x1.max(last);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if x0 > x1 {
        return gif::Frame {
            width: 1,
            height: 1,
            buffer: Cow::Owned(vec![TRANSPARENT]),
            transparent: Some(TRANSPARENT),
            ..gif::Frame::default()
        };
    }
    let (fw, fh) = (x1 - x0 + 1, y1 - y0 + 1);
    let mut buffer = Vec::with_capacity(fw * fh);
    for y in y0..=y1 {
        for x in x0..=x1 {
            let i = y * w + x;
            buffer.push(if prev[i] == next[i] {
                TRANSPARENT
            } else {
                next[i]
            });
        }
    }
    gif::Frame {
        left: x0 as u16,
        top: y0 as u16,
        width: fw as u16,
        height: fh as u16,
        buffer: Cow::Owned(buffer),
        transparent: Some(TRANSPARENT),
        ..gif::Frame::default()
    }
}

/// The fixed palette: the style's colours exactly, their blends over white, a grey ramp; at
/// most 255 entries (index 255 is the transparent one), no two in one [`Lut`] cell.
///
/// The signal colours of the animation — the modes' colours, the two target agents' and the
/// fallback's — are *reserved*: only a pixel in their own cell maps to them, never another
/// colour that happens to be nearest, so that they appear exactly where they are drawn.
pub(crate) struct Palette {
    /// `[r, g, b]` per entry, 256 entries (the unused ones black).
    pub(crate) rgb: Vec<u8>,
    /// The number of entries in use.
    pub(crate) len: usize,
    /// Per entry: whether it is reserved.
    reserved: Vec<bool>,
}

/// The reserved colours (see [`Palette`]).
fn reserved() -> Vec<RGBColor> {
    let mut colours = vec![style::AGENT_0, style::AGENT_1, draw::FALLBACK];
    for rank in 0..style::MODE_PALETTE.len() {
        colours.push(style::mode_colour(rank, 0));
        colours.push(style::mode_colour(rank, 1));
    }
    colours
}

/// The colours every frame is drawn with.
fn inks() -> Vec<RGBColor> {
    let mut inks = vec![
        style::BACKGROUND,
        style::TEXT,
        style::GROUND_TRUTH,
        style::AGENT_0,
        style::AGENT_1,
        style::AGENT_OTHER,
        draw::FALLBACK,
    ];
    for rank in 0..style::MODE_PALETTE.len() {
        inks.push(style::mode_colour(rank, 0));
        inks.push(style::mode_colour(rank, 1));
    }
    for c in [style::AGENT_0, style::AGENT_1, style::AGENT_OTHER] {
        inks.push(style::shade(c, 0.55));
    }
    use crate::sinks::render::input::SignalState;
    for s in [
        SignalState::Stop,
        SignalState::Caution,
        SignalState::Go,
        SignalState::Unknown,
    ] {
        inks.push(style::signal_colour(s));
    }
    inks.extend([
        style::STOP_SIGN,
        style::LANE_CENTRE,
        style::ROAD_LINE_WHITE,
        style::ROAD_LINE_YELLOW,
        style::ROAD_EDGE,
        style::MEDIAN_EDGE,
        style::CROSSWALK,
        RGBColor(40, 40, 40),
        RGBColor(160, 160, 160),
        RGBColor(0, 0, 0),
    ]);
    inks
}

fn blend(c: RGBColor, alpha: f32, under: RGBColor) -> [u8; 3] {
    let mix = |a: u8, b: u8| (f32::from(a) * alpha + f32::from(b) * (1.0 - alpha)).round() as u8;
    [mix(c.0, under.0), mix(c.1, under.1), mix(c.2, under.2)]
}

impl Palette {
    pub(crate) fn get() -> &'static Palette {
        static PALETTE: OnceLock<Palette> = OnceLock::new();
        PALETTE.get_or_init(Palette::build)
    }

    fn build() -> Palette {
        let inks = inks();
        let mut entries: Vec<[u8; 3]> = Vec::new();
        let mut cells = std::collections::HashSet::new();
        let mut add = |c: [u8; 3], entries: &mut Vec<[u8; 3]>| {
            if entries.len() < usize::from(TRANSPARENT) && cells.insert(Lut::cell(&c)) {
                entries.push(c);
            }
        };
        for c in &inks {
            add([c.0, c.1, c.2], &mut entries);
        }
        // A blended pixel is nearest its own ink's blend: the modes keep their hue.
        for &a in &BLENDS {
            for c in &inks {
                add(blend(*c, a, style::BACKGROUND), &mut entries);
            }
        }
        for v in (0..=255u16).step_by(17) {
            let v = v as u8;
            add([v, v, v], &mut entries);
        }
        let len = entries.len();
        let reserved_colours: Vec<[u8; 3]> = reserved().iter().map(|c| [c.0, c.1, c.2]).collect();
        let reserved = entries
            .iter()
            .map(|e| reserved_colours.contains(e))
            .collect();
        let mut rgb: Vec<u8> = entries.into_iter().flatten().collect();
        rgb.resize(256 * 3, 0);
        Palette { rgb, len, reserved }
    }

    fn entry(&self, i: usize) -> [u8; 3] {
        [self.rgb[3 * i], self.rgb[3 * i + 1], self.rgb[3 * i + 2]]
    }

    /// The index of the unreserved entry nearest `c` (squared RGB distance).
    fn nearest(&self, c: [u8; 3]) -> u8 {
        let d = |e: [u8; 3]| {
            (0..3)
                .map(|k| (i32::from(e[k]) - i32::from(c[k])).pow(2))
                .sum::<i32>()
        };
        (0..self.len)
            .filter(|&i| !self.reserved[i])
            .min_by_key(|&i| d(self.entry(i)))
            .unwrap_or(0) as u8
    }
}

/// RGB → palette index through cells of 6 bits per channel, filled as they are met with the
/// entry nearest the cell's centre (so the result depends on no order of pixels or threads);
/// a cell holding a palette entry maps to it, so every palette colour maps to itself exactly.
struct Lut {
    palette: &'static Palette,
    /// Per cell: the palette index, or [`UNKNOWN`].
    cells: Vec<u16>,
}

/// A [`Lut`] cell not met yet.
const UNKNOWN: u16 = u16::MAX;

impl Lut {
    fn new(palette: &'static Palette) -> Lut {
        let mut lut = Lut {
            palette,
            cells: vec![UNKNOWN; 1 << 18],
        };
        for i in 0..palette.len {
            let cell = Lut::cell(&palette.entry(i));
            lut.cells[cell] = i as u16;
        }
        lut
    }

    /// The palette indices of an RGB buffer.
    fn map(&mut self, rgb: &[u8]) -> Vec<u8> {
        let white = self.index(&[255, 255, 255]);
        rgb.chunks_exact(3)
            .map(|p| {
                if p == [255, 255, 255] {
                    white
                } else {
                    self.index(p)
                }
            })
            .collect()
    }

    fn cell(c: &[u8]) -> usize {
        (usize::from(c[0] >> 2) << 12) | (usize::from(c[1] >> 2) << 6) | usize::from(c[2] >> 2)
    }

    fn index(&mut self, c: &[u8]) -> u8 {
        let cell = Lut::cell(c);
        if self.cells[cell] == UNKNOWN {
            let centre = |v: u8| (v & !3) | 2;
            let nearest = self
                .palette
                .nearest([centre(c[0]), centre(c[1]), centre(c[2])]);
            self.cells[cell] = u16::from(nearest);
        }
        self.cells[cell] as u8
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_mode_colour_is_its_own_palette_entry() {
        let palette = Palette::get();
        assert!(palette.len <= 255);
        let mut lut = Lut::new(palette);
        let mut seen = std::collections::HashSet::new();
        for rank in 0..style::MODE_PALETTE.len() {
            for a in 0..2 {
                let c = style::mode_colour(rank, a);
                let i = lut.index(&[c.0, c.1, c.2]);
                assert_eq!(palette.entry(usize::from(i)), [c.0, c.1, c.2]);
                assert!(seen.insert(i), "mode {rank} agent {a} shares an entry");
            }
        }
        for c in [style::AGENT_0, style::AGENT_1, style::BACKGROUND] {
            let i = lut.index(&[c.0, c.1, c.2]);
            assert_eq!(palette.entry(usize::from(i)), [c.0, c.1, c.2]);
        }
    }

    #[test]
    fn only_their_own_colours_map_to_the_reserved_entries() {
        let palette = Palette::get();
        let mut lut = Lut::new(palette);
        let reserved: Vec<usize> = (0..palette.len).filter(|&i| palette.reserved[i]).collect();
        assert_eq!(reserved.len(), 3 + 2 * style::MODE_PALETTE.len());
        // Every colour in steps of 5 per channel: a reserved entry only from its own cell.
        for r in (0..=255u8).step_by(5) {
            for g in (0..=255u8).step_by(5) {
                for b in (0..=255u8).step_by(5) {
                    let c = [r, g, b];
                    let i = usize::from(lut.index(&c));
                    if palette.reserved[i] {
                        assert_eq!(Lut::cell(&c), Lut::cell(&palette.entry(i)), "{c:?}");
                    }
                }
            }
        }
    }

    #[test]
    fn a_faded_mode_keeps_its_hue() {
        let palette = Palette::get();
        let mut lut = Lut::new(palette);
        // Mode 1's green at 30 % over white: nearest a green blend, not a grey.
        let c = blend(style::mode_colour(1, 0), 0.3, style::BACKGROUND);
        let e = palette.entry(usize::from(lut.index(&c)));
        assert!(e[1] > e[0] + 20 && e[1] > e[2] + 20, "{e:?} for {c:?}");
    }

    #[test]
    fn a_delta_frame_covers_exactly_what_changed() {
        let (w, h) = (5, 4);
        let prev = vec![0u8; w * h];
        let mut next = prev.clone();
        next[w + 1] = 3;
        next[2 * w + 3] = 4;
        let f = delta_frame(&prev, &next, w, h);
        assert_eq!((f.left, f.top, f.width, f.height), (1, 1, 3, 2));
        assert_eq!(
            &f.buffer[..],
            &[3, TRANSPARENT, TRANSPARENT, TRANSPARENT, TRANSPARENT, 4]
        );
        let same = delta_frame(&prev, &prev, w, h);
        assert_eq!((same.width, same.height), (1, 1));
        assert_eq!(same.transparent, Some(TRANSPARENT));
    }
}
