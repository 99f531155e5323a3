//! Seeded arena families: determinism, validity over many seeds, errors named.

use rrl_sim::{Arena, CarConfig, FAMILIES, Layer, Shape, SimError, Start, World};

/// Seeds every family is checked on.
const SEEDS: u64 = 200;

/// A fixed stream of actions (a 64-bit LCG), the same on every platform.
fn actions(n: usize) -> impl Iterator<Item = usize> {
    let mut state = 7u64;
    (0..n).map(move |_| {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 33) as usize % 6
    })
}

/// True when some action moves the car 0.2 m or more from `pose` without contact.
fn leaves(world: &mut World, pose: rrl_sim::Pose2) -> bool {
    world.set_pose(pose).unwrap();
    let at = world.snapshot();
    (0..6).any(|a| {
        let o = world.step(a).unwrap();
        world.restore(&at);
        !o.hit && o.distance_moved >= 0.2
    })
}

#[test]
fn every_family_and_seed_gives_a_valid_arena_a_world_can_drive_in() {
    for &name in FAMILIES {
        for seed in 0..SEEDS {
            let arena = Arena::family(name, seed).unwrap_or_else(|e| panic!("{name}-{seed}: {e}"));
            assert_eq!(arena.name, format!("{name}-{seed}"));
            assert!(
                arena
                    .description
                    .starts_with(&format!("{name} family, seed {seed}"))
            );
            let Some(Start::Pose(pose)) = arena.starts.first().copied() else {
                panic!("{name}-{seed}: the first start is not a pose");
            };
            let mut world = World::new(&arena, CarConfig::default(), seed).unwrap();
            assert!(world.clearance_at(pose, 1.0) >= 0.15, "{name}-{seed}");
            assert!(
                leaves(&mut world, pose),
                "{name}-{seed}: stuck at the start"
            );
            let free = arena.free_cell_indices(0.5).unwrap();
            assert!(free.len() >= 8, "{name}-{seed}: {} free cells", free.len());
            let from_pose = Arena::from_parts(
                "pose only",
                arena.obstacles.clone(),
                vec![Start::Pose(pose)],
            )
            .unwrap();
            assert_eq!(
                from_pose.free_cell_indices(0.5).unwrap(),
                free,
                "{name}-{seed}: free floor the start cannot reach"
            );
            world.reset(Some(seed));
            for a in actions(200) {
                world.step(a).unwrap();
            }
        }
    }
}

#[test]
fn report_seeds_give_valid_arenas_too() {
    for &name in FAMILIES {
        for seed in 1000..1100 {
            let arena = Arena::family(name, seed).unwrap_or_else(|e| panic!("{name}-{seed}: {e}"));
            World::new(&arena, CarConfig::default(), seed).unwrap();
        }
    }
}

/// FNV-1a over the bits of every obstacle and start of `arena`.
fn fingerprint(arena: &Arena, mut h: u64) -> u64 {
    let mut eat = |v: f32| {
        for b in v.to_bits().to_le_bytes() {
            h = (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3);
        }
    };
    for o in &arena.obstacles {
        let (lo, hi) = o.shape.bounds();
        lo.into_iter().chain(hi).for_each(&mut eat);
        eat(f32::from(o.layer.mask()));
    }
    for s in &arena.starts {
        match *s {
            Start::Pose(p) => [p.x, p.y, p.heading].into_iter().for_each(&mut eat),
            Start::Region { min, max, .. } => min.into_iter().chain(max).for_each(&mut eat),
        }
    }
    h
}

#[test]
fn same_name_and_seed_give_the_same_arena_bit_for_bit() {
    for &name in FAMILIES {
        for seed in [0, 1, 99, u64::MAX] {
            let a = Arena::family(name, seed).unwrap();
            let b = Arena::family(name, seed).unwrap();
            assert_eq!(a, b, "{name}-{seed}");
            assert_eq!(fingerprint(&a, 0), fingerprint(&b, 0));
        }
        assert_ne!(
            Arena::family(name, 5).unwrap().obstacles,
            Arena::family(name, 6).unwrap().obstacles,
            "{name}"
        );
    }
}

/// Pins the draws of seeds 0..20 of every family: a change to a generator, the
/// generator's arithmetic or the validity rule shows here (update deliberately,
/// with a CHANGELOG entry: it changes every family arena).
#[test]
fn golden_fingerprint_of_the_first_draws() {
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    for &name in FAMILIES {
        for seed in 0..20 {
            h = fingerprint(&Arena::family(name, seed).unwrap(), h);
        }
    }
    assert_eq!(h, GOLDEN, "{h:#018x}");
}

const GOLDEN: u64 = 0xacab_69a7_a311_f899;

/// True when `p` is inside the closed polyline of wall segments (even-odd rule on
/// a ray towards +x).
fn inside_walls(arena: &Arena, p: [f32; 2]) -> bool {
    let mut inside = false;
    for o in &arena.obstacles {
        if let Shape::Segment { a, b } = o.shape
            && (a[1] > p[1]) != (b[1] > p[1])
        {
            let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            if x > p[0] {
                inside = !inside;
            }
        }
    }
    inside
}

#[test]
fn polygon_rooms_free_cells_are_inside_their_walls_and_exclude_the_outside() {
    for seed in 0..50 {
        let arena = Arena::family("polygon", seed).unwrap();
        let grid = arena.cell_grid(0.5).unwrap();
        let free = arena.free_cells(0.5).unwrap();
        for c in &free {
            assert!(inside_walls(&arena, *c), "polygon-{seed}: {c:?} is outside");
        }
        let inside = (0..grid.len())
            .map(|i| grid.centre(i))
            .filter(|&c| inside_walls(&arena, c) && !arena.point_blocked(c))
            .count();
        assert!(
            free.len() < grid.len(),
            "polygon-{seed}: the outside counted"
        );
        assert!(free.len() <= inside, "polygon-{seed}");
    }
}

#[test]
fn tall_table_tops_do_not_block_free_cells() {
    // Cells under a table top, between its legs, are free floor.
    let arena = (0..50)
        .map(|s| Arena::family("furnished", s).unwrap())
        .find(|a| a.obstacles.iter().any(|o| o.layer == Layer::Tall))
        .unwrap();
    let grid = arena.cell_grid(0.5).unwrap();
    let free = arena.free_cell_indices(0.5).unwrap();
    let under_tops = (0..grid.len()).filter(|&i| {
        let c = grid.centre(i);
        !arena.point_blocked(c)
            && arena
                .obstacles
                .iter()
                .any(|o| o.layer == Layer::Tall && o.shape.contains(c))
    });
    for i in under_tops {
        assert!(free.contains(&i), "{}: cell {i}", arena.name);
    }
}

#[test]
fn an_unknown_family_is_an_error_listing_the_known_ones() {
    let e = Arena::family("attic", 1).unwrap_err();
    assert!(
        matches!(
            e,
            SimError::UnknownName {
                kind: "arena family",
                ..
            }
        ),
        "{e:?}"
    );
    let m = e.to_string();
    assert!(m.contains("attic"), "{m}");
    for name in FAMILIES {
        assert!(m.contains(name), "{m}");
    }
}
