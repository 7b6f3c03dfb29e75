// Instanced primitives with procedural materials, lights, and an instance-ID target.
// Every view of a batch is drawn by the same instanced draws: each instance carries its view's
// index, the vertex shader maps the view's clip space into the view's atlas region and clip
// distances cut everything outside it (lavapipe pays about 1 ms per viewport change).
enable clip_distances;

struct Light {
    // xyz: direction toward the light (w = 0) or position (w = 1).
    pos: vec4<f32>,
    // rgb colour, a = intensity.
    color: vec4<f32>,
};

struct ViewData {
    view_proj: mat4x4<f32>,
    eye: vec4<f32>,
    ambient: vec4<f32>,
    background: vec4<f32>,
    // Clip-space remap into the atlas: x' = r.x * x + r.y * w, y' = r.z * y + r.w * w.
    region: vec4<f32>,
    lights: array<Light, 4>,
    light_count: vec4<u32>,
};

@group(0) @binding(0) var<storage, read> views: array<ViewData>;

fn to_atlas(clip: vec4<f32>, r: vec4<f32>) -> vec4<f32> {
    return vec4<f32>(r.x * clip.x + r.y * clip.w, r.z * clip.y + r.w * clip.w, clip.z, clip.w);
}

fn region_clip(clip: vec4<f32>) -> array<f32, 4> {
    return array<f32, 4>(clip.w + clip.x, clip.w - clip.x, clip.w + clip.y, clip.w - clip.y);
}

struct VsIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) m0: vec4<f32>,
    @location(3) m1: vec4<f32>,
    @location(4) m2: vec4<f32>,
    @location(5) m3: vec4<f32>,
    @location(6) color: vec4<f32>,
    @location(7) params: vec4<f32>,
    @location(8) scale: vec4<f32>,
    @location(9) id: u32,
    @location(10) view_index: u32,
};

struct VsOut {
    @builtin(position) clip: vec4<f32>,
    @builtin(clip_distances) clip_distances: array<f32, 4>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) local: vec3<f32>,
    // Per instance: flat, so llvmpipe sets up no interpolation for them.
    @location(3) @interpolate(flat) color: vec4<f32>,
    @location(4) @interpolate(flat) params: vec4<f32>,
    @location(5) @interpolate(flat) id: u32,
    // Ambient + diffuse light, computed per vertex: lavapipe shades on the CPU, and per-pixel
    // lighting was most of the frame time.
    @location(6) diffuse: vec3<f32>,
    @location(7) @interpolate(flat) view_index: u32,
};

// What the fragment stage reads (clip distances stay in the vertex stage).
struct FsIn {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) local: vec3<f32>,
    // Per instance: flat, so llvmpipe sets up no interpolation for them.
    @location(3) @interpolate(flat) color: vec4<f32>,
    @location(4) @interpolate(flat) params: vec4<f32>,
    @location(5) @interpolate(flat) id: u32,
    @location(6) diffuse: vec3<f32>,
    @location(7) @interpolate(flat) view_index: u32,
};

// Matte materials (specular <= 0.2) need no world position or normal per fragment: their
// pipeline interpolates six fewer values (the same colour, bit for bit).
struct VsMatteOut {
    @builtin(position) clip: vec4<f32>,
    @builtin(clip_distances) clip_distances: array<f32, 4>,
    @location(2) local: vec3<f32>,
    @location(3) @interpolate(flat) color: vec4<f32>,
    @location(4) @interpolate(flat) params: vec4<f32>,
    @location(5) @interpolate(flat) id: u32,
    @location(6) diffuse: vec3<f32>,
};

struct FsMatteIn {
    @builtin(position) clip: vec4<f32>,
    @location(2) local: vec3<f32>,
    @location(3) @interpolate(flat) color: vec4<f32>,
    @location(4) @interpolate(flat) params: vec4<f32>,
    @location(5) @interpolate(flat) id: u32,
    @location(6) diffuse: vec3<f32>,
};

fn light_dir(l: Light, p: vec3<f32>) -> vec4<f32> {
    // Direction toward the light, and its power at p.
    if (l.pos.w > 0.5) {
        let d = l.pos.xyz - p;
        return vec4<f32>(normalize(d), l.color.a / (1.0 + 0.15 * dot(d, d)));
    }
    return vec4<f32>(normalize(l.pos.xyz), l.color.a);
}

@vertex
fn vs_main(v: VsIn) -> VsOut {
    return transform(v);
}

@vertex
fn vs_matte(v: VsIn) -> VsMatteOut {
    let full = transform(v);
    var out: VsMatteOut;
    out.clip = full.clip;
    out.clip_distances = full.clip_distances;
    out.local = full.local;
    out.color = full.color;
    out.params = full.params;
    out.id = full.id;
    out.diffuse = full.diffuse;
    return out;
}

// Placement, clip-space position and per-vertex light of a vertex of an instance.
fn transform(v: VsIn) -> VsOut {
    let model = mat4x4<f32>(v.m0, v.m1, v.m2, v.m3);
    let local = v.position * v.scale.xyz;
    let world = model * vec4<f32>(local, 1.0);
    let clip = views[v.view_index].view_proj * world;
    var out: VsOut;
    out.clip = to_atlas(clip, views[v.view_index].region);
    out.clip_distances = region_clip(clip);
    out.view_index = v.view_index;
    out.world = world.xyz;
    out.normal = normalize((model * vec4<f32>(v.normal / v.scale.xyz, 0.0)).xyz);
    out.local = local;
    out.color = v.color;
    out.params = v.params;
    out.id = v.id;
    var light = views[v.view_index].ambient.rgb;
    let count = views[v.view_index].light_count.x;
    for (var i = 0u; i < count; i = i + 1u) {
        let l = views[v.view_index].lights[i];
        let dp = light_dir(l, out.world);
        light = light + l.color.rgb * dp.w * max(dot(out.normal, dp.xyz), 0.0);
    }
    out.diffuse = light;
    return out;
}

// An integer hash of a lattice point (cheap on lavapipe's SIMD, unlike sin-based hashes).
fn hash3(p: vec3<f32>) -> f32 {
    let q = bitcast<vec3<u32>>(vec3<i32>(p));
    var h = q.x * 73856093u ^ q.y * 19349663u ^ q.z * 83492791u;
    h = (h ^ (h >> 13u)) * 1274126177u;
    h = h ^ (h >> 16u);
    return f32(h & 0xffffffu) / 16777216.0;
}

fn noise3(p: vec3<f32>) -> f32 {
    let i = floor(p);
    let f = fract(p);
    let u = f * f * (3.0 - 2.0 * f);
    let a = mix(mix(hash3(i), hash3(i + vec3<f32>(1.0, 0.0, 0.0)), u.x),
                mix(hash3(i + vec3<f32>(0.0, 1.0, 0.0)), hash3(i + vec3<f32>(1.0, 1.0, 0.0)), u.x), u.y);
    let b = mix(mix(hash3(i + vec3<f32>(0.0, 0.0, 1.0)), hash3(i + vec3<f32>(1.0, 0.0, 1.0)), u.x),
                mix(hash3(i + vec3<f32>(0.0, 1.0, 1.0)), hash3(i + vec3<f32>(1.0, 1.0, 1.0)), u.x), u.y);
    return mix(a, b, u.z);
}

fn pattern(kind: f32, s: f32, p: vec3<f32>, base: vec3<f32>) -> vec3<f32> {
    let q = p * s;
    if (kind < 0.5) {
        return base;
    }
    if (kind < 1.5) {
        // Wood: noisy rings around the object's z axis.
        let r = length(q.xy) * 3.0 + noise3(q * 2.0) * 1.5;
        return base * (0.68 + 0.32 * (0.5 + 0.5 * sin(r * 6.2831853)));
    }
    if (kind < 2.5) {
        // Checker tiles of 1/s metres.
        let c = floor(q + vec3<f32>(1e-3));
        let parity = (i32(c.x) + i32(c.y) + i32(c.z)) & 1;
        return select(base, base * 0.45, parity == 1);
    }
    if (kind < 3.5) {
        // Brushed metal: streaks along x.
        return base * (0.82 + 0.18 * noise3(vec3<f32>(q.x * 0.5, q.y * 40.0, q.z * 40.0)));
    }
    if (kind > 4.5) {
        // Stripes: bands of 1/(2s) metres across x, a dark band every other one.
        return select(base, base * 0.35, fract(q.x) > 0.5);
    }
    // Fabric: a fine weave with some noise.
    let weave = 0.5 + 0.5 * sin(q.x * 40.0) * sin(q.y * 40.0 + q.z * 40.0);
    return base * (0.78 + 0.16 * weave + 0.12 * noise3(q * 6.0));
}

struct FsOut {
    @location(0) color: vec4<f32>,
    @location(1) id: u32,
};

// The lit, patterned colour of a fragment.
fn shade(f: FsIn) -> vec4<f32> {
    // Fields are read through the storage pointer, never the whole view: llvmpipe gathers
    // every loaded field per fragment lane.
    let base = pattern(f.params.x, f.params.y, f.local, f.color.rgb);
    var spec = vec3<f32>(0.0);
    // Specular highlights only for shiny materials (metal): per pixel, as a highlight must be.
    if (f.color.a > 0.2) {
        let n = normalize(f.normal);
        let v = normalize(views[f.view_index].eye.xyz - f.world);
        let count = views[f.view_index].light_count.x;
        for (var i = 0u; i < count; i = i + 1u) {
            let l = views[f.view_index].lights[i];
            let dp = light_dir(l, f.world);
            let h = normalize(dp.xyz + v);
            spec = spec + l.color.rgb * dp.w * pow(max(dot(n, h), 0.0), f.params.z) * f.color.a * step(0.0, dot(n, dp.xyz));
        }
    }
    return vec4<f32>(clamp(base * f.diffuse + spec, vec3<f32>(0.0), vec3<f32>(1.0)), 1.0);
}

@fragment
fn fs_main(f: FsIn) -> FsOut {
    var out: FsOut;
    out.color = shade(f);
    out.id = f.id;
    return out;
}

// Colour only, for frames whose instance IDs nobody reads.
@fragment
fn fs_rgb(f: FsIn) -> @location(0) vec4<f32> {
    return shade(f);
}

// The colour of a matte fragment: `shade` without its specular term.
fn shade_matte(f: FsMatteIn) -> vec4<f32> {
    let base = pattern(f.params.x, f.params.y, f.local, f.color.rgb);
    return vec4<f32>(clamp(base * f.diffuse, vec3<f32>(0.0), vec3<f32>(1.0)), 1.0);
}

@fragment
fn fs_matte(f: FsMatteIn) -> FsOut {
    var out: FsOut;
    out.color = shade_matte(f);
    out.id = f.id;
    return out;
}

@fragment
fn fs_matte_rgb(f: FsMatteIn) -> @location(0) vec4<f32> {
    return shade_matte(f);
}

// The background of a view whose clear colour differs from the pass's: one triangle covering
// the view's region (instance index = view index), drawn first.
struct ClearOut {
    @builtin(position) clip: vec4<f32>,
    @builtin(clip_distances) clip_distances: array<f32, 4>,
    @location(0) @interpolate(flat) view_index: u32,
};

@vertex
fn vs_clear(@builtin(vertex_index) i: u32, @builtin(instance_index) view_index: u32) -> ClearOut {
    let clip = vec4<f32>(f32(i32(i & 1u) * 4 - 1), f32(i32(i >> 1u) * 4 - 1), 1.0, 1.0);
    var out: ClearOut;
    out.clip = to_atlas(clip, views[view_index].region);
    out.clip_distances = region_clip(clip);
    out.view_index = view_index;
    return out;
}

struct ClearIn {
    @builtin(position) clip: vec4<f32>,
    @location(0) @interpolate(flat) view_index: u32,
};

@fragment
fn fs_clear(f: ClearIn) -> FsOut {
    var out: FsOut;
    out.color = vec4<f32>(views[f.view_index].background.rgb, 1.0);
    out.id = 0u;
    return out;
}

@fragment
fn fs_clear_rgb(f: ClearIn) -> @location(0) vec4<f32> {
    return vec4<f32>(views[f.view_index].background.rgb, 1.0);
}
