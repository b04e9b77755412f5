//! GPU renders of the default avatar. Each test prints a skip message and passes when the
//! machine has no Vulkan driver or the avatar is not found.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use std::path::Path;
use std::process::Command;

use common::*;
use signcast_render::{
    ApngSink, Background, Camera, CameraPreset, GifSink, MemorySink, Mp4Sink, RenderError,
    RenderSettings, frame_file_name, render_to_file,
};

fn small(width: u32, height: u32) -> RenderSettings {
    RenderSettings {
        msaa: 4,
        ..RenderSettings::new(width, height, 25.0)
    }
}

fn ffprobe(path: &Path, entries: &str) -> String {
    let out = Command::new("ffprobe")
        .args([
            "-v",
            "error",
            "-count_frames",
            "-show_entries",
            entries,
            "-of",
            "default=nw=1",
        ])
        .arg(path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "ffprobe: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

fn field<'a>(probe: &'a str, key: &str) -> &'a str {
    probe
        .lines()
        .find_map(|l| l.strip_prefix(&format!("{key}=")))
        .unwrap_or_else(|| panic!("no {key} in {probe}"))
}

#[test]
fn moving_clip_makes_a_valid_mp4_with_one_frame_per_clip_frame() {
    let Some(model) = avatar_or_skip("mp4 test") else {
        return;
    };
    let Some(mut renderer) = renderer_or_skip("mp4 test") else {
        return;
    };
    let clip = arm_raise_clip(model, 1.24);
    let settings = small(320, 240);
    let dir = scratch("mp4");
    let out = dir.join("out.mp4");
    let stats = render_to_file(&mut renderer, model, &clip, &settings, &out, None).unwrap();
    assert_eq!(stats.frames, 31);
    let bytes = std::fs::read(&out).unwrap();
    // Fast start: the index (moov) comes before the media data (mdat).
    let find = |tag: &[u8]| bytes.windows(4).position(|w| w == tag).unwrap();
    assert!(find(b"moov") < find(b"mdat"), "moov after mdat");
    let leftovers: Vec<_> = std::fs::read_dir(&dir).unwrap().flatten().collect();
    assert_eq!(leftovers.len(), 1, "temporary files left: {leftovers:?}");

    if !have("ffprobe") || !have("ffmpeg") {
        eprintln!("ffprobe/ffmpeg not installed: skipping the container checks");
        return;
    }
    let probe = ffprobe(
        &out,
        "stream=codec_name,nb_read_frames,nb_frames,duration,width,height:format=format_name,duration",
    );
    assert_eq!(field(&probe, "codec_name"), "h264");
    assert!(field(&probe, "format_name").contains("mp4"), "{probe}");
    assert_eq!(field(&probe, "width"), "320");
    assert_eq!(field(&probe, "nb_frames"), "31");
    assert_eq!(field(&probe, "nb_read_frames"), "31");
    let duration: f64 = field(&probe, "duration").parse().unwrap();
    assert!((duration - 31.0 / 25.0).abs() < 1e-3, "duration {duration}");
    let decode = Command::new("ffmpeg")
        .args(["-v", "error", "-i"])
        .arg(&out)
        .args(["-f", "null", "-"])
        .output()
        .unwrap();
    assert!(decode.status.success());
    assert!(
        decode.stderr.is_empty(),
        "ffmpeg reported: {}",
        String::from_utf8_lossy(&decode.stderr)
    );
    let _ = std::fs::remove_dir_all(dir);
}

/// The rest pose of the default avatar at 256×256 against the committed golden image
/// (regenerate with `SIGNCAST_BLESS=1`).
#[test]
fn rest_pose_matches_the_golden_image() {
    let Some(model) = avatar_or_skip("golden test") else {
        return;
    };
    let Some(mut renderer) = renderer_or_skip("golden test") else {
        return;
    };
    let mut sink = MemorySink::default();
    renderer
        .render_clip(model, &still_clip(0.04), &small(256, 256), &mut sink)
        .unwrap();
    assert_eq!(sink.frames.len(), 1);
    let frame = &sink.frames[0];
    let golden = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/rest_upper_body_256.png");
    if std::env::var_os("SIGNCAST_BLESS").is_some() {
        let mut png = Vec::new();
        signcast_render::encode_png(&mut png, 256, 256, frame, false).unwrap();
        std::fs::write(&golden, png).unwrap();
        eprintln!("blessed {}", golden.display());
        return;
    }
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(&golden).unwrap_or_else(|e| {
            panic!(
                "{}: {e} (create it with SIGNCAST_BLESS=1)",
                golden.display()
            )
        }),
    ));
    let mut reader = decoder.read_info().unwrap();
    let mut rgb = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut rgb).unwrap();
    assert_eq!((info.width, info.height), (256, 256));
    assert_eq!(info.color_type, png::ColorType::Rgb);
    let ours: Vec<u8> = frame
        .chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect();
    let diff = mean_abs_diff(&ours, &rgb[..info.buffer_size()]);
    assert!(
        diff <= 2.0,
        "mean absolute difference {diff:.3}/255 from the golden image"
    );
}

#[test]
fn frames_of_a_moving_clip_differ_and_a_still_clip_repeats() {
    let Some(model) = avatar_or_skip("frame difference test") else {
        return;
    };
    let Some(mut renderer) = renderer_or_skip("frame difference test") else {
        return;
    };
    let settings = small(160, 120);
    let mut moving = MemorySink::default();
    renderer
        .render_clip(model, &arm_raise_clip(model, 0.4), &settings, &mut moving)
        .unwrap();
    assert_eq!(moving.frames.len(), 10);
    for (i, pair) in moving.frames.windows(2).enumerate() {
        assert!(
            mean_abs_diff(&pair[0], &pair[1]) > 0.05,
            "frames {i} and {} are the same",
            i + 1
        );
    }
    let mut still = MemorySink::default();
    renderer
        .render_clip(model, &still_clip(0.2), &settings, &mut still)
        .unwrap();
    assert_eq!(still.frames.len(), 5);
    assert!(still.frames.iter().all(|f| *f == still.frames[0]));
    // The still clip is the rest pose, which is where the moving clip starts.
    assert!(mean_abs_diff(&still.frames[0], &moving.frames[0]) < 0.01);
    assert!(mean_abs_diff(&still.frames[0], &moving.frames[9]) > 1.0);
}

#[test]
fn transparent_background_has_clear_corners_and_an_opaque_avatar() {
    let Some(model) = avatar_or_skip("transparency test") else {
        return;
    };
    let Some(mut renderer) = renderer_or_skip("transparency test") else {
        return;
    };
    let settings = RenderSettings {
        background: Background::Transparent,
        ..small(200, 150)
    };
    let mut sink = MemorySink::default();
    renderer
        .render_clip(model, &still_clip(0.04), &settings, &mut sink)
        .unwrap();
    let f = &sink.frames[0];
    let alpha = |x: usize, y: usize| f[(y * 200 + x) * 4 + 3];
    for (x, y) in [(0, 0), (199, 0), (0, 149), (199, 149)] {
        assert_eq!(alpha(x, y), 0, "corner {x},{y}");
    }
    // The chest is in the middle of the upper-body framing.
    assert_eq!(alpha(100, 75), 255);
}

#[test]
fn presets_and_explicit_cameras_frame_differently() {
    let Some(model) = avatar_or_skip("camera test") else {
        return;
    };
    let Some(mut renderer) = renderer_or_skip("camera test") else {
        return;
    };
    let mut covered = Vec::new();
    let cameras = [
        Camera::Preset(CameraPreset::Face),
        Camera::Preset(CameraPreset::UpperBody),
        Camera::Preset(CameraPreset::FullBody),
        Camera::Explicit {
            eye: glam::Vec3::new(0.0, 1.5, 30.0),
            target: glam::Vec3::new(0.0, 1.5, 0.0),
            fov_y_degrees: 20.0,
        },
    ];
    for camera in cameras {
        let settings = RenderSettings {
            camera,
            background: Background::Transparent,
            ..small(128, 128)
        };
        let mut sink = MemorySink::default();
        renderer
            .render_clip(model, &still_clip(0.04), &settings, &mut sink)
            .unwrap();
        let opaque = sink.frames[0].chunks_exact(4).filter(|p| p[3] > 0).count();
        covered.push(opaque as f64 / (128.0 * 128.0));
    }
    // The closer the framing, the more of the image is avatar; from 30 m it is a speck.
    assert!(
        covered[0] > covered[1] && covered[1] > covered[2] && covered[2] > covered[3],
        "{covered:?}"
    );
    assert!(covered[3] < 0.01 && covered[3] > 0.0, "{covered:?}");
}

#[test]
fn png_folder_tar_apng_and_gif_hold_every_frame() {
    let Some(model) = avatar_or_skip("sequence test") else {
        return;
    };
    let Some(mut renderer) = renderer_or_skip("sequence test") else {
        return;
    };
    let clip = arm_raise_clip(model, 0.2);
    let settings = small(96, 64);
    let dir = scratch("sequences");

    let frames_dir = dir.join("frames/");
    render_to_file(&mut renderer, model, &clip, &settings, &frames_dir, None).unwrap();
    let mut names: Vec<String> = std::fs::read_dir(&frames_dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, (0..5).map(frame_file_name).collect::<Vec<_>>());

    let tar_path = dir.join("frames.tar");
    render_to_file(&mut renderer, model, &clip, &settings, &tar_path, None).unwrap();
    let mut archive = tar::Archive::new(std::fs::File::open(&tar_path).unwrap());
    let mut entries = Vec::new();
    for e in archive.entries().unwrap() {
        let mut e = e.unwrap();
        let name = e.path().unwrap().to_string_lossy().into_owned();
        let mut bytes = Vec::new();
        std::io::Read::read_to_end(&mut e, &mut bytes).unwrap();
        let info = png::Decoder::new(std::io::Cursor::new(bytes))
            .read_info()
            .unwrap();
        assert_eq!((info.info().width, info.info().height), (96, 64));
        entries.push(name);
    }
    assert_eq!(entries, names);

    let mut apng = Vec::new();
    renderer
        .render_clip(model, &clip, &settings, &mut ApngSink::new(&mut apng))
        .unwrap();
    let reader = png::Decoder::new(std::io::Cursor::new(&apng))
        .read_info()
        .unwrap();
    let control = reader.info().animation_control.unwrap();
    assert_eq!(control.num_frames, 5);

    let mut gif_bytes = Vec::new();
    renderer
        .render_clip(model, &clip, &settings, &mut GifSink::new(&mut gif_bytes))
        .unwrap();
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options.read_info(std::io::Cursor::new(&gif_bytes)).unwrap();
    let mut delays = Vec::new();
    while let Some(frame) = decoder.read_next_frame().unwrap() {
        delays.push(frame.delay);
    }
    assert_eq!(delays, vec![4; 5], "25 fps is 4 hundredths per frame");

    let mut mp4 = Vec::new();
    renderer
        .render_clip(model, &clip, &settings, &mut Mp4Sink::new(&mut mp4))
        .unwrap();
    assert_eq!(&mp4[4..8], b"ftyp");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn failed_renders_leave_no_output() {
    let Some(model) = avatar_or_skip("atomic output test") else {
        return;
    };
    let Some(mut renderer) = renderer_or_skip("atomic output test") else {
        return;
    };
    let dir = scratch("atomic");
    let clip = still_clip(0.1);
    // H.264 needs even sizes: the encoder refuses in begin(), after the file was opened.
    let odd = small(101, 64);
    let e = render_to_file(
        &mut renderer,
        model,
        &clip,
        &odd,
        &dir.join("odd.mp4"),
        None,
    )
    .unwrap_err();
    assert!(
        matches!(e, RenderError::Encode { format: "mp4", .. }),
        "{e}"
    );
    // A folder holding other files is not replaced, and stays as it was.
    let mine = dir.join("mine");
    std::fs::create_dir(&mine).unwrap();
    std::fs::write(mine.join("notes.txt"), b"keep").unwrap();
    let e = render_to_file(&mut renderer, model, &clip, &small(64, 64), &mine, None).unwrap_err();
    assert!(matches!(e, RenderError::Settings(_)), "{e}");
    assert_eq!(std::fs::read(mine.join("notes.txt")).unwrap(), b"keep");
    std::fs::remove_dir_all(&mine).unwrap();
    let bad_msaa = RenderSettings {
        msaa: 3,
        ..small(64, 64)
    };
    let e = render_to_file(
        &mut renderer,
        model,
        &clip,
        &bad_msaa,
        &dir.join("x.mp4"),
        None,
    )
    .unwrap_err();
    assert!(matches!(e, RenderError::Settings(_)), "{e}");
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .collect();
    assert!(left.is_empty(), "left behind: {left:?}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn morph_weights_move_the_face() {
    let Some(model) = avatar_or_skip("morph test") else {
        return;
    };
    let Some(mut renderer) = renderer_or_skip("morph test") else {
        return;
    };
    let settings = RenderSettings {
        camera: Camera::Preset(CameraPreset::Face),
        ..small(128, 128)
    };
    let render = |renderer: &mut signcast_render::Renderer, weight: f32| {
        let clip = signcast_clip::Clip {
            morphs: vec![signcast_clip::MorphTrack {
                morph: "jawOpen".into(),
                weight: signcast_clip::Curve::constant(weight),
            }],
            ..still_clip(0.04)
        };
        let mut sink = MemorySink::default();
        renderer
            .render_clip(model, &clip, &settings, &mut sink)
            .unwrap();
        sink.frames.remove(0)
    };
    let closed = render(&mut renderer, 0.0);
    let open = render(&mut renderer, 1.0);
    let rows = |f: &[u8], from: usize, to: usize| f[from * 128 * 4..to * 128 * 4].to_vec();
    // The mouth is in the lower half of the face framing; the brow and hair do not move.
    let lower = mean_abs_diff(&rows(&closed, 64, 128), &rows(&open, 64, 128));
    let upper = mean_abs_diff(&rows(&closed, 0, 40), &rows(&open, 0, 40));
    assert!(
        lower > 0.4,
        "jawOpen changed the lower face by only {lower:.3}"
    );
    assert!(lower > upper * 5.0, "lower {lower:.3} vs upper {upper:.3}");
    assert!(
        upper < 0.2,
        "jawOpen changed the top of the head by {upper:.3}"
    );
    assert_eq!(
        closed,
        render(&mut renderer, 0.0),
        "renders are deterministic"
    );
}

/// A sink that refuses its third frame, as a closed network stream would.
struct FailingSink(usize);

impl signcast_render::FrameSink for FailingSink {
    fn begin(&mut self, _: &signcast_render::VideoInfo) -> Result<(), RenderError> {
        Ok(())
    }
    fn frame(&mut self, f: &signcast_render::FrameImage<'_>) -> Result<(), RenderError> {
        self.0 += 1;
        if f.index == 2 {
            return Err(RenderError::Settings("client went away".into()));
        }
        Ok(())
    }
    fn finish(&mut self) -> Result<(), RenderError> {
        panic!("finish after a failed frame");
    }
}

#[test]
fn a_failed_sink_stops_the_render_and_the_renderer_goes_on() {
    let Some(model) = avatar_or_skip("failing sink test") else {
        return;
    };
    let Some(mut renderer) = renderer_or_skip("failing sink test") else {
        return;
    };
    let clip = arm_raise_clip(model, 0.4);
    let settings = small(64, 64);
    let mut failing = FailingSink(0);
    let e = renderer
        .render_clip(model, &clip, &settings, &mut failing)
        .unwrap_err();
    assert!(e.to_string().contains("client went away"), "{e}");
    assert_eq!(failing.0, 3, "frames after the failure were delivered");
    let mut sink = MemorySink::default();
    renderer
        .render_clip(model, &clip, &settings, &mut sink)
        .unwrap();
    assert_eq!(sink.frames.len(), 10);
    assert!(sink.finished);
}
