//! What the GPU examples share: the CPU renderer's image of a scene (the
//! reference they time and compare against) and the per-pixel error measure.

use std::sync::atomic::{AtomicUsize, Ordering};

use airlight_core::scene::Scene;

/// The CPU renderer's image of `scene` (airlight-core's `Scene::pixel`),
/// row-major, rows shared by `threads` std threads (the CLI does the same
/// with rayon).
pub fn cpu_image(scene: &Scene, threads: usize) -> Vec<[f64; 3]> {
    let (w, h) = (scene.camera.width() as usize, scene.camera.height() as usize);
    let next = AtomicUsize::new(0);
    let rows: Vec<(usize, Vec<[f64; 3]>)> = std::thread::scope(|s| {
        let hs: Vec<_> = (0..threads.max(1))
            .map(|_| {
                s.spawn(|| {
                    let mut mine = Vec::new();
                    loop {
                        let j = next.fetch_add(1, Ordering::Relaxed);
                        if j >= h {
                            break;
                        }
                        let row: Vec<[f64; 3]> = (0..w)
                            .map(|i| scene.pixel(i as u32, j as u32).unwrap().radiance())
                            .collect();
                        mine.push((j, row));
                    }
                    mine
                })
            })
            .collect();
        hs.into_iter().flat_map(|h| h.join().unwrap()).collect()
    });
    let mut image = vec![[0.0; 3]; w * h];
    for (j, row) in rows {
        image[j * w..(j + 1) * w].copy_from_slice(&row);
    }
    image
}

/// The largest over channels of `|gpu - cpu| / max(|cpu|, 1e-6)`.
pub fn pixel_error(gpu: [f32; 3], cpu: [f64; 3]) -> f64 {
    (0..3).fold(0.0f64, |e, c| {
        e.max((gpu[c] as f64 - cpu[c]).abs() / cpu[c].abs().max(1e-6))
    })
}

/// The processor time (user + system, all threads) this process has used,
/// in seconds, from /proc/self/stat (Linux; 0 elsewhere): on a shared
/// machine a fairer measure of work than wall time.
#[allow(dead_code)]
pub fn process_cpu_s() -> f64 {
    let Ok(stat) = std::fs::read_to_string("/proc/self/stat") else {
        return 0.0;
    };
    // the fields after the command name (which may hold spaces) in parentheses
    let Some(rest) = stat.rsplit_once(')').map(|(_, r)| r) else {
        return 0.0;
    };
    let f: Vec<&str> = rest.split_whitespace().collect();
    // utime and stime: fields 14 and 15 of proc(5), 12 and 13 after the name
    let ticks = |i: usize| f.get(i).and_then(|x| x.parse::<f64>().ok()).unwrap_or(0.0);
    // USER_HZ is 100 on every Linux ABI
    (ticks(11) + ticks(12)) / 100.0
}
