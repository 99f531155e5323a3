//! Sonar geometry: ranges from the mount point, layers, specular loss, thin echoes.

mod common;

use common::{square, world_at};
use rrl_sim::Pose2;

// Sonar order: 0 left, 1 forward, 2 right, 3 up, 4 rear. The default forward
// sonar sits at the nose (x = +0.225 m in the car frame); a reading is the
// distance from that mount point to the echoing surface.

#[test]
fn forward_sonar_reads_one_metre_from_its_mount_point() {
    let arena = square("floor", "");
    let w = world_at(&arena, Pose2::new(4.0 - 1.0 - 0.225, 2.0, 0.0));
    let r = w.reading();
    assert!((r.sonar[1] - 1.0).abs() <= 0.02, "forward {}", r.sonar[1]);
}

#[test]
fn side_and_rear_sonars_see_their_walls() {
    let arena = square("floor", "");
    let w = world_at(&arena, Pose2::new(2.5, 1.5, 0.0));
    let r = w.reading().sonar;
    assert!((r[0] - (4.0 - 1.5 - 0.125)).abs() <= 0.02, "left {}", r[0]);
    assert!((r[2] - (1.5 - 0.125)).abs() <= 0.02, "right {}", r[2]);
    assert!((r[4] - (2.5 - 0.225)).abs() <= 0.02, "rear {}", r[4]);
    assert_eq!(r[3], 3.0, "up hears no floor-level wall");
}

#[test]
fn up_sonar_ignores_floor_box_and_sees_tall_top() {
    let floor_box = square(
        "floor",
        "[[boxes]]\ncenter = [3.0, 2.0]\nsize = [0.4, 1.0]\nlayer = \"floor\"\n",
    );
    let w = world_at(&floor_box, Pose2::new(1.5, 2.0, 0.0));
    let r = w.reading().sonar;
    assert_eq!(r[3], 3.0, "up ignores the floor box");
    assert!(
        (r[1] - (2.8 - 1.725)).abs() <= 0.02,
        "forward sees it: {}",
        r[1]
    );

    let table = square(
        "floor",
        "[[boxes]]\ncenter = [3.0, 2.0]\nsize = [0.4, 1.0]\nlayer = \"tall\"\n",
    );
    let w = world_at(&table, Pose2::new(1.5, 2.0, 0.0));
    let r = w.reading().sonar;
    let up_mount = 1.5 + 0.225 - 0.02;
    assert!(
        (r[3] - (2.8 - up_mount)).abs() <= 0.02,
        "up sees the top: {}",
        r[3]
    );
    assert!(
        (r[1] - (4.0 - 1.725)).abs() <= 0.02,
        "forward looks under it: {}",
        r[1]
    );
}

#[test]
fn wall_at_grazing_angle_gives_no_echo() {
    let arena = square("floor", "");
    // Heading 50°: every ray of the 30° cone meets the x = 4 wall 35°..65° off its normal.
    let w = world_at(&arena, Pose2::new(3.0, 1.0, 50f32.to_radians()));
    assert_eq!(w.reading().sonar[1], 3.0);
    // Control: at 10° the axis is well within the 22.5° limit.
    let w = world_at(&arena, Pose2::new(3.0, 1.0, 10f32.to_radians()));
    assert!(w.reading().sonar[1] < 1.0);
}

#[test]
fn thin_leg_is_heard_near_and_missed_far() {
    let leg = "[[circles]]\ncenter = [3.0, 2.0]\nradius = 0.02\n";
    let arena = square("floor", leg);
    // The leg's near surface is at x = 2.98; put the forward mount 0.4 m from it.
    let near = world_at(&arena, Pose2::new(2.98 - 0.4 - 0.225, 2.0, 0.0));
    assert!(
        (near.reading().sonar[1] - 0.4).abs() <= 0.02,
        "near {}",
        near.reading().sonar[1]
    );
    let far = world_at(&arena, Pose2::new(2.98 - 2.0 - 0.225, 2.0, 0.0));
    assert!(
        far.reading().sonar[1] > 2.5,
        "far leg is inaudible: {}",
        far.reading().sonar[1]
    );
}

#[test]
fn too_close_reads_d_min() {
    let arena = square("floor", "");
    let w = world_at(&arena, Pose2::new(4.0 - 0.225 - 0.05, 2.0, 0.0));
    assert_eq!(w.reading().sonar[1], 0.15);
}

#[test]
fn noise_and_dropout_follow_their_parameters() {
    let arena = square("floor", "");
    let mut config = rrl_sim::CarConfig::default();
    config.sonars[1].noise_sigma = 0.02;
    config.sonars[1].dropout = 0.1;
    let mut w = rrl_sim::World::new(&arena, config, 9).unwrap();
    let pose = Pose2::new(4.0 - 1.0 - 0.225, 2.0, 0.0);
    let (mut echoes, mut drops) = (Vec::new(), 0);
    for _ in 0..4000 {
        let d = w.set_pose(pose).unwrap().sonar[1];
        if d == 3.0 { drops += 1 } else { echoes.push(d) }
    }
    let n = echoes.len() as f32;
    let mean = echoes.iter().sum::<f32>() / n;
    let sd = (echoes.iter().map(|d| (d - mean).powi(2)).sum::<f32>() / n).sqrt();
    assert!((mean - 1.0).abs() < 0.003, "mean {mean}");
    assert!((sd - 0.02).abs() < 0.003, "sd {sd}");
    assert!((300..500).contains(&drops), "drops {drops} of 4000");
}

#[test]
fn sonar_with_one_ray_and_no_thin_model() {
    let leg = "[[circles]]\ncenter = [3.0, 2.0]\nradius = 0.02\n";
    let arena = square("floor", leg);
    let mut config = rrl_sim::CarConfig::default();
    config.sonars[1].n_rays = 1;
    config.sonars[1].thin_ref_width = 0.0;
    let mut w = rrl_sim::World::new(&arena, config, 0).unwrap();
    let r = w
        .set_pose(Pose2::new(2.98 - 2.0 - 0.225, 2.0, 0.0))
        .unwrap();
    assert!(
        (r.sonar[1] - 2.0).abs() < 0.01,
        "heard at 2 m without the thin model: {}",
        r.sonar[1]
    );
}

#[test]
fn thin_leg_can_fall_between_rays() {
    // Five rays over 30° are 7.5° apart; a 4 cm leg 0.6 m away at a bearing of
    // 3.75° passes 3.9 cm from both neighbouring rays and goes unheard, while
    // the same leg on the axis is heard.
    let (x0, range) = (0.6f32, 0.6f32);
    let reading_with_leg_at = |bearing_deg: f32| {
        let b = bearing_deg.to_radians();
        let leg = format!(
            "[[circles]]\ncenter = [{}, {}]\nradius = 0.02\n",
            x0 + 0.225 + range * b.cos(),
            2.0 + range * b.sin()
        );
        world_at(&square("floor", &leg), Pose2::new(x0, 2.0, 0.0))
            .reading()
            .sonar[1]
    };
    let between = reading_with_leg_at(3.75);
    assert!(between > 2.0, "the leg fell between the rays: {between}");
    let on_axis = reading_with_leg_at(0.0);
    assert!(
        (on_axis - (range - 0.02)).abs() < 0.01,
        "on the axis it is heard: {on_axis}"
    );
}
