//! Reading the browser's screenshots: whether something was drawn on a background, and how
//! much two pictures of the same element differ.

use std::collections::HashMap;

/// A decoded picture, RGBA.
#[derive(Debug)]
pub struct Picture {
    pub width: u32,
    pub height: u32,
    rgba: Vec<[u8; 4]>,
}

/// Two colours further apart than this in any channel are different (anti-aliasing and
/// colour-space rounding move a pixel by a few levels).
const TOLERANCE: u8 = 24;

impl Picture {
    pub fn decode(png_bytes: &[u8]) -> anyhow::Result<Picture> {
        let mut decoder = png::Decoder::new(png_bytes);
        decoder.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
        let mut reader = decoder.read_info()?;
        let mut buffer = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buffer)?;
        let channels = info.color_type.samples();
        let bytes = &buffer[..info.buffer_size()];
        let rgba = bytes
            .chunks_exact(channels)
            .map(|p| match channels {
                1 => [p[0], p[0], p[0], 255],
                2 => [p[0], p[0], p[0], p[1]],
                3 => [p[0], p[1], p[2], 255],
                _ => [p[0], p[1], p[2], p[3]],
            })
            .collect();
        Ok(Picture {
            width: info.width,
            height: info.height,
            rgba,
        })
    }

    /// The most common colour: the background of a sparse plot.
    pub fn background(&self) -> [u8; 4] {
        let mut counts: HashMap<[u8; 4], usize> = HashMap::new();
        for p in &self.rgba {
            *counts.entry(*p).or_default() += 1;
        }
        counts
            .into_iter()
            .max_by_key(|&(_, n)| n)
            .map_or([0; 4], |(c, _)| c)
    }

    /// Pixels whose colour differs from the background.
    pub fn drawn_pixels(&self) -> usize {
        let background = self.background();
        self.rgba.iter().filter(|p| differ(**p, background)).count()
    }

    /// Pixels that differ between two pictures of the same size.
    pub fn differing_pixels(&self, other: &Picture) -> anyhow::Result<usize> {
        anyhow::ensure!(
            (self.width, self.height) == (other.width, other.height),
            "pictures of {}×{} and {}×{}",
            self.width,
            self.height,
            other.width,
            other.height
        );
        Ok(self
            .rgba
            .iter()
            .zip(&other.rgba)
            .filter(|(a, b)| differ(**a, **b))
            .count())
    }
}

fn differ(a: [u8; 4], b: [u8; 4]) -> bool {
    a.iter().zip(b).any(|(x, y)| x.abs_diff(y) > TOLERANCE)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn png_of(width: u32, height: u32, rgb: &[u8]) -> Vec<u8> {
        let mut out = Vec::new();
        let mut encoder = png::Encoder::new(&mut out, width, height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header().unwrap();
        writer.write_image_data(rgb).unwrap();
        drop(writer);
        out
    }

    #[test]
    fn counts_what_differs_from_the_background() {
        let mut rgb = vec![255; 4 * 4 * 3];
        rgb[0..3].copy_from_slice(&[0, 0, 200]);
        rgb[3..6].copy_from_slice(&[250, 250, 250]); // within the tolerance
        let picture = Picture::decode(&png_of(4, 4, &rgb)).unwrap();
        assert_eq!((picture.width, picture.height), (4, 4));
        assert_eq!(picture.background(), [255, 255, 255, 255]);
        assert_eq!(picture.drawn_pixels(), 1);
        let blank = Picture::decode(&png_of(4, 4, &[255; 48])).unwrap();
        assert_eq!(blank.drawn_pixels(), 0);
        assert_eq!(picture.differing_pixels(&blank).unwrap(), 1);
        let other = Picture::decode(&png_of(2, 2, &[255; 12])).unwrap();
        assert!(picture.differing_pixels(&other).is_err());
    }
}
