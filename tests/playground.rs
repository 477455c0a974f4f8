//! The rendered example, headless: `examples/playground.rs` runs under Xvfb (Mesa's software
//! Vulkan), saves a screenshot and the poses of its humanoids' shapes at that frame, and the
//! picture is checked against the poses: each humanoid is drawn where its engine pose says,
//! in its own colour, upright, with the sky above its head.
//!
//! Needs `Xvfb` on PATH (Debian's `xvfb`, with `mesa-vulkan-drivers`); without it the test
//! says so and passes, unless `GAITLAB_REQUIRE_RENDER=1` (as in CI), where it fails. The
//! example must be built first: `cargo build --release --features render --example playground`.
#![cfg(feature = "render")]

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// An X server of our own, stopped when dropped: asked to terminate, so that it removes its
/// lock and socket (a killed one leaves them, and a later server on that display fails).
struct Xvfb(Child);

impl Drop for Xvfb {
    fn drop(&mut self) {
        let asked = Command::new("kill").arg(self.0.id().to_string()).status().is_ok_and(|s| s.success());
        let deadline = Instant::now() + Duration::from_secs(5);
        while asked && Instant::now() < deadline && matches!(self.0.try_wait(), Ok(None)) {
            std::thread::sleep(Duration::from_millis(20));
        }
        self.0.kill().ok();
        self.0.wait().ok();
    }
}

/// A display number with no server's lock or socket left on it, from `start` on.
fn free_display(start: u32) -> Option<u32> {
    (0..100)
        .map(|i| 90 + (start + i) % 100)
        .find(|d| !PathBuf::from(format!("/tmp/.X{d}-lock")).exists() && !PathBuf::from(format!("/tmp/.X11-unix/X{d}")).exists())
}

fn start_xvfb() -> Option<(Xvfb, String)> {
    let display = free_display(std::process::id() % 100)?;
    let child = Command::new("Xvfb")
        .args([format!(":{display}").as_str(), "-screen", "0", "1280x720x24", "-extension", "Composite", "-nolisten", "tcp"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .ok()?;
    let mut server = Xvfb(child);
    let socket = PathBuf::from(format!("/tmp/.X11-unix/X{display}"));
    let start = Instant::now();
    while !socket.exists() {
        assert!(start.elapsed() < Duration::from_secs(20), "Xvfb :{display} did not start");
        assert!(matches!(server.0.try_wait(), Ok(None)), "Xvfb :{display} exited before it served");
        std::thread::sleep(Duration::from_millis(50));
    }
    Some((server, format!(":{display}")))
}

/// The example's own binary (`cargo build --release --features render --example playground`
/// leaves it beside this test's profile; `cargo test --all-targets` builds examples only as
/// test harnesses, `playground-<hash>`, which cannot run it).
fn example() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let path = exe.parent().and_then(Path::parent).unwrap().join("examples").join("playground");
    assert!(path.is_file(), "{} is missing: build it first (cargo build --release --features render --example playground)", path.display());
    path
}

fn hue_saturation([r, g, b]: [f32; 3]) -> (f32, f32) {
    let max = r.max(g).max(b);
    let min = r.min(g).min(b);
    let chroma = max - min;
    let saturation = if max > 0.0 { chroma / max } else { 0.0 };
    let hue = if chroma <= 1e-6 {
        0.0
    } else if max == r {
        60.0 * ((g - b) / chroma).rem_euclid(6.0)
    } else if max == g {
        60.0 * ((b - r) / chroma + 2.0)
    } else {
        60.0 * ((r - g) / chroma + 4.0)
    };
    (hue, saturation)
}

fn hue_distance(a: f32, b: f32) -> f32 {
    let d = (a - b).rem_euclid(360.0);
    d.min(360.0 - d)
}

struct Picture {
    width: usize,
    height: usize,
    rgb: Vec<u8>,
    channels: usize,
}

impl Picture {
    fn read(path: &Path) -> Picture {
        let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!(info.bit_depth, png::BitDepth::Eight);
        let channels = info.color_type.samples();
        Picture { width: info.width as usize, height: info.height as usize, rgb: buf, channels }
    }

    fn at(&self, x: f32, y: f32) -> Option<[f32; 3]> {
        let (x, y) = (x.round() as i64, y.round() as i64);
        if x < 0 || y < 0 || x as usize >= self.width || y as usize >= self.height {
            return None;
        }
        let i = (y as usize * self.width + x as usize) * self.channels;
        Some([self.rgb[i] as f32 / 255.0, self.rgb[i + 1] as f32 / 255.0, self.rgb[i + 2] as f32 / 255.0])
    }

    /// Whether a pixel within `r` of (x, y) has `colour`'s hue, clearly saturated.
    fn has_hue_near(&self, x: f32, y: f32, r: i32, colour: [f32; 3]) -> bool {
        let (want, _) = hue_saturation(colour);
        (-r..=r).flat_map(|dx| (-r..=r).map(move |dy| (dx, dy))).any(|(dx, dy)| {
            self.at(x + dx as f32, y + dy as f32).is_some_and(|p| {
                let (h, s) = hue_saturation(p);
                s > 0.35 && hue_distance(h, want) < 25.0
            })
        })
    }
}

#[test]
fn the_playground_draws_its_humanoids_where_the_engine_has_them() {
    let required = std::env::var("GAITLAB_REQUIRE_RENDER").is_ok_and(|v| v == "1");
    let Some((_server, display)) = start_xvfb() else {
        assert!(!required, "GAITLAB_REQUIRE_RENDER=1 but Xvfb cannot be started (apt-get install xvfb mesa-vulkan-drivers)");
        eprintln!("skipped: no Xvfb on PATH");
        return;
    };
    let dir = std::env::temp_dir().join(format!("gaitlab-playground-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (shot, poses) = (dir.join("shot.png"), dir.join("shot.json"));
    let mut child = Command::new(example())
        .args(["--frames", "90", "--screenshot"])
        .arg(&shot)
        .arg("--poses")
        .arg(&poses)
        .env("DISPLAY", &display)
        .env_remove("WAYLAND_DISPLAY")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if start.elapsed() > Duration::from_secs(300) {
            child.kill().ok();
            panic!("the playground did not finish within 300 s");
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(status.success(), "playground failed ({status}): {stderr}");
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap_or_else(|e| panic!("report: {e}: {stderr}"));
    assert_eq!(report["screenshot_saved"], true, "{report}");

    let poses: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&poses).unwrap()).unwrap();
    let picture = Picture::read(&shot);
    assert_eq!((picture.width as u64, picture.height as u64), (poses["width"].as_u64().unwrap(), poses["height"].as_u64().unwrap()));
    // 1.5 s of engine time have passed: the humanoids have stood on their pads a while.
    assert!(poses["sim_time_s"].as_f64().unwrap() > 1.0, "{poses}");

    let humanoids = poses["humanoids"].as_array().unwrap();
    assert_eq!(humanoids.len(), 4);
    let mut heads_x = Vec::new();
    for (i, h) in humanoids.iter().enumerate() {
        let colour: Vec<f32> = h["colour"].as_array().unwrap().iter().map(|c| c.as_f64().unwrap() as f32).collect();
        let colour = [colour[0], colour[1], colour[2]];
        let shapes = h["shapes"].as_array().unwrap();
        assert!(shapes.len() >= 10, "humanoid {i}: {} shapes", shapes.len());
        let world_y = |s: &serde_json::Value| s["world"][1].as_f64().unwrap() as f32;
        let pixel = |s: &serde_json::Value| (s["pixel"][0].as_f64().unwrap() as f32, s["pixel"][1].as_f64().unwrap() as f32);
        let head = shapes.iter().max_by(|a, b| world_y(a).total_cmp(&world_y(b))).unwrap();
        let foot = shapes.iter().min_by(|a, b| world_y(a).total_cmp(&world_y(b))).unwrap();
        // Upright, by the engine: the head's shape 1.2 m above the lowest foot shape.
        assert!(world_y(head) - world_y(foot) > 1.2, "humanoid {i}: head at {} m, foot at {} m", world_y(head), world_y(foot));
        let (hx, hy) = pixel(head);
        let (_, fy) = pixel(foot);
        assert!(hy + 100.0 < fy, "humanoid {i}: the head is not drawn above the feet ({hy} vs {fy} px)");
        // Drawn there, in its own colour (the head is on the trunk, in the character's colour)...
        assert!(picture.has_hue_near(hx, hy, 3, colour), "humanoid {i}: no {colour:?} at its head ({hx}, {hy})");
        // ...and its pelvis (humanoid3d's root, the lower trunk), halfway down.
        let trunk = shapes.iter().find(|s| s["link"] == "pelvis").expect("a pelvis shape");
        assert!(
            world_y(trunk) > world_y(foot) + 0.5 && world_y(trunk) < world_y(head) - 0.3,
            "humanoid {i}: pelvis at {} m",
            world_y(trunk)
        );
        let (tx, ty) = pixel(trunk);
        assert!(picture.has_hue_near(tx, ty, 3, colour), "humanoid {i}: no {colour:?} at its trunk ({tx}, {ty})");
        // The sky above its head: nothing drawn there.
        let above = picture.at(hx, hy - 60.0).expect("the space above the head is in the picture");
        assert!(hue_saturation(above).1 < 0.2, "humanoid {i}: {above:?} above the head");
        heads_x.push(hx);
    }
    // Side by side, in the order they stand, none on top of another.
    for w in heads_x.windows(2) {
        assert!((w[1] - w[0]).abs() > 30.0, "heads at {heads_x:?}");
    }
    let increasing = heads_x.windows(2).all(|w| w[1] > w[0]);
    let decreasing = heads_x.windows(2).all(|w| w[1] < w[0]);
    assert!(increasing || decreasing, "heads at {heads_x:?}");
    std::fs::remove_dir_all(&dir).ok();
}
