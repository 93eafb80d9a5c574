//! The flume's geometry (REFERENCE.md section 3): post and slit widths for every spacing, the
//! dam's position, the bed profile and the roughness layer.

use slitflow::flume::{Dam, Flume};
use slitflow::scenario::{DamSpec, FlumeSpec, Toe, WallSpec};

fn paper_flume(b_over_dmax: f64) -> FlumeSpec {
    let text = format!("[dam]\nb_over_dmax = {b_over_dmax}\n");
    toml::from_str(&text).unwrap()
}

#[test]
fn posts_and_slits_follow_table_2() {
    // REFERENCE.md section 3, from paper Table 2: b, post width (W - 2b)/3, sum(b)/W.
    for (b_over_dmax, b, post) in [
        (1.0, 0.03, 0.18),
        (3.0, 0.09, 0.14),
        (5.0, 0.15, 0.10),
        (7.0, 0.21, 0.06),
    ] {
        let f = Flume::new(&paper_flume(b_over_dmax));
        let dam = f.dam.as_ref().unwrap();
        assert!((dam.b - b).abs() < 1e-12, "b at b/d_max {b_over_dmax}");
        assert!(
            (dam.post_width - post).abs() < 1e-12,
            "post width at b/d_max {b_over_dmax}"
        );
        assert_eq!(dam.posts.len(), 3);
        let open: f64 = dam.posts.windows(2).map(|w| w[1].0 - w[0].1).sum();
        assert!(
            (open / 0.6 - 2.0 * b / 0.6).abs() < 1e-12,
            "sum(b)/W at {b_over_dmax}"
        );
        assert!((dam.posts[0].0 + 0.3).abs() < 1e-12 && (dam.posts[2].1 - 0.3).abs() < 1e-12);
        assert!(
            dam.posts[1].0 < 0.0 && dam.posts[1].1 > 0.0,
            "the middle post straddles the centre line"
        );
    }
}

#[test]
fn closed_dam_is_one_wall_across_the_channel() {
    let f = Flume::new(&paper_flume(0.0));
    let walls = f.walls(None);
    assert_eq!(walls.posts.len(), 1);
    match &walls.specs[walls.posts[0]] {
        WallSpec::Box { half_extents, .. } => {
            assert!((half_extents[1] - 0.3).abs() < 1e-12);
            assert!((half_extents[2] - 0.15).abs() < 1e-12, "0.3 m high");
        }
        other => panic!("the dam is a box, got {other:?}"),
    }
}

#[test]
fn dam_stands_2_85_m_up_from_the_plain_toe_and_profile_drops_2_m() {
    let f = Flume::new(&paper_flume(3.0));
    let dam = f.dam.as_ref().unwrap();
    let toe = f.profile.sections[2].s0;
    assert!((toe - dam.face_s - 2.85).abs() < 1e-12);
    assert!(
        (dam.face_s - f.profile.sections[1].s0 - 1.0).abs() < 1e-12,
        "1 m below the slope break"
    );
    // H_i = 3.0 sin 30 + 3.85 sin 7.6 (REFERENCE.md section 3: about 2.0 m).
    let h = 3.0 * 0.5 + 3.85 * 7.6f64.to_radians().sin();
    assert!((f.profile.drop_height() - h).abs() < 1e-12);
    assert!((f.profile.drop_height() - 2.0).abs() < 0.01);
    let other = Dam::new(
        &DamSpec {
            measured_from: Toe::SlopeBreak,
            distance: 0.5,
            ..paper_flume(3.0).dam.unwrap()
        },
        0.6,
        &f.profile,
    );
    assert!((f.profile.sections[1].s0 - other.face_s - 0.5).abs() < 1e-12);
}

#[test]
fn bed_positions_round_trip_on_every_section() {
    let f = Flume::new(&paper_flume(3.0));
    for s in [0.1, 1.5, 2.5, 3.5, 5.0, 6.5, 7.5, 8.0] {
        for h in [0.0, 0.05, 0.2] {
            let p = f.point(s, h, 0.1);
            let b = f.locate(&p);
            assert!(
                (b.s - s).abs() < 1e-9 && (b.h - h).abs() < 1e-9,
                "s {s} h {h}: got {b:?}"
            );
        }
    }
    // Just above a bend the height is the distance to the nearer surface.
    let b = f.locate(&f.point(2.99, 0.2, 0.0));
    assert!(b.section == 1 && b.h < 0.2 && b.h > 0.18, "{b:?}");
}

#[test]
fn roughness_spheres_touch_in_rows_and_rest_on_the_base() {
    let f = Flume::new(&paper_flume(3.0));
    let walls = f.walls(None);
    let spheres: Vec<([f64; 3], f64)> = walls
        .specs
        .iter()
        .filter_map(|w| match w {
            WallSpec::Sphere { center, radius, .. } => Some((*center, *radius)),
            _ => None,
        })
        .collect();
    let flume: Vec<_> = spheres.iter().filter(|s| s.1 == 0.010).collect();
    let plain: Vec<_> = spheres.iter().filter(|s| s.1 == 0.025).collect();
    // 30 per row across 0.6 m at 20 mm; 12 per row at 50 mm on the plain.
    assert_eq!(plain.len(), 60 * 12);
    let rows = (3.0f64 / 0.02).floor() as usize + (3.85f64 / 0.02).floor() as usize;
    let under_posts = rows * 30 - flume.len();
    assert!(
        under_posts > 0 && under_posts < 3 * 4 * 30,
        "spheres under the posts are left out: {under_posts}"
    );
    for (c, r) in &spheres {
        let b = f.locate(&slitflow::math::Vec3::from(*c));
        assert!(
            (b.h - r).abs() < 1e-9,
            "a roughness sphere rests on the base"
        );
    }
    let lateral: Vec<f64> = flume.iter().take(30).map(|s| s.0[1]).collect();
    for w in lateral.windows(2) {
        assert!(
            (w[1] - w[0] - 0.02).abs() < 1e-12,
            "neighbours touch across the channel"
        );
    }
}

#[test]
fn half_width_model_keeps_one_side_and_half_the_middle_post() {
    let mut spec = paper_flume(3.0);
    spec.half_width = true;
    let f = Flume::new(&spec);
    assert_eq!(f.lateral, (0.0, 0.3));
    let walls = f.walls(None);
    assert_eq!(
        walls.posts.len(),
        2,
        "half the middle post and the post on the wall"
    );
    let full = Flume::new(&paper_flume(3.0)).walls(None);
    let count = |w: &[WallSpec]| {
        w.iter()
            .filter(|w| matches!(w, WallSpec::Sphere { .. }))
            .count()
    };
    assert_eq!(2 * count(&walls.specs), count(&full.specs));
}
