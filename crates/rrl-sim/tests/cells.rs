//! The free-cell grid: which cells of an arena a coverage measure counts.

use rrl_sim::{Arena, CellGrid};

/// An L-shaped room: the 6 m x 4 m square without its top-right 3 m x 2 m quarter.
const L_ROOM: &str = "[[walls]]\npoints = [[0, 0], [6, 0], [6, 2], [3, 2], [3, 4], [0, 4]]\n\
                      closed = true\n[[start_regions]]\nmin = [0.5, 0.5]\nmax = [2.5, 3.5]\n";

#[test]
fn room_has_all_96_half_metre_cells() {
    let room = Arena::builtin("room").unwrap();
    let cells = room.free_cells(0.5).unwrap();
    assert_eq!(cells.len(), 96);
    assert_eq!(cells[0], [0.25, 0.25]);
    assert_eq!(cells[95], [5.75, 3.75]);
    assert_eq!(
        room.free_cell_indices(0.5).unwrap(),
        (0..96).collect::<Vec<_>>()
    );
}

#[test]
fn cell_of_inverts_centre_and_rejects_points_outside() {
    let grid = Arena::builtin("lab").unwrap().cell_grid(0.5).unwrap();
    for i in 0..grid.len() {
        let [x, y] = grid.centre(i);
        assert_eq!(grid.cell_of(x, y), Some(i));
    }
    assert_eq!(grid.cell_of(7.0, 5.0), Some(grid.len() - 1), "upper edge");
    assert_eq!(grid.cell_of(-0.01, 1.0), None);
    assert_eq!(grid.cell_of(1.0, 5.6), None);
    assert_eq!(grid.cell_of(f32::NAN, 1.0), None);
}

#[test]
fn outside_of_an_l_shaped_room_is_excluded() {
    let l_room = Arena::from_toml_str(L_ROOM).unwrap();
    let cells = l_room.free_cells(0.5).unwrap();
    // 96 cells less the missing 3 m x 2 m quarter (6 x 4 cells)
    assert_eq!(cells.len(), 96 - 24);
    assert!(cells.iter().all(|c| c[0] < 3.0 || c[1] < 2.0), "{cells:?}");
}

#[test]
fn floor_obstacles_block_cells_and_tall_ones_do_not() {
    let with = |layer: &str| {
        let text = format!(
            "{L_ROOM}[[boxes]]\ncenter = [1.0, 1.0]\nsize = [1.0, 1.0]\nlayer = \"{layer}\"\n"
        );
        Arena::from_toml_str(&text)
            .unwrap()
            .free_cells(0.5)
            .unwrap()
            .len()
    };
    assert_eq!(with("tall"), 72, "the car drives under a table top");
    assert_eq!(with("floor"), 72 - 4);
    assert_eq!(with("both"), 72 - 4);
}

#[test]
fn a_walled_off_pocket_is_not_free() {
    // A closed 1 m square of walls inside the room: its 4 cells are not reached.
    let text = "[[walls]]\npoints = [[0, 0], [6, 0], [6, 4], [0, 4]]\nclosed = true\n\
                [[walls]]\npoints = [[4, 1], [5, 1], [5, 2], [4, 2]]\nclosed = true\n\
                [[starts]]\nx = 1.0\ny = 1.0\n";
    let arena = Arena::from_toml_str(text).unwrap();
    assert_eq!(arena.free_cells(0.5).unwrap().len(), 92);
}

#[test]
fn bad_cell_sizes_are_errors_naming_cell() {
    let room = Arena::builtin("room").unwrap();
    for bad in [0.0, -0.5, f32::NAN, f32::INFINITY, 1e-4] {
        let m = room.free_cells(bad).unwrap_err().to_string();
        assert!(m.contains("cell"), "{bad}: {m}");
    }
    let m = room.cell_grid(1e-4).unwrap_err().to_string();
    assert!(m.contains(&CellGrid::MAX_CELLS.to_string()), "{m}");
    // a cell larger than the arena is one cell
    assert_eq!(room.cell_grid(100.0).unwrap().len(), 1);
}
