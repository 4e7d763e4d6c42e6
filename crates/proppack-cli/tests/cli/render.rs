//! `proppack render`: a PNG of the requested size, deterministic, for every view.

use crate::{proppack, small_pack, temp};

/// Decodes a PNG fully; returns its size and RGB bytes.
fn decode(path: &std::path::Path) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

#[test]
fn render_writes_a_png_of_the_requested_size() {
    let dir = temp();
    small_pack(dir.path(), "pack.csv");
    let run = proppack(dir.path(), &["render", "pack.csv", "-o", "pic.png", "--width-px", "320", "--height-px", "200"]);
    let run = run.expect(0);
    assert!(run.stdout.contains("wrote pic.png (320 x 200 px"), "{}", run.stdout);
    let bytes = std::fs::read(dir.path().join("pic.png")).unwrap();
    assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n"));
    // The IHDR chunk: width and height, big-endian.
    assert_eq!(&bytes[12..16], b"IHDR");
    assert_eq!(u32::from_be_bytes(bytes[16..20].try_into().unwrap()), 320);
    assert_eq!(u32::from_be_bytes(bytes[20..24].try_into().unwrap()), 200);
    let (w, h, pixels) = decode(&dir.path().join("pic.png"));
    assert_eq!((w, h), (320, 200));
    // White background at the corner, spheres (not white) in the middle.
    assert_eq!(&pixels[..3], &[255, 255, 255]);
    let middle = ((h / 2 * w + w / 2) * 3) as usize;
    assert_ne!(&pixels[middle..middle + 3], &[255, 255, 255]);
}

#[test]
fn render_is_deterministic_and_defaults_to_the_input_name() {
    let dir = temp();
    small_pack(dir.path(), "pack.vtp");
    proppack(dir.path(), &["render", "pack.vtp", "--width-px", "200"]).expect(0);
    let first = std::fs::read(dir.path().join("pack.png")).unwrap();
    proppack(dir.path(), &["render", "pack.vtp", "--width-px", "200"]).expect(0);
    assert_eq!(std::fs::read(dir.path().join("pack.png")).unwrap(), first);
}

#[test]
fn every_view_and_colouring_renders() {
    let dir = temp();
    small_pack(dir.path(), "pack.csv");
    for view in ["x", "y", "z", "iso"] {
        for color in ["height", "rule"] {
            let out = format!("{view}-{color}.png");
            let args = ["render", "pack.csv", "-o", &out, "--view", view, "--color", color, "--height-px", "120"];
            proppack(dir.path(), &args).expect(0);
            let (_, h, _) = decode(&dir.path().join(&out));
            assert_eq!(h, 120);
        }
    }
    // A cube seen face on is square.
    let (w, h, _) = decode(&dir.path().join("x-rule.png"));
    assert_eq!(w, h);
}

#[test]
fn render_refuses_other_extensions_and_missing_files() {
    let dir = temp();
    small_pack(dir.path(), "pack.csv");
    let run = proppack(dir.path(), &["render", "pack.csv", "-o", "pic.jpg"]).expect(2);
    assert_eq!(run.stderr.trim(), "error: out pic.jpg is invalid: must be a .png file");
    proppack(dir.path(), &["render", "nothing.csv"]).expect(2);
}
