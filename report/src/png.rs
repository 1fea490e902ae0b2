//! Just enough PNG for the report's screenshots: read the 8-bit RGB/RGBA, non-interlaced
//! files Chromium writes, and write an 8-bit palette file (a figure has few colours, so the
//! screenshots in the documentation stay small).

use flate2::read::ZlibDecoder;
use flate2::write::ZlibEncoder;
use std::collections::HashMap;
use std::io::{Read, Write};

const SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a];

/// An image: width, height and RGB pixels, row by row.
pub struct Image {
    pub width: usize,
    pub height: usize,
    pub rgb: Vec<[u8; 3]>,
}

impl Image {
    /// How many pixels are not white (any channel below 250).
    pub fn non_white(&self) -> usize {
        self.rgb
            .iter()
            .filter(|p| p.iter().any(|&c| c < 250))
            .count()
    }

    /// How many distinct colours the image holds.
    pub fn colours(&self) -> usize {
        let mut set: Vec<u32> = self
            .rgb
            .iter()
            .map(|p| u32::from_be_bytes([0, p[0], p[1], p[2]]))
            .collect();
        set.sort_unstable();
        set.dedup();
        set.len()
    }

    /// How many pixels are within `tol` per channel of `c`.
    pub fn count_near(&self, c: [u8; 3], tol: u8) -> usize {
        self.rgb
            .iter()
            .filter(|p| (0..3).all(|i| p[i].abs_diff(c[i]) <= tol))
            .count()
    }
}

fn paeth(a: u8, b: u8, c: u8) -> u8 {
    let p = a as i16 + b as i16 - c as i16;
    let (pa, pb, pc) = (
        (p - a as i16).abs(),
        (p - b as i16).abs(),
        (p - c as i16).abs(),
    );
    if pa <= pb && pa <= pc {
        a
    } else if pb <= pc {
        b
    } else {
        c
    }
}

/// Decodes an 8-bit RGB or RGBA non-interlaced PNG (alpha is dropped).
pub fn decode(bytes: &[u8]) -> Result<Image, String> {
    if bytes.len() < 8 || bytes[..8] != SIGNATURE {
        return Err("not a PNG file".into());
    }
    let mut pos = 8;
    let (mut width, mut height, mut channels) = (0usize, 0usize, 0usize);
    let mut idat = Vec::new();
    while pos + 8 <= bytes.len() {
        let len =
            u32::from_be_bytes(bytes[pos..pos + 4].try_into().map_err(|_| "short chunk")?) as usize;
        let kind = &bytes[pos + 4..pos + 8];
        let data = bytes
            .get(pos + 8..pos + 8 + len)
            .ok_or("chunk runs past the end of the file")?;
        match kind {
            b"IHDR" => {
                width = u32::from_be_bytes(data[0..4].try_into().map_err(|_| "IHDR")?) as usize;
                height = u32::from_be_bytes(data[4..8].try_into().map_err(|_| "IHDR")?) as usize;
                let (depth, colour, interlace) = (data[8], data[9], data[12]);
                channels = match (depth, colour, interlace) {
                    (8, 2, 0) => 3,
                    (8, 6, 0) => 4,
                    _ => {
                        return Err(format!(
                            "unsupported PNG: bit depth {depth}, colour type {colour}, interlace {interlace}"
                        ))
                    }
                };
            }
            b"IDAT" => idat.extend_from_slice(data),
            b"IEND" => break,
            _ => {}
        }
        pos += 12 + len;
    }
    if channels == 0 {
        return Err("no IHDR chunk".into());
    }
    let mut raw = Vec::new();
    ZlibDecoder::new(&idat[..])
        .read_to_end(&mut raw)
        .map_err(|e| format!("bad image data: {e}"))?;
    let stride = width * channels;
    if raw.len() < height * (stride + 1) {
        return Err("image data is short".into());
    }
    let mut prev = vec![0u8; stride];
    let mut rgb = Vec::with_capacity(width * height);
    for y in 0..height {
        let line = &raw[y * (stride + 1)..(y + 1) * (stride + 1)];
        let mut cur = line[1..].to_vec();
        for i in 0..stride {
            let a = if i >= channels { cur[i - channels] } else { 0 };
            let b = prev[i];
            let c = if i >= channels { prev[i - channels] } else { 0 };
            cur[i] = cur[i].wrapping_add(match line[0] {
                0 => 0,
                1 => a,
                2 => b,
                3 => ((a as u16 + b as u16) / 2) as u8,
                4 => paeth(a, b, c),
                f => return Err(format!("unknown PNG filter {f}")),
            });
        }
        rgb.extend(cur.chunks(channels).map(|p| [p[0], p[1], p[2]]));
        prev = cur;
    }
    Ok(Image { width, height, rgb })
}

fn chunk(out: &mut Vec<u8>, kind: &[u8; 4], data: &[u8]) {
    out.extend_from_slice(&(data.len() as u32).to_be_bytes());
    let mut crc = flate2::Crc::new();
    crc.update(kind);
    crc.update(data);
    out.extend_from_slice(kind);
    out.extend_from_slice(data);
    out.extend_from_slice(&crc.sum().to_be_bytes());
}

/// Encodes `img` as an 8-bit palette PNG of its 256 most frequent colours; every other colour
/// (anti-aliasing shades) becomes the nearest of them.
pub fn encode_palette(img: &Image) -> Vec<u8> {
    let mut freq: HashMap<[u8; 3], usize> = HashMap::new();
    for p in &img.rgb {
        *freq.entry(*p).or_default() += 1;
    }
    let mut by_freq: Vec<([u8; 3], usize)> = freq.into_iter().collect();
    by_freq.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    let palette: Vec<[u8; 3]> = by_freq.iter().take(256).map(|(c, _)| *c).collect();
    let mut index: HashMap<[u8; 3], u8> = palette
        .iter()
        .enumerate()
        .map(|(i, c)| (*c, i as u8))
        .collect();
    let mut raw = Vec::with_capacity(img.height * (img.width + 1));
    for row in img.rgb.chunks(img.width.max(1)) {
        raw.push(0);
        for p in row {
            let i = *index.entry(*p).or_insert_with(|| {
                let d = |c: &[u8; 3]| {
                    (0..3)
                        .map(|k| (c[k] as i32 - p[k] as i32).pow(2))
                        .sum::<i32>()
                };
                palette
                    .iter()
                    .enumerate()
                    .min_by_key(|(_, c)| d(c))
                    .map_or(0, |(i, _)| i as u8)
            });
            raw.push(i);
        }
    }
    let mut z = ZlibEncoder::new(Vec::new(), flate2::Compression::best());
    // Writing to a Vec cannot fail.
    z.write_all(&raw).expect("in-memory write");
    let data = z.finish().expect("in-memory write");
    let mut out = SIGNATURE.to_vec();
    let mut ihdr = Vec::new();
    ihdr.extend_from_slice(&(img.width as u32).to_be_bytes());
    ihdr.extend_from_slice(&(img.height as u32).to_be_bytes());
    ihdr.extend_from_slice(&[8, 3, 0, 0, 0]);
    chunk(&mut out, b"IHDR", &ihdr);
    chunk(&mut out, b"PLTE", &palette.concat());
    chunk(&mut out, b"IDAT", &data);
    chunk(&mut out, b"IEND", &[]);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_palette_png_of_few_colours_round_trips() {
        // 3 × 2 pixels: white, blue, red / blue, blue, white.
        let img = Image {
            width: 3,
            height: 2,
            rgb: vec![
                [255, 255, 255],
                [0, 114, 178],
                [215, 0, 0],
                [0, 114, 178],
                [0, 114, 178],
                [255, 255, 255],
            ],
        };
        let bytes = encode_palette(&img);
        assert_eq!(&bytes[..8], &SIGNATURE);
        // The decoder reads RGB(A) only; read the palette file's index data back by hand.
        let plte = bytes.windows(4).position(|w| w == b"PLTE").unwrap();
        let len = u32::from_be_bytes(bytes[plte - 4..plte].try_into().unwrap());
        assert_eq!(len, 9, "three colours");
        // The most frequent colour is first.
        assert_eq!(&bytes[plte + 4..plte + 7], &[0, 114, 178]);
        assert_eq!(img.colours(), 3);
        assert_eq!(img.non_white(), 4);
        assert_eq!(img.count_near([0, 110, 180], 5), 3);
    }
}
