//! Rendering on the real adapter (lavapipe on CI): colours, instance IDs, golden image,
//! determinism, batching and materials.

use std::path::Path;
use std::sync::{Mutex, OnceLock};

use glam::{Mat4, Quat, Vec3};
use spp_tasks::sim::render::png::load_png;
use spp_tasks::sim::render::{
    save_png, Camera, Frame, Light, Material, Pattern, Renderer, Scene, View,
};
use spp_tasks::sim::Shape;

fn renderer() -> std::sync::MutexGuard<'static, Renderer> {
    static R: OnceLock<Mutex<Renderer>> = OnceLock::new();
    R.get_or_init(|| {
        Mutex::new(Renderer::new().expect("a Vulkan adapter (lavapipe on CPU machines)"))
    })
    .lock()
    .unwrap_or_else(|e| e.into_inner())
}

fn lit(mut s: Scene) -> Scene {
    s.lights = vec![Light::Directional {
        direction: [0.3, -0.4, 1.0],
        color: [1.0, 1.0, 1.0],
        intensity: 1.0,
    }];
    s.ambient = [0.3, 0.3, 0.3];
    s.background = [0.2, 0.3, 0.4];
    s
}

fn red_box() -> Scene {
    let mut s = Scene::default();
    s.add_shape(
        Shape::Box { half: [0.1, 0.1, 0.1] },
        Mat4::from_translation(Vec3::new(1.0, 0.0, 0.0)),
        Material::plain([0.9, 0.05, 0.05]),
        7,
    );
    let mut s = lit(s);
    // A light from behind the camera, so the face toward it is lit.
    s.lights.push(Light::Directional {
        direction: [-1.0, 0.0, 0.2],
        color: [1.0, 1.0, 1.0],
        intensity: 0.8,
    });
    s
}

fn small_scene() -> Scene {
    let mut s = Scene::default();
    let at = |x: f32, y: f32, z: f32| Mat4::from_translation(Vec3::new(x, y, z));
    s.add_shape(
        Shape::Box { half: [1.5, 1.5, 0.01] },
        at(0.0, 0.0, -0.01),
        Material::patterned([0.8, 0.8, 0.8], Pattern::Checker),
        1,
    );
    s.add_shape(
        Shape::Box { half: [0.4, 0.3, 0.02] },
        at(0.0, 0.0, 0.4),
        Material::patterned([0.6, 0.4, 0.2], Pattern::Wood),
        2,
    );
    s.add_shape(
        Shape::Sphere { radius: 0.08 },
        at(-0.1, 0.1, 0.5),
        Material::plain([0.85, 0.1, 0.1]),
        3,
    );
    s.add_shape(
        Shape::Cylinder { radius: 0.07, half_length: 0.05 },
        at(0.15, -0.05, 0.47),
        Material::patterned([0.7, 0.7, 0.75], Pattern::Metal),
        4,
    );
    s.add_shape(
        Shape::Capsule { radius: 0.03, half_length: 0.08 },
        Mat4::from_rotation_translation(Quat::from_rotation_y(1.2), Vec3::new(0.0, -0.2, 0.47)),
        Material::patterned([0.2, 0.5, 0.9], Pattern::Fabric),
        5,
    );
    let mut s = lit(s);
    s.lights.push(Light::Point {
        position: [0.5, 0.5, 1.2],
        color: [1.0, 0.9, 0.8],
        intensity: 0.6,
    });
    s
}

fn camera(w: u32, h: u32) -> Camera {
    Camera::look_at(Vec3::new(1.1, 0.9, 1.1), Vec3::new(0.0, 0.0, 0.4), 60.0, w, h)
}

fn render_one(scene: &Scene, cam: Camera) -> Frame {
    renderer()
        .render(std::slice::from_ref(scene), &[View { scene: 0, camera: cam }], true)
        .unwrap()
        .remove(0)
}

#[test]
fn a_red_box_in_front_of_the_camera_is_red_with_its_id_at_the_centre() {
    let cam = Camera::look_at(Vec3::ZERO, Vec3::new(1.0, 0.0, 0.0), 60.0, 64, 48);
    let f = render_one(&red_box(), cam);
    let [r, g, b] = f.image.pixel(32, 24);
    assert!(r > 150 && g < 60 && b < 60, "centre pixel {:?}", [r, g, b]);
    assert_eq!(f.ids.as_ref().unwrap()[24 * 64 + 32], 7);
    // The corner shows the background, with id 0.
    assert_eq!(f.ids.as_ref().unwrap()[0], 0);
    let bg = f.image.pixel(0, 0);
    assert!(bg.iter().zip([51u8, 76, 102]).all(|(a, b)| a.abs_diff(b) <= 1), "background {bg:?}");
    assert!(f.pixels_of(7) > 40, "{} pixels", f.pixels_of(7));
}

#[test]
fn the_small_scene_matches_its_golden_image() {
    let f = render_one(&small_scene(), camera(160, 120));
    let golden = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/small_scene.png");
    if std::env::var_os("SPP_BENCH_BLESS").is_some() {
        save_png(&f.image, &golden).unwrap();
    }
    let want = load_png(&golden).expect("golden image (regenerate with SPP_BENCH_BLESS=1)");
    assert_eq!((want.width, want.height), (160, 120));
    let diff: Vec<u8> = f.image.rgb.iter().zip(&want.rgb).map(|(a, b)| a.abs_diff(*b)).collect();
    let mean = diff.iter().map(|&d| f64::from(d)).sum::<f64>() / diff.len() as f64;
    let large = diff.iter().filter(|&&d| d > 24).count();
    assert!(
        mean < 1.5 && large < diff.len() / 200,
        "mean abs diff {mean:.2}, {large} large differences"
    );
}

#[test]
fn two_renders_on_the_same_adapter_are_identical() {
    let a = render_one(&small_scene(), camera(96, 96));
    let b = render_one(&small_scene(), camera(96, 96));
    assert_eq!(a, b);
    let fresh = Renderer::new()
        .unwrap()
        .render(&[small_scene()], &[View { scene: 0, camera: camera(96, 96) }], true)
        .unwrap();
    assert_eq!(a, fresh[0], "a second renderer gives the same pixels");
}

/// Batching moves a view to another place in the atlas; the viewport transform's rounding then
/// differs by at most one intensity level on a few edge pixels (deterministic for a fixed batch).
#[test]
fn batched_views_match_views_rendered_alone() {
    // The second scene's background differs from the first's: its views draw their own.
    let mut other = red_box();
    other.background = [0.9, 0.1, 0.6];
    let scenes = vec![small_scene(), other];
    let views: Vec<View> = (0..10)
        .map(|i| View {
            scene: i % 2,
            camera: if i % 2 == 0 {
                camera(84, 84)
            } else {
                Camera::look_at(Vec3::ZERO, Vec3::X, 50.0 + i as f32, 84, 84)
            },
        })
        .collect();
    let batch = renderer().render(&scenes, &views, true).unwrap();
    for (i, (v, f)) in views.iter().zip(&batch).enumerate() {
        let alone = render_one(&scenes[v.scene], v.camera);
        let pairs = || f.image.rgb.iter().zip(&alone.image.rgb);
        let differing = pairs().filter(|(a, b)| a != b).count();
        let max = pairs().map(|(a, b)| a.abs_diff(*b)).max().unwrap();
        assert!(
            max <= 2 && differing * 1000 <= f.image.rgb.len(),
            "view {i}: {differing} bytes differ, by up to {max}"
        );
        let ids_differ = f
            .ids
            .as_ref()
            .unwrap()
            .iter()
            .zip(alone.ids.as_ref().unwrap())
            .filter(|(a, b)| a != b)
            .count();
        assert!(ids_differ * 200 <= 84 * 84, "view {i}: {ids_differ} ids differ");
        let corner = f.image.pixel(0, 0);
        let want = scenes[v.scene].background.map(|c| (c * 255.0) as u8);
        assert!(
            corner.iter().zip(want).all(|(a, b)| a.abs_diff(b) <= 1),
            "view {i} background {corner:?}"
        );
    }
}

#[test]
fn the_five_patterns_look_different() {
    let cam = Camera::look_at(Vec3::new(0.0, 0.0, 1.0), Vec3::ZERO, 60.0, 64, 64);
    let mut cam = cam;
    cam.rotation = Quat::from_rotation_y(std::f32::consts::FRAC_PI_2);
    let images: Vec<Vec<u8>> = Pattern::ALL
        .iter()
        .map(|&p| {
            let mut s = Scene::default();
            s.add_shape(
                Shape::Box { half: [1.0, 1.0, 0.01] },
                Mat4::IDENTITY,
                Material::patterned([0.6, 0.5, 0.4], p),
                1,
            );
            render_one(&lit(s), cam).image.rgb
        })
        .collect();
    for i in 0..images.len() {
        for j in i + 1..images.len() {
            let d: f64 = images[i]
                .iter()
                .zip(&images[j])
                .map(|(a, b)| f64::from(a.abs_diff(*b)))
                .sum::<f64>()
                / images[i].len() as f64;
            assert!(
                d > 2.0,
                "{:?} and {:?} differ by only {d:.2} per channel",
                Pattern::ALL[i],
                Pattern::ALL[j]
            );
        }
    }
}

#[test]
fn bad_requests_are_errors_not_panics() {
    let cam = camera(0, 10);
    let err =
        renderer().render(&[red_box()], &[View { scene: 0, camera: cam }], false).unwrap_err();
    assert!(err.to_string().contains("camera size 0x10"), "{err}");
    let err = renderer()
        .render(&[red_box()], &[View { scene: 3, camera: camera(8, 8) }], false)
        .unwrap_err();
    assert!(err.to_string().contains("scene 3 of 1"), "{err}");
}
