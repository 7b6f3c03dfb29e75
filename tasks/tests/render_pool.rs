//! The renderer pool and the colour-only pipeline on the real adapter (lavapipe on CI): every
//! renderer of a pool, and frames with or without instance IDs, give the same pixels.

use glam::{Mat4, Vec3};
use spp_tasks::sim::render::{Camera, Light, Material, Pattern, RenderPool, Scene, View};
use spp_tasks::sim::Shape;

fn scene() -> Scene {
    let mut s = Scene {
        lights: vec![Light::Directional {
            direction: [0.3, -0.4, 1.0],
            color: [1.0, 1.0, 1.0],
            intensity: 1.0,
        }],
        ambient: [0.3, 0.3, 0.3],
        background: [0.2, 0.3, 0.4],
        ..Default::default()
    };
    let at = |x: f32, y: f32, z: f32| Mat4::from_translation(Vec3::new(x, y, z));
    for (i, pattern) in Pattern::ALL.into_iter().enumerate() {
        let y = i as f32 * 0.25 - 0.5;
        s.add_shape(
            Shape::Box { half: [0.1, 0.1, 0.1] },
            at(1.0, y, 0.0),
            Material::patterned([0.7, 0.5, 0.3], pattern),
            10 + i as u32,
        );
        s.add_shape(
            Shape::Sphere { radius: 0.08 },
            at(1.3, y, 0.2),
            Material::patterned([0.3, 0.6, 0.8], pattern),
            20 + i as u32,
        );
    }
    s
}

fn views() -> Vec<View> {
    (0..3)
        .map(|i| View {
            scene: 0,
            camera: Camera::look_at(
                Vec3::new(-0.2, 0.1 * i as f32, 0.4),
                Vec3::new(1.1, 0.0, 0.05),
                70.0,
                96,
                80,
            ),
        })
        .collect()
}

#[test]
fn two_renderers_of_a_pool_draw_the_same_pixels() {
    let pool = RenderPool::new(2);
    assert_eq!((pool.capacity(), pool.open_count()), (2, 0));
    let first = pool.acquire().expect("a Vulkan adapter (lavapipe on CPU machines)");
    // The first renderer is busy: the pool opens its second.
    let mut second = pool.acquire().unwrap();
    assert_eq!(pool.open_count(), 2);
    let scenes = [scene()];
    let b = second.render(&scenes, &views(), true).unwrap();
    drop(second);
    let mut first = first;
    let a = first.render(&scenes, &views(), true).unwrap();
    assert_eq!(a, b, "the pool's renderers differ");
    drop(first);
    // Both free again: the next acquire finds one without opening a third.
    assert_eq!(pool.render(&scenes, &views(), true).unwrap(), a);
    assert_eq!(pool.open_count(), 2);
}

#[test]
fn colour_only_frames_equal_the_colour_of_frames_with_ids() {
    let pool = RenderPool::new(1);
    let scenes = [scene()];
    let with_ids = pool.render(&scenes, &views(), true).unwrap();
    let rgb_only = pool.render(&scenes, &views(), false).unwrap();
    for (a, b) in with_ids.iter().zip(&rgb_only) {
        assert!(a.ids.is_some() && b.ids.is_none());
        assert_eq!(a.image, b.image, "the colour-only pipeline changes pixels");
        assert!(a.pixels_of(10) > 20 && a.pixels_of(24) > 10, "the boxes and spheres are seen");
    }
}

#[test]
fn a_pool_of_one_waits_for_its_renderer() {
    let pool = std::sync::Arc::new(RenderPool::new(1));
    let scenes = [scene()];
    let alone = pool.render(&scenes, &views(), false).unwrap();
    let threads: Vec<_> = (0..3)
        .map(|_| {
            let pool = pool.clone();
            std::thread::spawn(move || pool.render(&[scene()], &views(), false).unwrap())
        })
        .collect();
    for t in threads {
        assert_eq!(t.join().unwrap(), alone);
    }
    assert_eq!(pool.open_count(), 1);
}
