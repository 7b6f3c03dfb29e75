//! Camera images for the CNN encoder: every view box-filtered down to `size x size`, stored as
//! u8 CHW, and the random-shift augmentation of DrQ (pad by 4 with the border pixels, crop back
//! at a random offset) applied to minibatches during updates.

use candle_core::{Device, Tensor};
use rand::Rng;
use spp_benchmark::{Image, Observation, StreamRng};

/// Pixels of padding of the random shift.
pub const SHIFT: usize = 4;

/// Appends `img` resized to `size x size` (area average over the source cells) in CHW order.
pub fn push_resized(img: &Image, size: usize, out: &mut Vec<u8>) {
    let (w, h) = (img.width as usize, img.height as usize);
    for c in 0..3 {
        for y in 0..size {
            let (y0, y1) = (y * h / size, ((y + 1) * h / size).max(y * h / size + 1));
            for x in 0..size {
                let (x0, x1) = (x * w / size, ((x + 1) * w / size).max(x * w / size + 1));
                let mut sum = 0u32;
                for yy in y0..y1.min(h) {
                    for xx in x0..x1.min(w) {
                        sum += u32::from(img.rgb[(yy * w + xx) * 3 + c]);
                    }
                }
                let n = ((y1.min(h) - y0) * (x1.min(w) - x0)).max(1) as u32;
                out.push((sum / n) as u8);
            }
        }
    }
}

/// Appends every camera view of `obs` (in `names` order; a missing view is black).
pub fn push_views(obs: &Observation, names: &[String], size: usize, out: &mut Vec<u8>) {
    for name in names {
        match obs.images.get(name) {
            Some(img) if !img.rgb.is_empty() => push_resized(img, size, out),
            _ => out.extend(std::iter::repeat_n(0u8, 3 * size * size)),
        }
    }
}

/// `[n * views, 3, size, size]` floats in 0..1 from u8 CHW entries.
pub fn to_tensor(bytes: &[u8], size: usize) -> candle_core::Result<Tensor> {
    let n = bytes.len() / (3 * size * size);
    let v: Vec<f32> = bytes.iter().map(|b| f32::from(*b) / 255.0).collect();
    Tensor::from_vec(v, (n, 3, size, size), &Device::Cpu)
}

/// The entries `rows` of `bytes` (each `entry` bytes long), every view shifted by a random
/// offset in -SHIFT..=SHIFT with border replication.
pub fn shifted(
    bytes: &[u8],
    rows: &[u32],
    entry: usize,
    size: usize,
    rng: &mut StreamRng,
) -> Vec<u8> {
    let view = 3 * size * size;
    let mut out = Vec::with_capacity(rows.len() * entry);
    for &r in rows {
        let src = &bytes[r as usize * entry..(r as usize + 1) * entry];
        for v in src.chunks(view) {
            let dx = rng.random_range(0..=2 * SHIFT) as isize - SHIFT as isize;
            let dy = rng.random_range(0..=2 * SHIFT) as isize - SHIFT as isize;
            let clamp = |p: isize| p.clamp(0, size as isize - 1) as usize;
            for c in 0..3 {
                for y in 0..size {
                    let sy = clamp(y as isize + dy);
                    for x in 0..size {
                        let sx = clamp(x as isize + dx);
                        out.push(v[c * size * size + sy * size + sx]);
                    }
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn resizing_averages_cells_and_shifting_replicates_borders() {
        let img = Image { width: 4, height: 4, rgb: (0..48).map(|i| (i * 5) as u8).collect() };
        let mut out = Vec::new();
        push_resized(&img, 2, &mut out);
        assert_eq!(out.len(), 12);
        // Red of the top-left 2x2 cell: pixels 0, 1, 4, 5 -> bytes 0, 15, 60, 75.
        assert_eq!(out[0], (15 + 60 + 75) / 4);
        let mut rng = StreamRng::seed_from_u64(1);
        let s = shifted(&out, &[0], 12, 2, &mut rng);
        assert_eq!(s.len(), 12);
        assert!(s.iter().all(|b| out.contains(b)), "shifted pixels come from the image");
    }
}
