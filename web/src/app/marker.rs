//! The selection marker of the scatter views: a point drawn again inside a white ring
//! (a white square, a dark square inside it, the point's own colour in the middle).

use super::gpu::{Draw, Gpu, Layer};
use crate::mesh::{Mesh, Vertex};

const RING: [f32; 4] = [1.0, 1.0, 1.0, 1.0];
const GAP: [f32; 4] = [0.06, 0.07, 0.09, 1.0];

#[derive(Default)]
pub struct Marker {
    layers: Option<[Layer; 3]>,
}

impl Marker {
    /// A marker at data position `pos` for a point of colour `color`.
    pub fn at(gpu: &Gpu, pos: [f32; 2], color: [f32; 4]) -> Marker {
        let layer = |c| {
            Layer::new(
                gpu,
                &Mesh::default(),
                &[Vertex {
                    pos: [pos[0], pos[1], 0.0],
                    color: c,
                }],
            )
        };
        Marker {
            layers: Some([layer(RING), layer(GAP), layer(color)]),
        }
    }

    /// Its draws for a point of `dot_px` pixels seen through `m` in viewport `vp`.
    pub fn draws(&self, m: [f32; 16], vp: [f32; 4], dot_px: f32) -> Vec<Draw<'_>> {
        let Some(layers) = &self.layers else {
            return Vec::new();
        };
        let sizes = [dot_px + 8.0, dot_px + 4.0, dot_px];
        layers
            .iter()
            .zip(sizes)
            .map(|(layer, px)| Draw {
                layer,
                clip_from_world: m,
                viewport: vp,
                point_px: px,
            })
            .collect()
    }
}
