// Skinned, morphed, textured avatar with a key, a fill and an ambient light.

struct Globals {
    view_proj: mat4x4<f32>,
    eye: vec4<f32>,
    key_dir: vec4<f32>,
    key_colour: vec4<f32>,
    fill_dir: vec4<f32>,
    fill_colour: vec4<f32>,
    ambient: vec4<f32>,
    vertex_count: u32,
    active_morphs: u32,
    pad0: u32,
    pad1: u32,
};

struct ActiveMorph {
    index: u32,
    weight: f32,
};

struct Material {
    base_colour: vec4<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;
@group(0) @binding(1) var<storage, read> bones: array<mat4x4<f32>>;
// [morph][vertex][xyz]
@group(0) @binding(2) var<storage, read> deltas: array<f32>;
@group(0) @binding(3) var<storage, read> morphs: array<ActiveMorph>;

@group(1) @binding(0) var<uniform> material: Material;
@group(1) @binding(1) var base_tex: texture_2d<f32>;
@group(1) @binding(2) var base_sampler: sampler;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
    @location(3) joints: vec4<u32>,
    @location(4) weights: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world_pos: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
};

@vertex
fn vs_main(v: VertexIn, @builtin(vertex_index) vi: u32) -> VertexOut {
    // Only the morphs with a non-zero weight are listed, so a neutral face costs nothing.
    var p = v.position;
    for (var i = 0u; i < globals.active_morphs; i = i + 1u) {
        let m = morphs[i];
        let b = (m.index * globals.vertex_count + vi) * 3u;
        p = p + vec3<f32>(deltas[b], deltas[b + 1u], deltas[b + 2u]) * m.weight;
    }
    let skin = bones[v.joints.x] * v.weights.x
        + bones[v.joints.y] * v.weights.y
        + bones[v.joints.z] * v.weights.z
        + bones[v.joints.w] * v.weights.w;
    let world = skin * vec4<f32>(p, 1.0);
    var out: VertexOut;
    out.clip = globals.view_proj * world;
    out.world_pos = world.xyz;
    // Skins carry no non-uniform scale, so the upper 3×3 serves as the normal matrix.
    out.normal = (skin * vec4<f32>(v.normal, 0.0)).xyz;
    out.uv = v.uv;
    return out;
}

@fragment
fn fs_main(in: VertexOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    let base = textureSample(base_tex, base_sampler, in.uv) * material.base_colour;
    var n = normalize(in.normal);
    if (!front) {
        n = -n;
    }
    let to_eye = normalize(globals.eye.xyz - in.world_pos);
    let key = max(dot(n, globals.key_dir.xyz), 0.0);
    let fill = max(dot(n, globals.fill_dir.xyz), 0.0);
    // A soft highlight (the material is rough cloth and skin) and a faint rim to separate
    // the silhouette from the background.
    let h = normalize(globals.key_dir.xyz + to_eye);
    let spec = pow(max(dot(n, h), 0.0), 16.0) * 0.035 * step(0.0001, key);
    let rim = pow(1.0 - max(dot(n, to_eye), 0.0), 4.0) * 0.08;
    let light = globals.ambient.rgb + globals.key_colour.rgb * key + globals.fill_colour.rgb * fill;
    let colour = base.rgb * light + vec3<f32>(spec + rim);
    return vec4<f32>(colour, 1.0);
}
