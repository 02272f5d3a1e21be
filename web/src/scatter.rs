//! Point clouds of the scatter views (latent codes, landings) as the GPU reads them:
//! one RGBA32F texel per point (x, y, colour value, size scale) in a texture
//! `TEXTURE_WIDTH` texels wide, and a 256-entry colour table. The vertex shader turns
//! point `i` into a screen-space quad by fetching texel `i`, so 90 000 points are one
//! upload per data change and one draw call per frame.

use crate::colormap;

/// Texels per row of a cloud's texture (WebGL2 guarantees 2048).
pub const TEXTURE_WIDTH: usize = 1024;
/// Entries of the colour table.
pub const LUT_SIZE: usize = 256;

/// A cloud ready for upload: `width * height * 4` floats, the first `count` texels used.
#[derive(Debug, Clone, PartialEq)]
pub struct Packed {
    pub width: u32,
    pub height: u32,
    pub count: u32,
    pub texels: Vec<f32>,
}

/// Packs `n` points: position, a colour value in [0, 1] (the colour table's index
/// over 255) and a size scale (1 = the draw's point size; 0 hides the point).
pub fn pack(n: usize, point: impl Fn(usize) -> ([f64; 2], f64, f64)) -> Packed {
    let width = TEXTURE_WIDTH.min(n.max(1));
    let height = n.div_ceil(width).max(1);
    let mut texels = vec![0f32; width * height * 4];
    for i in 0..n {
        let ([x, y], v, s) = point(i);
        let visible = x.is_finite() && y.is_finite();
        let t = &mut texels[i * 4..i * 4 + 4];
        t[0] = if visible { x as f32 } else { 0.0 };
        t[1] = if visible { y as f32 } else { 0.0 };
        t[2] = if v.is_finite() {
            v.clamp(0.0, 1.0) as f32
        } else {
            0.0
        };
        t[3] = if visible { s.max(0.0) as f32 } else { 0.0 };
    }
    Packed {
        width: width as u32,
        height: height as u32,
        count: n as u32,
        texels,
    }
}

/// Texel (column, row) of point `i` in a texture `width` texels wide (the shader's
/// lookup).
pub fn texel_of(i: usize, width: usize) -> (usize, usize) {
    (i % width, i / width)
}

/// How a cloud's points get their colour.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Scale {
    /// A continuous ramp over [lo, hi].
    Ramp { lo: f64, hi: f64 },
    /// Category k gets entry k of the category palette.
    Categories,
}

impl Scale {
    /// Colour value in [0, 1] of a datum (a value for a ramp, an index for categories).
    pub fn unit(&self, v: f64) -> f64 {
        match *self {
            Scale::Ramp { lo, hi } if hi > lo => ((v - lo) / (hi - lo)).clamp(0.0, 1.0),
            Scale::Ramp { .. } => 0.5,
            Scale::Categories => (v.max(0.0).round() / (LUT_SIZE - 1) as f64).min(1.0),
        }
    }

    /// The colour table: RGBA8 per entry.
    pub fn table(&self) -> Vec<[u8; 4]> {
        (0..LUT_SIZE)
            .map(|k| {
                let c = match self {
                    Scale::Ramp { .. } => colormap::ramp(k as f64 / (LUT_SIZE - 1) as f64),
                    Scale::Categories => colormap::category(k),
                };
                [
                    (c[0].clamp(0.0, 1.0) * 255.0).round() as u8,
                    (c[1].clamp(0.0, 1.0) * 255.0).round() as u8,
                    (c[2].clamp(0.0, 1.0) * 255.0).round() as u8,
                    255,
                ]
            })
            .collect()
    }

    /// The table entry a colour value selects (the shader's rounding).
    pub fn entry(unit: f64) -> usize {
        ((unit.clamp(0.0, 1.0) * (LUT_SIZE - 1) as f64) + 0.5) as usize
    }
}

/// The colour a point of colour value `unit` gets from `table` (as the shader reads
/// it), as RGBA in [0, 1].
pub fn rgba(table: &[[u8; 4]], unit: f64) -> [f32; 4] {
    let c = table
        .get(Scale::entry(unit))
        .or(table.last())
        .copied()
        .unwrap_or([255; 4]);
    c.map(|b| b as f32 / 255.0)
}

/// A two-colour table for yes/no values: entry 0 `no`, every other `yes` (colour
/// value 0 and `Scale::Categories.unit(1.0)`).
pub fn yes_no_table(no: [u8; 4], yes: [u8; 4]) -> Vec<[u8; 4]> {
    (0..LUT_SIZE)
        .map(|k| if k == 0 { no } else { yes })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_point_lands_in_its_own_texel() {
        let n = 2500;
        let p = pack(n, |i| ([i as f64, -(i as f64)], 0.25, 1.0));
        assert_eq!(p.width as usize, TEXTURE_WIDTH);
        assert_eq!(p.height, 3);
        assert_eq!(p.texels.len(), 1024 * 3 * 4);
        for i in [0, 1, 1023, 1024, 2499] {
            let (c, r) = texel_of(i, p.width as usize);
            let t = &p.texels[(r * p.width as usize + c) * 4..][..4];
            assert_eq!(t, [i as f32, -(i as f32), 0.25, 1.0]);
        }
        // Texels past the last point stay hidden (size 0).
        assert_eq!(p.texels[2500 * 4 + 3], 0.0);
    }

    #[test]
    fn small_clouds_use_a_narrow_texture_and_bad_points_are_hidden() {
        let p = pack(3, |i| {
            let x = if i == 1 { f64::NAN } else { 1.0 };
            ([x, 2.0], if i == 2 { 7.0 } else { f64::NAN }, 1.5)
        });
        assert_eq!((p.width, p.height, p.count), (3, 1, 3));
        assert_eq!(&p.texels[..4], &[1.0, 2.0, 0.0, 1.5]);
        assert_eq!(p.texels[4 + 3], 0.0, "a NaN position hides the point");
        assert_eq!(p.texels[8 + 2], 1.0, "colour values clamp to [0, 1]");
        let empty = pack(0, |_| ([0.0; 2], 0.0, 1.0));
        assert_eq!((empty.width, empty.height, empty.count), (1, 1, 0));
    }

    #[test]
    fn colour_values_select_the_right_table_entries() {
        let ramp = Scale::Ramp { lo: 1.0, hi: 2.5 };
        assert_eq!(Scale::entry(ramp.unit(1.0)), 0);
        assert_eq!(Scale::entry(ramp.unit(2.5)), 255);
        assert_eq!(Scale::entry(ramp.unit(9.0)), 255);
        assert_eq!(Scale::entry(ramp.unit(1.75)), 128);
        let cat = Scale::Categories;
        for k in [0usize, 1, 5, 17] {
            assert_eq!(Scale::entry(cat.unit(k as f64)), k);
        }
        let t = cat.table();
        assert_eq!(t.len(), LUT_SIZE);
        let c = colormap::category(3);
        assert_eq!(t[3][0], (c[0] * 255.0).round() as u8);
        assert_eq!(Scale::Ramp { lo: 1.0, hi: 1.0 }.unit(1.0), 0.5);
    }

    #[test]
    fn rgba_reads_the_entry_the_shader_reads() {
        let t = yes_no_table([255, 0, 0, 255], [0, 255, 0, 255]);
        let cat = Scale::Categories;
        assert_eq!(rgba(&t, cat.unit(0.0)), [1.0, 0.0, 0.0, 1.0]);
        assert_eq!(rgba(&t, cat.unit(1.0)), [0.0, 1.0, 0.0, 1.0]);
        let ramp = Scale::Ramp { lo: 0.0, hi: 1.0 };
        let table = ramp.table();
        let c = rgba(&table, 1.0);
        assert_eq!(c[0], table[255][0] as f32 / 255.0);
    }
}
