// Point clouds as screen-space quads: point i is texel i of `cloud` (x, y, colour
// value, size scale); six vertices per point and no vertex buffer, so a whole cloud is
// one draw call. The colour value indexes the 256-entry table `lut`.
struct Uniforms {
    clip_from_world: mat4x4<f32>,
    // xy: half size of a point in NDC.
    params: vec4<f32>,
};
@group(0) @binding(0) var<uniform> u: Uniforms;
@group(1) @binding(0) var cloud: texture_2d<f32>;
@group(1) @binding(1) var lut: texture_2d<f32>;

struct VOut {
    @builtin(position) pos: vec4<f32>,
    @location(0) color: vec4<f32>,
};

@vertex
fn vs_cloud(@builtin(vertex_index) vi: u32) -> VOut {
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(-1.0, 1.0));
    let i = vi / 6u;
    let w = textureDimensions(cloud).x;
    let p = textureLoad(cloud, vec2<i32>(i32(i % w), i32(i / w)), 0);
    let c = u.clip_from_world * vec4<f32>(p.xy, 0.0, 1.0);
    var out: VOut;
    // Size 0 puts all six corners on one spot: nothing is rasterised.
    out.pos = vec4<f32>(c.xy + corners[vi % 6u] * u.params.xy * p.w * c.w, c.z, c.w);
    let k = i32(clamp(p.z, 0.0, 1.0) * 255.0 + 0.5);
    out.color = textureLoad(lut, vec2<i32>(k, 0), 0);
    return out;
}

@fragment
fn fs_cloud(in: VOut) -> @location(0) vec4<f32> {
    return in.color;
}

