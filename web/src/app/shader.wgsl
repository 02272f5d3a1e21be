// One unlit shader for every drawing: colours are computed on the CPU (see mesh.rs).
struct Uniforms {
    clip_from_world: mat4x4<f32>,
    // xy: half size of a point sprite in NDC; zw unused.
    params: vec4<f32>,
};
@group(0) @binding(0) var<uniform> u: Uniforms;

struct VOut {
    @builtin(position) pos: vec4<f32>,
    @location(0) color: vec4<f32>,
};

@vertex
fn vs_main(@location(0) pos: vec3<f32>, @location(1) color: vec4<f32>) -> VOut {
    var out: VOut;
    out.pos = u.clip_from_world * vec4<f32>(pos, 1.0);
    out.color = color;
    return out;
}

// Instanced square sprites: one instance per point, six vertices per square.
@vertex
fn vs_point(@builtin(vertex_index) vi: u32, @location(0) pos: vec3<f32>, @location(1) color: vec4<f32>) -> VOut {
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(-1.0, 1.0));
    let c = u.clip_from_world * vec4<f32>(pos, 1.0);
    var out: VOut;
    out.pos = vec4<f32>(c.xy + corners[vi] * u.params.xy * c.w, c.z, c.w);
    out.color = color;
    return out;
}

@fragment
fn fs_main(in: VOut) -> @location(0) vec4<f32> {
    return in.color;
}
