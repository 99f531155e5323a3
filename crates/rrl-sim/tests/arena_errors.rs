//! Arena files with each kind of error are rejected with a message naming the place.

use rrl_sim::{Arena, SimError};

const WALLS: &str = "[[walls]]\npoints = [[0, 0], [4, 0], [4, 4], [0, 4]]\nclosed = true\n";

fn err(text: &str) -> String {
    match Arena::from_toml_str(text) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn syntax_error_names_the_line() {
    let m = err(&format!("{WALLS}[[starts]]\nx = 1.0\ny = = 2\n"));
    assert!(m.contains("line 6"), "{m}");
}

#[test]
fn missing_field_is_named() {
    let m = err(&format!(
        "{WALLS}[[circles]]\nradius = 0.1\n[[starts]]\nx = 1\ny = 1\n"
    ));
    assert!(m.contains("missing field `center`"), "{m}");
}

#[test]
fn bad_layer_value_is_rejected() {
    let m = err(&format!(
        "{WALLS}[[boxes]]\ncenter = [1, 1]\nsize = [1, 1]\nlayer = \"ceiling\"\n[[starts]]\nx = 3\ny = 3\n"
    ));
    assert!(m.contains("ceiling") && m.contains("line"), "{m}");
}

#[test]
fn unknown_field_is_rejected() {
    let m = err(&format!(
        "{WALLS}[[boxes]]\ncentre = [1, 1]\nsize = [1, 1]\n[[starts]]\nx = 3\ny = 3\n"
    ));
    assert!(m.contains("centre"), "{m}");
}

#[test]
fn polyline_needs_two_points() {
    let m = err(&format!(
        "{WALLS}[[walls]]\npoints = [[1, 1]]\n[[starts]]\nx = 3\ny = 3\n"
    ));
    assert!(m.contains("walls[1].points: need at least 2 points"), "{m}");
}

#[test]
fn non_finite_number_is_rejected() {
    let m = err(&format!(
        "{WALLS}[[circles]]\ncenter = [1, 1]\nradius = nan\n[[starts]]\nx = 3\ny = 3\n"
    ));
    assert!(
        m.contains("circles[0].radius") && m.contains("finite"),
        "{m}"
    );
    let m = err(&format!(
        "{WALLS}[[boxes]]\ncenter = [inf, 1]\nsize = [1, 1]\n[[starts]]\nx = 3\ny = 3\n"
    ));
    assert!(m.contains("boxes[0].center"), "{m}");
}

#[test]
fn start_inside_an_obstacle_is_rejected() {
    let m = err(&format!(
        "{WALLS}[[boxes]]\ncenter = [1, 1]\nsize = [1, 1]\n[[starts]]\nx = 1.2\ny = 0.9\n"
    ));
    assert!(
        m.contains("starts[0]") && m.contains("inside an obstacle"),
        "{m}"
    );
    let m = err(&format!("{WALLS}[[starts]]\nx = 9\ny = 1\n"));
    assert!(m.contains("outside the arena"), "{m}");
}

#[test]
fn empty_arena_is_rejected() {
    assert!(err("[[starts]]\nx = 1\ny = 1\n").contains("empty arena"));
    assert!(err(WALLS).contains("start"));
}

#[test]
fn start_that_cannot_hold_the_car_fails_world_creation() {
    // The point is free, but a 0.45 m car does not fit 0.1 m from the wall.
    let arena = Arena::from_toml_str(&format!("{WALLS}[[starts]]\nx = 0.1\ny = 2\n")).unwrap();
    let e = rrl_sim::World::new(&arena, rrl_sim::CarConfig::default(), 0).unwrap_err();
    assert!(matches!(e, SimError::InvalidArena { .. }), "{e}");
}

#[test]
fn builtins_load_and_unknown_names_list_the_known() {
    for name in Arena::builtin_names() {
        let a = Arena::builtin(name).unwrap();
        assert!(!a.obstacles.is_empty() && !a.starts.is_empty());
    }
    let m = Arena::builtin("nope").unwrap_err().to_string();
    assert!(m.contains("room") && m.contains("clutter"), "{m}");
}

#[cfg(feature = "fs")]
#[test]
fn from_path_reads_files_and_reports_io_errors() {
    let dir = std::env::temp_dir().join(format!("rrl-sim-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("room.toml");
    std::fs::write(&path, Arena::builtin_source("room").unwrap()).unwrap();
    assert_eq!(
        Arena::from_path(&path).unwrap(),
        Arena::builtin("room").unwrap()
    );
    assert!(matches!(
        Arena::from_path(dir.join("missing.toml")),
        Err(SimError::Io(_))
    ));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn random_arena_that_cannot_fit_its_boxes_fails_instead_of_hanging() {
    let params = rrl_sim::RandomArenaParams {
        width: 1.0,
        height: 1.0,
        box_size: [0.5, 0.8],
        clear_radius: 0.5,
        ..Default::default()
    };
    let err = rrl_sim::Arena::random(0, &params).unwrap_err();
    assert!(err.to_string().contains("n_boxes"), "{err}");
}
