//! End-of-frame statistics (`Option "statistics" "endofframe" [1]`, `chiaro render
//! --stats`): time per stage, grids, micropolygons, shaded points, rays, texture tiles
//! and the memory peak.

use std::time::Duration;

/// What one frame did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FrameStats {
    /// Bounding, culling and splitting the primitives into jobs (wall time).
    pub planning: Duration,
    /// The buckets: shading the jobs they need, sampling, filtering (wall time).
    pub buckets: Duration,
    /// The part of the buckets' work spent dicing and shading, summed over threads.
    pub shading: Duration,
    pub film: Duration,
    /// Jobs planned, and grids shaded (the others were hidden or off screen).
    pub jobs: usize,
    pub grids: usize,
    pub micropolygons: usize,
    pub points: usize,
    /// Rays cast by `trace()` (and `environment("raytrace")`), those that met something,
    /// and shadow rays (`transmission()`, `visibility()`, traced shadows).
    pub rays: usize,
    pub ray_hits: usize,
    pub shadow_rays: usize,
    /// Records worked out for the irradiance caches (`occlusion()`, `indirectdiffuse()`)
    /// and the caches they are in.
    pub irradiance_records: usize,
    pub irradiance_caches: usize,
    /// Photons sent by the frame's lights, those stored, and the time they took.
    pub photons: Option<(u64, usize, Duration)>,
    /// The photon maps a photon pass wrote, with their photons.
    pub photon_maps: Vec<(String, usize)>,
    /// What the tile cache read of made textures, and let go to stay within its bound.
    pub tiles: chiaro_texture::TileStats,
}

impl FrameStats {
    /// The report, one line per figure.
    pub fn lines(&self, frame: Option<i32>) -> Vec<String> {
        let secs = |d: Duration| d.as_secs_f64();
        let total = self.planning + self.buckets + self.film;
        let rate = |n: usize, d: Duration| {
            if d.is_zero() {
                String::new()
            } else {
                format!(" ({:.2} M/s)", n as f64 / secs(d) / 1e6)
            }
        };
        let mut out = vec![
            format!(
                "frame {}: {:.3} s",
                frame.map_or("-".to_owned(), |n| n.to_string()),
                secs(total)
            ),
            format!("  bound, split    {:.3} s", secs(self.planning)),
            format!("  buckets         {:.3} s", secs(self.buckets)),
            format!(
                "    dice, shade   {:.3} s of thread time",
                secs(self.shading)
            ),
            format!("  imager, display {:.3} s", secs(self.film)),
            format!(
                "  jobs            {} ({} hidden or unseen)",
                self.jobs,
                self.jobs.saturating_sub(self.grids)
            ),
            format!(
                "  grids           {}{}",
                self.grids,
                rate(self.grids, self.shading)
            ),
            format!(
                "  micropolygons   {}{}",
                self.micropolygons,
                rate(self.micropolygons, self.buckets)
            ),
            format!(
                "  shaded points   {}{}",
                self.points,
                rate(self.points, self.shading)
            ),
        ];
        if self.rays + self.shadow_rays > 0 {
            out.push(format!(
                "  rays            {} traced ({} met something), {} shadow",
                self.rays, self.ray_hits, self.shadow_rays
            ));
        }
        if self.irradiance_records > 0 {
            let caches = match self.irradiance_caches {
                1 => "1 cache".to_owned(),
                n => format!("{n} caches"),
            };
            out.push(format!(
                "  irradiance      {} records in {caches}",
                self.irradiance_records
            ));
        }
        if let Some((sent, stored, took)) = self.photons {
            out.push(format!(
                "  photons         {sent} sent, {stored} stored, {:.3} s",
                secs(took)
            ));
        }
        for (path, count) in &self.photon_maps {
            out.push(format!("  photon map      {path}: {count} photons"));
        }
        let t = &self.tiles;
        if t.reads > 0 {
            out.push(format!(
                "  texture tiles   {} read, {} let go, {} KB held at most (of {} KB)",
                t.reads,
                t.evictions,
                t.peak.div_ceil(1024),
                t.budget / 1024
            ));
        }
        if let Some(peak) = memory_peak() {
            out.push(format!("  memory peak     {:.1} MB", peak as f64 / 1e6));
        }
        out
    }
}

/// The process's peak resident memory, in bytes, where the system says (Linux).
fn memory_peak() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_report_names_every_stage_and_count() {
        let s = FrameStats {
            buckets: Duration::from_millis(500),
            shading: Duration::from_millis(500),
            grids: 10,
            points: 2560,
            micropolygons: 2250,
            ..FrameStats::default()
        };
        let lines = s.lines(Some(3));
        assert_eq!(lines[0], "frame 3: 0.500 s");
        assert!(
            !lines.iter().any(|l| l.contains("rays")),
            "no rays, no line"
        );
        let traced = FrameStats {
            rays: 7,
            ray_hits: 5,
            shadow_rays: 3,
            ..s.clone()
        };
        let traced = traced.lines(None);
        assert!(
            traced
                .iter()
                .any(|l| l == "  rays            7 traced (5 met something), 3 shadow"),
            "{traced:#?}"
        );
        assert!(
            lines.iter().any(|l| l == "  grids           10 (0.00 M/s)"),
            "{lines:#?}"
        );
        assert!(
            lines
                .iter()
                .any(|l| l.starts_with("  shaded points   2560")),
            "{lines:#?}"
        );
    }
}
