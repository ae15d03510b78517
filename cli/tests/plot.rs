//! `forcetrack plot`: the run's panels as SVG and PNG files, drawn by the
//! page's drawing code; bad input refused in one line, nothing left behind.

// Not every helper is used here.
#[allow(dead_code)]
mod common;

use std::path::Path;

use common::{
    entries, forcetrack, scratch_dir, stderr, stdout, with_closed_stdout, with_full_stdout,
};

/// Decodes a PNG: (width, height, RGB bytes).
fn decode(path: &Path) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(path).expect("open"),
    ));
    let mut reader = decoder.read_info().expect("a PNG header");
    let mut pixels = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut pixels).expect("a PNG frame");
    assert_eq!(info.color_type, png::ColorType::Rgb);
    pixels.truncate(info.buffer_size());
    (info.width, info.height, pixels)
}

/// Pixels within 24 of `colour` in every channel.
fn pixels_near(pixels: &[u8], colour: [u8; 3]) -> usize {
    pixels
        .chunks_exact(3)
        .filter(|p| p.iter().zip(colour).all(|(&a, b)| a.abs_diff(b) <= 24))
        .count()
}

#[test]
fn an_svg_holds_all_five_panels_with_their_captions_and_legends() {
    let dir = scratch_dir("plot-svg");
    let path = dir.join("fig.svg");
    let output = forcetrack(&["plot", "--output", path.to_str().unwrap()]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(stderr(&output).is_empty(), "{}", stderr(&output));
    let svg = std::fs::read_to_string(&path).expect("the SVG");
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    // 900 px wide, five panels of 300 px.
    assert!(
        svg.contains("width=\"900\"") && svg.contains("height=\"1500\""),
        "{}",
        &svg[..200]
    );
    for caption in [
        "Position",
        "Stiffness estimate",
        "Contact force",
        "Actuator force",
        "Lyapunov function and sliding variable",
    ] {
        // plotters writes each text on a line of its own.
        assert!(svg.contains(&format!("\n{caption}\n")), "caption {caption}");
    }
    // Subscripts are text runs of their own: "F" then "d" (never "F_d").
    assert!(
        !svg.contains("F_d") && !svg.contains("x_r"),
        "markup leaked into the SVG"
    );
    assert!(svg.contains("desired force"));
    // V's axis is labelled in whole decades.
    assert!(svg.contains("\n10⁻"), "V's decade labels");
    assert_eq!(entries(&dir), ["fig.svg"], "no temporary file left");
}

#[test]
fn a_png_is_drawn_at_twice_the_size_with_the_runs_curves_and_one_panel_on_request() {
    let dir = scratch_dir("plot-png");
    let all = dir.join("all.png");
    let output = forcetrack(&["plot", "--output", all.to_str().unwrap()]);
    assert!(output.status.success(), "{}", stderr(&output));
    let (width, height, pixels) = decode(&all);
    assert_eq!((width, height), (1800, 3000), "2× of 900 × (5 × 300)");
    // The robot's x, F_e, F_in and V are drawn in the light theme's blue.
    let blue = pixels_near(&pixels, [0, 114, 178]);
    assert!(blue > 20_000, "{blue} blue pixels");
    // Text is drawn (the bundled font): dark ink on the left axis titles.
    let ink = pixels_near(&pixels, [40, 40, 40]);
    assert!(ink > 5_000, "{ink} ink pixels");

    let force = dir.join("force.png");
    let output = forcetrack(&[
        "plot",
        "--output",
        force.to_str().unwrap(),
        "--panel",
        "force",
        "--scale",
        "1",
        "--width",
        "640",
        "--panel-height",
        "320",
        "--theme",
        "dark",
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let (width, height, pixels) = decode(&force);
    assert_eq!((width, height), (640, 320));
    // The dark theme's background covers most of it.
    let background = pixels_near(&pixels, [24, 26, 30]);
    assert!(background > 640 * 320 / 2, "{background} background pixels");
}

#[test]
fn saturation_and_sampling_show_their_marks() {
    let dir = scratch_dir("plot-marks");
    let (plain, marked) = (dir.join("plain.svg"), dir.join("marked.svg"));
    let output = forcetrack(&["plot", "--output", plain.to_str().unwrap()]);
    assert!(output.status.success(), "{}", stderr(&output));
    let output = forcetrack(&[
        "plot",
        "--output",
        marked.to_str().unwrap(),
        "--set",
        "ts=0.004",
        "--set",
        "f_max=3",
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let (plain, marked) = (
        std::fs::read_to_string(plain).unwrap(),
        std::fs::read_to_string(marked).unwrap(),
    );
    // The continuous controller keeps V non-increasing: no band, no key.
    assert!(!plain.contains("V rising"));
    assert!(!plain.contains("saturation"));
    assert!(
        marked.contains("V rising"),
        "a 4 ms sampled controller lets V rise"
    );
    assert!(marked.contains("saturation"), "±f_max drawn when set");
}

#[test]
fn bad_input_is_one_line_naming_the_value_and_leaves_no_file() {
    let dir = scratch_dir("plot-bad");
    let file = |name: &str| dir.join(name).to_string_lossy().into_owned();
    for (args, expected) in [
        (vec!["plot", "--output", &file("fig.pdf")], ".svg or .png"),
        (vec!["plot", "--output", &file("fig")], ".svg or .png"),
        (
            vec!["plot", "--output", &file("f.svg"), "--panel", "velocity"],
            "\"velocity\"",
        ),
        (
            vec!["plot", "--output", &file("f.svg"), "--theme", "neon"],
            "\"neon\"",
        ),
        (
            vec!["plot", "--output", &file("f.svg"), "--width", "5"],
            "100 to 8000",
        ),
        (
            vec!["plot", "--output", &file("f.png"), "--scale", "1e400"],
            "0.5 to 4",
        ),
        (
            vec!["plot", "--output", &file("f.png"), "--scale", "NaN"],
            "0.5 to 4",
        ),
        (
            vec!["plot", "--output", &file("f.svg"), "--dt", "1e-7"],
            "dt",
        ),
        (
            vec!["plot", "--output", "/nonexistent-dir/f.svg"],
            "cannot create",
        ),
        (
            vec!["plot", "--output", &file("f.svg"), "--set", "k=1e400"],
            "k",
        ),
    ] {
        let output = forcetrack(&args);
        let message = stderr(&output);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {message}");
        assert_eq!(message.lines().count(), 1, "{args:?}: {message}");
        assert!(message.contains(expected), "{args:?}: {message}");
        assert!(!message.contains("panicked"), "{args:?}");
    }
    // A run that fails (α = 1e-12 with K = 500 exhausts the step budget,
    // as in the sweep tests) is exit 1 with its reason, and leaves no file.
    let output = forcetrack(&[
        "plot",
        "--output",
        &file("f.svg"),
        "--set",
        "alpha=1e-12",
        "--set",
        "k=500",
        "--ode45",
        "--t-end",
        "2",
    ]);
    let message = stderr(&output);
    assert_eq!(output.status.code(), Some(1), "{message}");
    assert_eq!(message.lines().count(), 1, "{message}");
    assert!(message.contains("t = "), "the time reached: {message}");
    assert!(
        entries(&dir).is_empty(),
        "files left behind: {:?}",
        entries(&dir)
    );
}

/// `--output` a device or pipe writes to it; a rename would have replaced
/// it with a file (as root, `/dev/null` itself).
#[test]
fn an_output_that_is_not_a_regular_file_is_written_to_not_replaced() {
    let output = forcetrack(&["simulate", "--dt", "1", "--output", "/dev/stdout"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    assert!(text.starts_with("t,x,v,"), "{text}");
    assert_eq!(text.lines().count(), 1 + 6, "header and t = 0…5 s");
    let output = forcetrack(&["simulate", "--dt", "1", "--output", "/dev/null"]);
    assert!(output.status.success(), "{}", stderr(&output));
    use std::os::unix::fs::FileTypeExt;
    let null = std::fs::metadata("/dev/null").expect("/dev/null");
    assert!(
        null.file_type().is_char_device(),
        "/dev/null must stay a device"
    );
}

/// `plot` writes nothing to stdout: a closed or a full one changes nothing.
#[test]
fn a_closed_or_full_stdout_still_draws_the_figure() {
    let dir = scratch_dir("plot-streams");
    let path = dir.join("fig.svg");
    let args = [
        "plot",
        "--output",
        path.to_str().unwrap(),
        "--panel",
        "force",
    ];
    for run in [with_closed_stdout, with_full_stdout] {
        let output = run(&args);
        assert!(output.status.success(), "{}", stderr(&output));
        let svg = std::fs::read_to_string(&path).expect("the SVG");
        assert!(svg.contains("Contact force"));
        std::fs::remove_file(&path).expect("remove the SVG");
    }
}

/// A run whose |F_in| is absurd (T_s = 50 ms: 2e5 N for F_d = 1 N) keeps
/// F_d readable on the force axis: what lies beyond ±5 F_d is drawn on the
/// edge, and the key says so. Trial B's axis is whole.
#[test]
fn the_force_axis_of_an_absurd_run_keeps_f_d_readable() {
    let dir = scratch_dir("plot-absurd");
    let (plain, absurd) = (dir.join("plain.svg"), dir.join("absurd.svg"));
    for (path, extra) in [(&plain, None), (&absurd, Some("ts=0.05"))] {
        let mut args = vec![
            "plot",
            "--panel",
            "force",
            "--output",
            path.to_str().unwrap(),
        ];
        if let Some(set) = extra {
            args.extend(["--set", set]);
        }
        let output = forcetrack(&args);
        assert!(output.status.success(), "{}", stderr(&output));
    }
    let plain = std::fs::read_to_string(&plain).expect("the SVG");
    let absurd = std::fs::read_to_string(&absurd).expect("the SVG");
    assert!(!plain.contains("drawn on the edge"));
    assert!(absurd.contains("drawn on the edge"), "the key says so");
    // No tick of the axis beyond ±10 N (F̂_e reached 1.26e6 N).
    assert!(
        !absurd.contains("\n1e6\n") && !absurd.contains("200000"),
        "the ticks stay near F_d"
    );
}
