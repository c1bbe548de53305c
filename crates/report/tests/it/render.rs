//! Map figures through the public API: formats, atomic writes, errors.

use plotters::style::RGBColor;
use rlpath_map::{load_map, Map, Point};
use rlpath_report::render::{render_map, PathOverlay, RenderError};
use std::fs;
use std::path::Path;

const PNG_SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a];

fn map1() -> Map {
    load_map(concat!(env!("CARGO_MANIFEST_DIR"), "/../../maps/map1.toml")).unwrap()
}

fn overlays(map: &Map) -> Vec<PathOverlay> {
    vec![
        PathOverlay {
            label: "planned".into(),
            points: vec![
                map.start(),
                Point::new(6.75, 3.25),
                Point::new(9.25, 8.25),
                Point::new(9.25, 11.25),
                map.goal(),
            ],
            color: RGBColor(0, 90, 200),
            dashed: false,
        },
        PathOverlay {
            label: "straight line".into(),
            points: vec![map.start(), map.goal()],
            color: RGBColor(230, 120, 0),
            dashed: true,
        },
    ]
}

/// The names in `dir`, sorted.
fn entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn png_and_svg_are_written_with_the_right_magic_and_nothing_else() {
    let map = map1();
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("map1.png");
    let svg = dir.path().join("map1.SVG");
    render_map(&map, &overlays(&map), &png).unwrap();
    render_map(&map, &overlays(&map), &svg).unwrap();

    let bytes = fs::read(&png).unwrap();
    assert!(bytes.len() > 1000, "{} bytes", bytes.len());
    assert_eq!(bytes[..8], PNG_SIGNATURE);

    let text = fs::read_to_string(&svg).unwrap();
    assert!(text.contains("<svg"));
    assert!(text.contains("map1"), "the title names the map");
    assert!(
        text.contains("planned, length"),
        "the legend names the path"
    );

    assert_eq!(entries(dir.path()), ["map1.SVG", "map1.png"]);
}

#[test]
fn a_map_without_overlays_renders_and_so_do_degenerate_overlays() {
    let map = map1();
    let dir = tempfile::tempdir().unwrap();
    render_map(&map, &[], &dir.path().join("bare.png")).unwrap();
    let odd = [
        PathOverlay {
            label: String::new(),
            points: vec![],
            color: RGBColor(0, 0, 0),
            dashed: true,
        },
        PathOverlay {
            label: "one point".into(),
            points: vec![Point::new(10.0, 10.0)],
            color: RGBColor(0, 128, 0),
            dashed: false,
        },
        PathOverlay {
            // On the world's border: allowed.
            label: "corner to corner".into(),
            points: vec![Point::new(0.0, 0.0), Point::new(20.0, 20.0)],
            color: RGBColor(128, 0, 128),
            dashed: true,
        },
    ];
    render_map(&map, &odd, &dir.path().join("odd.svg")).unwrap();
    assert_eq!(entries(dir.path()), ["bare.png", "odd.svg"]);
}

#[test]
fn an_existing_file_is_replaced() {
    let map = map1();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fig.png");
    fs::write(&out, b"old contents").unwrap();
    render_map(&map, &overlays(&map), &out).unwrap();
    assert_eq!(fs::read(&out).unwrap()[..8], PNG_SIGNATURE);
    assert_eq!(entries(dir.path()), ["fig.png"]);
}

#[test]
fn an_unknown_extension_is_an_error_naming_the_path_and_the_allowed_ones() {
    let map = map1();
    let dir = tempfile::tempdir().unwrap();
    for name in ["map1.jpg", "map1", "map1.png.bak"] {
        let out = dir.path().join(name);
        let err = render_map(&map, &[], &out).unwrap_err();
        assert!(
            matches!(err, RenderError::UnsupportedExtension { .. }),
            "{err:?}"
        );
        let msg = err.to_string();
        assert!(msg.contains(&out.display().to_string()), "{msg}");
        assert!(msg.contains(".png") && msg.contains(".svg"), "{msg}");
    }
    assert!(entries(dir.path()).is_empty());
}

#[test]
fn a_missing_directory_is_an_error_not_a_panic() {
    let map = map1();
    let dir = tempfile::tempdir().unwrap();
    for name in ["map1.png", "map1.svg"] {
        let out = dir.path().join("no").join("such").join(name);
        let err = render_map(&map, &overlays(&map), &out).unwrap_err();
        assert!(matches!(err, RenderError::Io { .. }), "{err:?}");
        assert!(
            err.to_string().contains(&out.display().to_string()),
            "{err}"
        );
    }
    assert!(entries(dir.path()).is_empty());
}

#[test]
fn a_failed_rename_leaves_no_temporary_file() {
    let map = map1();
    let dir = tempfile::tempdir().unwrap();
    // A directory where the figure should go: writing the temporary file works, the
    // rename over the directory does not.
    let out = dir.path().join("taken.png");
    fs::create_dir(&out).unwrap();
    fs::write(out.join("inside"), b"x").unwrap();
    let err = render_map(&map, &overlays(&map), &out).unwrap_err();
    assert!(matches!(err, RenderError::Io { .. }), "{err:?}");
    assert_eq!(entries(dir.path()), ["taken.png"]);
    assert_eq!(entries(&out), ["inside"]);
}

#[test]
fn overlay_points_must_be_finite_and_inside_the_world() {
    let map = map1();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("bad.png");
    for bad in [
        Point::new(f64::NAN, 1.0),
        Point::new(1.0, f64::INFINITY),
        Point::new(-0.5, 3.0),
        Point::new(3.0, 20.5),
    ] {
        let overlay = PathOverlay {
            label: "wild".into(),
            points: vec![map.start(), bad],
            color: RGBColor(255, 0, 255),
            dashed: false,
        };
        let err = render_map(&map, &[overlay], &out).unwrap_err();
        match &err {
            RenderError::InvalidPoint { label, index, .. } => {
                assert_eq!((label.as_str(), *index), ("wild", 1));
            }
            other => panic!("{other:?}"),
        }
        assert!(err.to_string().contains("wild"), "{err}");
    }
    assert!(entries(dir.path()).is_empty());
}

#[test]
fn renders_from_several_threads_at_once() {
    let map = map1();
    let dir = tempfile::tempdir().unwrap();
    std::thread::scope(|s| {
        for i in 0..4 {
            let (map, dir) = (&map, dir.path());
            s.spawn(move || {
                let ext = if i % 2 == 0 { "png" } else { "svg" };
                render_map(map, &overlays(map), &dir.join(format!("f{i}.{ext}"))).unwrap();
            });
        }
    });
    assert_eq!(
        entries(dir.path()),
        ["f0.png", "f1.svg", "f2.png", "f3.svg"]
    );
}

#[test]
fn a_path_that_doubles_back_stays_inside_the_plot() {
    // A greedy policy dithering in place: tiny back-and-forth steps. Drawn as one thick
    // polyline, its miter joins spiked off across the map and past the axes.
    let map = map1();
    // (Waypoints of a DDPG run that drew such spikes.)
    let mut points = vec![map.start(), Point::new(1.2573, 4.8349)];
    let zigzag = [
        (1.2475, 5.2403),
        (1.4889, 4.7981),
        (1.3792, 5.1722),
        (1.5131, 4.8985),
        (1.39, 5.2746),
        (1.5686, 4.7955),
        (1.4247, 5.1592),
        (1.5191, 4.938),
        (1.3974, 5.3094),
        (1.5762, 4.8252),
        (1.4282, 5.1894),
        (1.5461, 4.8757),
        (1.4095, 5.2464),
        (1.5753, 4.7833),
        (1.4289, 5.1455),
        (1.5094, 4.9711),
        (1.4074, 5.3271),
    ];
    points.extend(zigzag.iter().map(|&(x, y)| Point::new(x, y)));
    let color = RGBColor(0, 200, 0);
    let overlay = vec![PathOverlay {
        label: "dither".into(),
        points,
        color,
        dashed: false,
    }];
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("dither.png");
    render_map(&map, &overlay, &path).unwrap();
    let decoder = png::Decoder::new(std::io::BufReader::new(fs::File::open(&path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    let channels = info.color_type.samples();
    let (w, h) = (info.width as usize, info.height as usize);
    // Pixels of the path's colour: all of them near the dithering spot (x 1-1.6, y 1-5.5
    // in map units, the left tenth and lower-middle of the plot), none in the lower part of
    // the image below the axis nor to the right of x = 3 map units.
    let mut stray = 0;
    for y in 0..h {
        for x in 0..w {
            let p = &buf[(y * w + x) * channels..(y * w + x) * channels + 3];
            let near = p[0] < 60 && p[1] > 160 && p[2] < 60;
            if near && (y > h * 92 / 100 || x > w * 30 / 100) {
                stray += 1;
            }
        }
    }
    assert_eq!(stray, 0, "{stray} path-coloured pixels off the path");
}
