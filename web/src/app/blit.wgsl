// A cloud's cached picture (drawn once per change of data, view or size) composited
// over the frame: one full-viewport triangle reading the texel under each fragment.
struct Uniforms {
    clip_from_world: mat4x4<f32>,
    // zw: the viewport's origin in framebuffer pixels.
    params: vec4<f32>,
};
@group(0) @binding(0) var<uniform> u: Uniforms;
@group(1) @binding(0) var picture: texture_2d<f32>;

@vertex
fn vs_blit(@builtin(vertex_index) vi: u32) -> @builtin(position) vec4<f32> {
    let x = f32(i32(vi & 1u) * 4 - 1);
    let y = f32(i32(vi & 2u) * 2 - 1);
    return vec4<f32>(x, y, 0.5, 1.0);
}

@fragment
fn fs_blit(@builtin(position) p: vec4<f32>) -> @location(0) vec4<f32> {
    let size = vec2<i32>(textureDimensions(picture));
    let at = clamp(vec2<i32>(p.xy - u.params.zw), vec2<i32>(0), size - vec2<i32>(1));
    return textureLoad(picture, at, 0);
}
